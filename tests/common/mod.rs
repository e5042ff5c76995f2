//! Helpers shared by the integration tests.
#![allow(dead_code)]

use std::path::{Path, PathBuf};

/// `../shared` beside the project (read-only references and source models), or `None` with a
/// printed reason when it is missing. In CI (`CI` set) a missing `../shared` fails the test:
/// CI always has it, so a skip there would hide a broken set-up.
pub fn shared_dir() -> Option<PathBuf> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../shared");
    if dir.join("reference").is_dir() && dir.join("models").is_dir() {
        return Some(dir);
    }
    if std::env::var_os("CI").is_some() {
        panic!("{} is missing; CI must provide ../shared beside the clone", dir.display());
    }
    eprintln!("SKIPPED: {} not found (the tests that compare with OpenSim need ../shared)", dir.display());
    None
}

/// The `shared_dir()`, or return from the test (after saying it is skipped).
#[macro_export]
macro_rules! require_shared {
    () => {
        match common::shared_dir() {
            Some(dir) => dir,
            None => return,
        }
    };
}

/// MoBL-ARMS's `.osim` in `../shared`.
pub fn mobl_osim(shared: &Path) -> PathBuf {
    shared.join("models/mobl_arms/MOBL_ARMS_fixed_41.osim")
}

/// Arm26's `.osim` in `../shared`.
pub fn arm26_osim(shared: &Path) -> PathBuf {
    shared.join("models/arm26/opensim/arm26.osim")
}

/// A JSON file from `../shared/reference`.
pub fn reference_json(shared: &Path, name: &str) -> serde_json::Value {
    let path = shared.join("reference").join(name);
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    serde_json::from_str(&text).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

/// `value` as `f64`s.
pub fn floats(value: &serde_json::Value) -> Vec<f64> {
    value.as_array().expect("an array").iter().map(|v| v.as_f64().expect("a number")).collect()
}
