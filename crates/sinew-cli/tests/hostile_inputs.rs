//! Issue 20, hostile inputs through the command line: a deep `.osim` overflowed the stack of
//! `sinew summary`, 1e300 degrees in a `.mot` ran `sinew track` to exit 0 with an RMS of inf and
//! `shoulder_elv` missing from its last line, a 10^9-point sweep wrote 5.3 GB, and a junk
//! scenario was echoed whole on stderr.

use std::path::PathBuf;
use std::process::{Command, Output};

fn sinew(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_sinew")).args(args).output().expect("the sinew binary runs")
}

fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("sinew-hostile-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

#[test]
fn summary_of_an_osim_nested_fifteen_thousand_deep_is_an_error_not_an_overflow() {
    let file = scratch("deep").join("deep.osim");
    std::fs::write(
        &file,
        format!("<OpenSimDocument Version=\"40000\">\n<Model name=\"m\">\n{}{}</Model></OpenSimDocument>\n", "<a>".repeat(15_000), "</a>".repeat(15_000)),
    )
    .unwrap();
    for args in [vec!["summary", file.to_str().unwrap()], vec!["import", file.to_str().unwrap(), "-o", "/dev/null"]] {
        let run = sinew(&args);
        assert_eq!(run.status.code(), Some(1), "{args:?}");
        let stderr = String::from_utf8_lossy(&run.stderr);
        assert_eq!(
            stderr.trim_end(),
            format!("error: {}:3: elements are nested more than 256 deep (an OpenSim model nests about a dozen); refused before parsing", file.display())
        );
    }
}

#[test]
fn track_refuses_an_angle_of_1e300_degrees_naming_column_row_and_value() {
    let motion = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../sinew-input/tests/data/mot/value_1e300.mot");
    let out = scratch("1e300");
    let run = sinew(&["track", "--motion", motion.to_str().unwrap(), "--out", out.to_str().unwrap()]);
    assert_eq!(run.status.code(), Some(1));
    let stderr = String::from_utf8_lossy(&run.stderr);
    assert!(stderr.contains("value_1e300.mot: column `shoulder_elv`, row 41 (time 0.4 s): 1e300 deg is beyond ±10 rad"), "{stderr}");
    assert!(run.stdout.is_empty(), "no last line of results: {}", String::from_utf8_lossy(&run.stdout));
}

#[test]
fn track_reads_a_trial_whose_header_declares_more_rows_with_a_warning() {
    let motion = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../sinew-input/tests/data/mot/nrows_larger.mot");
    let out = scratch("nrows");
    let run = sinew(&["track", "--motion", motion.to_str().unwrap(), "--out", out.to_str().unwrap()]);
    let stderr = String::from_utf8_lossy(&run.stderr);
    assert!(run.status.success(), "{stderr}");
    assert!(stderr.contains("nrows_larger.mot:3: the header declares nRows=250 but the file has 88 rows: the 88 rows are read"), "{stderr}");
    let stdout = String::from_utf8_lossy(&run.stdout);
    let last: serde_json::Value = serde_json::from_str(stdout.lines().last().unwrap()).unwrap();
    assert_eq!(last["frames"], 88);
    // Every free coordinate is in the line: those the file gives and those held at defaults.
    let rms = last["rms_deg"].as_object().unwrap();
    assert_eq!(rms.len(), 7, "{last}");
    assert!(rms["shoulder_elv"].is_number() && rms["elbow_flexion"].is_number(), "{last}");
    assert_eq!(last["warnings"], 2, "{last}");
}

#[test]
fn a_sweep_of_a_billion_points_is_refused() {
    let out = scratch("sweep").join("d.json");
    let run = sinew(&["dynamics", "--sweep", "shoulder_elv:0:90:1000000000", "--out", out.to_str().unwrap()]);
    assert_eq!(run.status.code(), Some(1));
    let stderr = String::from_utf8_lossy(&run.stderr);
    assert!(stderr.contains("--sweep shoulder_elv:0:90:1000000000: 1000000000 points is more than 10000"), "{stderr}");
    assert!(!out.exists());
}

#[test]
fn a_junk_scenario_is_not_echoed_on_stderr() {
    let file = scratch("junk").join("junk.ron");
    std::fs::write(&file, "junk ".repeat(2_000_000)).unwrap();
    let run = sinew(&["run", file.to_str().unwrap(), "--quiet"]);
    assert_eq!(run.status.code(), Some(1));
    assert!(run.stderr.len() < 500, "{} bytes on stderr", run.stderr.len());
}
