//! Live mode: a 30 Hz Kinect stream over loopback for 10 s drives the simulation in real time;
//! outputs come back; the latency from a frame's arrival to the first output computed from it is
//! reported; no frame is lost silently, bad datagrams included.

mod common;

use common::LoopbackServer;

use sinew_lab::scenario::ControllerSpec;
use sinew_model::embedded;
use std::time::{Duration, Instant};

#[test]
fn a_ten_second_kinect_stream_is_served_in_real_time() {
    let model = embedded::default_model();
    let served = LoopbackServer::start(&model, "kinect", Duration::from_millis(200), |config| {
        config.duration = Some(10.5);
        config.controller = Some(ControllerSpec::article_pid());
        config.scenario = None;
    });
    let sender = served.sender();
    let LoopbackServer { server, outputs, out, .. } = served;
    let (mut sent_frames, mut skipped, mut garbage, mut out_of_range) = (0u64, 0u64, 0u64, 0u64);
    let start = Instant::now();
    let mut received = Vec::new();
    for k in 0..300i64 {
        let t = k as f64 / 30.0;
        let pose = [90f64.to_radians(), (30.0 + 20.0 * (t * 0.6).sin()).to_radians(), 0.0, (60.0 + 40.0 * (t * 0.9).sin()).to_radians(), 0.0, 0.0, 0.0];
        if k % 97 == 50 {
            skipped += 1; // a frame the camera dropped
        } else {
            let mut frame = common::kinect_frame(&model, &pose, t, k);
            frame["type"] = "kinect".into();
            sender.send(frame.to_string().as_bytes()).unwrap();
            sent_frames += 1;
        }
        if k % 60 == 10 {
            sender.send(b"\xff\xfe not json").unwrap();
            sender.send(br#"{"type": "coordinates", "time": 1.0, "values": {"elbow_flexion": NaN}}"#).unwrap();
            garbage += 2;
        }
        if k == 200 {
            // Well-formed but out of range (elbow_flexion spans 0-130 deg): counted, not used.
            sender.send(format!(r#"{{"type": "coordinates", "time": {t}, "values": {{"elbow_flexion": 4.0}}}}"#).as_bytes()).unwrap();
            out_of_range += 1;
        }
        let next = start + Duration::from_secs_f64((k + 1) as f64 / 30.0);
        while Instant::now() < next {
            let mut buffer = [0u8; 65536];
            if let Ok(n) = outputs.recv(&mut buffer) {
                received.push(serde_json::from_slice::<serde_json::Value>(&buffer[..n]).expect("outputs are JSON"));
            }
        }
    }
    let report = server.join().unwrap().expect("serves");
    let (median, p99) = (report.latency_quantile(0.5).unwrap(), report.latency_quantile(0.99).unwrap());
    println!(
        "served {} ticks ({} late), {} frames used; received {}, rejected {}, out of order {}, dropped {}, unusable {}; \
         {} superseded; {} outputs sent, {} read here; latency median {:.3} ms, 99th percentile {:.3} ms; \
         tick lateness median {:.3} ms, 99th percentile {:.3} ms",
        report.ticks,
        report.late_ticks,
        report.frames_used,
        report.received,
        report.rejected,
        report.out_of_order,
        report.dropped,
        report.unusable,
        report.superseded,
        report.sent,
        received.len(),
        median * 1e3,
        p99 * 1e3,
        report.tick_lateness.quantile(0.5).unwrap() * 1e3,
        report.tick_lateness.quantile(0.99).unwrap() * 1e3
    );
    assert!(report.error.is_none(), "{:?}", report.error);
    // Every datagram is accounted for: frames accepted, frames the camera skipped counted as
    // dropped, garbage rejected.
    assert_eq!(report.received, sent_frames + out_of_range);
    assert_eq!(report.dropped, skipped);
    assert_eq!(report.rejected, garbage);
    assert_eq!(report.unusable, out_of_range, "{:?}", report.warnings);
    // Frames the loop could not use because a newer one arrived within the same tick (only
    // when the machine is too loaded to keep the 1 ms pace) are counted, never lost.
    assert_eq!(report.frames_used + report.superseded, sent_frames);
    assert!(report.warnings.iter().any(|w| w.contains("elbow_flexion") && w.contains("outside its range")));
    // The recordings survive the session.
    for file in ["coordinates.sto", "coordinates.csv", "muscles.sto"] {
        assert!(out.join(file).exists(), "{file}");
    }
    assert!(received.len() > 400, "only {} outputs arrived", received.len());
    let last = received.last().unwrap();
    assert_eq!(last["excitations"].as_array().unwrap().len(), 50);
    assert!(last["frame_id"].as_i64().is_some());
    // The aim is under 2 ms; it is reported, not asserted (timing is not a test's business),
    // beyond a sanity bound that a frame is used within a few ticks.
    assert!(p99 < 0.05, "99th percentile latency {p99} s");
}
