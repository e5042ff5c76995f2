//! Helpers shared by the integration tests.
#![allow(dead_code)]

use std::io::Write as _;
use std::path::{Path, PathBuf};

/// The reference tables committed with the tests (`tests/data/reference/`: OpenSim 4.6's own
/// outputs for MoBL-ARMS; provenance, licence and the script that regenerates each in its
/// README.md). They are part of the repository, so a missing one is a broken checkout: the
/// tests that read them fail, never skip.
pub fn reference_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/reference")
}

/// A file of [`reference_dir`].
pub fn reference_file(name: &str) -> PathBuf {
    let path = reference_dir().join(name);
    assert!(path.is_file(), "{} is missing: the reference tables are committed with the repository", path.display());
    path
}

/// A JSON table of [`reference_dir`].
pub fn reference_json(name: &str) -> serde_json::Value {
    let path = reference_file(name);
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    serde_json::from_str(&text).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

/// `../shared/models` beside the project: the other programs' own model files (the `.osim`
/// sources), which are not copied into the repository. `None`, after printing
/// `SKIPPED: <reason>`, when it is missing; in CI (`CI` set) a missing folder fails the test
/// instead: CI always has it, so a skip there would hide a broken set-up.
pub fn shared_models(test: &str) -> Option<PathBuf> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../shared/models");
    if dir.is_dir() {
        return Some(dir);
    }
    if std::env::var_os("CI").is_some() {
        panic!("{test}: {} is missing; CI must provide ../shared beside the clone", dir.display());
    }
    // Written to the process's stderr, not through `eprintln!`, which the test harness captures
    // for passing tests: a skip is shown in every `cargo test` run.
    let _ = writeln!(std::io::stderr(), "SKIPPED: {test}: {} not found (it reads OpenSim's own .osim files from ../shared/models)", dir.display());
    None
}

/// The [`shared_models`] folder, or return from the test (after saying it is skipped).
#[macro_export]
macro_rules! require_models {
    ($test:expr) => {
        match common::shared_models($test) {
            Some(dir) => dir,
            None => return,
        }
    };
}

/// MoBL-ARMS's `.osim` in `../shared/models`.
pub fn mobl_osim(models: &Path) -> PathBuf {
    models.join("mobl_arms/MOBL_ARMS_fixed_41.osim")
}

/// Arm26's `.osim` in `../shared/models`.
pub fn arm26_osim(models: &Path) -> PathBuf {
    models.join("arm26/opensim/arm26.osim")
}

/// `value` as `f64`s.
pub fn floats(value: &serde_json::Value) -> Vec<f64> {
    value.as_array().expect("an array").iter().map(|v| v.as_f64().expect("a number")).collect()
}
