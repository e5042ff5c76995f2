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

#[test]
fn a_name_that_is_a_path_is_refused() {
    // `name` becomes runs/<name>: "../../x" wrote outside runs/.
    for name in ["../../x", "a/b", "/tmp/x", "..", ".", "a..b", "", "x\\\\y", "door task"] {
        let error = error_of(&format!(r#"(name: "{name}", duration: 1.0, {MOTION})"#));
        assert!(error.starts_with("bad.ron: name: `") && error.contains("is not a plain folder name"), "{name}: {error}");
    }
    for name in ["door", "rt1_bed_8cm", "v1.2-final"] {
        parse(&format!(r#"(name: "{name}", duration: 1.0, {MOTION})"#), "ok.ron", std::env::temp_dir()).unwrap_or_else(|e| panic!("{name}: {e}"));
    }
}

/// Issue 20: values no person or lab has ran unchecked (`kp: -50`, `mass: 1e300`, a robot
/// speed of 1e300, `dt: 1e-300`, `duration: 1e9`); each is refused with its field and bound.
#[test]
fn values_beyond_any_person_or_lab_are_refused_with_the_field() {
    let door = r#"Door((name: "door", position: (0.4, 1.0, 0.0), travel: 0.9, mass: MASS, friction: 15.0))"#;
    let walker = r#"Robot((name: "rt1", urdf: "URDF", position: (0.6, 0.0, 0.0)))"#;
    let urdf = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../assets/robots/rt1_walker.urdf");
    let walker = walker.replace("URDF", urdf.to_str().unwrap());
    let cases = [
        (
            format!(r#"(name: "x", duration: 1.0, controller: LengthPid(kp: -50.0, ki: 0.01, kd: 100.0), {MOTION})"#),
            "bad.ron: controller.kp: -50 1/m is outside [0, 10000] 1/m",
        ),
        (
            format!(r#"(name: "x", duration: 1.0, {MOTION}, objects: [{}])"#, door.replace("MASS", "1e300")),
            "bad.ron: objects[0] (door).mass: 1e300 kg is outside [0, 1000] kg",
        ),
        (
            format!(r#"(name: "x", duration: 1.0, {MOTION}, objects: [Barbell((name: "bar", mass: 5000.0))])"#),
            "objects[0] (bar).mass: 5000 kg is outside [0, 1000] kg",
        ),
        (
            format!(
                r#"(name: "x", duration: 1.0, {MOTION}, objects: [{walker}], robot_targets: [(robot: "rt1", joint: "drive", time: 0.0, target: Velocity(1e300))])"#
            ),
            "robot_targets[0].target: 1e300 m/s or rad/s is outside [-10, 10] m/s or rad/s",
        ),
        (format!(r#"(name: "x", duration: 1.0, dt: 1e-300, {MOTION})"#), "bad.ron: dt: 1e-300 s is outside [1e-5, 0.006] s"),
        (format!(r#"(name: "x", duration: 1e9, {MOTION})"#), "bad.ron: duration: 1e9 s is outside [0, 3600] s"),
        (format!(r#"(name: "x", duration: 1.0, dt: 0.007, {MOTION})"#), "bad.ron: dt: 0.007 s is too long: the built-in scenarios diverge above 0.006 s"),
        (
            format!(r#"(name: "x", duration: 1.0, person: (thorax: [(time: 0.0, position: (0.0, 1e9, 0.0))]), {MOTION})"#),
            "person.thorax[0].position[1]: 1e9 m is outside [-100, 100] m",
        ),
        (
            r#"(name: "x", duration: 1.0, motion: Scripted(keyframes: [(time: 0.0, degrees: {"shoulder_elv": 1e300})]))"#.to_string(),
            "motion.keyframes[0].degrees.shoulder_elv: 1e300 deg is outside [-573, 573] deg",
        ),
    ];
    for (text, expected) in cases {
        let error = error_of(&text);
        assert!(error.contains(expected), "expected `{expected}`, got `{error}`");
    }
}

/// Issue 20: a 50 MB junk scenario was echoed whole on stderr; errors quote at most 200
/// characters of the input.
#[test]
fn errors_quote_a_short_excerpt_of_the_input() {
    let junk = "x".repeat(5_000_000);
    let error = error_of(&junk);
    assert!(error.len() < 400, "{} characters: {}", error.len(), &error[..400.min(error.len())]);
    let name = format!("(name: \"{}/\", duration: 1.0, {MOTION})", "n".repeat(1_000_000));
    let error = error_of(&name);
    assert!(error.len() < 600 && error.contains("is not a plain folder name"), "{} characters", error.len());
}
