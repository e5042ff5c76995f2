//! Every built-in scenario runs from the repository's `assets/` and produces its report, with
//! the physically meaningful outcomes the article reports.

use sinew_lab::{load, run, RunOptions};
use sinew_model::embedded;
use std::path::{Path, PathBuf};

fn assets() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../assets/scenarios")
}

fn out(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("sinew-scenario-test-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    dir
}

fn report(dir: &Path) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(dir.join("report.json")).expect("report.json written")).expect("report.json parses")
}

/// A recorded column's values over `[from, to)` seconds.
fn column(dir: &Path, file: &str, column: &str, from: f64, to: f64) -> Vec<f64> {
    let mut reader = csv::Reader::from_path(dir.join(file)).expect("recording");
    let headers = reader.headers().unwrap().clone();
    let c = headers.iter().position(|h| h == column).unwrap_or_else(|| panic!("no column {column}"));
    reader.records().map(|r| r.unwrap()).filter(|r| (from..to).contains(&r[0].parse::<f64>().unwrap())).map(|r| r[c].parse::<f64>().unwrap()).collect()
}

/// Mean of a recorded column over `[from, to)` seconds.
fn mean(dir: &Path, file: &str, name: &str, from: f64, to: f64) -> f64 {
    let values = column(dir, file, name, from, to);
    values.iter().sum::<f64>() / values.len() as f64
}

/// The largest (`highest`) or smallest value of a recorded column over `[from, to)` seconds.
fn extreme(dir: &Path, file: &str, name: &str, from: f64, to: f64, highest: bool) -> f64 {
    let values = column(dir, file, name, from, to).into_iter();
    if highest {
        values.fold(f64::NEG_INFINITY, f64::max)
    } else {
        values.fold(f64::INFINITY, f64::min)
    }
}

/// The largest magnitude of a recorded column over `[from, to)` seconds.
fn max_abs(dir: &Path, file: &str, name: &str, from: f64, to: f64) -> f64 {
    column(dir, file, name, from, to).into_iter().map(f64::abs).fold(0.0, f64::max)
}

#[test]
fn the_door_opens_under_the_hand_and_the_shoulder_flexors_work_for_it() {
    let model = embedded::default_model();
    let loaded = load(assets().join("door.ron")).expect("door.ron loads");
    // door.ron's controller: computed muscle control, the hand led along the handle's rail.
    let dir = out("door");
    let outcome = run(&loaded, &model, &dir, RunOptions::default()).expect("runs");
    assert!(outcome.complete, "{:?}", outcome.stopped_because);
    let r = report(&dir);
    assert_eq!(r["complete"], true);
    let opening = mean(&dir, "sensors.csv", "door.D_c", 9.5, 10.0);
    let push = max_abs(&dir, "sensors.csv", "door.F_Hx", 4.5, 8.0);
    println!("door: final D_c {opening:.2}, peak handle force along the opening {push:.1} N");
    // The door ends open (a third or more of its 0.9 m travel), pushed through its 15 N
    // friction and 10 N latch.
    assert!(opening > 0.3, "the door opened only {opening}");
    assert!(push > 15.0, "handle force {push} N while pushing");
    // Issue 15: the shoulder and the elbow follow the motion within 2 degrees RMS (after the
    // first 200 ms), the push included.
    for t in r["tracking"].as_array().expect("tracking") {
        let (name, rms) = (t["coordinate"].as_str().unwrap(), t["rms_deg"].as_f64().unwrap());
        println!("{name}: {rms:.2} deg RMS");
        if ["elv_angle", "shoulder_elv", "shoulder_rot", "elbow_flexion"].contains(&name) {
            assert!(rms < 2.0, "{name}: {rms} deg RMS");
        }
    }
    // The same walk and arm sweep with no door to hold: what the door itself asks of the arm.
    let mut free = loaded.clone();
    free.scenario.grasps.clear();
    let free_dir = out("door-free");
    run(&free, &model, &free_dir, RunOptions::default()).expect("runs");
    for muscle in ["DELT1", "CORB"] {
        let column = format!("{muscle}.activation");
        let (with_door, without) = (mean(&dir, "muscles.csv", &column, 5.0, 8.0), mean(&free_dir, "muscles.csv", &column, 5.0, 8.0));
        let before = mean(&dir, "muscles.csv", &column, 3.6, 4.0);
        println!("{muscle}: mean activation while opening {with_door:.4} (before grasping {before:.4}; same motion without the door {without:.4})");
        // The article: anterior deltoid and coracobrachialis activations rise while opening the door.
        assert!(with_door > without && with_door > before, "{muscle}: {with_door} vs {without} without the door, {before} before");
    }
}

/// Runs `assets/scenarios/<file>` (door.ron under another muscle law), checks its law, that it
/// ran to the end and that the door opened; gives the run's folder and report.
fn door_under(file: &str, law: sinew_engine::MuscleLaw, out_name: &str) -> (PathBuf, serde_json::Value) {
    let model = embedded::default_model();
    let loaded = load(assets().join(file)).unwrap_or_else(|e| panic!("{file} loads: {e}"));
    assert_eq!(loaded.scenario.muscle_law, law);
    let dir = out(out_name);
    let outcome = run(&loaded, &model, &dir, RunOptions::default()).expect("runs");
    assert!(outcome.complete, "{:?}", outcome.stopped_because);
    let opening = mean(&dir, "sensors.csv", "door.D_c", 9.5, 10.0);
    println!("{file}: final D_c {opening:.2}");
    assert!(opening > 0.3, "the door opened only {opening}");
    let r = report(&dir);
    (dir, r)
}

#[test]
fn the_door_opens_with_opensims_millard_muscles_too() {
    // assets/scenarios/millard/door.ron: door.ron with `muscle_law: Millard2012Rigid`.
    let (dir, r) = door_under("millard/door.ron", sinew_engine::MuscleLaw::Millard2012Rigid, "door-millard");
    for t in r["tracking"].as_array().expect("tracking") {
        let (name, rms) = (t["coordinate"].as_str().unwrap(), t["rms_deg"].as_f64().unwrap());
        println!("{name}: {rms:.2} deg RMS");
        if ["elv_angle", "shoulder_elv", "shoulder_rot", "elbow_flexion"].contains(&name) {
            assert!(rms < 2.0, "{name}: {rms} deg RMS");
        }
    }
    assert!(std::fs::read_to_string(dir.join("report.md")).unwrap().contains("Muscle law: OpenSim's Millard 2012 with a rigid tendon"));
}

#[test]
fn the_door_opens_with_opensims_elastic_tendons() {
    // assets/scenarios/millard/door_elastic.ron: door.ron with `muscle_law: Millard2012Elastic`
    // (every tendon but PECM1's elastic, each fibre length a state). The door opens as with the
    // rigid tendon; computed muscle control, which takes an elastic muscle's force as the one its
    // fibre would settle on, follows the shoulder, and the report must say plainly where the
    // motion was not followed (the forearm and wrist: README, Control).
    let (dir, r) = door_under("millard/door_elastic.ron", sinew_engine::MuscleLaw::Millard2012Elastic, "door-millard-elastic");
    let text = std::fs::read_to_string(dir.join("report.md")).unwrap();
    assert!(text.contains("Muscle law: OpenSim's Millard 2012 with the model's elastic tendons"));
    for t in r["tracking"].as_array().expect("tracking") {
        let (name, rms) = (t["coordinate"].as_str().unwrap(), t["rms_deg"].as_f64().unwrap());
        println!("{name}: {rms:.2} deg RMS");
        if ["elv_angle", "shoulder_elv", "shoulder_rot"].contains(&name) {
            assert!(rms < 2.0, "{name}: {rms} deg RMS");
        }
        if rms > 5.0 {
            assert!(
                text.contains("THE MOTION WAS NOT FOLLOWED") && text.contains(&format!("{name} {rms:.1}° RMS")),
                "{name} at {rms} deg RMS is not in the report's warning"
            );
        }
    }
}

#[test]
fn a_lower_bed_asks_more_of_biceps_and_coracobrachialis() {
    let model = embedded::default_model();
    let mut activity = Vec::new();
    for height in [8, 40, 60] {
        let loaded = load(assets().join(format!("rt1_bed_{height}cm.ron"))).expect("loads");
        let dir = out(&format!("rt1-{height}"));
        let outcome = run(&loaded, &model, &dir, RunOptions::default()).expect("runs");
        assert!(outcome.complete, "{height} cm: {:?}", outcome.stopped_because);
        let biceps = mean(&dir, "muscles.csv", "BIClong.activation", 2.0, 4.0) + mean(&dir, "muscles.csv", "BICshort.activation", 2.0, 4.0);
        let corb = mean(&dir, "muscles.csv", "CORB.activation", 2.0, 4.0);
        let handle = max_abs(&dir, "sensors.csv", "rt1.F_x", 2.0, 4.0);
        println!("{height} cm bed: rising, biceps (long + short) {biceps:.4}, coracobrachialis {corb:.4}, peak handle force along x {handle:.1} N");
        assert!(handle > 0.0, "the walker's handle should feel the hand");
        activity.push((height, biceps, corb));
    }
    let (low, mid, high) = (activity[0], activity[1], activity[2]);
    // The article: in the 8 cm case biceps and coracobrachialis work more than at 40 and 60 cm.
    // In sinew the hand's support demand grows with lower beds by assumption (crate::support);
    // what is simulated is which muscles answer it.
    assert!(low.1 > mid.1 && low.1 > high.1, "biceps {activity:?}");
    assert!(low.2 > mid.2 && low.2 > high.2, "coracobrachialis {activity:?}");
}

#[test]
fn the_validation_moves_print_the_articles_peak_force_ratios() {
    let model = embedded::default_model();
    let loaded = load(assets().join("validation.ron")).expect("loads");
    let dir = out("validation");
    let outcome = run(&loaded, &model, &dir, RunOptions::default()).expect("runs");
    assert!(outcome.complete, "{:?}", outcome.stopped_because);
    let r = report(&dir);
    let groups = r["ratios"].as_array().expect("ratios");
    assert_eq!(groups.len(), 3);
    for g in groups {
        let error = g["mean_error"].as_f64().unwrap();
        println!("{}: mean error ratio {error:.3} (article {})", g["group"], g["article_error"]);
        assert!(error.is_finite() && g["article_error"].as_f64().unwrap() > 0.0);
    }
    let text = std::fs::read_to_string(dir.join("report.md")).unwrap();
    assert!(text.contains("(article 0.125)") && text.contains("(article 0.030)") && text.contains("(article 0.127)"));
    // Issue 15's bars with the default controller (5 kg barbell): every reported coordinate
    // within 3 degrees RMS of its target after the first 200 ms, and the report says the motion
    // was followed.
    for row in r["tracking"].as_array().expect("tracking") {
        let rms = row["rms_deg"].as_f64().unwrap();
        assert!(rms <= 3.0, "{}: {rms:.2} deg RMS", row["coordinate"]);
    }
    assert_eq!(r["motion_followed"], true);
    // No move's peak more than 5 degrees short of its target: the simulated extreme within
    // 0.3 s of each move's extreme keyframe (validation.ron) against the keyframe's value.
    for (time, coordinate, target, highest) in [
        (1.5, "elbow_flexion", 115.0, true),
        (4.5, "shoulder_elv", 85.0, true),
        (8.3, "shoulder_elv", 85.0, true),
        (12.0, "shoulder_elv", 45.0, true),
        (14.9, "elbow_flexion", 10.0, false),
    ] {
        let reached = extreme(&dir, "coordinates.csv", coordinate, time - 0.3, time + 0.3, highest);
        let short = if highest { target - reached } else { reached - target };
        println!("{coordinate} at {time} s: reached {reached:.2} deg of {target} deg");
        assert!(short <= 5.0, "{coordinate} at {time} s reached {reached:.2} deg of its {target} deg target");
    }
    for plot in ["activation.svg", "force.svg", "angles.svg", "sensors.svg"] {
        assert!(std::fs::metadata(dir.join(plot)).map(|m| m.len() > 1000).unwrap_or(false), "{plot}");
    }
}

/// A scenario's `integrator:` is the one its person is stepped with, and its report says so:
/// door.ron as it is (the default, the generalized-α method) and with `integrator: RungeKutta4`
/// both open the door as far (D_c 0.639 under both, `docs/implicit_fast.md`'s scenario table:
/// within 0.01 here), and only the named one is in the report.
#[test]
fn a_scenarios_integrator_steps_its_person() {
    let model = embedded::default_model();
    let file = assets().join("door.ron");
    let text = std::fs::read_to_string(&file).unwrap();
    let with_rk4 = text.replacen("    duration: 10.0,\n", "    duration: 10.0,\n    integrator: RungeKutta4,\n", 1);
    assert_ne!(with_rk4, text, "door.ron names its duration as the test expects");
    let mut openings = Vec::new();
    for (text, expected, name) in [
        (text.as_str(), sinew_engine::Integrator::GENERALIZED_ALPHA, "GeneralizedAlpha"),
        (with_rk4.as_str(), sinew_engine::Integrator::RUNGE_KUTTA_4, "RungeKutta4"),
    ] {
        let loaded = sinew_lab::parse(text, "door.ron", assets()).unwrap();
        assert_eq!(loaded.scenario.simulation_options().integrator, expected);
        let dir = out(&format!("door_{name}"));
        let outcome = run(&loaded, &model, &dir, RunOptions::default()).expect("runs");
        assert!(outcome.complete, "{:?}", outcome.stopped_because);
        assert_eq!(report(&dir)["integrator"], name);
        openings.push(mean(&dir, "sensors.csv", "door.D_c", 9.5, 10.0));
    }
    println!("door.ron's final D_c: {:.3} (generalized-α), {:.3} (RK4)", openings[0], openings[1]);
    assert!(openings[0] > 0.6 && (openings[0] - openings[1]).abs() < 0.01, "{openings:?}");
}
