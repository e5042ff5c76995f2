//! Live mode with a room (issue 14): `sinew serve` in `door.ron`'s room, driven by a 30 Hz
//! Kinect stream over loopback of a person reaching for the handle and pushing the door open,
//! opens the door; every datagram is accounted for.
//!
//! The streamed person: the targets `sinew run` follows in the door scenario (its keyframes,
//! the reach that puts the hand on the handle and keeps it there), sampled at 30 Hz from an
//! offline run and turned into Kinect frames by MoBL-ARMS's own kinematics (`common`). The
//! live person walks as the scenario places them (its thorax waypoints, on the simulation's
//! clock), grasps the handle at the scenario's time when the hand is within reach, and the
//! door moves only through the grasp: nothing of the offline run reaches the server but the
//! frames. The frames leave with up to 25 ms of jitter, as a camera's do; the live targets'
//! speeds are taken on the camera's clock, so the person still follows them.

mod common;

use common::LoopbackServer;

use sinew_lab::ScenarioRun;
use sinew_model::embedded;
use std::path::Path;
use std::time::{Duration, Instant};

const RATE: f64 = 30.0;

/// The door scenario's target poses (free coordinates, rad) every 1/30 s for `seconds`, from
/// an offline run of it (the reach's targets depend on where the door is, so the run is
/// stepped, not only sampled).
fn door_targets(door: &Path, seconds: f64) -> Vec<Vec<f64>> {
    let model = embedded::default_model();
    let loaded = sinew_lab::load(door).unwrap();
    let mut run = ScenarioRun::new(&loaded, &model).unwrap();
    let dt = loaded.scenario.dt;
    let frames = (seconds * RATE) as usize;
    let mut poses = Vec::with_capacity(frames);
    let mut tick = 0usize;
    for k in 0..frames {
        let due = ((k as f64 / RATE) / dt).round() as usize;
        while tick <= due {
            run.tick().unwrap();
            tick += 1;
        }
        poses.push(run.pipeline.frame().pose.clone());
    }
    poses
}

#[test]
fn a_kinect_stream_of_a_reach_and_push_opens_the_door_live() {
    let door = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../assets/scenarios/door.ron");
    let seconds = 10.0;
    let poses = door_targets(&door, seconds);
    let model = embedded::default_model();
    let served = LoopbackServer::start(&model, "door", Duration::from_millis(50), |config| {
        config.send_rate = 20.0;
        config.duration = Some(seconds + 0.5);
        config.controller = None; // the scenario's (computed muscle control)
        config.scenario = Some(door.to_string_lossy().into_owned());
    });
    let sender = served.sender();
    let LoopbackServer { server, outputs, out, .. } = served;
    // The outputs are read on a thread of their own, so that the frames leave on time.
    let reader = std::thread::spawn(move || {
        let mut room_outputs = Vec::new();
        let mut buffer = [0u8; 65536];
        let until = Instant::now() + Duration::from_secs_f64(seconds + 1.0);
        while Instant::now() < until {
            if let Ok(n) = outputs.recv(&mut buffer) {
                let message: serde_json::Value = serde_json::from_slice(&buffer[..n]).expect("outputs are JSON");
                if let Some(room) = message.get("room") {
                    room_outputs.push(room.clone());
                }
            }
        }
        room_outputs
    });
    let (mut sent, mut garbage) = (0u64, 0u64);
    // Each frame leaves up to 25 ms after its 30 Hz slot (a fixed pseudo-random draw), as a
    // camera's frames reach a port through USB, a network and a sender's scheduler: two frames
    // 33 ms apart on the camera's clock arrive 8 to 58 ms apart.
    let mut draw = 0x2545_f491_u64;
    let start = Instant::now();
    for (k, pose) in poses.iter().enumerate() {
        draw = draw.wrapping_mul(6_364_136_223_846_793_005).wrapping_add(1_442_695_040_888_963_407);
        let jitter = (draw >> 33) as f64 / (1u64 << 31) as f64 * 0.025;
        let due = start + Duration::from_secs_f64(k as f64 / RATE + jitter);
        std::thread::sleep(due.saturating_duration_since(Instant::now()));
        let mut frame = common::kinect_frame(&model, pose, k as f64 / RATE, k as i64);
        frame["type"] = "kinect".into();
        sender.send(frame.to_string().as_bytes()).unwrap();
        sent += 1;
        if k % 90 == 45 {
            sender.send(b"{\"type\": \"kinect\", \"frame_id\": ").unwrap(); // cut off
            garbage += 1;
        }
    }
    let report = server.join().unwrap().expect("serves");
    let room_outputs = reader.join().unwrap();
    let opening = report.door_openings.get("door").copied();
    let peak = report.peak_grasp_forces.get("door").copied();
    let p99 = report.tick_lateness.quantile(0.99).unwrap_or(0.0) * 1e3;
    println!(
        "door opened {opening:?} m, peak handle force {peak:?} N; ticks {} ({} late, lateness p99 {p99:.3} ms); frames used {} (+{} superseded, {} unfinished), received {}, rejected {}, unusable {}; {} outputs with the room read here; warnings {:?}",
        report.ticks, report.late_ticks, report.frames_used, report.superseded, report.ik_unfinished, report.received, report.rejected, report.unusable, room_outputs.len(), report.warnings
    );
    assert!(report.error.is_none(), "{:?}", report.error);
    // Every datagram is accounted for: each frame used, superseded by a newer one, or still with
    // the IK at the end; the cut-off datagrams rejected.
    assert_eq!(report.received, sent);
    assert_eq!(report.rejected, garbage);
    assert_eq!(report.dropped, 0);
    assert_eq!(report.unusable, 0, "{:?}", report.warnings);
    assert_eq!(report.frames_used + report.superseded + report.ik_unfinished, sent);
    // The door opens through the grasp: `sinew run` opens it 0.575 m following these targets
    // from their first frame; live, the frames arrive about 0.3 s after the simulation's clock
    // started and each is held until the next, and the example's bar for a door opened by a
    // reach and push is 0.3 m in 10 s.
    let opening = opening.expect("the room's door");
    assert!(opening >= 0.3, "the door opened {opening} m");
    // The handle's load cell read the push: more than the latch and friction (10 N + 15 N) and
    // below the grasp's break force (300 N, the grasp held to the release).
    let peak = peak.expect("the door is graspable");
    assert!(peak > 25.0 && peak < 300.0, "peak handle force {peak} N");
    // The outputs carry the room: the door's opening grows, the grasp is seen held.
    let openings: Vec<f64> = room_outputs.iter().filter_map(|r| r["door_openings"]["door"].as_f64()).collect();
    assert!(openings.len() > 100, "{} outputs with the door", openings.len());
    assert!(openings.last().unwrap() >= &0.3, "last door opening sent {:?}", openings.last());
    assert!(room_outputs.iter().any(|r| r["grasps"]["door"]["held"] == true));
    // The room's virtual sensors are recorded at the scenario's 30 Hz: the door's position
    // sensor ends where the report says the door is (it rests after the release at 9 s: within
    // 1 mm), and D_c is that opening over the door's 0.9 m travel.
    let mut sensors = csv::Reader::from_path(out.join("sensors.csv")).unwrap();
    let headers = sensors.headers().unwrap().clone();
    let column = |name: &str| headers.iter().position(|h| h == name).unwrap_or_else(|| panic!("no {name} column"));
    let rows: Vec<csv::StringRecord> = sensors.records().map(Result::unwrap).collect();
    assert!(rows.len() >= 300, "{} sensor rows in 10.5 s at 30 Hz", rows.len());
    let last = |name: &str| rows.last().unwrap()[column(name)].parse::<f64>().unwrap();
    assert!((last("door.position") - opening).abs() < 1e-3, "sensor {} m, the report {opening} m", last("door.position"));
    assert!((last("door.D_c") - last("door.position") / 0.9).abs() < 1e-6);
    assert!(out.join("sensors.sto").exists());
    // The person follows the stream: each coordinate against its streamed target (the pose the
    // IK fitted to the newest frame, as recorded every 10 ms) after the first 0.5 s (the arm
    // starts at the model's default pose, the first frame far from it).
    let errors = tracking_rms(&out.join("coordinates.csv"), 0.5);
    println!("tracking RMS (deg) after 0.5 s: {errors:?}");
    // The bars of `sinew run`'s scenarios (issue 15): shoulder and elbow within 2 degrees RMS
    // in the door scenario, every coordinate within 3 degrees. Before the speeds were taken on
    // the camera's clock (arrival times, this jitter), the wrist and shoulder rotation were
    // thrown 20-90 degrees off their targets and the grasp pulled 287 N.
    for (name, rms) in &errors {
        let bar = if ["elv_angle", "shoulder_elv", "elbow_flexion"].contains(&name.as_str()) { 2.0 } else { 3.0 };
        assert!(*rms <= bar, "{name}: {rms:.2} deg RMS from its streamed target (bar {bar})");
    }
}

/// Each coordinate's RMS difference between the simulated and the target columns of a live
/// `coordinates.csv` (degrees), over the rows after `from` s.
fn tracking_rms(path: &Path, from: f64) -> Vec<(String, f64)> {
    let mut reader = csv::Reader::from_path(path).unwrap();
    let header: Vec<String> = reader.headers().unwrap().iter().map(str::to_string).collect();
    let names: Vec<&String> = header[1..].iter().filter(|h| !h.ends_with("_target")).collect();
    let mut sums = vec![0.0; names.len()];
    let mut rows = 0usize;
    for record in reader.records() {
        let record = record.unwrap();
        let value = |k: usize| record[k].parse::<f64>().unwrap();
        if value(0) < from {
            continue;
        }
        for (i, name) in names.iter().enumerate() {
            let target = header.iter().position(|h| *h == format!("{name}_target")).unwrap();
            sums[i] += (value(1 + i) - value(target)).powi(2);
        }
        rows += 1;
    }
    names.iter().zip(sums).map(|(n, s)| (n.to_string(), (s / rows as f64).sqrt())).collect()
}
