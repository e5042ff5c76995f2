//! Issue 20: the documented longest tick was 0.01 s, yet the door diverged at 7.35 s with it.
//! `scenario::bounds::MAX_DT` is the longest tick with which every built-in scenario
//! (`assets/scenarios/*.ron`) runs to its end; this test runs them all at it.

use sinew_lab::scenario::bounds::MAX_DT;
use sinew_lab::{load, run, RunOptions};
use std::path::PathBuf;

fn scenarios() -> Vec<PathBuf> {
    let folder = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../assets/scenarios");
    let mut files: Vec<PathBuf> =
        std::fs::read_dir(&folder).unwrap().map(|e| e.unwrap().path()).filter(|p| p.extension().is_some_and(|e| e == "ron")).collect();
    files.sort();
    assert_eq!(files.len(), 6, "{files:?}");
    files
}

/// Runs every built-in scenario at tick `dt` (set after loading, past the bound's check);
/// returns, per scenario, how far it ran and why it stopped.
fn run_all(dt: f64) -> Vec<(String, f64, Option<String>)> {
    scenarios()
        .iter()
        .map(|file| {
            let mut loaded = load(file).unwrap();
            loaded.scenario.dt = dt;
            let model = sinew_model::embedded::model(&loaded.scenario.model).unwrap();
            let out = std::env::temp_dir().join(format!("sinew-longest-tick-{}-{}", std::process::id(), loaded.scenario.name));
            let outcome = run(&loaded, &model, &out, RunOptions::default()).unwrap();
            let _ = std::fs::remove_dir_all(&out);
            (loaded.scenario.name.clone(), outcome.simulated, outcome.stopped_because)
        })
        .collect()
}

#[test]
fn every_built_in_scenario_runs_to_its_end_at_the_longest_tick() {
    for (name, simulated, stopped) in run_all(MAX_DT) {
        assert_eq!(stopped, None, "{name} stopped at {simulated} s with dt {MAX_DT}");
    }
}

/// The search for `MAX_DT` (0.006 ran all six to the end; 0.007 stops the door at 0.12 s):
/// `SINEW_PROBE_DT=0.007 cargo test --release -p sinew-lab --test
/// longest_tick -- --ignored --nocapture` prints how far each scenario runs at that tick.
#[test]
#[ignore]
fn probe_a_tick() {
    let dt: f64 = std::env::var("SINEW_PROBE_DT").ok().and_then(|v| v.parse().ok()).unwrap_or(0.01);
    for (name, simulated, stopped) in run_all(dt) {
        println!("dt {dt}: {name}: {simulated:.3} s, {}", stopped.as_deref().unwrap_or("to the end"));
    }
}
