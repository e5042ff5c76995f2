//! The `sinew` command line, run as a user runs it.

// Kinect and Leap frames synthesised from the model, shared with sinew-lab's tests.
#[path = "../../sinew-lab/tests/common/mod.rs"]
mod common;

use std::io::Write as _;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn sinew(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_sinew")).args(args).output().expect("the sinew binary runs")
}

fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("sinew-cli-{}-{name}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// `../shared/models` beside the repository (OpenSim's own `.osim` files, not copied into it),
/// or `None` after printing `SKIPPED: <reason>`; in CI (`CI` set) a missing folder fails.
fn shared_models(test: &str) -> Option<PathBuf> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../../shared/models");
    if dir.is_dir() {
        return Some(dir);
    }
    assert!(std::env::var_os("CI").is_none(), "{test}: {} is missing in CI", dir.display());
    // Written to the process's stderr, not through `eprintln!`, which the test harness captures
    // for passing tests: a skip is shown in every `cargo test` run.
    let _ = writeln!(
        std::io::stderr(),
        "SKIPPED: {test}: {} not found (it reads models that are not copied into the repository from ../shared/models)",
        dir.display()
    );
    None
}

#[test]
fn import_prints_the_counts_as_its_last_line() {
    let Some(models) = shared_models("import_prints_the_counts_as_its_last_line") else { return };
    let out = scratch("import").join("mobl.json");
    let run = sinew(&["import", models.join("mobl_arms/MOBL_ARMS_fixed_41.osim").to_str().unwrap(), "-o", out.to_str().unwrap()]);
    assert!(run.status.success(), "{}", String::from_utf8_lossy(&run.stderr));
    let stdout = String::from_utf8(run.stdout).unwrap();
    let counts: serde_json::Value = serde_json::from_str(stdout.lines().last().unwrap()).unwrap();
    assert_eq!(counts["bodies"], 11);
    assert_eq!(counts["coordinates"], 20);
    assert_eq!(counts["free_coordinates"], 7);
    assert_eq!(counts["couplings"], 13);
    assert_eq!(counts["muscles"], 50);
    assert_eq!(counts["path_points"]["fixed"], 280);
    assert_eq!(counts["path_points"]["moving"], 23);
    assert_eq!(counts["path_points"]["conditional"], 11);
    assert_eq!(counts["wrap_surfaces"]["cylinder"], 49);
    assert_eq!(counts["wrap_surfaces"]["ellipsoid"], 23);
    assert_eq!(counts["wrap_surfaces"]["torus"], 11);
    assert_eq!(counts["wrap_surfaces"]["sphere"], 4);
    assert!(String::from_utf8_lossy(&run.stderr).contains("phantom body"));
    assert!(out.is_file());
}

#[test]
fn import_of_a_broken_file_fails_with_the_place() {
    let dir = scratch("broken");
    let file = dir.join("broken.osim");
    std::fs::write(&file, "<OpenSimDocument Version=\"40000\"><Model name=\"m\"><BodySet>").unwrap();
    let run = sinew(&["import", file.to_str().unwrap(), "-o", dir.join("x.json").to_str().unwrap()]);
    assert!(!run.status.success());
    let stderr = String::from_utf8_lossy(&run.stderr);
    assert!(stderr.contains("broken.osim:1") && stderr.contains("truncated"), "{stderr}");
}

#[test]
fn moment_arms_from_a_poses_file() {
    let dir = scratch("poses");
    let poses = dir.join("poses.csv");
    std::fs::write(&poses, "pose,elbow_flexion,shoulder_elv\nrest,0,0.5236\nflexed,1.5708,0.5236\n").unwrap();
    let out = dir.join("arms.csv");
    let run = sinew(&["moment-arms", "--model", "mobl_arms", "--poses", poses.to_str().unwrap(), "--out", out.to_str().unwrap()]);
    assert!(run.status.success(), "{}", String::from_utf8_lossy(&run.stderr));
    let text = std::fs::read_to_string(&out).unwrap();
    let mut lines = text.lines();
    assert_eq!(lines.next(), Some("pose,muscle,coordinate,length_m,moment_arm_m,path"));
    assert_eq!(lines.count(), 2 * 50 * 7);
    // BIClong flexes the elbow: a positive moment arm about elbow_flexion at 90 degrees.
    let row = text.lines().find(|l| l.starts_with("flexed,BIClong,elbow_flexion,")).unwrap();
    let arm: f64 = row.split(',').nth(4).unwrap().parse().unwrap();
    assert!(arm > 0.03 && arm < 0.06, "{row}");
    assert!(row.ends_with(",exact"), "{row}");
}

/// `--path-model fitted` writes what the engine runs on: the embedded fit's lengths and moment
/// arms (those of `sinew_path::fit::FittedPaths`, to the CSV's 10 significant digits), exact
/// wrapping for the muscles whose fit is not reliable, as the engine does; muscles fitted within
/// 0.1 mm of OpenSim's wrapping over their sample (their fit report) are within 0.1 mm of the
/// exact output here too.
#[test]
fn moment_arms_on_the_engines_fitted_paths() {
    use sinew_path::fit::{embedded_fit, PathFit, MOBL_ARMS_FIT_JSON};
    let dir = scratch("fitted");
    let poses = dir.join("poses.csv");
    std::fs::write(&poses, "pose,elbow_flexion,shoulder_elv,elv_angle,pro_sup\nreach,0.7,1.1,1.2,0.3\nflexed,1.5,0.5,0.8,-0.4\n").unwrap();
    let table = |model: &str| -> Vec<Vec<String>> {
        let out = dir.join(format!("{model}.csv"));
        let run = sinew(&["moment-arms", "--poses", poses.to_str().unwrap(), "--out", out.to_str().unwrap(), "--path-model", model]);
        assert!(run.status.success(), "{}", String::from_utf8_lossy(&run.stderr));
        std::fs::read_to_string(&out).unwrap().lines().skip(1).map(|l| l.split(',').map(str::to_string).collect()).collect()
    };
    let (fitted, exact) = (table("fitted"), table("exact"));
    assert_eq!(fitted.len(), exact.len());
    let model = sinew_model::embedded::default_model();
    let fit = embedded_fit(&model).unwrap();
    let reports = PathFit::from_json(MOBL_ARMS_FIT_JSON, "embedded").unwrap();
    let skeleton = sinew_model::Skeleton::new(&model).unwrap();
    let free: Vec<String> = skeleton.free_coordinates().iter().map(|&i| model.coordinates[i].name.clone()).collect();
    let mut state = fit.new_state();
    let (mut fitted_rows, mut compared) = (0, 0);
    for (f, e) in fitted.iter().zip(&exact) {
        assert_eq!(f[..3], e[..3]);
        let m = model.muscles.iter().position(|x| x.name == f[1]).unwrap();
        let j = free.iter().position(|x| *x == f[2]).unwrap();
        let number = |row: &[String], k: usize| row[k].parse::<f64>().unwrap();
        if f[5] == "exact" {
            assert!(!fit.is_reliable(m), "{}", f[1]);
            assert_eq!(f[3..5], e[3..5], "an unreliable fit's muscle is evaluated exactly");
            continue;
        }
        fitted_rows += 1;
        let mut pose: Vec<f64> = skeleton.free_coordinates().iter().map(|&i| model.coordinates[i].default_value).collect();
        let values = [("reach", [0.7, 1.1, 1.2, 0.3]), ("flexed", [1.5, 0.5, 0.8, -0.4])];
        let given = values.iter().find(|(name, _)| *name == f[0]).unwrap().1;
        for (name, value) in ["elbow_flexion", "shoulder_elv", "elv_angle", "pro_sup"].iter().zip(given) {
            pose[free.iter().position(|x| x == name).unwrap()] = value;
        }
        fit.evaluate(&pose, &mut state);
        // Printed with 10 significant digits: within 1e-9 relative of the fit's own numbers.
        assert!((number(f, 3) - state.lengths[m]).abs() <= 1e-9 * state.lengths[m].abs(), "{f:?}");
        let arm = state.moment_arms[m * free.len() + j];
        assert!((number(f, 4) - arm).abs() <= 1e-9 * arm.abs() + 1e-15, "{f:?}");
        if reports.muscles[m].report.length_max <= 1e-4 {
            assert!((number(f, 3) - number(e, 3)).abs() <= 1e-4, "{f:?} against exact {e:?}");
            compared += 1;
        }
    }
    assert!(fitted_rows > 0 && compared > 0, "{fitted_rows} fitted rows, {compared} compared with exact");
}

#[test]
fn moment_arms_sweep_writes_plots() {
    let dir = scratch("sweep");
    let run = sinew(&["moment-arms", "--sweep", "elbow_flexion:0:130:14", "--out", dir.join("s.csv").to_str().unwrap(), "--plot", dir.to_str().unwrap()]);
    assert!(run.status.success(), "{}", String::from_utf8_lossy(&run.stderr));
    let svg = std::fs::read_to_string(dir.join("moment_arms_elbow_flexion_elbow_flexors.svg")).unwrap();
    assert!(svg.starts_with("<svg") && svg.contains("BIClong"));
}

#[test]
fn bad_poses_are_refused_with_the_reason() {
    let dir = scratch("bad");
    for (content, expected) in [
        ("pose,elbow\nrest,0\n", "elbow is not a coordinate"),
        ("pose,shoulder1_r2\nrest,0\n", "coupled coordinate"),
        ("pose,elbow_flexion\nrest,NaN\n", "row 2, column elbow_flexion"),
        ("pose,elbow_flexion\nrest,abc\n", "not a finite number"),
        ("elbow_flexion\n0\n", "first column must be `pose`"),
    ] {
        let poses = dir.join("p.csv");
        std::fs::write(&poses, content).unwrap();
        let run = sinew(&["moment-arms", "--poses", poses.to_str().unwrap(), "--out", dir.join("o.csv").to_str().unwrap()]);
        assert!(!run.status.success());
        let stderr = String::from_utf8_lossy(&run.stderr);
        assert!(stderr.contains(expected), "{content:?}: {stderr}");
    }
    let run = sinew(&["moment-arms", "--sweep", "elbow:0:1:2", "--out", dir.join("o.csv").to_str().unwrap()]);
    assert!(String::from_utf8_lossy(&run.stderr).contains("not a free coordinate"));
}

#[test]
fn track_follows_an_opensim_motion_of_another_model_within_two_degrees() {
    // Arm26's reach, written by OpenSim (degrees, its own coordinate names), renamed onto
    // MoBL-ARMS: shoulder elevation and elbow flexion.
    let out = std::env::temp_dir().join(format!("sinew-track-{}", std::process::id()));
    // Written by OpenSim's own Storage writer; committed with sinew-input's tests.
    let motion = Path::new(env!("CARGO_MANIFEST_DIR")).join("../sinew-input/tests/data/arm26_reach.mot");
    let run = sinew(&[
        "track",
        "--motion",
        motion.to_str().unwrap(),
        "--rename",
        "r_shoulder_elev=shoulder_elv",
        "--rename",
        "r_elbow_flex=elbow_flexion",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(run.status.success(), "{}", String::from_utf8_lossy(&run.stderr));
    let stdout = String::from_utf8_lossy(&run.stdout);
    let last: serde_json::Value = serde_json::from_str(stdout.lines().last().expect("a last line")).expect("the last line is JSON");
    println!("{last}");
    assert_eq!(last["frames"], 601);
    for (coordinate, rms) in last["rms_deg"].as_object().expect("rms_deg") {
        // Issue 15: RMS of simulated against target angle after the first 200 ms under 2 degrees
        // (computed muscle control, `sinew track`'s default; measured 0.003-0.10 degrees).
        assert!(rms.as_f64().unwrap() < 2.0, "{coordinate}: {rms} deg");
    }
    assert!(out.join("angles.svg").exists() && out.join("coordinates.sto").exists());
    // A missing column is named, not guessed.
    let bad = sinew(&["track", "--motion", motion.to_str().unwrap(), "--rename", "r_elbow_flex=no_such_coordinate", "--out", out.to_str().unwrap()]);
    assert!(!bad.status.success());
    assert!(String::from_utf8_lossy(&bad.stderr).contains("no_such_coordinate"), "{}", String::from_utf8_lossy(&bad.stderr));
}

/// The wrist's targets (pro_sup, deviation, flexion) of a `sinew track` run, against `truth`:
/// RMS in degrees over 0.2-1.9 s, read from the run's `coordinates.csv`.
fn wrist_target_rms(out: &Path, truth: impl Fn(f64) -> [f64; 7]) -> f64 {
    let mut reader = csv::Reader::from_path(out.join("coordinates.csv")).expect("coordinates.csv");
    let header = reader.headers().unwrap().clone();
    let column = |name: &str| header.iter().position(|h| h == name).unwrap_or_else(|| panic!("no column {name}"));
    let columns = [column("time"), column("pro_sup_target"), column("deviation_target"), column("flexion_target")];
    let (mut sum, mut count) = (0.0, 0);
    for row in reader.records() {
        let row = row.unwrap();
        let value = |i: usize| row[columns[i]].parse::<f64>().unwrap();
        let t = value(0);
        if !(0.2..=1.9).contains(&t) {
            continue;
        }
        let q = truth(t);
        for (i, j) in [(1, 4), (2, 5), (3, 6)] {
            sum += (value(i) - q[j].to_degrees()).powi(2);
            count += 1;
        }
    }
    (sum / count as f64).sqrt()
}

#[test]
fn track_takes_a_leap_recording_beside_a_kinect_one() {
    // A Kinect recording whose hand is lost (HAND, HANDTIP, THUMB null) while the wrist moves,
    // and a Leap recording of the same motion on its own clock (5 s ahead), both synthesised
    // from the model without noise. With `--hand` the wrist's targets follow the Leap (sinew-lab's
    // tracks_kinect test measures a worst error of 1.86° from the elbow moving between Kinect
    // frames: bound 2.5° RMS); without it the Kinect cannot see the wrist and its targets stay
    // put (the wrist moves by up to 40°: bound, more than 3 times the error with the Leap).
    let model = sinew_model::embedded::default_model();
    let truth = |t: f64| {
        let s = (t / 3.0).clamp(0.0, 1.0);
        let elbow = 20.0 + 80.0 * s * s * (3.0 - 2.0 * s);
        [90f64, 35.0, 0.0, elbow, 40.0 * (0.8 * t).sin(), 8.0 + 8.0 * t.sin(), 30.0 * (0.9 * t).sin()].map(f64::to_radians)
    };
    let frames: Vec<serde_json::Value> = (0..=60)
        .map(|k| {
            let t = k as f64 / 30.0;
            let mut frame = common::kinect_frame(&model, &truth(t), t, k);
            for j in 15..=17 {
                frame["bodies"][0]["joint_positions"][j] = serde_json::Value::Null;
            }
            frame
        })
        .collect();
    let hand: Vec<String> = (0..=200).map(|k| common::leap_frame(&model, &truth(k as f64 * 0.01), 5.0 + k as f64 * 0.01, k).to_string()).collect();
    let dir = scratch("track-leap");
    let (kinect, leap) = (dir.join("recording.json"), dir.join("hand.jsonl"));
    std::fs::write(&kinect, serde_json::json!({"joint_names": sinew_input::KINECT_JOINTS, "frames": frames}).to_string()).unwrap();
    std::fs::write(&leap, hand.join("\n")).unwrap();
    let placement = common::leap_to_camera();
    let (t, q) = (placement.translation.vector, placement.rotation.quaternion());
    let leap_to_camera = format!("{},{},{},{},{},{},{}", t.x, t.y, t.z, q.w, q.i, q.j, q.k);

    let (with, without) = (dir.join("with"), dir.join("without"));
    let run = sinew(&[
        "track",
        "--motion",
        kinect.to_str().unwrap(),
        "--hand",
        leap.to_str().unwrap(),
        "--leap-to-camera",
        &leap_to_camera,
        "--hand-offset",
        "-5",
        "--out",
        with.to_str().unwrap(),
    ]);
    assert!(run.status.success(), "{}", String::from_utf8_lossy(&run.stderr));
    let last: serde_json::Value = serde_json::from_str(String::from_utf8_lossy(&run.stdout).lines().last().expect("a last line")).expect("JSON");
    assert_eq!(last["frames"], 61, "{last}");
    let run = sinew(&["track", "--motion", kinect.to_str().unwrap(), "--out", without.to_str().unwrap()]);
    assert!(run.status.success(), "{}", String::from_utf8_lossy(&run.stderr));
    let (leap_rms, kinect_rms) = (wrist_target_rms(&with, truth), wrist_target_rms(&without, truth));
    println!("wrist targets against the true wrist: {leap_rms:.2} deg RMS with the Leap, {kinect_rms:.2} deg without");
    assert!(leap_rms < 2.5, "{leap_rms} deg with the Leap");
    assert!(kinect_rms > 3.0 * leap_rms, "without the Leap {kinect_rms} deg, with {leap_rms} deg");
    // --hand without the Leap's placement is refused by name.
    let bad = sinew(&["track", "--motion", kinect.to_str().unwrap(), "--hand", leap.to_str().unwrap(), "--out", with.to_str().unwrap()]);
    assert!(!bad.status.success());
    assert!(String::from_utf8_lossy(&bad.stderr).contains("leap-to-camera"), "{}", String::from_utf8_lossy(&bad.stderr));
}

/// The rows of a `sinew strength` CSV: header and records.
fn strength_rows(file: &Path) -> (Vec<String>, Vec<Vec<String>>) {
    let text = std::fs::read_to_string(file).unwrap();
    let mut lines = text.lines().map(|l| l.split(',').map(str::to_string).collect::<Vec<_>>());
    (lines.next().expect("a header"), lines.collect())
}

#[test]
fn strength_sweep_writes_the_table_and_the_curves() {
    let dir = scratch("strength-sweep");
    let out = dir.join("strength.csv");
    let run = sinew(&["strength", "--sweep", "elbow_flexion:0:120:7", "--out", out.to_str().unwrap(), "--plot", dir.to_str().unwrap()]);
    assert!(run.status.success(), "{}", String::from_utf8_lossy(&run.stderr));
    let (header, rows) = strength_rows(&out);
    // pose, 7 angles, 3 torques for each of the 7 free coordinates.
    assert_eq!(header.len(), 1 + 7 + 3 * 7, "{header:?}");
    assert_eq!(&header[..2], ["pose", "elv_angle_deg"]);
    let column = |name: &str| header.iter().position(|h| h == name).unwrap_or_else(|| panic!("no column {name}"));
    assert_eq!(rows.len(), 7);
    let row = rows.iter().find(|r| r[0] == "elbow_flexion=60.000").expect("the 60 degree row");
    let value = |name: &str| row[column(name)].parse::<f64>().unwrap();
    assert!((value("elbow_flexion_deg") - 60.0).abs() < 1e-9);
    // sinew's own figures at 60° (a regression check: sinew-engine's strength test checks
    // them against OpenSim's moment arms): 89.61 / -47.06 N m, as printed to 7 digits (89.58 /
    // -47.36 while the length ranges came from exact wrapping, whose far branches stretched
    // TRIlong's and the extensors' `L0`; 86.90 / -47.37 before the robust ranges gave ECRL
    // its force-length curve back).
    assert!((value("elbow_flexion_positive_nm") - 89.61).abs() < 0.01, "{row:?}");
    assert!((value("elbow_flexion_negative_nm") + 47.06).abs() < 0.01, "{row:?}");
    let svg = std::fs::read_to_string(dir.join("strength_elbow_flexion.svg")).unwrap();
    assert!(svg.starts_with("<svg") && svg.contains("about elbow_flexion") && svg.contains("torque (N m)") && svg.contains("negative (active)"));
}

#[test]
fn strength_at_poses_from_a_file() {
    let dir = scratch("strength-poses");
    let poses = dir.join("poses.csv");
    std::fs::write(&poses, "pose,elbow_flexion,shoulder_elv\nrest,0,0.5236\nflexed,1.5708,0.5236\n").unwrap();
    let out = dir.join("strength.csv");
    let run = sinew(&["strength", "--poses", poses.to_str().unwrap(), "--out", out.to_str().unwrap()]);
    assert!(run.status.success(), "{}", String::from_utf8_lossy(&run.stderr));
    let (header, rows) = strength_rows(&out);
    assert_eq!(rows.iter().map(|r| r[0].as_str()).collect::<Vec<_>>(), ["rest", "flexed"]);
    let column = |name: &str| header.iter().position(|h| h == name).unwrap();
    let elbow = |r: &Vec<String>| r[column("elbow_flexion_positive_nm")].parse::<f64>().unwrap();
    // Flexors are far stronger at 90 degrees than straight (99.3 against 37.1 N m).
    assert!(elbow(&rows[1]) > 2.0 * elbow(&rows[0]), "{rows:?}");
    for r in &rows {
        for (h, v) in header.iter().zip(r) {
            if h.ends_with("_positive_nm") {
                assert!(v.parse::<f64>().unwrap() >= 0.0, "{h} = {v}");
            } else if h.ends_with("_negative_nm") {
                assert!(v.parse::<f64>().unwrap() <= 0.0, "{h} = {v}");
            }
        }
    }
}

#[test]
fn strength_refuses_bad_input_by_name() {
    let dir = scratch("strength-bad");
    let out = dir.join("o.csv");
    let poses = dir.join("p.csv");
    std::fs::write(&poses, "pose,elbow_flexion\nrest,abc\n").unwrap();
    for (args, expected) in [
        (vec!["strength", "--poses", poses.to_str().unwrap(), "--out", out.to_str().unwrap()], "row 2, column elbow_flexion"),
        (vec!["strength", "--sweep", "elbow:0:1:2", "--out", out.to_str().unwrap()], "not a free coordinate"),
        (vec!["strength", "--sweep", "elbow_flexion:0:x:2", "--out", out.to_str().unwrap()], "start and stop must be numbers"),
        (vec!["strength", "--model", "no_such_model", "--sweep", "elbow_flexion:0:1:2", "--out", out.to_str().unwrap()], "no_such_model"),
        (vec!["strength", "--poses", poses.to_str().unwrap(), "--out", out.to_str().unwrap(), "--plot", dir.to_str().unwrap()], "--sweep"),
        (vec!["strength", "--poses", poses.to_str().unwrap(), "--out", poses.to_str().unwrap()], "would overwrite the input"),
    ] {
        let run = sinew(&args);
        assert!(!run.status.success(), "{args:?}");
        let stderr = String::from_utf8_lossy(&run.stderr);
        assert!(stderr.contains(expected) && !stderr.contains("panicked"), "{args:?}: {stderr}");
    }
}

/// `sinew bench --people 3 --threads 2`: three people stepped on two threads, beside one person
/// measured in the same run; the figures are consistent with each other (no speed is asserted:
/// that is the benchmark's business).
#[test]
fn bench_with_many_people_reports_per_person_and_total_rates() {
    let run = sinew(&["bench", "--people", "3", "--threads", "2", "--seconds", "0.3", "--warmup-steps", "10"]);
    assert!(run.status.success(), "{}", String::from_utf8_lossy(&run.stderr));
    let stdout = String::from_utf8_lossy(&run.stdout);
    let report: serde_json::Value = serde_json::from_str(stdout.lines().last().unwrap()).unwrap();
    assert_eq!(report["people"], 3);
    assert_eq!(report["threads"], 2);
    let (per_person, total, single) = (
        report["steps_per_second"].as_f64().unwrap(),
        report["total_steps_per_second"].as_f64().unwrap(),
        report["single_person_steps_per_second"].as_f64().unwrap(),
    );
    assert!(per_person > 0.0 && single > 0.0);
    // Rounded to 0.1 step/s each.
    assert!((total - 3.0 * per_person).abs() <= 0.5, "{report}");
    assert!((report["total_over_single"].as_f64().unwrap() - total / single).abs() <= 0.01, "{report}");
    let bad = sinew(&["bench", "--people", "0"]);
    assert!(!bad.status.success() && String::from_utf8_lossy(&bad.stderr).contains("--people must be at least 1"));
}

#[test]
fn summary_reads_an_mjcf_file() {
    let myoarm = Path::new(env!("CARGO_MANIFEST_DIR")).join("../sinew-mjcf/tests/data/myoarm_r/myoarm_r.xml");
    let run = sinew(&["summary", myoarm.to_str().unwrap()]);
    assert!(run.status.success(), "{}", String::from_utf8_lossy(&run.stderr));
    let stdout = String::from_utf8(run.stdout).unwrap();
    let counts: serde_json::Value = serde_json::from_str(stdout.lines().last().unwrap()).unwrap();
    // MuJoCo 4.0's counts of the same file: nq 38, ntendon 67, nu 63, nwrap 464 (sites + geoms).
    assert_eq!(counts["coordinates"], 38);
    assert_eq!(counts["spatial_tendons"], 67);
    assert_eq!(counts["muscles"], 63);
    assert_eq!(counts["path_sites"].as_u64().unwrap() + counts["path_geoms"].as_u64().unwrap(), 464);
}

#[test]
fn summary_reads_the_uitb_mobl_arms_conversion() {
    let Some(models) = shared_models("summary_reads_the_uitb_mobl_arms_conversion") else { return };
    let run = sinew(&["summary", models.join("mujoco/uitb_mobl_arms/bm_model_mujoco4.xml").to_str().unwrap()]);
    assert!(run.status.success(), "{}", String::from_utf8_lossy(&run.stderr));
    let stdout = String::from_utf8(run.stdout).unwrap();
    let counts: serde_json::Value = serde_json::from_str(stdout.lines().last().unwrap()).unwrap();
    // Its SOURCE.md: 17 joints (5 independent), 26 muscles, 108 site wrap points, 13
    // equalities: 11 polynomials of another joint (couplings), one that locks r_z_constraint
    // (free but locked: 6 free coordinates) and an inactive weld.
    assert_eq!(counts["coordinates"], 17);
    assert_eq!(counts["free_coordinates"], 6);
    assert_eq!(counts["couplings"], 11);
    assert_eq!(counts["muscles"], 26);
    assert_eq!(counts["path_sites"], 108);
}

/// `sinew moment-arms` and `sinew dynamics` on MyoConverter's arm26 (MJCF) at the first of the
/// 200 poses of `crates/sinew-mjcf/tests/data/mujoco_arm26.json` (MuJoCo 4.0): every moment arm
/// is MuJoCo's `ten_J` negated (sinew's `r = −∂l/∂q`), every length its `ten_length`, and the
/// mass matrix its `mj_fullM` (armature included), within 1e-9 (the CSV's 10 significant digits).
#[test]
fn moment_arms_and_dynamics_read_an_mjcf_file_as_mujoco_computes_them() {
    let data = Path::new(env!("CARGO_MANIFEST_DIR")).join("../sinew-mjcf/tests/data");
    let reference: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(data.join("mujoco_arm26.json")).unwrap()).unwrap();
    let pose = &reference["poses"][0];
    let qpos: Vec<f64> = pose["qpos"].as_array().unwrap().iter().map(|x| x.as_f64().unwrap()).collect();
    let joints: Vec<&str> = reference["joints"].as_array().unwrap().iter().map(|x| x.as_str().unwrap()).collect();
    let dir = scratch("mjcf-arms");
    let poses = dir.join("poses.csv");
    std::fs::write(&poses, format!("pose,{}\nfirst,{},{}\n", joints.join(","), qpos[0], qpos[1])).unwrap();
    let model = data.join("arm26/arm26_cvt3_mujoco4.xml");
    let (out, dynamics) = (dir.join("arms.csv"), dir.join("dynamics.json"));
    let run = sinew(&["moment-arms", "--model", model.to_str().unwrap(), "--poses", poses.to_str().unwrap(), "--out", out.to_str().unwrap()]);
    assert!(run.status.success(), "{}", String::from_utf8_lossy(&run.stderr));
    let text = std::fs::read_to_string(&out).unwrap();
    assert_eq!(text.lines().count(), 1 + 6 * 2);
    let tendons = reference["tendons"].as_array().unwrap();
    let mut moments = vec![[0.0; 2]; tendons.len()];
    for (entry, value) in reference["moment_pattern"].as_array().unwrap().iter().zip(pose["ten_moment"].as_array().unwrap()) {
        moments[entry[0].as_u64().unwrap() as usize][entry[1].as_u64().unwrap() as usize] = value.as_f64().unwrap();
    }
    for line in text.lines().skip(1) {
        let fields: Vec<&str> = line.split(',').collect();
        let t = tendons.iter().position(|n| n.as_str().unwrap() == format!("{}_tendon", fields[1])).unwrap();
        let j = joints.iter().position(|n| *n == fields[2]).unwrap();
        let (length, arm): (f64, f64) = (fields[3].parse().unwrap(), fields[4].parse().unwrap());
        assert!((length - pose["ten_length"][t].as_f64().unwrap()).abs() < 1e-9, "{line}");
        assert!((arm + moments[t][j]).abs() < 1e-9, "{line}: MuJoCo's ten_J {}", moments[t][j]);
        assert_eq!(fields[5], "mujoco");
    }
    let run = sinew(&["dynamics", "--model", model.to_str().unwrap(), "--poses", poses.to_str().unwrap(), "--out", dynamics.to_str().unwrap()]);
    assert!(run.status.success(), "{}", String::from_utf8_lossy(&run.stderr));
    let report: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(&dynamics).unwrap()).unwrap();
    let mass = &report["poses"][0]["mass_matrix"];
    for (entry, value) in reference["mass_pattern"].as_array().unwrap().iter().zip(pose["mass_matrix"].as_array().unwrap()) {
        let (i, j) = (entry[0].as_u64().unwrap() as usize, entry[1].as_u64().unwrap() as usize);
        assert!((mass[i][j].as_f64().unwrap() - value.as_f64().unwrap()).abs() < 1e-9, "M[{i}][{j}]");
    }
}

/// `sinew bench --model <file.xml>` steps the MJCF model (MyoSuite's elbow) and reports in the
/// baseline script's fields; the commands that do not take MJCF yet say which do.
#[test]
fn bench_runs_an_mjcf_file_and_other_commands_name_the_ones_that_read_it() {
    let model = Path::new(env!("CARGO_MANIFEST_DIR")).join("../sinew-mjcf/tests/data/myoelbow/myoelbow_1dof6muscles.xml");
    let run = sinew(&["bench", "--model", model.to_str().unwrap(), "--seconds", "0.2", "--warmup-steps", "200"]);
    assert!(run.status.success(), "{}", String::from_utf8_lossy(&run.stderr));
    let report: serde_json::Value = serde_json::from_str(String::from_utf8(run.stdout).unwrap().lines().last().unwrap()).unwrap();
    assert_eq!((report["format"].as_str(), report["muscles"].as_u64(), report["dofs"].as_u64()), (Some("mjcf"), Some(6), Some(1)));
    assert!(report["steps_per_second"].as_f64().unwrap() > 0.0 && report["simulated_seconds"].as_f64().unwrap() >= 2.2);
    let many = sinew(&["bench", "--model", model.to_str().unwrap(), "--people", "2"]);
    assert!(!many.status.success() && String::from_utf8_lossy(&many.stderr).contains("one person"));
    let strength = sinew(&["strength", "--model", model.to_str().unwrap(), "--sweep", "r_elbow_flex:0:90:3", "--out", "/nonexistent/x.csv"]);
    let stderr = String::from_utf8_lossy(&strength.stderr);
    assert!(!strength.status.success() && stderr.contains("summary, moment-arms, dynamics, bench, ik (a Leap recording) and track"), "{stderr}");
}
