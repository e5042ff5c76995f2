//! MediaPipe Pose/Hands JSON lines: landmarks kept with their visibility, low-visibility ones
//! left out (not zeroed), the mapping onto the Kinect joints the IK follows, broken lines named.

use nalgebra::Vector3;
use sinew_input::{MediaPipeRecording, KINECT_JOINTS};

/// Pose landmark `i` at (i, -i, 2i) cm with visibility `vis(i)`.
fn pose(vis: impl Fn(usize) -> f64) -> String {
    let points: Vec<String> = (0..33).map(|i| format!("[{}, {}, {}, {}]", i as f64 / 100.0, -(i as f64) / 100.0, 2.0 * i as f64 / 100.0, vis(i))).collect();
    format!("[{}]", points.join(", "))
}

/// Hand landmark `i` at (i, 0, 0) mm about the hand centre, shifted by 0.5 m in x.
fn hand() -> String {
    let points: Vec<String> = (0..21).map(|i| format!("[{}, 0.0, 0.0]", 0.5 + i as f64 / 1000.0)).collect();
    format!("[{}]", points.join(", "))
}

fn joint(name: &str) -> usize {
    KINECT_JOINTS.iter().position(|j| *j == name).unwrap()
}

#[test]
fn reads_pose_and_hand_landmarks_with_visibility() {
    let text = format!(
        "{{\"time\": 0.0, \"frame_id\": 4, \"pose_world_landmarks\": {}}}\n\n{{\"time\": 0.033, \"pose_world_landmarks\": {}, \"right_hand_world_landmarks\": {}}}\n",
        pose(|_| 0.9),
        pose(|i| if i == 14 { 0.49 } else { 0.5 }),
        hand()
    );
    let r = MediaPipeRecording::parse(&text, "take.jsonl").unwrap();
    assert_eq!(r.frames.len(), 2);
    let (a, b) = (&r.frames[0], &r.frames[1]);
    assert_eq!((a.frame_id, b.frame_id, a.low_visibility, b.low_visibility), (Some(4), None, 0, 1));
    let elbow = a.pose[14].unwrap();
    assert!((elbow.position - Vector3::new(0.14, -0.14, 0.28)).norm() < 1e-12);
    assert_eq!(elbow.confidence, Some(0.9));
    // Visibility 0.49 < 0.5: left out, not zeroed; exactly 0.5 is kept.
    assert!(b.pose[14].is_none());
    assert_eq!(b.pose[13].unwrap().confidence, Some(0.5));
    let hand = b.right_hand.unwrap();
    assert!((hand[20].unwrap().position.x - 0.52).abs() < 1e-12);
    assert!(b.left_hand.is_none());
}

#[test]
fn maps_onto_the_kinect_joints_the_ik_uses() {
    let text = format!("{{\"time\": 1.0, \"pose_world_landmarks\": {}}}", pose(|i| if i == 12 { 0.6 } else { 0.9 }));
    let frame = &MediaPipeRecording::parse(&text, "t").unwrap().frames[0];
    let k = frame.kinect_joints();
    let at = |i: usize| Vector3::new(i as f64, -(i as f64), 2.0 * i as f64) / 100.0;
    for (name, index) in [("SHOULDER_LEFT", 11), ("SHOULDER_RIGHT", 12), ("ELBOW_RIGHT", 14), ("WRIST_RIGHT", 16), ("HIP_LEFT", 23), ("HIP_RIGHT", 24)] {
        assert!((k[joint(name)].unwrap().position - at(index)).norm() < 1e-12, "{name}");
    }
    let pelvis = (at(23) + at(24)) / 2.0;
    let neck = (at(11) + at(12)) / 2.0;
    assert!((k[joint("PELVIS")].unwrap().position - pelvis).norm() < 1e-12);
    assert!((k[joint("NECK")].unwrap().position - neck).norm() < 1e-12);
    assert!((k[joint("SPINE_CHEST")].unwrap().position - (pelvis + (neck - pelvis) * 0.75)).norm() < 1e-12);
    // An estimate is as confident as its least confident source (right shoulder, 0.6).
    assert_eq!(k[joint("NECK")].unwrap().confidence, Some(0.6));
    assert!(k[joint("CLAVICLE_RIGHT")].is_none() && k[joint("HANDTIP_RIGHT")].is_none());
    let skeleton = frame.to_skeleton_frame(7);
    assert_eq!((skeleton.frame_id, skeleton.time), (7, 1.0));
    assert_eq!(skeleton.joints[joint("WRIST_RIGHT")], Some(at(16)));
}

#[test]
fn hand_landmarks_are_placed_on_the_pose_wrist() {
    let text = format!("{{\"time\": 1.0, \"pose_world_landmarks\": {}, \"right_hand_world_landmarks\": {}}}", pose(|_| 0.8), hand());
    let k = MediaPipeRecording::parse(&text, "t").unwrap().frames[0].kinect_joints();
    let wrist = Vector3::new(0.16, -0.16, 0.32);
    // The hand's WRIST (0.5 m) goes onto the pose wrist: the middle fingertip (landmark 12) is
    // 12 mm from it along x, the thumb tip 4 mm, the palm 4.5 mm (midway to landmark 9).
    assert!((k[joint("HANDTIP_RIGHT")].unwrap().position - (wrist + Vector3::new(0.012, 0.0, 0.0))).norm() < 1e-12);
    assert!((k[joint("THUMB_RIGHT")].unwrap().position - (wrist + Vector3::new(0.004, 0.0, 0.0))).norm() < 1e-12);
    assert!((k[joint("HAND_RIGHT")].unwrap().position - (wrist + Vector3::new(0.0045, 0.0, 0.0))).norm() < 1e-12);
    assert_eq!(k[joint("HANDTIP_RIGHT")].unwrap().confidence, Some(0.8));
    assert!(k[joint("HANDTIP_LEFT")].is_none());
}

#[test]
fn unseen_landmarks_are_left_out_and_no_person_is_an_empty_frame() {
    let with_null = pose(|_| 0.9).replacen("[0.05, -0.05, 0.1, 0.9]", "[null, -0.05, 0.1, 0.9]", 1);
    let text = format!("{{\"time\": 0.0, \"pose_world_landmarks\": {with_null}}}\n{{\"time\": 0.1, \"pose_world_landmarks\": []}}");
    let r = MediaPipeRecording::parse(&text, "t").unwrap();
    assert!(r.frames[0].pose[5].is_none() && r.frames[0].pose[6].is_some());
    assert_eq!(r.frames[0].low_visibility, 1);
    assert!(r.frames[1].pose.iter().all(Option::is_none));
}

#[test]
fn broken_lines_say_which_line_and_field() {
    let good = format!("{{\"time\": 0.0, \"pose_world_landmarks\": {}}}", pose(|_| 1.0));
    let cases = [
        (format!("{good}\n{{\"time\": 0.1,"), "t.jsonl:2:", "malformed JSON"),
        (format!("{good}\n{}", good.replace("\"time\": 0.0, ", "")), "t.jsonl:2:", "time: missing"),
        (format!("{good}\n{}", good.replace("0.0, \"pose", "NaN, \"pose")), "t.jsonl:2:", "NaN"),
        (format!("{good}\n{good}"), "t.jsonl:2:", "time: 0 s does not increase"),
        (good.replacen("[0, -0, 0, 1], ", "", 1), "t.jsonl:1:", "32 landmarks, expected 33"),
        (good.replace("pose_world_landmarks", "pose"), "t.jsonl:1:", "pose_world_landmarks: missing"),
        (good.replacen("[0, -0, 0, 1]", "[0, \"a\", 0, 1]", 1), "t.jsonl:1:", "pose_world_landmarks[0][1]: not a number"),
    ];
    for (text, start, expected) in cases {
        let e = MediaPipeRecording::parse(&text, "t.jsonl").unwrap_err().to_string();
        assert!(e.starts_with(start) && e.contains(expected), "{expected}: {e}");
    }
}
