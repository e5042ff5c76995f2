//! Issue 20, the input side: what a hostile but fair sender did to `UdpSource` over loopback,
//! each case sent exactly and the behaviour pinned — a far-future time no longer makes every
//! later datagram "out of order", a clock restart is followed, absurd forces and points are
//! rejected, a forged body does not capture the tracking, only allowed senders are read, a
//! key's signature is checked, and a huge frame-id jump is not counted as millions of drops.

use serde_json::{json, Value};
use sinew_input::{send_json, send_signed, Allowlist, Key, RejectReason, StreamData, StreamError, StreamFrame, UdpSource};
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

/// Sends each message and reads its result, one at a time (so arrivals are in order).
fn exchange(source: &mut UdpSource, sender: &UdpSocket, messages: &[Value]) -> Vec<Result<StreamFrame, StreamError>> {
    messages
        .iter()
        .flat_map(|m| {
            send_json(sender, m).unwrap();
            collect(source, 1)
        })
        .collect()
}

/// A body whose PELVIS sits at `pelvis` (mm, camera frame) and every other joint 10 mm per
/// index above it.
fn body(id: i64, pelvis: [f64; 3]) -> Value {
    let positions: Vec<Value> = (0..32).map(|j| json!([pelvis[0], pelvis[1] - 10.0 * j as f64, pelvis[2]])).collect();
    json!({"body_id": id, "joint_positions": positions})
}

/// A Kinect datagram at frame `id` (30 Hz clock) with `bodies`.
fn kinect_with(id: i64, bodies: Vec<Value>) -> Value {
    json!({"type": "kinect", "timestamp_usec": id * 33333, "frame_id": id, "num_bodies": bodies.len(), "bodies": bodies})
}

fn kinect(id: i64) -> Value {
    kinect_with(id, vec![body(1, [0.0, 0.0, 2000.0])])
}

fn coordinates(time: f64) -> Value {
    json!({"type": "coordinates", "time": time, "values": {"elbow_flexion": 1.0}})
}

fn followed(result: &Result<StreamFrame, StreamError>) -> Option<i64> {
    match result {
        Ok(StreamFrame { data: StreamData::Kinect(frame), .. }) => frame.body.as_ref().map(|b| b.body_id),
        other => panic!("not a Kinect frame: {other:?}"),
    }
}

#[test]
fn a_far_future_time_is_rejected_and_the_good_frames_after_it_are_used() {
    // Before: one `time: 1e300` made the next 120 of 120 good coordinates "out of order".
    let (mut source, sender) = pair();
    let mut messages = vec![coordinates(0.0), json!({"type": "coordinates", "time": 1e300, "values": {"elbow_flexion": 1.0}})];
    messages.extend((1..=120).map(|k| coordinates(k as f64 * 0.01)));
    let results = exchange(&mut source, &sender, &messages);
    let e = results[1].as_ref().unwrap_err();
    assert!(matches!(e, StreamError::BadTime { .. }) && e.to_string().contains("implausible"), "{e}");
    assert!(results.iter().enumerate().all(|(i, r)| r.is_ok() == (i != 1)));
    assert_eq!((source.received(), source.rejected_for(RejectReason::BadTime), source.out_of_order()), (121, 1, 0));
    // The same for a Kinect frame stamped 1e18 µs (11.6 days short of 32 000 years).
    let mut far = kinect(1);
    far["timestamp_usec"] = json!(1e18);
    let mut kinect_messages = vec![kinect(0), far];
    kinect_messages.extend((2..=121).map(kinect));
    let results = exchange(&mut source, &sender, &kinect_messages);
    assert!(matches!(results[1], Err(StreamError::BadTime { .. })), "{:?}", results[1]);
    assert_eq!(results.iter().filter(|r| r.is_ok()).count(), 121);
    assert_eq!((source.rejected_for(RejectReason::BadTime), source.out_of_order(), source.clock_epochs()), (2, 0, 0));
    // Frame 1 was rejected: its id is the one gap.
    assert_eq!(source.dropped(), 1);
}

#[test]
fn a_sender_whose_clock_restarts_is_followed_after_five_frames() {
    let (mut source, sender) = pair();
    let before: Vec<Value> = (0..90).map(kinect).collect();
    assert!(exchange(&mut source, &sender, &before).iter().all(Result::is_ok));
    // The camera restarts: its clock and frame ids start again from 0 (2.97 s behind the last
    // accepted time: "late" on the old clock).
    let after: Vec<Value> = (0..60).map(kinect).collect();
    let results = exchange(&mut source, &sender, &after);
    let ok: Vec<bool> = results.iter().map(Result::is_ok).collect();
    assert_eq!(ok[..6], [false, false, false, false, true, true]);
    assert!(ok[4..].iter().all(|&x| x));
    assert!(results[..4].iter().all(|r| matches!(r, Err(StreamError::OutOfOrder { .. }))));
    assert_eq!((source.received(), source.out_of_order(), source.clock_epochs(), source.dropped()), (90 + 56, 4, 1, 0));
    // A jump ahead (the clock set forward by an hour) is followed the same way, counted as
    // off the clock rather than late.
    let jumped: Vec<Value> = (0..10).map(|k| coordinates(3600.0 + k as f64 * 0.01)).collect();
    let results = exchange(&mut source, &sender, &[vec![coordinates(1.0)], jumped].concat());
    assert_eq!(results.iter().map(Result::is_ok).collect::<Vec<_>>(), [true, false, false, false, false, true, true, true, true, true, true]);
    assert!(matches!(results[1], Err(StreamError::OffClock { consistent: 1, .. })));
    assert_eq!((source.rejected_for(RejectReason::OffClock), source.clock_epochs()), (4, 2));
}

#[test]
fn a_force_of_ten_meganewtons_and_a_joint_ten_kilometres_away_are_rejected() {
    let (mut source, sender) = pair();
    let mut far = kinect(2);
    far["bodies"][0]["joint_positions"][14] = json!([0.0, 0.0, 1e7]);
    let messages = [
        json!({"type": "forces", "time": 0.0, "sensors": {"fx": 1e7, "fy": 0.0, "fz": 0.0}}),
        json!({"type": "forces", "time": 0.1, "sensors": {"fx": 4999.0, "fy": -5000.0, "fz": 0.0}}),
        json!({"type": "forces", "time": 0.2, "sensors": {"fx": 0.0, "fy": -5000.5, "fz": 0.0}}),
        kinect(1),
        far,
        kinect(3),
    ];
    let results = exchange(&mut source, &sender, &messages);
    assert_eq!(results.iter().map(Result::is_ok).collect::<Vec<_>>(), [false, true, false, true, false, true]);
    let StreamError::OutOfBounds { place, value, limit, .. } = results[0].clone().unwrap_err() else { panic!("{:?}", results[0]) };
    assert_eq!((place.as_str(), value, limit), ("sensors.fx", 1e7, 5e3));
    let StreamError::OutOfBounds { place, value, limit, .. } = results[4].clone().unwrap_err() else { panic!("{:?}", results[4]) };
    assert_eq!((place.as_str(), value, limit), ("bodies[0].joint_positions[14]", 1e4, 10.0));
    assert_eq!((source.received(), source.rejected_for(RejectReason::OutOfBounds)), (3, 3));
}

#[test]
fn a_forged_body_does_not_capture_the_tracking() {
    // Before: the first body id seen was followed forever; one frame with body 666 and the
    // real body 1 was never tracked.
    let (mut source, sender) = pair();
    let real = || body(1, [0.0, 0.0, 2000.0]);
    let forged = || body(666, [1500.0, 0.0, 1200.0]); // nearer the camera, 1.7 m from body 1
    let start = Instant::now();
    // 1. The forged body comes first, alone: it is acquired.
    assert_eq!(followed(&exchange(&mut source, &sender, &[kinect_with(0, vec![forged()])])[0]), Some(666));
    // 2. The real body's frames: 1.7 m from the tracked one, not it, until the forged one has
    //    been lost for 1 s; then the real one is acquired and kept.
    let mut id = 1;
    let mut acquired_at = None;
    while acquired_at.is_none() && start.elapsed() < Duration::from_secs(3) {
        let result = exchange(&mut source, &sender, &[kinect_with(id, vec![real()])]);
        id += 1;
        if followed(&result[0]) == Some(1) {
            acquired_at = Some(start.elapsed().as_secs_f64());
        }
        std::thread::sleep(Duration::from_millis(33));
    }
    let acquired_at = acquired_at.expect("the real body is acquired");
    assert!((1.0..1.5).contains(&acquired_at), "acquired after {acquired_at} s");
    // 3. From then on the real body is followed, whatever the forged one does: listed first,
    //    listed alone, or given the real one's id far away.
    let frames = [
        kinect_with(id, vec![forged(), real()]),
        kinect_with(id + 1, vec![forged()]),
        kinect_with(id + 2, vec![body(1, [-1500.0, 0.0, 2000.0]), real()]),
        kinect_with(id + 3, vec![forged(), body(7, [20.0, 0.0, 2010.0])]), // the tracker renumbered the person
    ];
    let results = exchange(&mut source, &sender, &frames);
    let chosen: Vec<Option<i64>> = results.iter().map(followed).collect();
    assert_eq!(chosen, [Some(1), None, Some(1), Some(7)]);
    let StreamData::Kinect(frame) = &results[2].as_ref().unwrap().data else { unreachable!() };
    assert_eq!(frame.body.as_ref().unwrap().skeleton.joints[0].unwrap().x, 0.0, "the body 1 at the tracked place");
    assert_eq!(source.body_acquisitions(), 2);
    // 4. With a configured body id, that body and no other.
    source.follow_body(Some(666));
    let results = exchange(&mut source, &sender, &[kinect_with(id + 4, vec![real()]), kinect_with(id + 5, vec![real(), forged()])]);
    assert_eq!(results.iter().map(followed).collect::<Vec<_>>(), [None, Some(666)]);
}

#[test]
fn only_allowed_senders_are_read_and_refusals_are_counted_by_sender() {
    let (mut source, allowed) = pair();
    source.set_allowlist(Allowlist::parse(&["127.0.0.1"]).unwrap());
    // Another loopback address stands for another host (Linux routes all of 127.0.0.0/8 to lo).
    let stranger = UdpSocket::bind("127.0.0.2:0").unwrap();
    stranger.connect(source.local_addr().unwrap()).unwrap();
    for k in 0..3 {
        send_json(&stranger, &coordinates(k as f64)).unwrap();
    }
    send_json(&allowed, &coordinates(0.5)).unwrap();
    let results = collect(&mut source, 4);
    assert_eq!(results.iter().filter(|r| matches!(r, Err(StreamError::NotAllowed { .. }))).count(), 3);
    assert!(results.iter().any(|r| r.as_ref().is_ok_and(|f| f.sender == allowed.local_addr().unwrap())));
    assert!(results.iter().filter_map(|r| r.as_ref().err()).all(|e| e.to_string().contains("127.0.0.2")));
    assert_eq!(source.refused_senders().iter().map(|(ip, n)| (ip.to_string(), *n)).collect::<Vec<_>>(), [("127.0.0.2".to_string(), 3)]);
    assert_eq!((source.received(), source.rejected_for(RejectReason::NotAllowed)), (1, 3));
    // The default is loopback only: 127.0.0.2 is let in, as any loopback sender.
    let (mut open, _) = pair();
    stranger.connect(open.local_addr().unwrap()).unwrap();
    send_json(&stranger, &coordinates(0.0)).unwrap();
    assert!(collect(&mut open, 1)[0].is_ok());
}

#[test]
fn with_a_key_only_correctly_signed_datagrams_are_read() {
    let (mut source, sender) = pair();
    let key = Key::from_hex("000102030405060708090a0b0c0d0e0f101112131415161718191a1b1c1d1e1f").unwrap();
    let other = Key::from_hex(&"ff".repeat(32)).unwrap();
    source.set_key(Some(key.clone()));
    send_signed(&sender, &coordinates(0.0), &key).unwrap();
    send_json(&sender, &coordinates(0.1)).unwrap(); // unsigned
    send_signed(&sender, &coordinates(0.2), &other).unwrap(); // another key
    let mut altered = key.sign(coordinates(0.3).to_string().as_bytes());
    let n = altered.len();
    altered[n - 3] = b'9'; // a digit of the value changed after signing
    sender.send(&altered).unwrap();
    send_signed(&sender, &coordinates(0.4), &key).unwrap();
    let results = collect(&mut source, 5);
    assert_eq!(results.iter().map(Result::is_ok).collect::<Vec<_>>(), [true, false, false, false, true]);
    let messages: Vec<String> = results.iter().filter_map(|r| r.as_ref().err()).map(ToString::to_string).collect();
    assert!(messages[0].contains("unsigned") && messages[1].contains("wrong MAC") && messages[2].contains("wrong MAC"), "{messages:?}");
    assert_eq!(source.rejected_for(RejectReason::BadMac), 3);
    // The wire format: 64 lowercase hex digits, a space, the JSON as sent (what a Python
    // sender writes with hmac.new(key, body, hashlib.sha256).hexdigest()).
    let body = br#"{"type":"coordinates","time":1.0,"values":{}}"#;
    let signed = key.sign(body);
    assert_eq!((signed[64], &signed[65..]), (b' ', &body[..]));
    assert!(signed[..64].iter().all(|c| c.is_ascii_hexdigit() && !c.is_ascii_uppercase()));
    // The same MAC computed independently (Python 3.12: hmac.new(bytes(range(32)), body,
    // hashlib.sha256).hexdigest()).
    assert_eq!(std::str::from_utf8(&signed[..64]).unwrap(), PYTHON_MAC);
}

/// `python3 -c 'import hmac,hashlib; print(hmac.new(bytes(range(32)), b"{\"type\":\"coordinates\",\"time\":1.0,\"values\":{}}", hashlib.sha256).hexdigest())'`
const PYTHON_MAC: &str = "4a3c2b5d2c4bb250f370b844d972fe1ff4466e18e2a254e996373d1dbdb667a3";

#[test]
fn a_huge_frame_id_jump_is_a_renumbering_not_millions_of_drops() {
    let (mut source, sender) = pair();
    let mut jump = kinect(3);
    jump["frame_id"] = json!(9_000_000_000_000_000_000i64);
    let results = exchange(&mut source, &sender, &[kinect(1), kinect(2), jump, kinect(4), kinect(6)]);
    assert!(results.iter().all(Result::is_ok));
    // 1 → 2 → (9e18: renumbered) → 4 (lower: a new numbering) → 6: one frame dropped.
    assert_eq!((source.dropped(), source.renumbered()), (1, 1));
}

#[test]
fn poll_until_stops_at_its_deadline() {
    let (mut source, sender) = pair();
    for k in 0..200 {
        send_json(&sender, &coordinates(k as f64 * 0.001)).unwrap();
    }
    std::thread::sleep(Duration::from_millis(20));
    // A deadline already passed: one datagram, the rest left on the socket.
    assert_eq!(source.poll_until(Instant::now()).len(), 1);
    assert_eq!(collect(&mut source, 199).len(), 199);
    assert_eq!(source.received(), 200);
    // Nothing was lost before reading (Linux reports the socket's drops).
    if cfg!(target_os = "linux") {
        assert_eq!(source.kernel_drops(), Some(0));
        // The 4 MiB buffer asked for, or the system's cap (net.core.rmem_max, doubled).
        println!("receive buffer {} bytes", source.receive_buffer().unwrap());
        assert!(source.receive_buffer().unwrap() >= 400_000);
    }
}
