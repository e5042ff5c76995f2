//! The `sinew` command line, run as a user runs it.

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

fn shared() -> Option<PathBuf> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../../shared");
    if dir.join("models").is_dir() {
        return Some(dir);
    }
    assert!(std::env::var_os("CI").is_none(), "../shared is missing in CI");
    eprintln!("SKIPPED: ../shared not found");
    None
}

#[test]
fn import_prints_the_counts_as_its_last_line() {
    let Some(shared) = shared() else { return };
    let out = scratch("import").join("mobl.json");
    let run = sinew(&["import", shared.join("models/mobl_arms/MOBL_ARMS_fixed_41.osim").to_str().unwrap(), "-o", out.to_str().unwrap()]);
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
    assert_eq!(lines.next(), Some("pose,muscle,coordinate,length_m,moment_arm_m"));
    assert_eq!(lines.count(), 2 * 50 * 7);
    // BIClong flexes the elbow: a positive moment arm about elbow_flexion at 90 degrees.
    let row = text.lines().find(|l| l.starts_with("flexed,BIClong,elbow_flexion,")).unwrap();
    let arm: f64 = row.rsplit(',').next().unwrap().parse().unwrap();
    assert!(arm > 0.03 && arm < 0.06, "{row}");
}

#[test]
fn moment_arms_sweep_writes_plots() {
    let dir = scratch("sweep");
    let run = sinew(&[
        "moment-arms", "--sweep", "elbow_flexion:0:130:14", "--out", dir.join("s.csv").to_str().unwrap(), "--plot", dir.to_str().unwrap(),
    ]);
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
fn track_follows_an_opensim_motion_of_another_model_within_five_degrees() {
    // Arm26's reach, written by OpenSim (degrees, its own coordinate names), renamed onto
    // MoBL-ARMS: shoulder elevation and elbow flexion.
    let Some(shared) = shared() else { return };
    let out = std::env::temp_dir().join(format!("sinew-track-{}", std::process::id()));
    let motion = shared.join("reference/arm26_reach.mot");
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
        // Issue 6: RMS of simulated against target angle after the first 200 ms under 5 degrees.
        assert!(rms.as_f64().unwrap() < 5.0, "{coordinate}: {rms} deg");
    }
    assert!(out.join("angles.svg").exists() && out.join("coordinates.sto").exists());
    // A missing column is named, not guessed.
    let bad = sinew(&["track", "--motion", motion.to_str().unwrap(), "--rename", "r_elbow_flex=no_such_coordinate", "--out", out.to_str().unwrap()]);
    assert!(!bad.status.success());
    assert!(String::from_utf8_lossy(&bad.stderr).contains("no_such_coordinate"), "{}", String::from_utf8_lossy(&bad.stderr));
}
