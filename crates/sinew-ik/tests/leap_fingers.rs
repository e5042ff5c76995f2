//! A Leap recording of a hand opening and closing moves MyoArm's fingers: Leap frames made from
//! MyoArm's own kinematics at known poses (the committed `myoarm_r.xml` of `sinew-mjcf`'s tests,
//! imported by sinew), written in the Leap JSON-lines format (millimetres, the Leap's frame),
//! read back by `sinew_input::LeapRecording`, solved frame by frame by `IkSolver::solve_hand`
//! from the previous frame (the first from the body placed with the hand open, as a session
//! starts), and compared with the poses that made them.
//!
//! The motion: 3 s at 60 Hz, the hand closing into a fist and opening twice (every digit
//! coordinate from near its open end to 85% of the way to its closed end and back, the
//! abductions swinging across their range), the forearm rotating by ±40° and the wrist flexing
//! by ±30° and deviating by ±10° meanwhile, the shoulder and elbow held. The Leap sits 30 cm
//! below the hand, looking up (its +y).
//!
//! Noise: none (the points come back to their poses), then 1 mm 3-D RMS on every point
//! (Weichert et al. 2013, Sensors 13: 6380, measured the Leap's dynamic accuracy at 1.2 mm;
//! Guna et al. 2014 found its static jitter below 0.5 mm near the device), isotropic Gaussian,
//! independent between points and frames.

mod common;

use common::Random;
use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};
use sinew_ik::{IkSolver, LeapHandMarkers};
use sinew_input::{LeapOptions, LeapRecording};
use sinew_model::{Model, Skeleton};
use std::fmt::Write;
use std::sync::OnceLock;
use std::time::Instant;

const RATE: f64 = 60.0;
const SECONDS: f64 = 3.0;

fn myoarm() -> &'static Model {
    static MODEL: OnceLock<Model> = OnceLock::new();
    MODEL.get_or_init(|| {
        let file = concat!(env!("CARGO_MANIFEST_DIR"), "/../sinew-mjcf/tests/data/myoarm_r/myoarm_r.xml");
        sinew_mjcf::import_file(file).expect("MyoArm imports").model
    })
}

/// The free coordinates at `t` (s): the arm held, the wrist moving, the hand closing and
/// opening twice.
fn pose_at(model: &Model, skeleton: &Skeleton, hand: &LeapHandMarkers, t: f64) -> Vec<f64> {
    let free = skeleton.free_coordinates();
    let mut q: Vec<f64> = free.iter().map(|&i| model.coordinates[i].default_value).collect();
    let set = |q: &mut Vec<f64>, name: &str, value: f64| {
        let k = free.iter().position(|&i| model.coordinates[i].name == name).expect("a free coordinate");
        q[k] = value;
    };
    set(&mut q, "shoulder_elv_r", 0.6);
    set(&mut q, "elv_angle_r", 0.4);
    set(&mut q, "elbow_flexion_r", 1.4);
    let phase = std::f64::consts::TAU * t / (SECONDS / 2.0);
    set(&mut q, "pro_sup_r", 40f64.to_radians() * (0.5 * phase).sin());
    set(&mut q, "flexion_r", 30f64.to_radians() * (0.7 * phase).sin());
    set(&mut q, "deviation_r", 0.13 + 10f64.to_radians() * (0.3 * phase).cos());
    // 0 open, 1 closed.
    let closing = 0.5 - 0.5 * phase.cos();
    for &k in &hand.fingers {
        let c = &model.coordinates[free[k]];
        let [low, high] = c.range;
        q[k] = if c.name.contains("abduction") {
            // Spread when open, together when closed, within the middle 70% of the range.
            let middle = 0.5 * (low + high);
            middle + 0.35 * (high - low) * (1.0 - 2.0 * closing) * if c.name.starts_with("cmc") { -1.0 } else { 1.0 }
        } else {
            // From 5% to 85% of the way from the extended end to the flexed (the range's upper
            // end, or the lower for the thumb's flexions, whose axes point the other way).
            let (open, closed) = if c.name.starts_with("cmc") || c.name.starts_with("mp_") || c.name.starts_with("ip_") { (high, low) } else { (low, high) };
            open + (closed - open) * (0.05 + 0.8 * closing)
        };
    }
    q
}

/// The Leap's pose in the model's frame: 30 cm below the hand at the start, its +y up.
fn model_from_leap(model: &Model, skeleton: &Skeleton, q: &[f64]) -> Isometry3<f64> {
    let mut state = skeleton.new_state();
    skeleton.update(q, &mut state);
    let palm = state.poses[model.body_index("thirdmc_r").unwrap()].translation.vector;
    Isometry3::from_parts(Translation3::from(palm - Vector3::new(0.0, 0.3, 0.0)), UnitQuaternion::identity())
}

/// The recording's text (Leap JSON lines, mm in the Leap's frame) and the poses that made it.
fn recording(noise: f64, seed: u64) -> (String, Vec<Vec<f64>>, Isometry3<f64>) {
    let model = myoarm();
    let skeleton = Skeleton::new(model).unwrap();
    let hand = LeapHandMarkers::myoarm(model).expect("MyoArm has the hand's bodies and coordinates");
    let mut random = Random(seed);
    let leap = model_from_leap(model, &skeleton, &pose_at(model, &skeleton, &hand, 0.0));
    let mut state = skeleton.new_state();
    let (mut text, mut poses) = (String::new(), Vec::new());
    let frames = (SECONDS * RATE) as usize;
    for f in 0..frames {
        let t = f as f64 / RATE;
        let q = pose_at(model, &skeleton, &hand, t);
        skeleton.update(&q, &mut state);
        let seen =
            hand.hand_at(&state.poses, |p| Some(sinew_input::Landmark { position: (leap.inverse() * p).coords + random.vector(noise), confidence: None }));
        let mm = |p: Option<sinew_input::Landmark>| {
            p.map_or("null".to_string(), |l| format!("[{:.4},{:.4},{:.4}]", 1e3 * l.position.x, 1e3 * l.position.y, 1e3 * l.position.z))
        };
        let mut joints: Vec<String> = seen.joints.iter().map(|j| mm(*j)).collect();
        // Leap's thumb metacarpal has zero length: its base is the carpometacarpal point.
        joints[0] = joints[1].clone();
        assert!(joints.iter().all(|j| j != "null"), "every Leap point is mapped on MyoArm");
        writeln!(
            text,
            r#"{{"timestamp_usec": {}, "frame_id": {f}, "hands": [{{"id": 1, "side": "right", "confidence": 0.95, "wrist": {}, "joints": [{}]}}]}}"#,
            (t * 1e6).round() as i64,
            mm(seen.wrist),
            joints.join(",")
        )
        .unwrap();
        poses.push(q);
    }
    (text, poses, leap)
}

/// Solves the recording; per digit coordinate the RMS error (rad) over the frames, and the
/// slowest frame's solve time (s).
fn solve(noise: f64, seed: u64) -> (Vec<(String, f64)>, f64) {
    let model = myoarm();
    let (text, poses, model_from_leap) = recording(noise, seed);
    let recorded = LeapRecording::parse(&text, "open_close.leap.jsonl", &LeapOptions::default()).expect("the recording parses");
    assert_eq!(recorded.frames.len(), poses.len());
    let hand = LeapHandMarkers::myoarm(model).unwrap();
    let mut solver = IkSolver::for_hand(model, hand.clone()).unwrap();
    // The session starts with the arm where it is and the hand open.
    solver.place_body(model_from_leap.inverse(), &poses[0]);
    let skeleton = Skeleton::new(model).unwrap();
    let free = skeleton.free_coordinates();
    let mut squared = vec![0.0; hand.hand_only.len()];
    let mut times = Vec::new();
    for (frame, truth) in recorded.frames.iter().zip(&poses) {
        let right = frame.hands.iter().find(|h| h.side == sinew_input::Side::Right).expect("a right hand");
        let start = Instant::now();
        let solution = solver.solve_hand(right).expect("the frame solves");
        times.push((start.elapsed().as_secs_f64(), solution.iterations));
        for (s, &k) in squared.iter_mut().zip(&hand.hand_only) {
            *s += (solution.free[k] - truth[k]).powi(2);
        }
    }
    let errors = hand.hand_only.iter().zip(&squared).map(|(&k, s)| (model.coordinates[free[k]].name.clone(), (s / poses.len() as f64).sqrt())).collect();
    times.sort_by(|a, b| a.0.total_cmp(&b.0));
    println!(
        "solve times: median {:.3} ms, 90% {:.3} ms, slowest {:.3} ms ({} iterations)",
        times[times.len() / 2].0 * 1e3,
        times[times.len() * 9 / 10].0 * 1e3,
        times[times.len() - 1].0 * 1e3,
        times[times.len() - 1].1
    );
    (errors, times[times.len() - 1].0)
}

fn report(label: &str, errors: &[(String, f64)], slowest: f64) {
    let all = (errors.iter().map(|(_, e)| e * e).sum::<f64>() / errors.len() as f64).sqrt();
    println!("{label}: RMS over the hand's {} coordinates {:.4}°, slowest frame {:.3} ms", errors.len(), all.to_degrees(), slowest * 1e3);
    for (name, e) in errors {
        println!("  {name:18} {:.4}°", e.to_degrees());
    }
}

#[test]
fn noise_free_frames_give_the_poses_back() {
    let (errors, slowest) = solve(0.0, 1);
    report("noise-free", &errors, slowest);
    // The points are the model's own: the fit ends at the pose, to the solver's convergence
    // tolerance (0.01° is far below any use and above LM's stopping step).
    for (name, e) in &errors {
        assert!(e.to_degrees() < 0.01, "{name}: {:.5}° RMS", e.to_degrees());
    }
}

#[test]
fn fingers_follow_within_five_degrees_with_the_leaps_noise() {
    let (errors, slowest) = solve(0.001, 7);
    report("1 mm noise", &errors, slowest);
    // Issue 19's bar: the finger coordinates within 5° RMS.
    let model = myoarm();
    let hand = LeapHandMarkers::myoarm(model).unwrap();
    let fingers = &errors[hand.hand_only.len() - hand.fingers.len()..];
    let all = (fingers.iter().map(|(_, e)| e * e).sum::<f64>() / fingers.len() as f64).sqrt();
    assert!(all.to_degrees() < 5.0, "the digits' coordinates {:.2}° RMS", all.to_degrees());
    for (name, e) in fingers {
        assert!(e.to_degrees() < 5.0, "{name}: {:.2}° RMS", e.to_degrees());
    }
}
