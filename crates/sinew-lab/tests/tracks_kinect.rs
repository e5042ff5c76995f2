//! A Kinect recording drives the arm: frames synthesised from MoBL-ARMS's own kinematics (the
//! joints where `sinew_ik::KinectArmMarkers` puts them, in the depth camera's frame and
//! millimetres, written as the offline_processor's JSON) go through IK to target poses and the
//! muscles follow them.

mod common;

use serde_json::json;
use sinew_lab::motion::TargetMotion;
use sinew_lab::{parse, run, RunOptions};
use sinew_model::embedded;

fn true_pose(t: f64) -> [f64; 7] {
    let s = (t / 3.0).clamp(0.0, 1.0);
    let ease = s * s * (3.0 - 2.0 * s);
    [90f64.to_radians(), 35f64.to_radians(), 0.0, (20.0 + 80.0 * ease).to_radians(), 0.0, 0.0, 0.0]
}

#[test]
fn a_kinect_recording_is_tracked_through_ik() {
    let model = embedded::default_model();
    let frames: Vec<_> = (0..=105).map(|k| common::kinect_frame(&model, &true_pose(k as f64 / 30.0), k as f64 / 30.0, k)).collect();
    let dir = std::env::temp_dir().join(format!("sinew-kinect-track-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("recording.json");
    std::fs::write(&file, json!({"joint_names": sinew_input::KINECT_JOINTS, "frames": frames}).to_string()).unwrap();
    let scenario =
        format!(r#"(name: "kinect", duration: 3.5, controller: LengthPid(kp: 50.0, ki: 0.01, kd: 3.333), motion: Kinect(file: "{}"))"#, file.display());
    let loaded = parse(&scenario, "kinect.ron", dir.clone()).expect("parses");
    // The IK's poses against the truth (no noise: the fit is exact up to its tolerance).
    let sim = sinew_engine::Simulation::new(&model, sinew_engine::SimulationOptions::default()).unwrap();
    let motion = TargetMotion::new(&loaded, &model, sim.coordinate_names(), sim.coordinates()).expect("IK of every frame");
    let mut worst = 0.0f64;
    for k in 0..=100 {
        let t = k as f64 * 0.035;
        let (ik, truth) = (motion.at(t), true_pose(t));
        for j in [1, 3] {
            worst = worst.max((ik[j] - truth[j]).abs().to_degrees());
        }
    }
    println!("IK of the synthesised recording: worst shoulder_elv/elbow error {worst:.3} deg");
    // Noise-free frames; linear interpolation between 30 Hz frames of an eased ramp adds < 0.1°.
    assert!(worst < 0.5, "IK off by {worst} deg");
    let outcome = run(&loaded, &model, &dir.join("out"), RunOptions::default()).expect("runs");
    assert!(outcome.complete, "{:?}", outcome.stopped_because);
    let report: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(dir.join("out/report.json")).unwrap()).unwrap();
    for entry in report["rms_deg"].as_array().unwrap() {
        println!("tracking RMS {}: {:.2} deg", entry[0], entry[1].as_f64().unwrap());
        assert!(entry[1].as_f64().unwrap() < 5.0, "{entry}");
    }
}

/// A Leap recording beside the Kinect's (`Motion::Kinect.hand`): the Kinect has lost the hand
/// (HAND, HANDTIP, THUMB null) while the wrist moves; the Leap's frames (100 Hz, its own clock
/// 5 s ahead, `offset` -5 s) give the wrist's coordinates back. No noise. Between Kinect
/// frames a Leap frame refits the wrist with the shoulder and elbow held from the last Kinect
/// frame, while the elbow moves at up to 40°/s (1.3° in a Kinect period): that motion goes into
/// the wrist's coordinates (measured worst 1.86°). Tolerance 2.5° at every 10 ms.
#[test]
fn a_leap_recording_beside_a_kinect_one_gives_the_wrist() {
    let model = embedded::default_model();
    let pose = |t: f64| {
        let mut q = true_pose(t);
        q[4] = (40.0 * (0.8 * t).sin()).to_radians();
        q[5] = (8.0 + 8.0 * t.sin()).to_radians();
        q[6] = (30.0 * (0.9 * t).sin()).to_radians();
        q
    };
    let frames: Vec<_> = (0..=60)
        .map(|k| {
            let t = k as f64 / 30.0;
            let mut f = common::kinect_frame(&model, &pose(t), t, k);
            for j in 15..=17 {
                f["bodies"][0]["joint_positions"][j] = serde_json::Value::Null;
            }
            f
        })
        .collect();
    let leap: Vec<String> = (0..=200).map(|k| common::leap_frame(&model, &pose(k as f64 * 0.01), 5.0 + k as f64 * 0.01, k).to_string()).collect();
    let dir = std::env::temp_dir().join(format!("sinew-kinect-leap-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(dir.join("recording.json"), json!({"joint_names": sinew_input::KINECT_JOINTS, "frames": frames}).to_string()).unwrap();
    std::fs::write(dir.join("hand.jsonl"), leap.join("\n")).unwrap();
    let placement = common::leap_to_camera();
    let (t, q) = (placement.translation.vector, placement.rotation.quaternion());
    let scenario = format!(
        r#"(name: "kinect_leap", duration: 2.0, motion: Kinect(file: "recording.json", hand: Some((file: "hand.jsonl",
            leap_to_camera: (translation: ({}, {}, {}), rotation: ({}, {}, {}, {})), offset: Some(-5.0)))))"#,
        t.x, t.y, t.z, q.w, q.i, q.j, q.k
    );
    let loaded = parse(&scenario, "kinect_leap.ron", dir.clone()).expect("parses");
    let sim = sinew_engine::Simulation::new(&model, sinew_engine::SimulationOptions::default()).unwrap();
    let motion = TargetMotion::new(&loaded, &model, sim.coordinate_names(), sim.coordinates()).expect("IK of every frame");
    let TargetMotion::Sampled { times, hand, skipped, .. } = &motion else { panic!("sampled") };
    println!("{} samples, hand frames used/left out {hand:?}, Kinect frames skipped {skipped}", times.len());
    // The first Leap frame comes before any Kinect frame (taken first at equal times): it cannot
    // refit the wrist alone and is counted as left out (the first Kinect frame uses it).
    assert_eq!((*skipped, hand.0, hand.1), (0, 200, 1));
    let mut worst = 0.0f64;
    for k in 1..=199 {
        let t = k as f64 * 0.01;
        let (ik, truth) = (motion.at(t), pose(t));
        for j in [4, 5, 6] {
            worst = worst.max((ik[j] - truth[j]).abs().to_degrees());
        }
    }
    println!("wrist from the Leap recording: worst pro_sup/deviation/flexion error {worst:.3} deg");
    assert!(worst < 2.5, "{worst} deg");
}
