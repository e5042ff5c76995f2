//! `sinew track --model myoarm --motion <kinect.json> --hand <leap.jsonl>`: a Kinect recording
//! and a Leap recording of one session (synthetic, noise-free: MyoArm's own kinematics on the
//! open-and-close motion of `sinew-ik`'s `tests/common/open_close.rs`, the Kinect at 30 Hz, the
//! Leap at 60 Hz) drive MyoArm's IK per Kinect frame, its hand refitted by each Leap frame, and
//! MyoArm's muscles follow.

#[path = "../../sinew-ik/tests/common/mod.rs"]
mod ik_common;

use nalgebra::{Isometry3, Point3, Translation3, UnitQuaternion, Vector3};
use serde_json::{json, Value};
use sinew_ik::{KinectArmMarkers, LeapHandMarkers};
use sinew_model::Skeleton;
use std::process::Command;

#[test]
fn a_kinect_and_a_leap_recording_drive_myoarm() {
    let dir = std::env::temp_dir().join(format!("sinew-cli-track-kinect-myoarm-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let mjcf = sinew_mjcf::embedded("myoarm").unwrap().unwrap();
    let model = ik_common::open_close::myoarm();
    let skeleton = Skeleton::new(model).unwrap();
    let hand = LeapHandMarkers::myoarm(model).unwrap();
    let site = |name: &str| mjcf.sites.iter().find(|s| s.name == name).map(|s| (s.body, Vector3::from(s.position)));
    let markers = KinectArmMarkers::myoarm(model, site).unwrap();
    // The camera 2 m in front of the person; the Leap where the recording's generator put it.
    let camera_from_model = Isometry3::from_parts(Translation3::new(0.1, -0.3, 2.0), UnitQuaternion::from_euler_angles(-1.5, 0.2, 0.3));
    let (leap_text, _, model_from_leap) = ik_common::open_close::recording(0.0, 3);
    let leap_to_camera = camera_from_model * model_from_leap;
    let leap_file = dir.join("hand.leap.jsonl");
    std::fs::write(&leap_file, leap_text).unwrap();
    let mut state = skeleton.new_state();
    let frames: Vec<Value> = (0..=(ik_common::open_close::SECONDS * 30.0) as usize)
        .map(|k| {
            let t = k as f64 / 30.0;
            skeleton.update(&ik_common::open_close::pose_at(model, &skeleton, &hand, t), &mut state);
            let mut joints = vec![json!([0.0, 0.0, 0.0]); 32];
            for m in markers.trunk.iter().chain(&markers.arm) {
                let p = camera_from_model * m.body.map_or(Point3::from(m.location), |b| state.poses[b] * Point3::from(m.location));
                joints[m.joint] = json!([p.x * 1000.0, p.y * 1000.0, p.z * 1000.0]);
            }
            json!({"timestamp_usec": (t * 1e6).round() as i64, "frame_id": k, "num_bodies": 1,
                "bodies": [{"body_id": 1, "joint_positions": joints, "joint_orientations": vec![Value::Null; 32]}]})
        })
        .collect();
    let kinect_file = dir.join("body.json");
    std::fs::write(&kinect_file, json!({"joint_names": sinew_input::KINECT_JOINTS, "frames": frames}).to_string()).unwrap();
    let (t, q) = (leap_to_camera.translation.vector, leap_to_camera.rotation.quaternion());
    let placement = format!("{},{},{},{},{},{},{}", t.x, t.y, t.z, q.w, q.i, q.j, q.k);
    let out = dir.join("run");
    let run = Command::new(env!("CARGO_BIN_EXE_sinew"))
        .args(["track", "--model", "myoarm", "--motion", kinect_file.to_str().unwrap(), "--hand", leap_file.to_str().unwrap()])
        .args([&format!("--leap-to-camera={placement}"), "--out", out.to_str().unwrap()])
        .output()
        .unwrap();
    let stdout = String::from_utf8_lossy(&run.stdout);
    assert!(run.status.success(), "{stdout}{}", String::from_utf8_lossy(&run.stderr));
    let summary: Value = serde_json::from_str(stdout.lines().last().unwrap()).unwrap();
    let rms = summary["rms_deg"].as_object().unwrap();
    println!("{summary}");
    // The same bars as the .mot of the same motion (`ik_leap.rs`): the arm and the wrist within
    // 1° RMS, the index finger within 3°.
    for name in ["shoulder_elv_r", "elbow_flexion_r", "pro_sup_r", "deviation_r", "flexion_r"] {
        assert!(rms[name].as_f64().unwrap() < 1.0, "{name}: {}", rms[name]);
    }
    for name in ["mcp2_flexion_r", "pm2_flexion_r", "md2_flexion_r"] {
        assert!(rms[name].as_f64().unwrap() < 3.0, "{name}: {}", rms[name]);
    }
    assert_eq!(summary["warnings"], 0);
}
