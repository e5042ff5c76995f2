//! `sinew ik` on a Leap hand recording, as a user runs it: the synthetic open-and-close
//! recording on MyoArm (`sinew-ik`'s `tests/common/open_close.rs`, what
//! `examples/leap_open_close.rs` writes, 1 mm noise) comes back as the coordinates that made it,
//! the arm held where `--hold` puts it; bad input exits 1 naming what and where.

#[path = "../../sinew-ik/tests/common/mod.rs"]
mod ik_common;

use sinew_input::storage::Storage;
use sinew_model::Skeleton;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn sinew(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_sinew")).args(args).output().expect("the sinew binary runs")
}

fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("sinew-cli-ik-leap-{}-{name}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn text(path: &Path) -> &str {
    path.to_str().unwrap()
}

const MYOARM: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../sinew-mjcf/tests/data/myoarm_r/myoarm_r.xml");

/// Writes the recording; returns its path and the poses (free coordinates) behind its frames.
fn write_recording(dir: &Path, noise: f64) -> (PathBuf, Vec<Vec<f64>>) {
    let (recording, poses, _) = ik_common::open_close::recording(noise, 7);
    let file = dir.join("open_close.leap.jsonl");
    std::fs::write(&file, recording).unwrap();
    (file, poses)
}

#[test]
fn a_leap_recording_moves_myoarms_fingers() {
    let dir = scratch("fingers");
    let (recording, poses) = write_recording(&dir, 0.001);
    let model = ik_common::open_close::myoarm();
    let skeleton = Skeleton::new(model).unwrap();
    let free = skeleton.free_coordinates();
    // Hold the arm (and start the wrist) where the recording's first frame has them.
    let holds: Vec<String> = ["shoulder_elv_r", "elv_angle_r", "elbow_flexion_r", "pro_sup_r", "deviation_r", "flexion_r"]
        .iter()
        .map(|name| {
            let k = free.iter().position(|&i| model.coordinates[i].name == *name).unwrap();
            format!("{name}={}", poses[0][k].to_degrees())
        })
        .collect();
    let out = dir.join("hand.mot");
    let mut args = vec!["ik", text(&recording), "--model", MYOARM, "-o", text(&out), "--quiet"];
    for hold in &holds {
        args.extend(["--hold", hold]);
    }
    let run = sinew(&args);
    let stdout = String::from_utf8_lossy(&run.stdout);
    assert!(run.status.success(), "{stdout}{}", String::from_utf8_lossy(&run.stderr));
    let summary: serde_json::Value = serde_json::from_str(stdout.lines().last().unwrap()).unwrap();
    assert_eq!(summary["frames"], 240);
    assert_eq!(summary["frames_held"], 0);
    assert_eq!(summary["coordinates_fitted"], 23);
    // The points' own noise, 1 mm 3-D RMS, is what the fit leaves (±30%).
    let rms = summary["hand_rms_mm"].as_f64().unwrap();
    assert!((0.7..1.3).contains(&rms), "hand residual {rms} mm");
    let motion = Storage::read(&out).unwrap();
    assert!(dir.join("hand_hand_residuals.sto").exists());
    let hand = sinew_ik::LeapHandMarkers::myoarm(model).unwrap();
    for &k in &hand.fingers {
        let name = &model.coordinates[free[k]].name;
        let column = motion.column(name).unwrap_or_else(|| panic!("{name} in the .mot"));
        let squared: f64 = motion.values.iter().zip(&poses).map(|(row, q)| (row[column] - q[k].to_degrees()).powi(2)).sum();
        let rms = (squared / poses.len() as f64).sqrt();
        // Issue 19's bar: 5° RMS.
        assert!(rms < 5.0, "{name}: {rms:.2}° RMS");
    }
}

#[test]
fn leap_to_ik_to_myoarms_muscles() {
    let dir = scratch("chain");
    let (recording, poses) = write_recording(&dir, 0.001);
    let model = ik_common::open_close::myoarm();
    let free = Skeleton::new(model).unwrap().free_coordinates().to_vec();
    let hold = |name: &str| {
        let k = free.iter().position(|&i| model.coordinates[i].name == name).unwrap();
        format!("{name}={}", poses[0][k].to_degrees())
    };
    let holds: Vec<String> = ["shoulder_elv_r", "elv_angle_r", "elbow_flexion_r", "deviation_r"].iter().map(|n| hold(n)).collect();
    let ik = dir.join("hand.mot");
    let mut args = vec!["ik", text(&recording), "--model", MYOARM, "-o", text(&ik), "--quiet"];
    for h in &holds {
        args.extend(["--hold", h]);
    }
    assert!(sinew(&args).status.success());
    // The IK's 1 mm noise low-passed at 4 Hz (the hand closes at 0.5 Hz), then followed.
    let out = dir.join("run");
    let run = sinew(&["track", "--model", MYOARM, "--motion", text(&ik), "--lowpass-hz", "4", "--out", text(&out)]);
    let stdout = String::from_utf8_lossy(&run.stdout);
    assert!(run.status.success(), "{stdout}{}", String::from_utf8_lossy(&run.stderr));
    let summary: serde_json::Value = serde_json::from_str(stdout.lines().last().unwrap()).unwrap();
    let rms = summary["rms_deg"].as_object().unwrap();
    for name in ["elbow_flexion_r", "pro_sup_r", "deviation_r", "flexion_r"] {
        assert!(rms[name].as_f64().unwrap() < 1.0, "{name}: {}", rms[name]);
    }
    for name in ["mcp2_flexion_r", "pm2_flexion_r", "md2_flexion_r"] {
        assert!(rms[name].as_f64().unwrap() < 3.0, "{name}: {}", rms[name]);
    }
    let report: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(out.join("report.json")).unwrap()).unwrap();
    assert_eq!(report["lowpass_hz"], 4.0);
}

#[test]
fn bad_leap_input_is_named() {
    let dir = scratch("bad");
    let (recording, _) = write_recording(&dir, 0.0);
    let out = dir.join("hand.mot");
    let cases: [(&[&str], &str); 3] = [
        (&["--hold", "wrist_twist=10"], "no coordinate wrist_twist"),
        (&["--hold", "elbow_flexion_r=500"], "outside elbow_flexion_r's range"),
        (&["--hold", "shoulder1_r2_r=10"], "set by a coupling"),
    ];
    for (extra, expected) in cases {
        let mut args = vec!["ik", text(&recording), "--model", MYOARM, "-o", text(&out), "--quiet"];
        args.extend(extra);
        let run = sinew(&args);
        let stderr = String::from_utf8_lossy(&run.stderr);
        assert_eq!(run.status.code(), Some(1), "{stderr}");
        assert!(stderr.contains(expected), "{expected:?} in {stderr}");
    }
    // A recording whose second line is broken: the reader names the file and the line.
    let broken = dir.join("broken.leap.jsonl");
    let first = std::fs::read_to_string(&recording).unwrap().lines().next().unwrap().to_string();
    std::fs::write(&broken, format!("{first}\n{{\"timestamp_usec\": 20000, \"hands\": [{{\"side\": \"right\", \"joints\": [1, 2]}}]}}\n")).unwrap();
    let run = sinew(&["ik", text(&broken), "--model", MYOARM, "-o", text(&out), "--quiet"]);
    let stderr = String::from_utf8_lossy(&run.stderr);
    assert_eq!(run.status.code(), Some(1), "{stderr}");
    assert!(stderr.contains("broken.leap.jsonl") && stderr.contains('2'), "{stderr}");
    // No right hand anywhere: nothing to place the Leap with.
    let left = dir.join("left.leap.jsonl");
    std::fs::write(&left, first.replace("\"right\"", "\"left\"")).unwrap();
    let run = sinew(&["ik", text(&left), "--model", MYOARM, "-o", text(&out), "--quiet"]);
    let stderr = String::from_utf8_lossy(&run.stderr);
    assert_eq!(run.status.code(), Some(1), "{stderr}");
    assert!(stderr.contains("no frame has a right hand"), "{stderr}");
}

/// The recording's poses as a `.mot` of every MyoArm coordinate (degrees).
fn write_truth(dir: &Path, poses: &[Vec<f64>]) -> PathBuf {
    let model = ik_common::open_close::myoarm();
    let skeleton = Skeleton::new(model).unwrap();
    let times: Vec<f64> = (0..poses.len()).map(|k| k as f64 / ik_common::open_close::RATE).collect();
    let rows: Vec<Vec<f64>> = poses.iter().map(|q| skeleton.complete(q)).collect();
    let file = dir.join("truth.mot");
    std::fs::write(&file, Storage::of_coordinates(model, "truth", times, &rows).to_text()).unwrap();
    file
}

#[test]
fn myoarms_muscles_follow_the_recorded_hand_where_they_can() {
    let dir = scratch("track");
    let (_, poses) = write_recording(&dir, 0.0);
    let motion = write_truth(&dir, &poses);
    let out = dir.join("run");
    let run = sinew(&["track", "--model", MYOARM, "--motion", text(&motion), "--out", text(&out)]);
    let stdout = String::from_utf8_lossy(&run.stdout);
    let stderr = String::from_utf8_lossy(&run.stderr);
    assert!(run.status.success(), "{stdout}{stderr}");
    let summary: serde_json::Value = serde_json::from_str(stdout.lines().last().unwrap()).unwrap();
    assert_eq!(summary["frames"], 240);
    let rms = summary["rms_deg"].as_object().unwrap();
    assert_eq!(rms.len(), 27, "every free coordinate is in the motion");
    // The arm and the wrist follow within 1° RMS (issue 19's forward bar); the index finger
    // within 3° (1.3° here); coordinates over 5° are named, on stderr and in the JSON.
    for name in ["shoulder_elv_r", "elbow_flexion_r", "pro_sup_r", "deviation_r", "flexion_r"] {
        assert!(rms[name].as_f64().unwrap() < 1.0, "{name}: {}", rms[name]);
    }
    for name in ["mcp2_flexion_r", "pm2_flexion_r", "md2_flexion_r"] {
        assert!(rms[name].as_f64().unwrap() < 3.0, "{name}: {}", rms[name]);
    }
    let not_followed: Vec<&str> = summary["not_followed"].as_array().unwrap().iter().map(|v| v.as_str().unwrap()).collect();
    for (name, value) in rms {
        assert_eq!(value.as_f64().unwrap() > 5.0, not_followed.contains(&name.as_str()), "{name}: {value}");
    }
    if !not_followed.is_empty() {
        assert!(stderr.contains("not followed"), "{stderr}");
    }
    for file in ["coordinates.sto", "targets.sto", "muscles.sto", "report.json"] {
        assert!(out.join(file).exists(), "{file}");
    }
    let muscles = Storage::read(out.join("muscles.sto")).unwrap();
    assert_eq!(muscles.labels.len(), 63);
    assert!(muscles.labels.iter().all(|l| l.ends_with(".activation")));
    // A motion of the fingers alone: the rest is held at MyoArm's reference pose, said so.
    let mut fingers = Storage::read(&motion).unwrap();
    let keep: Vec<usize> = (0..fingers.labels.len()).filter(|&c| ["mcp", "pm", "md"].iter().any(|p| fingers.labels[c].starts_with(p))).collect();
    fingers.labels = keep.iter().map(|&c| fingers.labels[c].clone()).collect();
    fingers.values = fingers.values.iter().map(|row| keep.iter().map(|&c| row[c]).collect()).collect();
    let fingers_file = dir.join("fingers.mot");
    std::fs::write(&fingers_file, fingers.to_text()).unwrap();
    let run = sinew(&["track", "--model", MYOARM, "--motion", text(&fingers_file), "--out", text(&dir.join("fingers"))]);
    assert!(run.status.success(), "{}", String::from_utf8_lossy(&run.stderr));
    let report: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(dir.join("fingers/report.json")).unwrap()).unwrap();
    assert_eq!(report["held_at_reference"].as_array().unwrap().len(), 27 - 16);
    assert_eq!(report["rms_deg"].as_object().unwrap().len(), 16);
    // A Kinect recording or a length PID on an MJCF model is refused, naming why.
    let run = sinew(&["track", "--model", MYOARM, "--motion", text(&motion), "--out", text(&dir.join("pid")), "--controller", "pid"]);
    assert_eq!(run.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&run.stderr).contains("computed muscle control only"));
}

/// The embedded MyoArm (`myoarm`) serves the MJCF commands; a scenario on it is refused by
/// `sinew run`, naming the commands that take it.
#[test]
fn the_embedded_myoarm_serves_the_mjcf_commands() {
    let run = sinew(&["summary", "myoarm"]);
    assert!(run.status.success(), "{}", String::from_utf8_lossy(&run.stderr));
    let stdout = String::from_utf8_lossy(&run.stdout);
    let counts: serde_json::Value = serde_json::from_str(stdout.lines().last().unwrap()).unwrap();
    assert_eq!((counts["muscles"].as_u64(), counts["free_coordinates"].as_u64()), (Some(63), Some(27)));
    let dir = scratch("embedded");
    let (recording, _) = write_recording(&dir, 0.0);
    let out = dir.join("hand.mot");
    let run = sinew(&["ik", text(&recording), "--model", "myoarm", "-o", text(&out), "--quiet"]);
    assert!(run.status.success(), "{}", String::from_utf8_lossy(&run.stderr));
    let door = std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("../../assets/scenarios/door.ron")).unwrap();
    let scenario = dir.join("door_myoarm.ron");
    std::fs::write(&scenario, door.replace("model: \"mobl_arms\"", "model: \"myoarm\"")).unwrap();
    let run = sinew(&["run", text(&scenario), "--out", text(&dir.join("run"))]);
    let stderr = String::from_utf8_lossy(&run.stderr);
    assert_eq!(run.status.code(), Some(1), "{stderr}");
    assert!(stderr.contains("myoarm") && stderr.contains("ik (a Leap recording) and track"), "{stderr}");
}
