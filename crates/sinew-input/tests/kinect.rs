//! Azure Kinect offline_processor recordings: a well-formed file, dropped frames, several
//! bodies, bad joints and broken files.

use sinew_input::{KinectRecording, KINECT_JOINTS};

fn recording(frames: &str) -> String {
    let names: Vec<String> = KINECT_JOINTS.iter().map(|n| format!("\"{n}\"")).collect();
    format!(
        "{{\"k4abt_sdk_version\": \"1.1.2\", \"source_file\": \"take.mkv\", \"joint_names\": [{}], \"bone_list\": [], \"frames\": [{frames}]}}",
        names.join(", ")
    )
}

fn body(id: i64, x: f64) -> String {
    let joints: Vec<String> = (0..32).map(|j| format!("[{}, {}, 2000.0]", x + j as f64, -100.0 * j as f64)).collect();
    let orientations: Vec<String> = (0..32).map(|_| "[1, 0, 0, 0]".to_string()).collect();
    format!("{{\"body_id\": {id}, \"joint_positions\": [{}], \"joint_orientations\": [{}]}}", joints.join(", "), orientations.join(", "))
}

fn frame(t_usec: u64, bodies: &[String]) -> String {
    format!("{{\"timestamp_usec\": {t_usec}, \"frame_id\": {}, \"num_bodies\": {}, \"bodies\": [{}]}}", t_usec / 33333, bodies.len(), bodies.join(", "))
}

#[test]
fn reads_positions_in_metres_and_counts_dropped_frames() {
    let text = recording(&[frame(0, &[body(1, 10.0)]), frame(33333, &[]), frame(66666, &[body(1, 20.0)])].join(", "));
    let r = KinectRecording::parse(&text, "take.json", None).unwrap();
    assert_eq!((r.body_id, r.frames.len(), r.dropped_frames, r.invalid_joints), (1, 2, 1, 0));
    let wrist = r.frames[1].joints[14].unwrap(); // WRIST_RIGHT
    assert!((wrist - nalgebra::Vector3::new(0.034, -1.4, 2.0)).norm() < 1e-12);
    assert_eq!(r.frames[1].orientations[14], Some(nalgebra::UnitQuaternion::identity()));
    assert!((r.frames[1].time - 0.066666).abs() < 1e-12);
}

#[test]
fn follows_the_requested_body() {
    let text = recording(&[frame(0, &[body(3, 10.0), body(7, 500.0)]), frame(33333, &[body(3, 11.0)])].join(", "));
    let r = KinectRecording::parse(&text, "take.json", Some(7)).unwrap();
    assert_eq!((r.frames.len(), r.dropped_frames), (1, 1));
    assert!((r.frames[0].joints[0].unwrap().x - 0.5).abs() < 1e-12);
    assert!(KinectRecording::parse(&text, "take.json", Some(9)).unwrap_err().to_string().contains("no frame tracks body 9"));
}

#[test]
fn bad_joints_are_left_out_not_zeroed() {
    let good = body(1, 0.0);
    let with_nan = good.replacen("[14, -1400, 2000.0]", "[null, -1400, 2000.0]", 1).replacen("[15, -1500, 2000.0]", "[15, -1500]", 1).replacen(
        "[1, 0, 0, 0]",
        "[2, 0, 0, 0]",
        1,
    );
    assert_ne!(good, with_nan);
    let r = KinectRecording::parse(&recording(&frame(0, &[with_nan])), "take.json", None).unwrap();
    assert_eq!(r.invalid_joints, 2);
    assert!(r.frames[0].joints[14].is_none() && r.frames[0].joints[15].is_none() && r.frames[0].joints[16].is_some());
    // A quaternion that is not of unit length is no orientation.
    assert!(r.frames[0].orientations[0].is_none() && r.frames[0].orientations[1].is_some());
}

#[test]
fn older_spelling_and_case_of_joint_names_are_accepted() {
    let text = recording(&frame(0, &[body(1, 0.0)])).replace("\"SPINE_NAVEL\"", "\"spine_naval\"");
    assert!(KinectRecording::parse(&text, "take.json", None).is_ok());
}

#[test]
fn broken_files_say_where() {
    let good = recording(&[frame(0, &[body(1, 0.0)]), frame(33333, &[body(1, 0.0)])].join(", "));
    let cases = [
        (good[..good.len() / 2].to_string(), "malformed JSON"),
        (good.replace("\"PELVIS\", ", ""), "joint_names"),
        (good.replace("\"timestamp_usec\": 33333", "\"timestamp_usec\": 0"), "frames[1].timestamp_usec: time 0 s does not increase"),
        (good.replacen("[0, -0, 2000.0], ", "", 1), "frames[0].bodies[0].joint_positions: 31 joints"),
        ("{\"frames\": []}".to_string(), "joint_names: missing"),
    ];
    for (text, expected) in cases {
        let e = KinectRecording::parse(&text, "take.json", None).unwrap_err().to_string();
        assert!(e.starts_with("take.json") && e.contains(expected), "{expected}: {e}");
    }
}

/// Issue 20: joints given as strings, at 1e300 mm or all at zero were used as positions; such a
/// frame is left out, counted and described in a warning.
#[test]
fn frames_with_joints_no_body_has_are_left_out_with_a_warning() {
    let good = body(1, 0.0);
    let strings = good.replacen("[14, -1400, 2000.0]", "[\"14\", \"-1400\", \"2000\"]", 1);
    let far = good.replacen("[14, -1400, 2000.0]", "[1e300, -1400, 2000.0]", 1);
    let zeros = {
        let joints: Vec<String> = (0..32).map(|_| "[0, 0, 0]".to_string()).collect();
        format!("{{\"body_id\": 1, \"joint_positions\": [{}]}}", joints.join(", "))
    };
    assert!(strings != good && far != good);
    let frames = [frame(0, std::slice::from_ref(&good)), frame(33333, &[strings]), frame(66666, &[far]), frame(99999, &[zeros]), frame(133332, &[good])];
    let r = KinectRecording::parse(&recording(&frames.join(", ")), "take.json", None).unwrap();
    assert_eq!((r.frames.len(), r.rejected_frames, r.dropped_frames), (2, 3, 0));
    assert_eq!(r.frames.iter().map(|f| f.frame_id).collect::<Vec<_>>(), vec![0, 4]);
    assert_eq!(
        r.warnings,
        vec![
            "take.json: frames[1] (body 1): joint_positions[14] (WRIST_RIGHT) is [\"14\",\"-1400\",\"2000\"], not numbers: frame left out",
            "take.json: frames[2] (body 1): joint_positions[14] (WRIST_RIGHT) has 1e300 mm, beyond 10000 mm from the camera: frame left out",
            "take.json: frames[3] (body 1): all 32 joints at the camera's origin (0, 0, 0): no tracked body: frame left out",
        ]
    );
}

/// A gap of 1e9 s between two frames made `sinew track` simulate for 30 years.
#[test]
fn a_gap_of_more_than_an_hour_is_refused_naming_the_frame() {
    let text = recording(&[frame(0, &[body(1, 0.0)]), frame(1_000_000_000_000_000, &[body(1, 0.0)])].join(", "));
    let e = KinectRecording::parse(&text, "take.json", None).unwrap_err().to_string();
    assert_eq!(e, "take.json: frames[1].timestamp_usec: 1000000000 s after the previous frame of the body, more than 3600 s: not one session");
}
