//! Leap Motion JSON lines: 25 points per hand in millimetres → metres, the transform option,
//! the hand's Kinect joints, and broken lines named.

use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};
use sinew_input::{LeapOptions, LeapRecording, Side, KINECT_JOINTS, LEAP_JOINTS};

/// Point `j` of the hand at (10·j, 200 + j, -j) mm.
fn hand(side: &str) -> String {
    let joints: Vec<String> = (0..25).map(|j| format!("[{}, {}, {}]", 10 * j, 200 + j, -j)).collect();
    format!("{{\"id\": 3, \"side\": \"{side}\", \"confidence\": 0.75, \"palm\": [0, 180, 20], \"wrist\": [0, 150, 70], \"joints\": [{}]}}", joints.join(", "))
}

fn line(t_usec: u64, hands: &[String]) -> String {
    format!("{{\"timestamp_usec\": {t_usec}, \"frame_id\": {}, \"hands\": [{}]}}", t_usec / 10000, hands.join(", "))
}

fn joint(name: &str) -> usize {
    KINECT_JOINTS.iter().position(|j| *j == name).unwrap()
}

#[test]
fn reads_hands_in_metres() {
    let text = [line(1_000_000, &[hand("Right")]), line(1_011_000, &[]), line(1_022_000, &[hand("left"), hand("right")])].join("\n");
    let r = LeapRecording::parse(&text, "leap.jsonl", &LeapOptions::default()).unwrap();
    assert_eq!(r.frames.len(), 3);
    assert!((r.frames[1].time - 1.011).abs() < 1e-12);
    assert_eq!((r.frames[0].frame_id, r.frames[1].hands.len(), r.frames[2].hands[0].side), (Some(100), 0, Side::Left));
    let h = &r.frames[0].hands[0];
    assert_eq!((h.id, h.side), (3, Side::Right));
    let tip = h.joints[LEAP_JOINTS.iter().position(|n| *n == "MIDDLE_TIP").unwrap()].unwrap();
    assert!((tip.position - Vector3::new(0.14, 0.214, -0.014)).norm() < 1e-12);
    assert_eq!(tip.confidence, Some(0.75));
    assert!((h.wrist.unwrap().position - Vector3::new(0.0, 0.15, 0.07)).norm() < 1e-12);
    let k = h.kinect_joints();
    assert_eq!(k[joint("HANDTIP_RIGHT")], Some(tip));
    assert_eq!(k[joint("HAND_RIGHT")], h.palm);
    assert_eq!(k[joint("THUMB_RIGHT")], h.joints[4]);
    assert!(k[joint("WRIST_LEFT")].is_none());
}

#[test]
fn the_transform_moves_points_after_the_conversion_to_metres() {
    // The device turned 90° about x and 0.5 m in front of the camera: Leap's +y (up) becomes
    // the output's +z. The palm at (0, 180, 20) mm → (0, -0.02, 0.18) + (0, 0, 0.5) m.
    let rotation = UnitQuaternion::from_axis_angle(&Vector3::x_axis(), std::f64::consts::FRAC_PI_2);
    let options = LeapOptions { transform: Isometry3::from_parts(Translation3::new(0.0, 0.0, 0.5), rotation) };
    let r = LeapRecording::parse(&line(0, &[hand("right")]), "leap.jsonl", &options).unwrap();
    let palm = r.frames[0].hands[0].palm.unwrap().position;
    assert!((palm - Vector3::new(0.0, -0.02, 0.68)).norm() < 1e-12, "{palm}");
}

#[test]
fn unseen_points_are_left_out() {
    let text = line(0, &[hand("right").replacen("[30, 203, -3]", "[30, null, -3]", 1)]);
    let h = &LeapRecording::parse(&text, "leap.jsonl", &LeapOptions::default()).unwrap().frames[0].hands[0];
    assert!(h.joints[3].is_none() && h.joints[4].is_some());
    // A whole point `null` (what a sender writes for a lost joint) is left out too.
    let text = line(0, &[hand("right").replacen("[30, 203, -3]", "null", 1)]);
    let h = &LeapRecording::parse(&text, "leap.jsonl", &LeapOptions::default()).unwrap().frames[0].hands[0];
    assert!(h.joints[3].is_none() && h.joints[4].is_some());
}

#[test]
fn broken_lines_say_which_line_and_field() {
    let good = line(0, &[hand("right")]);
    let cases = [
        (good.replace("\"side\": \"right\"", "\"side\": \"up\""), "hands[0].side"),
        (good.replacen("[0, 200, 0], ", "", 1), "hands[0].joints: 24 points, expected 25"),
        (good.replace("\"timestamp_usec\": 0", "\"timestamp_usec\": \"soon\""), "timestamp_usec: not a finite number"),
        (good.replace("0.75", "NaN"), "NaN"),
        (format!("{good}\n{good}"), "leap.jsonl:2: timestamp_usec: 0 s does not increase"),
    ];
    for (text, expected) in cases {
        let e = LeapRecording::parse(&text, "leap.jsonl", &LeapOptions::default()).unwrap_err().to_string();
        assert!(e.starts_with("leap.jsonl:") && e.contains(expected), "{expected}: {e}");
    }
}
