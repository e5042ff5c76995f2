//! The UDP input stream over loopback: every datagram type read, every kind of bad datagram
//! named with its sender and counted (never a panic), late frames dropped, frame-id gaps
//! counted exactly, and nothing lost silently over 300 Kinect frames at a 30 Hz clock.

use serde_json::{json, Value};
use sinew_input::{send_json, JointConfidence, StreamData, StreamError, StreamFrame, UdpSource, KINECT_JOINTS};
use std::net::UdpSocket;
use std::time::{Duration, Instant};

/// A receiver on a free loopback port and a sender connected to it.
fn pair() -> (UdpSource, UdpSocket) {
    let source = UdpSource::bind("127.0.0.1:0").unwrap();
    let sender = UdpSocket::bind("127.0.0.1:0").unwrap();
    sender.connect(source.local_addr().unwrap()).unwrap();
    (source, sender)
}

/// Polls until `n` results have come (loopback delivers at once; 2 s is only a safety net).
fn collect(source: &mut UdpSource, n: usize) -> Vec<Result<StreamFrame, StreamError>> {
    let start = Instant::now();
    let mut out = Vec::new();
    while out.len() < n && start.elapsed() < Duration::from_secs(2) {
        out.extend(source.poll());
        std::thread::sleep(Duration::from_millis(1));
    }
    out
}

/// A Kinect datagram at frame `id` (30 Hz clock), one body whose joint j sits at
/// (j, 10 j, 2000 + j) mm.
fn kinect(id: i64) -> Value {
    let positions: Vec<Value> = (0..32).map(|j| json!([j as f64, 10.0 * j as f64, 2000.0 + j as f64])).collect();
    let orientations: Vec<Value> = (0..32).map(|_| json!([1.0, 0.0, 0.0, 0.0])).collect();
    json!({"type": "kinect", "timestamp_usec": id * 33333, "frame_id": id, "num_bodies": 1,
           "bodies": [{"body_id": 1, "joint_positions": positions, "joint_orientations": orientations}]})
}

#[test]
fn reads_every_datagram_type() {
    let (mut source, sender) = pair();
    let pose: Vec<Value> = (0..33).map(|i| json!([0.01 * i as f64, 0.0, 0.0, 0.9])).collect();
    let leap_joints: Vec<Value> = (0..25).map(|j| json!([j, 200, 0])).collect();
    let messages = [
        kinect(3),
        json!({"type": "mediapipe", "time": 0.5, "frame_id": 15, "pose_world_landmarks": pose}),
        json!({"type": "leap", "timestamp_usec": 2_000_000, "hands": [{"side": "right", "joints": leap_joints}]}),
        json!({"type": "coordinates", "time": 0.1, "values": {"elbow_flexion": 1.2, "shoulder_elv": 0.3}}),
        json!({"type": "forces", "time": 0.1, "sensors": {"door.F_Hx": -12.5}}),
    ];
    for m in &messages {
        send_json(&sender, m).unwrap();
    }
    let results = collect(&mut source, messages.len());
    let frames: Vec<StreamFrame> = results.into_iter().map(Result::unwrap).collect();
    assert!(frames.iter().all(|f| f.sender == sender.local_addr().unwrap()));
    let StreamData::Kinect(k) = &frames[0].data else { panic!("{:?}", frames[0]) };
    let body = k.body.as_ref().unwrap();
    assert_eq!((k.frame_id, body.body_id, body.skeleton.frame_id), (Some(3), 1, 3));
    let wrist = body.skeleton.joints[14].unwrap();
    assert!((wrist - nalgebra::Vector3::new(0.014, 0.14, 2.014)).norm() < 1e-12);
    let StreamData::MediaPipe(m) = &frames[1].data else { panic!() };
    assert!((m.pose[12].unwrap().position.x - 0.12).abs() < 1e-12);
    let StreamData::Leap(l) = &frames[2].data else { panic!() };
    assert!((l.hands[0].joints[24].unwrap().position - nalgebra::Vector3::new(0.024, 0.2, 0.0)).norm() < 1e-12);
    let StreamData::Coordinates { time, values } = &frames[3].data else { panic!() };
    assert_eq!((*time, values["elbow_flexion"], values.len()), (0.1, 1.2, 2));
    let StreamData::Forces { sensors, .. } = &frames[4].data else { panic!() };
    assert_eq!(sensors["door.F_Hx"], -12.5);
    assert_eq!((source.received(), source.rejected(), source.dropped(), source.out_of_order()), (5, 0, 0, 0));
}

#[test]
fn bad_datagrams_are_named_and_counted_never_a_panic() {
    let (mut source, sender) = pair();
    let from = sender.local_addr().unwrap().to_string();
    let good = serde_json::to_string(&kinect(1)).unwrap();
    let cases: Vec<(Vec<u8>, &str)> = vec![
        (vec![0xff, 0xfe, 0x00, 0x41], "not UTF-8"),
        (b"hello sinew".to_vec(), "not JSON"),
        (b"[1, 2, 3]".to_vec(), "not a JSON object"),
        (good.replacen("[0.0,0.0,2000.0]", "[NaN,0.0,2000.0]", 1).into_bytes(), "NaN"),
        (br#"{"type": "coordinates", "time": 0.2, "values": {"elbow_flexion": NaN}}"#.to_vec(), "NaN"),
        (br#"{"type": "coordinates", "time": 0.2, "values": {"elbow_flexion": null}}"#.to_vec(), "values.elbow_flexion: not a finite number"),
        (br#"{"type": "coordinates", "values": {"elbow_flexion": 1.0}}"#.to_vec(), "coordinates datagram from"),
        (br#"{"type": "forces", "time": 0.2}"#.to_vec(), "sensors: missing"),
        (good.replace("\"frame_id\":1,", "").into_bytes(), "frame_id: missing"),
        (good.replace("\"timestamp_usec\":33333,", "").into_bytes(), "timestamp_usec: missing"),
        (good.replace("\"joint_positions\"", "\"positions\"").into_bytes(), "bodies[0].joint_positions: missing"),
        (br#"{"type": "vicon", "time": 0}"#.to_vec(), "unknown type \"vicon\""),
        (br#"{"time": 0}"#.to_vec(), "no \"type\" field"),
    ];
    assert!(cases[3].0 != good.as_bytes() && cases[8].0 != good.as_bytes() && cases[9].0 != good.as_bytes());
    for (bytes, _) in &cases {
        sender.send(bytes).unwrap();
    }
    let results = collect(&mut source, cases.len());
    assert_eq!(results.len(), cases.len());
    for (result, (_, expected)) in results.iter().zip(&cases) {
        let e = result.as_ref().unwrap_err().to_string();
        assert!(e.contains(expected) && e.contains(&from), "{expected}: {e}");
    }
    assert_eq!((source.received(), source.rejected()), (0, cases.len() as u64));
    // The source still works after all of that.
    send_json(&sender, &kinect(2)).unwrap();
    assert!(collect(&mut source, 1)[0].is_ok());
}

#[test]
fn oversized_datagrams_are_rejected() {
    let (source, sender) = pair();
    let mut source = source.with_max_datagram(16 * 1024);
    sender.send(&vec![b' '; 20_000]).unwrap();
    let results = collect(&mut source, 1);
    assert!(matches!(results[0], Err(StreamError::Oversized { limit: 16384, .. })), "{results:?}");
    assert_eq!(source.rejected(), 1);
}

#[test]
fn a_datagram_over_64_kib_cannot_be_sent_and_one_just_under_is_read() {
    // UDP over IPv4 carries at most 65 507 bytes: the OS refuses a larger datagram at the
    // sender, so the 64 KiB default limit only has to cope with what can arrive.
    let (mut source, sender) = pair();
    assert!(sender.send(&vec![b' '; 70_000]).is_err());
    let mut text = serde_json::to_string(&kinect(1)).unwrap();
    text.push_str(&" ".repeat(65_000 - text.len()));
    sender.send(text.as_bytes()).unwrap();
    let results = collect(&mut source, 1);
    assert!(results.len() == 1 && results[0].is_ok(), "{results:?}");
}

#[test]
fn joints_with_confidence_none_are_left_out() {
    let (mut source, sender) = pair();
    let mut levels = vec![json!(2); 32];
    levels[14] = json!(0);
    levels[15] = json!("K4ABT_JOINT_CONFIDENCE_NONE");
    levels[16] = json!("low");
    let mut message = kinect(1);
    message["bodies"][0]["confidence_level"] = json!(levels);
    send_json(&sender, &message).unwrap();
    let results = collect(&mut source, 1);
    let Ok(StreamFrame { data: StreamData::Kinect(frame), .. }) = &results[0] else { panic!("{results:?}") };
    let body = frame.body.as_ref().unwrap();
    assert!(body.skeleton.joints[14].is_none() && body.skeleton.joints[15].is_none());
    assert!(body.skeleton.joints[16].is_some() && body.skeleton.joints[13].is_some());
    assert_eq!((body.confidence[16], body.invalid_joints), (Some(JointConfidence::Low), 2));
    assert_eq!(KINECT_JOINTS[14], "WRIST_RIGHT");
    // A level that is not one of k4abt's is a malformed datagram.
    message["bodies"][0]["confidence_level"][3] = json!(7);
    send_json(&sender, &message).unwrap();
    let e = collect(&mut source, 1)[0].clone().unwrap_err().to_string();
    assert!(e.contains("bodies[0].confidence_level[3]"), "{e}");
}

#[test]
fn late_frames_are_dropped_and_gaps_counted() {
    let (mut source, sender) = pair();
    for id in [1, 2, 5, 3, 5, 6] {
        send_json(&sender, &kinect(id)).unwrap();
    }
    // A coordinates datagram has its own clock: time 0 is not late for it.
    send_json(&sender, &json!({"type": "coordinates", "time": 0.0, "values": {}})).unwrap();
    let results = collect(&mut source, 7);
    let ok: Vec<bool> = results.iter().map(Result::is_ok).collect();
    assert_eq!(ok, [true, true, true, false, false, true, true]);
    assert!(matches!(results[3], Err(StreamError::OutOfOrder { .. })));
    // 3 and 4 never arrived in time: 2 dropped; the late 3 and the repeated 5 are out of order.
    assert_eq!((source.received(), source.dropped(), source.out_of_order(), source.rejected()), (5, 2, 2, 0));
}

#[test]
fn three_hundred_frames_at_30_hz_none_lost_silently() {
    let (mut source, sender) = pair();
    let skipped = [17, 100, 101, 102, 250];
    let garbage_after = [40, 41, 200];
    let mut results = Vec::new();
    for id in 0..300 {
        if !skipped.contains(&id) {
            send_json(&sender, &kinect(id)).unwrap();
        }
        if garbage_after.contains(&id) {
            sender.send(b"{\"type\": \"kinect\", \"frame_id\": ").unwrap();
        }
        // Sent at about 1 kHz rather than 30 Hz (the timestamps keep the 30 Hz clock); read
        // as a 100 Hz loop would, every 10 datagrams.
        std::thread::sleep(Duration::from_micros(300));
        if id % 10 == 9 {
            results.extend(source.poll());
        }
    }
    let sent = 300 - skipped.len() + garbage_after.len();
    results.extend(collect(&mut source, sent - results.len()));
    assert_eq!(results.len(), sent);
    let ids: Vec<i64> = results.iter().filter_map(|r| r.as_ref().ok()).filter_map(|f| f.data.frame_id()).collect();
    assert_eq!(ids, (0..300).filter(|i| !skipped.contains(i)).collect::<Vec<_>>());
    assert_eq!((source.received(), source.dropped(), source.rejected(), source.out_of_order()), (295, 5, 3, 0));
    // Every frame of the camera and every datagram sent is accounted for.
    assert_eq!(source.received() + source.dropped() + source.rejected(), (300 + garbage_after.len()) as u64);
}
