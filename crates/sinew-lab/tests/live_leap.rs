//! Live mode with a Leap hand: a 30 Hz Kinect stream that has lost the hand (HAND, HANDTIP and
//! THUMB null, so its joints do not see the wrist) and a 100 Hz Leap stream of the right hand,
//! both synthesised from MoBL-ARMS's own kinematics (no noise) and sent over loopback for 5 s.
//! The Leap frames must be used (counted) and the wrist must follow them; bad Leap input (a
//! NaN, no hand, a left hand, a hand without usable points, frames before any body frame,
//! garbage) is counted, never a panic.

mod common;

use serde_json::{json, Value};
use sinew_lab::scenario::{ControllerSpec, LeapPlacement};
use sinew_model::{embedded, Skeleton};
use std::time::{Duration, Instant};

/// The arm's true pose at `t`: the shoulder and elbow moving slowly, the forearm's rotation and
/// the wrist swinging (periods 6-8 s: slow against the PID's lag of tens of milliseconds).
fn truth(t: f64) -> [f64; 7] {
    let d = |x: f64| x.to_radians();
    [
        d(90.0),
        d(35.0 + 5.0 * (0.5 * t).sin()),
        0.0,
        d(80.0 + 10.0 * (0.6 * t).sin()),
        d(40.0 * (0.8 * t).sin()),
        d(8.0 + 8.0 * (1.0 * t).sin()),
        d(30.0 * (0.9 * t).sin()),
    ]
}

use common::{leap_frame, leap_to_camera, LoopbackServer};

#[test]
fn leap_frames_drive_the_wrist_live() {
    // Tolerance 5°: the PID follows the 10 ms-spaced targets with a lag of a few tens of ms, at
    // most 2-3° at these speeds, plus its steady error.
    leap_session("pid", Some(ControllerSpec::article_pid()), 5.0);
}

/// The live mode's default controller, computed muscle control, on the same streams.
#[test]
fn leap_frames_drive_the_wrist_live_under_computed_muscle_control() {
    // Tolerance 1°: computed muscle control follows a scenario's targets within 0.01-0.5° RMS
    // (the door, `sinew run`); live, each Leap refit is held and carried forward at its speed on
    // the Leap's clock for up to 10 ms, so the error adds at most the change of the targets over
    // that time against the truth (40°·0.8 rad/s·10 ms ≈ 0.3° for pro_sup at its fastest).
    leap_session("cmc", None, 1.0);
}

/// A 5 s session of the streams under `controller` (`None`: the live mode's default); asserts
/// the accounting and each wrist coordinate's RMS against the truth below `bar` degrees.
fn leap_session(label: &str, controller: Option<ControllerSpec>, bar: f64) {
    let model = embedded::default_model();
    let names: Vec<String> = {
        let skeleton = Skeleton::new(&model).unwrap();
        skeleton.free_coordinates().iter().map(|&i| model.coordinates[i].name.clone()).collect()
    };
    let placement = leap_to_camera();
    let q = placement.rotation.quaternion();
    let served = LoopbackServer::start(&model, &format!("leap-{label}"), Duration::from_millis(5), |config| {
        config.duration = Some(5.5);
        config.controller = controller;
        config.scenario = None;
        config.leap_to_camera = Some(LeapPlacement { translation: placement.translation.vector.into(), rotation: [q.w, q.i, q.j, q.k] });
        config.hand_max_age = 0.05;
    });
    let sender = served.sender();
    let LoopbackServer { server, outputs, .. } = served;

    let (mut kinect_sent, mut leap_good, mut leap_unusable, mut rejected) = (0u64, 0u64, 0u64, 0u64);
    let (mut kinect_id, mut leap_id) = (0i64, 0i64);
    let start = Instant::now();
    let mut received: Vec<Value> = Vec::new();
    for i in 0..500i64 {
        let t = i as f64 * 0.01;
        let pose = truth(t);
        let mut leap = leap_frame(&model, &pose, t, leap_id);
        leap["type"] = "leap".into();
        leap_id += 1;
        match i {
            // Before any body frame (the first is sent at i = 3, after the Leap's): the hand
            // cannot place the arm (it is kept for the first body frame).
            0..=3 => leap_unusable += 1,
            100 => {
                leap["hands"] = json!([]); // the hand left the view
                leap_unusable += 1;
            }
            150 => {
                leap["hands"][0]["side"] = "left".into(); // only the other hand
                leap_unusable += 1;
            }
            200 => {
                leap["hands"][0]["joints"] = json!(vec![Value::Null; 25]);
                leap["hands"][0]["wrist"] = Value::Null; // nothing usable
                leap_unusable += 1;
            }
            _ => leap_good += 1,
        }
        let mut text = leap.to_string();
        if i == 250 {
            // A NaN is not JSON: the whole datagram is rejected (and its frame id missed).
            text = text.replacen("\"confidence\":0.95", "\"confidence\":NaN", 1);
            assert!(text.contains("NaN"));
            leap_good -= 1;
            rejected += 1;
        }
        sender.send(text.as_bytes()).unwrap();
        if i == 300 {
            sender.send(b"\x00\x01 leap?").unwrap();
            rejected += 1;
        }
        if i % 3 == 0 && i >= 3 {
            let mut frame = common::kinect_frame(&model, &pose, t, kinect_id);
            kinect_id += 1;
            for j in 15..=17 {
                frame["bodies"][0]["joint_positions"][j] = Value::Null; // HAND, HANDTIP, THUMB lost
            }
            frame["type"] = "kinect".into();
            sender.send(frame.to_string().as_bytes()).unwrap();
            kinect_sent += 1;
        }
        let next = start + Duration::from_secs_f64((i + 1) as f64 * 0.01);
        while Instant::now() < next {
            let mut buffer = [0u8; 65536];
            if let Ok(n) = outputs.recv(&mut buffer) {
                received.push(serde_json::from_slice(&buffer[..n]).expect("outputs are JSON"));
            }
        }
    }
    let report = server.join().unwrap().expect("serves");
    println!(
        "ticks {} ({} late), body frames used {} (+{} superseded, {} with a hand), hand frames used {} (+{} superseded, {} unusable); received {}, rejected {}, out of order {}, dropped {}, kernel drops {:?}, IK unfinished {}; tick lateness p99 {:.3} ms; warnings {:?}",
        report.ticks,
        report.late_ticks,
        report.frames_used,
        report.superseded,
        report.body_frames_with_hand,
        report.hand_frames_used,
        report.hand_superseded,
        report.hand_frames_unusable,
        report.received,
        report.rejected,
        report.out_of_order,
        report.dropped,
        report.kernel_drops,
        report.ik_unfinished,
        report.tick_lateness.quantile(0.99).unwrap_or(0.0) * 1e3,
        report.warnings
    );
    assert!(report.error.is_none(), "{:?}", report.error);
    // Every datagram is accounted for.
    assert_eq!(report.rejected, rejected);
    assert_eq!(report.received, kinect_sent + leap_good + leap_unusable);
    assert_eq!(report.dropped, 1, "the rejected Leap frame's id");
    // Each Leap frame is used, superseded or unusable. The IK runs on its own thread, newest
    // frame first: a frame still waiting when the next Leap frame arrives (10 ms later; only
    // when the worker is held up, as on this 2-core machine under other builds' load) is
    // superseded unsolved, whether or not it would have been usable; so of the frames
    // designed to be unusable, those solved are counted unusable, each with its reason, and the
    // rest superseded.
    assert_eq!(report.hand_frames_used + report.hand_superseded + report.hand_frames_unusable, leap_good + leap_unusable);
    assert!(report.hand_frames_unusable <= leap_unusable, "{:?}", report.warnings);
    assert_eq!(report.unusable, report.hand_frames_unusable, "{:?}", report.warnings);
    let hand_warnings = report.warnings.iter().filter(|w| w.starts_with("leap frame")).count() as u64;
    assert_eq!(hand_warnings, report.hand_frames_unusable, "{:?}", report.warnings);
    if report.hand_superseded == 0 {
        // Nothing superseded (a machine with a core to spare): every one of them, with its reason.
        assert_eq!(report.hand_frames_unusable, leap_unusable, "{:?}", report.warnings);
        for reason in ["no body frame", "no right hand", "only 0 hand points"] {
            assert!(report.warnings.iter().any(|w| w.contains(reason)), "{reason}: {:?}", report.warnings);
        }
    }
    assert_eq!(report.frames_used + report.superseded + report.ik_unfinished, kinect_sent);
    // Nearly every body frame finds a hand within 50 ms (not the ones right after the hand
    // was lost or unusable).
    assert!(report.body_frames_with_hand + 5 >= report.frames_used, "{} of {}", report.body_frames_with_hand, report.frames_used);
    // The wrist follows the Leap: the simulated coordinates in the outputs against the truth at
    // the Leap frame each was computed from, over the last 4 s. The Kinect alone sees nothing
    // of the wrist here (it would stay near its start; the truth's RMS is 21-28°).
    let column = |name: &str| names.iter().position(|n| n == name).unwrap();
    let mut squared = [0.0; 3];
    let mut count = 0;
    for message in &received {
        let Some(id) = message["hand_frame_id"].as_i64() else { continue };
        let t = id as f64 * 0.01;
        if t < 1.0 {
            continue;
        }
        let true_pose = truth(t);
        for (k, name) in ["pro_sup", "deviation", "flexion"].iter().enumerate() {
            let simulated = message["coordinates"][*name].as_f64().unwrap();
            squared[k] += (simulated - true_pose[column(name)]).to_degrees().powi(2);
        }
        count += 1;
    }
    assert!(count > 150, "only {count} outputs with a hand frame");
    for (k, name) in ["pro_sup", "deviation", "flexion"].iter().enumerate() {
        let rms = (squared[k] / count as f64).sqrt();
        println!("{label}: {name}: simulated vs Leap truth RMS {rms:.2} deg over {count} outputs");
        assert!(rms < bar, "{label}: {name}: {rms} deg");
    }
}
