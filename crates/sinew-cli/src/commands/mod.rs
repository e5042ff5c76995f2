//! One module per subcommand.

pub mod bench;
pub mod bench_mjcf;
pub mod dynamics;
pub mod emg;
pub mod experiment;
pub mod fit_paths;
pub mod ik;
pub mod ik_leap;
pub mod import;
pub mod moment_arms;
pub mod output;
pub mod poses;
pub mod run;
pub mod serve;
pub mod strength;
pub mod summary;
pub mod track;
pub mod track_kinect_mjcf;
pub mod track_mjcf;
pub mod track_prepare;
pub mod view;

use anyhow::Context;
use sinew_model::Model;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;

/// The model file behind a model spec (`None` for an embedded name).
pub fn model_file(spec: &str) -> Option<PathBuf> {
    (!sinew_model::embedded::NAMES.contains(&spec) && !sinew_mjcf::EMBEDDED.contains(&spec)).then(|| PathBuf::from(spec))
}

/// A flag set by SIGINT (Ctrl-C) and SIGTERM alike (`ctrlc`'s `termination` feature; SIGHUP
/// too), for a command to stop, flush its recordings and mark its report incomplete.
pub fn stop_on_signals() -> Arc<AtomicBool> {
    let stop = Arc::new(AtomicBool::new(false));
    let flag = stop.clone();
    if let Err(error) = ctrlc::set_handler(move || flag.store(true, Ordering::Relaxed)) {
        eprintln!("warning: no signal handler ({error}): Ctrl-C and SIGTERM end the process without flushing");
    }
    stop
}

/// Whether a model spec names an MJCF model: an `.xml` file, an embedded MJCF model
/// (`myoarm`), or a `.json` that `sinew import <file>.xml` wrote (an object with `tendons` and
/// `wrap_geoms`).
pub fn is_mjcf(spec: &str) -> bool {
    let path = Path::new(spec);
    let extension = |e: &str| path.extension().is_some_and(|x| x.eq_ignore_ascii_case(e));
    if sinew_mjcf::EMBEDDED.contains(&spec) || extension("xml") {
        return true;
    }
    extension("json")
        && std::fs::read_to_string(path)
            .ok()
            .and_then(|text| serde_json::from_str::<serde_json::Value>(&text).ok())
            .is_some_and(|v| v.get("tendons").is_some() && v.get("wrap_geoms").is_some())
}

/// Loads an MJCF model spec ([`is_mjcf`]): the embedded one, an `.xml` imported now, or sinew's
/// JSON of one.
pub fn load_mjcf(spec: &str) -> anyhow::Result<sinew_mjcf::MjcfModel> {
    if let Some(embedded) = sinew_mjcf::embedded(spec) {
        return Ok(embedded?);
    }
    let path = Path::new(spec);
    if path.extension().is_some_and(|e| e.eq_ignore_ascii_case("json")) {
        let text = std::fs::read_to_string(path).with_context(|| format!("reading {spec}"))?;
        return Ok(sinew_mjcf::MjcfModel::from_json(&text, spec)?);
    }
    Ok(sinew_mjcf::import_file(path)?)
}

/// The commands that take an MJCF file, for the error of the others.
pub const MJCF_COMMANDS: &str = "summary, moment-arms, dynamics, bench, ik (a Leap recording) and track";

/// Loads a model given as an embedded name (`mobl_arms`, `arm26`), a sinew `.json` file or an
/// OpenSim `.osim` file (imported on the fly; warnings go to stderr). An MJCF file is refused
/// with the commands that read one.
pub fn load_model(spec: &str) -> anyhow::Result<Model> {
    if sinew_model::embedded::NAMES.contains(&spec) {
        return Ok(sinew_model::embedded::model(spec)?);
    }
    if is_mjcf(spec) {
        anyhow::bail!("{spec}: an MJCF model is read by {MJCF_COMMANDS} only (its muscles are MuJoCo's, which this command does not run yet)");
    }
    let path = Path::new(spec);
    if path.extension().is_some_and(|e| e.eq_ignore_ascii_case("osim")) {
        let import = sinew_osim::import_file(path)?;
        for warning in &import.warnings {
            eprintln!("warning: {warning}");
        }
        return Ok(import.model);
    }
    Model::load(path)
        .with_context(|| format!("loading model {spec} (give an embedded name: {}, a .json or an .osim file)", sinew_model::embedded::NAMES.join(", ")))
}
