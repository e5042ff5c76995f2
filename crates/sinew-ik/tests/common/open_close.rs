//! A Leap recording of a hand opening and closing on MyoArm, made from the model's own
//! kinematics at known poses: shared by the finger-IK test and the example that writes the
//! committed recording (`examples/leap_open_close.rs`).
//!
//! The motion: 4 s at 60 Hz, the hand closing into a loose fist and opening twice (the
//! knuckles and proximal joints from 5% to 55% of the way from their extended end to their
//! flexed end and back, the distal joints two thirds of that, the thumb's to 35%, the
//! abductions swinging across the middle 40% of their range), the forearm rotating by ±30°,
//! the wrist flexing by ±15° and deviating by ±5° meanwhile, the shoulder and elbow held
//! (`shoulder_elv_r` 0.6, `elv_angle_r` 0.4, `elbow_flexion_r` 1.4 rad). The Leap sits 30 cm
//! below the middle metacarpal at the start, looking up. The model is the
//! committed `myoarm_r.xml` of `sinew-mjcf`'s tests, imported by sinew.

use super::Random;
use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};
use sinew_ik::LeapHandMarkers;
use sinew_model::{Model, Skeleton};
use std::fmt::Write;
use std::sync::OnceLock;

pub const RATE: f64 = 60.0;
pub const SECONDS: f64 = 4.0;

pub fn myoarm() -> &'static Model {
    static MODEL: OnceLock<Model> = OnceLock::new();
    MODEL.get_or_init(|| {
        let file = concat!(env!("CARGO_MANIFEST_DIR"), "/../sinew-mjcf/tests/data/myoarm_r/myoarm_r.xml");
        sinew_mjcf::import_file(file).expect("MyoArm imports").model
    })
}

/// The free coordinates at `t` (s): the arm held, the wrist moving, the hand closing and
/// opening twice.
pub fn pose_at(model: &Model, skeleton: &Skeleton, hand: &LeapHandMarkers, t: f64) -> Vec<f64> {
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
    set(&mut q, "pro_sup_r", 30f64.to_radians() * (0.5 * phase).sin());
    set(&mut q, "flexion_r", 15f64.to_radians() * (0.7 * phase).sin());
    set(&mut q, "deviation_r", 0.13 + 5f64.to_radians() * (0.3 * phase).cos());
    // 0 open, 1 closed.
    let closing = 0.5 - 0.5 * phase.cos();
    for &k in &hand.fingers {
        let c = &model.coordinates[free[k]];
        let [low, high] = c.range;
        let thumb = c.name.starts_with("cmc") || c.name.starts_with("mp_") || c.name.starts_with("ip_");
        q[k] = if c.name.contains("abduction") {
            // Spread when open, together when closed, within the middle 40% of the range.
            let middle = 0.5 * (low + high);
            middle + 0.2 * (high - low) * (1.0 - 2.0 * closing) * if thumb { -1.0 } else { 1.0 }
        } else {
            // From 5% of the way from the extended end to the flexed (the range's upper end, or
            // the lower for the thumb's flexions, whose axes point the other way) to 55% for
            // the knuckles and the proximal joints, two thirds of that for the distal ones (a
            // hand's oblique retinacular ligament couples them so), 35% for the thumb.
            let (open, closed) = if thumb { (high, low) } else { (low, high) };
            let reach = if thumb {
                0.3
            } else if c.name.starts_with("md") {
                0.5 * 2.0 / 3.0
            } else {
                0.5
            };
            open + (closed - open) * (0.05 + reach * closing)
        };
    }
    q
}

/// The Leap's pose in the model's frame: 30 cm below the middle metacarpal at the start
/// (MuJoCo's ground has +z up), looking up as a Leap on a table does: its +y along the model's
/// +z, its +x along the model's +x.
pub fn model_from_leap(model: &Model, skeleton: &Skeleton, q: &[f64]) -> Isometry3<f64> {
    let mut state = skeleton.new_state();
    skeleton.update(q, &mut state);
    let palm = state.poses[model.body_index("thirdmc_r").unwrap()].translation.vector;
    let up = UnitQuaternion::from_axis_angle(&Vector3::x_axis(), std::f64::consts::FRAC_PI_2);
    Isometry3::from_parts(Translation3::from(palm - Vector3::new(0.0, 0.0, 0.3)), up)
}

/// The recording's text (Leap JSON lines, mm in the Leap's frame), the free coordinates that
/// made each frame, and the Leap's pose in the model's frame; `noise` m 3-D RMS on every
/// point, from the seeded source `seed`.
pub fn recording(noise: f64, seed: u64) -> (String, Vec<Vec<f64>>, Isometry3<f64>) {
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
