//! The article's live mode: input streams on UDP in, the simulation at 1 kHz in real time,
//! muscle excitations, activations, forces and the pose out as UDP JSON datagrams.
//!
//! Inputs (the formats of `sinew_input::stream`): `kinect` and `mediapipe` frames go through IK
//! to a target pose; `leap` frames (with `leap_to_camera` configured) add the right hand: each
//! refits the wrist at once (`pro_sup`, `deviation`, `flexion`, the rest held from the last body
//! frame) and is kept for the next body frame, which is solved with the newest hand that
//! arrived within `hand_max_age` of it (`sinew_ik::ArmTracker`, on arrival times: the devices'
//! clocks differ); `coordinates` set target values of named free coordinates; `forces` with
//! `fx`, `fy`, `fz` (N, world axes) act on the hand. Whatever is wrong with an input — a garbage
//! or oversized datagram, a frame the IK cannot fit, a coordinate out of its range — is counted
//! and the simulation runs on the last good targets; nothing is lost silently.
//!
//! Outputs, one JSON object per datagram to `send_to`:
//! `{"type": "sinew", "time": s, "frame_id": last body frame used or null, "hand_frame_id":
//! last Leap frame used or null, "coordinates":
//! {name: rad}, "excitations": [...], "activations": [...], "forces": [N, ...]}` (muscles in model
//! order; with a `scenario` whose room has doors or grasps, also `"room": {"door_openings":
//! {door: m}, "grasps": {object: {"held": bool, "force": [N; 3]}}}`, the force the hand applies
//! through the grasp in world axes), at `send_rate` and, in addition, right after the first tick
//! that used a new input frame. The latency reported is from a frame's arrival (the socket is polled every 0.1 ms
//! between ticks) to that first output.
//!
//! Hostile input (issue 20; rules in `crates/sinew-input/STREAMS.md`): only the senders in
//! `allow` are read (loopback by default), signed with `key` when one is set; times, forces and
//! points out of bounds are rejected, counted by reason in [`ServeReport::rejections`]; a
//! sender's clock may jump or restart (followed after 5 consistent datagrams); the Kinect body
//! is chosen by position. The IK runs on its own thread (`live/ik_worker.rs`): the tick loop
//! hands it the newest frame and never waits for it; reading the socket stops at each tick's
//! slot, so a flood of datagrams delays no tick by more than one datagram's parse.

mod held_targets;
mod ik_worker;
mod lateness;
mod priority;
mod recorder;
mod setup;

pub use lateness::TickLateness;

use crate::lab::Lab;
use crate::pipeline::Pipeline;
use crate::record::Recording;
use crate::scenario::{ControllerSpec, LeapPlacement, LoadedScenario};
use crate::LabError;
use held_targets::{HeldTargets, PoseSource};
use ik_worker::{IkWorker, Job, Outcome};
use nalgebra::Vector3;
use recorder::Recorder;
use serde::Deserialize;
use serde_json::json;
use sinew_engine::Simulation;
use sinew_input::StreamData;
use sinew_model::Model;
use std::collections::BTreeMap;
use std::net::{SocketAddr, UdpSocket};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant};

/// `sinew serve`'s configuration (RON).
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ServeConfig {
    /// Address to listen on for input datagrams.
    pub listen: String,
    /// Address to send outputs to.
    pub send_to: String,
    /// Output rate (Hz): finite and above 0 (refused otherwise).
    #[serde(default = "default_rate")]
    pub send_rate: f64,
    /// Stop after this many seconds, finite and ≥ 0 (`None`: until Ctrl-C).
    #[serde(default)]
    pub duration: Option<f64>,
    /// The person's controller (`None`: the room scenario's, else computed muscle control).
    #[serde(default)]
    pub controller: Option<ControllerSpec>,
    /// A scenario file whose room (objects, grasps, the person's place, sensors) the streamed
    /// person is in; its motion is not used (the streams give the targets). `None`: no room.
    #[serde(default)]
    pub scenario: Option<String>,
    /// The Kinect body to follow (`None`: by position — the body nearest to the last one
    /// followed, re-acquired after 1 s without it; STREAMS.md, "Which body").
    #[serde(default)]
    pub body_id: Option<i64>,
    /// The Leap device's pose in the Kinect's depth-camera frame (`None`: Leap frames are
    /// counted as unusable, since their points cannot be put beside the body's).
    #[serde(default)]
    pub leap_to_camera: Option<LeapPlacement>,
    /// The largest gap (s) between the arrivals of a body frame and of the hand solved with it
    /// (0.05 by default).
    #[serde(default = "default_hand_age")]
    pub hand_max_age: f64,
    /// Who may send inputs: `"loopback"` (127.0.0.0/8 and ::1, any port), an IP address (any
    /// port) or an address and port; `["loopback"]` by default. Datagrams from anyone else are
    /// rejected and counted by sender ([`ServeReport::refused_senders`]).
    #[serde(default = "default_allow")]
    pub allow: Vec<String>,
    /// A shared key (hex digits, at least 32): every datagram must then be signed with
    /// HMAC-SHA256 (the wire format in STREAMS.md, "Senders").
    #[serde(default)]
    pub key: Option<String>,
    /// A file holding the key's hex digits, instead of `key`.
    #[serde(default)]
    pub key_file: Option<PathBuf>,
}

impl ServeConfig {
    /// Listening on `listen` and sending to `send_to`, everything else at its default.
    pub fn new(listen: impl Into<String>, send_to: impl Into<String>) -> ServeConfig {
        ServeConfig {
            listen: listen.into(),
            send_to: send_to.into(),
            send_rate: default_rate(),
            duration: None,
            controller: None,
            scenario: None,
            body_id: None,
            leap_to_camera: None,
            hand_max_age: default_hand_age(),
            allow: default_allow(),
            key: None,
            key_file: None,
        }
    }
}

/// The live recordings, by their place in the recorder.
const COORDINATES: usize = 0;
const MUSCLES: usize = 1;
const SENSORS: usize = 2;

fn default_allow() -> Vec<String> {
    vec!["loopback".into()]
}

fn default_hand_age() -> f64 {
    0.05
}

fn default_rate() -> f64 {
    100.0
}

/// What a live session did.
#[derive(Clone, Debug, Default)]
pub struct ServeReport {
    /// The address the input socket was bound to (the port chosen when `listen` asked for 0).
    pub listening: Option<SocketAddr>,
    /// Ticks run.
    pub ticks: u64,
    /// Ticks that started later than their 1 ms slot.
    pub late_ticks: u64,
    /// Whether the 1 kHz loop ran at real-time priority (`SCHED_FIFO`; see `live/priority.rs`).
    pub realtime_priority: bool,
    /// How late each tick started after its slot (quantiles: [`TickLateness::quantile`]).
    pub tick_lateness: TickLateness,
    /// Input frames turned into targets.
    pub frames_used: u64,
    /// Body frames replaced by a newer one before they were used: waiting for the IK worker
    /// when a newer one came, or solved within the same tick as a newer one. Counted, not used,
    /// no latency recorded.
    pub superseded: u64,
    /// Datagrams accepted, rejected (all reasons), out of order, and frames that never arrived
    /// (frame-id gaps). Every datagram read is in exactly one of received, rejected and
    /// out_of_order.
    pub received: u64,
    /// See `received`; by reason in `rejections`.
    pub rejected: u64,
    /// Rejected datagrams by reason (`sinew_input::RejectReason::name`: `not_allowed`,
    /// `bad_mac`, `oversized`, `not_utf8`, `json`, `type`, `field`, `out_of_bounds`, `bad_time`,
    /// `off_clock`), reasons that occurred only.
    pub rejections: BTreeMap<String, u64>,
    /// Datagrams refused as not allowed, by sender address (`"(others)"` beyond the first 64
    /// addresses).
    pub refused_senders: BTreeMap<String, u64>,
    /// New clock epochs followed (a sender's clock jumped or restarted).
    pub clock_epochs: u64,
    /// Frame-id jumps too large to be losses (the sender renumbered), not counted in `dropped`.
    pub renumbered: u64,
    /// Kinect bodies acquired (the first followed, and each after the followed one was lost).
    pub body_acquisitions: u64,
    /// Frames handed to the IK worker and not applied when the session ended (still waiting,
    /// being solved, or solved after the last tick).
    pub ik_unfinished: u64,
    /// See `received`.
    pub out_of_order: u64,
    /// Datagrams still waiting on the socket when the session stopped: read and discarded
    /// unparsed, counted.
    pub unread_at_stop: u64,
    /// Datagrams the operating system dropped before they could be read (a full receive
    /// buffer; Linux only, `None` elsewhere): with `received`, `rejected`, `out_of_order` and
    /// `unread_at_stop`, every datagram that reached the port.
    pub kernel_drops: Option<u64>,
    /// See `received`.
    pub dropped: u64,
    /// Accepted inputs not used (IK failed, coordinate out of range or unknown, Leap frames
    /// without a usable right hand), counted.
    pub unusable: u64,
    /// Leap frames whose right hand set the wrist's targets (a tick that took up a hand
    /// refit; the hand also joins the next body frame within `hand_max_age`).
    pub hand_frames_used: u64,
    /// Leap frames replaced by a newer Leap frame before they were used (waiting for the IK
    /// worker, or refitted within the same tick), as `superseded` for camera frames.
    pub hand_superseded: u64,
    /// Leap frames not used (no right hand, too few usable points, no body frame solved yet, no
    /// `leap_to_camera`): also counted in `unusable`.
    pub hand_frames_unusable: u64,
    /// Body frames solved together with a Leap hand.
    pub body_frames_with_hand: u64,
    /// Output datagrams sent.
    pub sent: u64,
    /// Output datagrams the system refused (nobody listening at `send_to`: loopback answers
    /// every other send on a connected socket with "connection refused").
    pub undelivered: u64,
    /// Arrival-to-first-output latencies (s), one per frame used.
    pub latencies: Vec<f64>,
    /// The room's doors (a `scenario` with a room): how far each had opened at the end (m).
    pub door_openings: BTreeMap<String, f64>,
    /// The largest force the hand applied through its grasp to each object the scenario lets
    /// it hold, over the session (N; 0 if never held): what a load cell in the handle reads.
    pub peak_grasp_forces: BTreeMap<String, f64>,
    /// The first warnings, for the log.
    pub warnings: Vec<String>,
    /// Why it stopped, if not at the end of its duration or by Ctrl-C.
    pub error: Option<String>,
}

impl ServeReport {
    /// Counts body and hand frames superseded before the IK worker took them up.
    fn superseded_by_kind(&mut self, [body, hand]: [u64; 2]) {
        self.superseded += body;
        self.hand_superseded += hand;
    }

    /// The `q`-quantile of the latencies (s).
    pub fn latency_quantile(&self, q: f64) -> Option<f64> {
        let mut sorted = self.latencies.clone();
        sorted.sort_by(f64::total_cmp);
        (!sorted.is_empty()).then(|| sorted[((sorted.len() - 1) as f64 * q).round() as usize])
    }

    fn warn_hand(&mut self, message: String) {
        self.hand_frames_unusable += 1;
        self.warn(message);
    }

    /// Counts an unusable input and keeps its warning.
    fn warn(&mut self, message: String) {
        self.unusable += 1;
        self.note(message);
    }

    /// Keeps a warning that is not about an input (it counts nothing).
    fn note(&mut self, message: String) {
        if self.warnings.len() < 20 {
            self.warnings.push(message);
        }
    }
}

/// Serves `model` live with `config` until its duration ends or `stop` is set; recordings go to
/// `out` (flushed on every exit path). A configuration that cannot work (see
/// [`ServeConfig::validate`]) is refused before anything starts. Once the input socket is
/// bound, its address (the port chosen for `listen` port 0) and any warning are written to
/// stderr, and kept in the report.
pub fn serve(model: &Model, config: &ServeConfig, out: &Path, stop: &AtomicBool) -> Result<ServeReport, LabError> {
    let (mut source, listening, warnings) = setup::open_source(config)?;
    eprintln!("sinew serve: listening on {listening}");
    for warning in &warnings {
        eprintln!("sinew serve: warning: {warning}");
    }
    std::fs::create_dir_all(out).map_err(|e| LabError::Output(format!("{}: {e}", out.display())))?;
    let leap_placed = match &config.leap_to_camera {
        Some(placement) => {
            source.set_leap_options(placement.options().map_err(|e| LabError::Input(format!("leap_to_camera: {e}")))?);
            true
        }
        None => false,
    };
    let sink = UdpSocket::bind("0.0.0.0:0")
        .and_then(|s| s.connect(config.send_to.as_str()).map(|_| s))
        .map_err(|e| LabError::Output(format!("UDP {}: {e}", config.send_to)))?;
    let loaded = match &config.scenario {
        Some(file) => crate::load(file)?,
        None => LoadedScenario::bare("serve", "mobl_arms", config.duration.unwrap_or(f64::INFINITY)),
    };
    let sim = Simulation::new(model, loaded.scenario.simulation_options())?;
    let names = sim.coordinate_names().to_vec();
    let ranges = sim.coordinate_ranges().to_vec();
    // The free coordinates a Leap hand refits between body frames (their speeds follow the Leap's clock).
    let mut hand_coordinates = Vec::new();
    let tracker = match sinew_ik::KinectArmMarkers::mobl_arms(model) {
        Some(markers) => {
            let mut solver = sinew_ik::IkSolver::new(model, markers).map_err(|e| LabError::Model(e.to_string()))?;
            if let Some(hand) = sinew_ik::LeapHandMarkers::mobl_arms(model) {
                hand_coordinates.clone_from(&hand.hand_only);
                solver = solver.with_hand_markers(hand);
            }
            let mut tracker = sinew_ik::ArmTracker::new(solver);
            tracker.hand_max_age = config.hand_max_age;
            Some(tracker)
        }
        None => None,
    };
    let mut target_pose = sim.coordinates().to_vec();
    let mut hand_force = Vector3::zeros();
    let choice = config.controller.unwrap_or(loaded.scenario.controller).choice();
    let lab = Lab::new(&loaded, model, sim, &target_pose)?;
    let mut pipeline = Pipeline::new(lab, &choice);
    let mut held = HeldTargets::new(&target_pose);
    let doors: Vec<String> = pipeline.lab().scene().doors.iter().map(|d| d.name.clone()).collect();
    let mut graspable: Vec<String> = loaded.scenario.grasps.iter().map(|g| g.object.clone()).collect();
    graspable.sort();
    graspable.dedup();
    let sim = pipeline.lab().simulation();
    let coordinates = Recording::create(out, "coordinates", [names.clone(), names.iter().map(|c| format!("{c}_target")).collect()].concat(), true)?;
    let muscle_names = sim.muscle_names().to_vec();
    let muscles = Recording::create(
        out,
        "muscles",
        [muscle_names.iter().map(|m| format!("{m}.activation")).collect::<Vec<_>>(), muscle_names.iter().map(|m| format!("{m}.force")).collect()].concat(),
        false,
    )?;
    // The recordings are written on a thread of their own: a file write can block for tens
    // of milliseconds while the disk is busy, which the 1 kHz loop must never wait for.
    // With a room, its virtual sensors (door load cells, mats, ...) at the scenario's rate.
    let sensors = (!loaded.scenario.objects.is_empty()).then(|| crate::sensors::SensorSet::new(&loaded));
    // In the recorder's order: COORDINATES, MUSCLES, then SENSORS when there is a room.
    let mut recordings = vec![coordinates, muscles];
    if let Some(set) = &sensors {
        recordings.push(Recording::create(out, "sensors", set.labels(), false)?);
    }
    let recorder = Recorder::spawn(recordings).map_err(|e| LabError::Output(format!("cannot start the recording thread: {e}")))?;

    let mut report = ServeReport { listening: Some(listening), warnings, ..ServeReport::default() };
    report.peak_grasp_forces = graspable.iter().map(|g| (g.clone(), 0.0)).collect();
    let dt = sim.options().dt;
    let sensor_every = ((1.0 / loaded.scenario.sensors.rate.max(1e-3)) / dt).round().max(1.0) as u64;
    let names = names.clone();
    let send_every = ((1.0 / config.send_rate.max(1e-3)) / dt).round().max(1.0) as u64;
    let start = Instant::now();
    let mut ik = match tracker {
        Some(tracker) => Some(IkWorker::spawn(tracker, start).map_err(|e| LabError::Model(format!("cannot start the IK thread: {e}")))?),
        None => None,
    };
    let mut last_frame: Option<i64> = None;
    let mut last_hand_frame: Option<i64> = None;
    let mut pending: Option<Instant> = None;
    let mut frame_counter = 0i64;
    // After the IK worker is spawned (a new thread inherits its parent's policy): only this
    // thread runs at real-time priority.
    let (realtime, raised) = priority::RealtimeGuard::raise();
    report.realtime_priority = realtime.raised();
    if let Err(why) = raised {
        report.note(format!("the 1 kHz loop runs at ordinary priority ({why}): ticks may start late on a loaded machine"));
    }
    loop {
        let tick = report.ticks;
        if stop.load(Ordering::Relaxed) || config.duration.is_some_and(|d| tick as f64 * dt >= d) {
            break;
        }
        // Wait for this tick's slot, reading inputs as they come.
        let slot = start + Duration::from_secs_f64(tick as f64 * dt);
        if Instant::now() > slot + Duration::from_secs_f64(dt) {
            report.late_ticks += 1;
        }
        let mut new_pose = false;
        let mut camera_pose_waiting = false;
        let mut other_pose = false; // a body frame or coordinates set targets this tick
        let mut hand_pose_waiting = false;
        loop {
            // Read until the slot (at least 0.1 ms when late, so that a flood is still read
            // while the loop catches up; what is left waits on the socket), hand body and hand
            // frames to the IK worker, then take up what it has solved.
            let deadline = slot.max(Instant::now() + Duration::from_micros(100));
            for result in source.poll_until(deadline) {
                let arrival = Instant::now();
                let frame = match result {
                    Ok(frame) => frame,
                    Err(error) => {
                        if report.warnings.len() < 20 {
                            report.warnings.push(error.to_string());
                        }
                        continue;
                    }
                };
                // Camera frames (Kinect, MediaPipe) go through the IK; the rest set targets directly.
                let camera = match frame.data {
                    StreamData::Kinect(kinect) => {
                        let kinect = *kinect;
                        Some(("kinect", kinect.frame_id, kinect.body.map(|b| b.skeleton)))
                    }
                    StreamData::MediaPipe(frame) => {
                        frame_counter += 1;
                        Some(("mediapipe", frame.frame_id, Some(frame.to_skeleton_frame(frame.frame_id.unwrap_or(frame_counter)))))
                    }
                    StreamData::Coordinates { time, values } => {
                        for (name, value) in values {
                            match names.iter().position(|c| *c == name) {
                                Some(j) if value >= ranges[j][0] - 1e-9 && value <= ranges[j][1] + 1e-9 => {
                                    target_pose[j] = value;
                                    held.observe(PoseSource::Coordinates, time, j, value);
                                    new_pose = true;
                                    other_pose = true;
                                    pending = pending.or(Some(arrival));
                                }
                                Some(j) => {
                                    report.warn(format!("coordinate `{name}` = {value} is outside its range [{}, {}]: ignored", ranges[j][0], ranges[j][1]))
                                }
                                None => report.warn(format!("no free coordinate `{name}`: ignored")),
                            }
                        }
                        None
                    }
                    StreamData::Forces { sensors, .. } => {
                        let get = |k: &str| sensors.get(k).copied();
                        match (get("fx"), get("fy"), get("fz")) {
                            (Some(x), Some(y), Some(z)) => hand_force = Vector3::new(x, y, z),
                            _ => report.warn("forces datagram without fx, fy, fz: ignored".into()),
                        }
                        None
                    }
                    StreamData::Leap(leap) => {
                        match ik.as_mut() {
                            None => report.warn_hand(format!("leap frame {:?}: no IK for this model", leap.frame_id)),
                            Some(_) if !leap_placed => {
                                report.warn_hand(format!("leap frame {:?}: no leap_to_camera in the configuration: ignored", leap.frame_id))
                            }
                            Some(worker) => report.superseded_by_kind(worker.submit(Job::Hand { leap: Box::new(leap), arrival })),
                        }
                        None
                    }
                };
                let Some((kind, frame_id, skeleton)) = camera else { continue };
                let (Some(worker), Some(skeleton)) = (ik.as_mut(), skeleton) else {
                    report.warn(format!("{kind} frame {frame_id:?}: no body or no IK for this model"));
                    continue;
                };
                report.superseded_by_kind(worker.submit(Job::Body { kind, frame_id, skeleton: Box::new(skeleton), arrival }));
            }
            if let Some(worker) = ik.as_mut() {
                report.superseded_by_kind(worker.hand_over());
            }
            for outcome in ik.iter().flat_map(IkWorker::outcomes) {
                match outcome {
                    Outcome::Body { kind, frame_id, time, arrival, result } => match result {
                        Ok((free, with_hand)) => {
                            for (j, &value) in free.iter().enumerate() {
                                held.observe(PoseSource::Body, time, j, value);
                            }
                            if camera_pose_waiting {
                                report.superseded += 1;
                            }
                            report.body_frames_with_hand += u64::from(with_hand);
                            camera_pose_waiting = true;
                            target_pose = free;
                            new_pose = true;
                            other_pose = true;
                            last_frame = frame_id;
                            pending = pending.or(Some(arrival));
                        }
                        Err(error) => report.warn(format!("{kind} frame {frame_id:?}: {error}")),
                    },
                    Outcome::Hand { frame_id, time, arrival, result } => match result {
                        Ok(free) => {
                            for &j in &hand_coordinates {
                                held.observe(PoseSource::Hand, time, j, free[j]);
                            }
                            if hand_pose_waiting {
                                report.hand_superseded += 1;
                            }
                            hand_pose_waiting = true;
                            target_pose = free;
                            new_pose = true;
                            last_hand_frame = frame_id;
                            pending = pending.or(Some(arrival));
                        }
                        Err(error) => report.warn_hand(format!("leap frame {frame_id:?}: {error}")),
                    },
                }
            }
            let now = Instant::now();
            if now >= slot {
                break;
            }
            std::thread::sleep((slot - now).min(Duration::from_micros(100)));
        }
        report.tick_lateness.record(Instant::now().saturating_duration_since(slot));
        if new_pose {
            held.set(&target_pose, start.elapsed().as_secs_f64());
            report.frames_used += u64::from(other_pose);
            report.hand_frames_used += u64::from(hand_pose_waiting);
        }
        // The one tick: the held targets, the controller, the room's and the stream's loads.
        pipeline.lab_mut().set_hand_push(hand_force);
        held.now = start.elapsed().as_secs_f64();
        if let Err(error) = pipeline.tick(&mut held) {
            report.error = Some(error.to_string());
            break;
        }
        let lab = pipeline.lab();
        let sim = lab.simulation();
        report.ticks += 1;
        for (object, peak) in report.peak_grasp_forces.iter_mut() {
            *peak = peak.max(lab.force_on(object).norm());
        }
        let first_output = pending.is_some() && new_pose;
        if first_output || report.ticks.is_multiple_of(send_every) {
            let coordinates: serde_json::Map<String, serde_json::Value> = names.iter().zip(sim.coordinates()).map(|(c, q)| (c.clone(), json!(q))).collect();
            let mut message = json!({"type": "sinew", "time": sim.time(), "frame_id": last_frame, "hand_frame_id": last_hand_frame, "coordinates": coordinates,
                "excitations": sim.excitations(), "activations": sim.activations(), "forces": sim.muscle_forces()});
            if !doors.is_empty() || !graspable.is_empty() {
                let openings: serde_json::Map<String, serde_json::Value> = doors.iter().map(|d| (d.clone(), json!(lab.door_opening(d)))).collect();
                let grasps: serde_json::Map<String, serde_json::Value> = graspable
                    .iter()
                    .map(|g| {
                        let f = lab.force_on(g);
                        (g.clone(), json!({"held": lab.holds(g), "force": [f.x, f.y, f.z]}))
                    })
                    .collect();
                message["room"] = json!({"door_openings": openings, "grasps": grasps});
            }
            match sinew_input::send_json(&sink, &message) {
                Ok(()) => report.sent += 1,
                Err(_) => report.undelivered += 1,
            }
            if first_output {
                if let Some(arrival) = pending.take() {
                    report.latencies.push(arrival.elapsed().as_secs_f64());
                }
            }
        }
        if report.ticks.is_multiple_of(10) {
            let row: Vec<f64> = sim.coordinates().iter().chain(&target_pose).map(|x| x.to_degrees()).collect();
            recorder.push(COORDINATES, sim.time(), row);
            recorder.push(MUSCLES, sim.time(), sim.activations().iter().chain(sim.muscle_forces()).copied().collect());
        }
        if let Some(set) = sensors.as_ref().filter(|_| report.ticks.is_multiple_of(sensor_every)) {
            recorder.push(SENSORS, sim.time(), set.read(&lab.sensor_frame()));
        }
    }
    report.door_openings = doors.iter().filter_map(|d| Some((d.clone(), pipeline.lab().door_opening(d)?))).collect();
    let recordings = recorder.finish()?;
    report.ik_unfinished = ik.map_or(0, IkWorker::finish);
    report.unread_at_stop = source.discard_waiting();
    report.received = source.received();
    report.rejected = source.rejected();
    report.out_of_order = source.out_of_order();
    report.dropped = source.dropped();
    report.rejections = source.rejections().filter(|(_, n)| *n > 0).map(|(r, n)| (r.name().to_string(), n)).collect();
    report.refused_senders = source.refused_senders().iter().map(|(ip, n)| (ip.to_string(), *n)).collect();
    if source.refused_other_senders() > 0 {
        report.refused_senders.insert("(others)".into(), source.refused_other_senders());
    }
    report.kernel_drops = source.kernel_drops();
    report.clock_epochs = source.clock_epochs();
    report.renumbered = source.renumbered();
    report.body_acquisitions = source.body_acquisitions();
    for warning in pipeline.target_warnings() {
        if report.warnings.len() < 20 {
            report.warnings.push(warning);
        }
    }
    for mut recording in recordings {
        recording.finish(out)?;
    }
    Ok(report)
}
