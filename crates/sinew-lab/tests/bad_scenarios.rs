//! Bad scenario files are refused with the field named; a run stopped early says so in its report.

use sinew_lab::{parse, run, RunOptions};
use sinew_model::embedded;
use std::sync::atomic::AtomicBool;

fn error_of(text: &str) -> String {
    parse(text, "bad.ron", std::env::temp_dir()).err().map(|e| e.to_string()).unwrap_or_else(|| panic!("accepted: {text}"))
}

const MOTION: &str = r#"motion: Scripted(keyframes: [(time: 0.0, degrees: {"shoulder_elv": 20.0})])"#;

#[test]
fn bad_fields_are_named() {
    let unknown = error_of(&format!(r#"(name: "x", duration: 1.0, {MOTION}, colour: "red")"#));
    assert!(unknown.contains("colour") && unknown.contains("bad.ron:1"), "{unknown}");
    let missing = error_of(r#"(name: "x", duration: 1.0, motion: Mot(file: "nowhere.mot"))"#);
    assert!(missing.contains("motion.file") && missing.contains("nowhere.mot"), "{missing}");
    let negative = error_of(&format!(r#"(name: "x", duration: 1.0, {MOTION}, objects: [Barbell((name: "bar", mass: -5.0))])"#));
    assert!(negative.contains("objects[0] (bar).mass") && negative.contains("-5"), "{negative}");
    let bed = error_of(&format!(r#"(name: "x", duration: 1.0, {MOTION}, objects: [Bed((name: "bed", height: -0.1, position: (0.0, 0.0, 0.0)))])"#));
    assert!(bed.contains("objects[0] (bed).height"), "{bed}");
    let grasp = error_of(&format!(r#"(name: "x", duration: 1.0, {MOTION}, grasps: [(object: "ghost")])"#));
    assert!(grasp.contains("grasps[0].object") && grasp.contains("ghost"), "{grasp}");
    let dt = error_of(&format!(r#"(name: "x", duration: 1.0, dt: 0.5, {MOTION})"#));
    assert!(dt.contains("dt"), "{dt}");
    let robot = error_of(&format!(r#"(name: "x", duration: 1.0, {MOTION}, objects: [Robot((name: "r", urdf: "missing.urdf", position: (0.0, 0.0, 0.0)))])"#));
    assert!(robot.contains("objects[0] (r).urdf"), "{robot}");
    let truncated = error_of(r#"(name: "x", duration: "#);
    assert!(truncated.contains("bad.ron:1:"), "{truncated}");
}

#[test]
fn an_interrupted_run_writes_its_recordings_and_says_its_report_is_incomplete() {
    let dir = std::env::temp_dir().join(format!("sinew-interrupted-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let loaded = parse(&format!(r#"(name: "x", duration: 5.0, {MOTION})"#), "x.ron", std::env::temp_dir()).unwrap();
    let stop = AtomicBool::new(true); // as if Ctrl-C came at once
    let outcome = run(&loaded, &embedded::default_model(), &dir, RunOptions { stop: Some(&stop), ..RunOptions::default() }).expect("stops cleanly");
    assert!(!outcome.complete);
    let report = std::fs::read_to_string(dir.join("report.md")).unwrap();
    assert!(report.contains("INCOMPLETE") && report.contains("interrupted"), "{report}");
    for file in ["coordinates.sto", "coordinates.csv", "muscles.sto", "sensors.csv"] {
        assert!(dir.join(file).exists(), "{file}");
    }
    assert!(!dir.join("report.partial").exists());
}
