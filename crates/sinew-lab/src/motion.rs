//! Target motions of the arm: scripted keyframes or a recorded `.mot` file, as free-coordinate
//! targets at any time; and the trunk's path.

use crate::scenario::{HandRecording, Keyframe, LoadedScenario, Motion, Waypoint};
use crate::LabError;
use sinew_input::storage::{CoordinateMotion, Storage};
use sinew_model::Model;

/// Where the arm should be, over time.
pub enum TargetMotion {
    /// Keyframes: each coordinate eases from one keyframe's value to the next by the cubic
    /// `3s² − 2s³` (zero speed at every keyframe: a person's point-to-point moves start and end
    /// at rest, and the PID's derivative term gets no kicks).
    Scripted {
        /// Keyframe times (s).
        times: Vec<f64>,
        /// Free-coordinate values at each keyframe (rad), every coordinate filled in.
        poses: Vec<Vec<f64>>,
    },
    /// Poses at sample times (from IK of a tracked recording), linear between them.
    Sampled {
        /// Sample times (s), increasing.
        times: Vec<f64>,
        /// Free coordinates at each (rad).
        poses: Vec<Vec<f64>>,
        /// Frames the IK could not use (too few joints), left out.
        skipped: usize,
        /// Hand frames used (a Leap recording beside a Kinect one), and those left out (no
        /// right hand, too few points, before the first body frame).
        hand: (usize, usize),
    },
    /// A recorded motion, linear between its samples (OpenSim's own reading of a `.mot`).
    Recorded {
        /// The motion, per model coordinate.
        motion: CoordinateMotion,
        /// Model index of each free coordinate.
        free: Vec<usize>,
        /// Defaults of the free coordinates, for columns the file lacks.
        defaults: Vec<f64>,
    },
}

/// The cubic ease `3s² − 2s³` on [0, 1].
pub fn ease(s: f64) -> f64 {
    let s = s.clamp(0.0, 1.0);
    s * s * (3.0 - 2.0 * s)
}

impl TargetMotion {
    /// The scenario's motion for `model` (free coordinates in `free`, defaults `defaults`).
    pub fn new(loaded: &LoadedScenario, model: &Model, free_names: &[String], defaults: &[f64]) -> Result<TargetMotion, LabError> {
        match &loaded.scenario.motion {
            Motion::Scripted { keyframes } | Motion::Reach { keyframes, .. } => scripted(loaded, keyframes, free_names, defaults),
            Motion::Kinect { file, body_id, hand } => kinect(loaded, model, file, *body_id, hand.as_ref()),
            Motion::Mot { file, renames } => {
                let path = loaded.resolve(file);
                let storage = Storage::read(&path).map_err(|e| LabError::Input(e.to_string()))?;
                let motion = CoordinateMotion::from_storage(&storage, model, renames).map_err(|e| LabError::Input(e.to_string()))?;
                let free = free_names.iter().map(|n| model.coordinate_index(n).expect("a free coordinate of the model")).collect();
                Ok(TargetMotion::Recorded { motion, free, defaults: defaults.to_vec() })
            }
        }
    }

    /// Free-coordinate targets (rad) at time `t`.
    pub fn at(&self, t: f64) -> Vec<f64> {
        match self {
            TargetMotion::Scripted { times, poses } => {
                if t <= times[0] {
                    return poses[0].clone();
                }
                let Some(k) = times.iter().rposition(|&k| k <= t) else {
                    return poses[0].clone();
                };
                if k + 1 >= times.len() {
                    return poses[k].clone();
                }
                let s = ease((t - times[k]) / (times[k + 1] - times[k]));
                poses[k].iter().zip(&poses[k + 1]).map(|(a, b)| a + (b - a) * s).collect()
            }
            TargetMotion::Sampled { times, poses, .. } => {
                let k = times.partition_point(|&x| x <= t);
                if k == 0 {
                    return poses[0].clone();
                }
                if k >= times.len() {
                    return poses[times.len() - 1].clone();
                }
                let s = (t - times[k - 1]) / (times[k] - times[k - 1]);
                poses[k - 1].iter().zip(&poses[k]).map(|(a, b)| a + (b - a) * s).collect()
            }
            TargetMotion::Recorded { motion, free, defaults } => free.iter().zip(defaults).map(|(&c, &d)| motion.value_at(c, t).unwrap_or(d)).collect(),
        }
    }
}

/// IK of every frame of a Kinect recording; times from the first frame's.
///
/// With a Leap recording beside it, its frames are placed on the Kinect's clock (`t_kinect =
/// t_leap + offset`; by default the first frames of the two taken as simultaneous) and taken in
/// time order with the Kinect's (a Leap frame first at equal times) by `sinew_ik::ArmTracker`:
/// each Kinect frame solved with the newest hand within 50 ms, each Leap frame refitting the
/// wrist (`pro_sup`, `deviation`, `flexion`) between them. The targets then follow the Kinect's
/// frames for the other coordinates (linear between them, as without a hand) and every frame
/// of either device for the wrist's.
fn kinect(loaded: &LoadedScenario, model: &Model, file: &str, body_id: Option<i64>, hand: Option<&HandRecording>) -> Result<TargetMotion, LabError> {
    let recording = sinew_input::KinectRecording::read(loaded.resolve(file), body_id).map_err(|e| LabError::Input(e.to_string()))?;
    let markers = sinew_ik::KinectArmMarkers::mobl_arms(model).ok_or_else(|| LabError::Model("the Kinect joint mapping needs MoBL-ARMS's bodies".into()))?;
    let mut solver = sinew_ik::IkSolver::new(model, markers).map_err(|e| LabError::Model(e.to_string()))?;
    let start = recording.frames.first().map_or(0.0, |f| f.time);
    let mut hand_frames = Vec::new();
    if let Some(hand) = hand {
        let options = hand.leap_to_camera.options().map_err(|e| LabError::Input(format!("{}: leap_to_camera: {e}", hand.file)))?;
        let leap = sinew_input::LeapRecording::read(loaded.resolve(&hand.file), &options).map_err(|e| LabError::Input(e.to_string()))?;
        let markers = sinew_ik::LeapHandMarkers::mobl_arms(model).ok_or_else(|| LabError::Model("the Leap hand mapping needs MoBL-ARMS's hand".into()))?;
        solver = solver.with_hand_markers(markers);
        let offset = hand.offset.unwrap_or_else(|| start - leap.frames.first().map_or(0.0, |f| f.time));
        hand_frames = leap.frames.into_iter().map(|f| (f.time + offset - start, f)).collect();
    }
    let hand_only = solver.hand_markers().map(|m| m.hand_only.clone()).unwrap_or_default();
    let mut tracker = sinew_ik::ArmTracker::new(solver);
    // Body samples (all coordinates) and wrist samples (body and hand frames alike).
    let mut body: Vec<(f64, Vec<f64>)> = Vec::new();
    let mut wrist: Vec<(f64, Vec<f64>)> = Vec::new();
    let (mut skipped, mut hands_used, mut hands_skipped) = (0, 0, 0);
    let mut leap = hand_frames.iter().peekable();
    let push = |series: &mut Vec<(f64, Vec<f64>)>, t: f64, q: Vec<f64>| {
        if series.last().is_none_or(|(last, _)| t > *last) {
            series.push((t, q));
        }
    };
    for frame in &recording.frames {
        let t = frame.time - start;
        while let Some((th, h)) = leap.next_if(|(th, _)| *th <= t) {
            match tracker.hand(h, *th) {
                Ok(solution) => {
                    hands_used += 1;
                    push(&mut wrist, *th, solution.free);
                }
                Err(_) => hands_skipped += 1,
            }
        }
        match tracker.body(frame, t) {
            Ok(tracked) if body.last().is_none_or(|(last, _)| t > *last) => {
                push(&mut wrist, t, tracked.solution.free.clone());
                body.push((t, tracked.solution.free));
            }
            _ => skipped += 1,
        }
    }
    hands_skipped += leap.count(); // after the last Kinect frame: no body to hold
    if body.is_empty() {
        return Err(LabError::Input(format!("{file}: no frame of the recording could be fitted")));
    }
    let body_times: Vec<f64> = body.iter().map(|(t, _)| *t).collect();
    let body_poses: Vec<Vec<f64>> = body.into_iter().map(|(_, q)| q).collect();
    if hand_only.is_empty() || wrist.len() == body_times.len() {
        return Ok(TargetMotion::Sampled { times: body_times, poses: body_poses, skipped, hand: (hands_used, hands_skipped) });
    }
    // Every sample time of either series; the body's coordinates linear between its samples,
    // the wrist's between theirs.
    let body_motion = TargetMotion::Sampled { times: body_times, poses: body_poses, skipped, hand: (0, 0) };
    let wrist_times: Vec<f64> = wrist.iter().map(|(t, _)| *t).collect();
    let wrist_motion = TargetMotion::Sampled { times: wrist_times.clone(), poses: wrist.into_iter().map(|(_, q)| q).collect(), skipped: 0, hand: (0, 0) };
    let poses = wrist_times
        .iter()
        .map(|&t| {
            let mut q = body_motion.at(t);
            let w = wrist_motion.at(t);
            for &j in &hand_only {
                q[j] = w[j];
            }
            q
        })
        .collect();
    Ok(TargetMotion::Sampled { times: wrist_times, poses, skipped, hand: (hands_used, hands_skipped) })
}

fn scripted(loaded: &LoadedScenario, keyframes: &[Keyframe], free_names: &[String], defaults: &[f64]) -> Result<TargetMotion, LabError> {
    let mut current = defaults.to_vec();
    let mut poses = Vec::with_capacity(keyframes.len());
    for (i, keyframe) in keyframes.iter().enumerate() {
        for (name, degrees) in &keyframe.degrees {
            let Some(j) = free_names.iter().position(|n| n == name) else {
                return Err(loaded
                    .invalid(format!("motion.keyframes[{i}].degrees.{name}"), format!("not a free coordinate of the model ({})", free_names.join(", ")))
                    .into());
            };
            current[j] = degrees.to_radians();
        }
        poses.push(current.clone());
    }
    Ok(TargetMotion::Scripted { times: keyframes.iter().map(|k| k.time).collect(), poses })
}

/// The trunk's path: thorax position (m, world) and velocity (m/s) at time `t`, eased between
/// waypoints like the keyframes.
pub fn thorax_at(waypoints: &[Waypoint], t: f64) -> ([f64; 3], [f64; 3]) {
    if waypoints.len() == 1 || t <= waypoints[0].time {
        return (waypoints[0].position, [0.0; 3]);
    }
    let k = waypoints.iter().rposition(|w| w.time <= t).unwrap_or(0);
    if k + 1 >= waypoints.len() {
        return (waypoints[k].position, [0.0; 3]);
    }
    let (a, b) = (&waypoints[k], &waypoints[k + 1]);
    let span = b.time - a.time;
    let s = ((t - a.time) / span).clamp(0.0, 1.0);
    let (e, rate) = (ease(s), 6.0 * s * (1.0 - s) / span);
    let mut position = [0.0; 3];
    let mut velocity = [0.0; 3];
    for i in 0..3 {
        position[i] = a.position[i] + (b.position[i] - a.position[i]) * e;
        velocity[i] = (b.position[i] - a.position[i]) * rate;
    }
    (position, velocity)
}

/// The article's Targets stage: each muscle's musculotendon length at a target pose, from the
/// same path model the simulation runs on (its path fit for fitted muscles, exact wrapping for
/// the others), so that a held target pose gives zero length error.
pub struct TargetLengths {
    paths: sinew_path::PathSet,
    state: sinew_model::KinematicState,
    geometry: sinew_path::PathGeometry,
    fitted: Option<(std::sync::Arc<sinew_path::fit::FittedPaths>, sinew_path::fit::FittedState)>,
    uses_fit: Vec<bool>,
    /// The fitted muscles a [`TargetLengths::update`] asks for (a reused mask).
    wanted: Vec<bool>,
}

impl TargetLengths {
    /// For the muscles of `sim`, as `sim` computes their lengths.
    pub fn new(sim: &sinew_engine::Simulation) -> TargetLengths {
        let paths = sim.paths();
        let fitted = sim.path_fit().map(|fit| {
            let state = fit.new_state();
            (fit, state)
        });
        let uses_fit = (0..paths.names().len()).map(|m| sim.is_fitted(m)).collect();
        let wanted = vec![false; paths.names().len()];
        TargetLengths { state: paths.skeleton().new_state(), paths: paths.clone(), geometry: sinew_path::PathGeometry::default(), fitted, uses_fit, wanted }
    }

    /// Every muscle's length (m) at free coordinates `pose`, model order.
    pub fn at(&mut self, pose: &[f64]) -> Vec<f64> {
        let muscles: Vec<usize> = (0..self.paths.names().len()).collect();
        let mut out = vec![0.0; muscles.len()];
        self.update(pose, &muscles, &mut out);
        out
    }

    /// The lengths of `muscles` only, into `out` (indexed by muscle).
    pub fn update(&mut self, pose: &[f64], muscles: &[usize], out: &mut [f64]) {
        if let Some((fit, state)) = &mut self.fitted {
            self.wanted.fill(false);
            muscles.iter().for_each(|&m| self.wanted[m] = self.uses_fit[m]);
            let wanted = &self.wanted;
            fit.evaluate_where(pose, state, |m| wanted[m]);
        }
        if muscles.iter().any(|&m| !self.uses_fit[m]) {
            self.paths.skeleton().update(pose, &mut self.state);
        }
        for &m in muscles {
            out[m] = match &self.fitted {
                Some((_, state)) if self.uses_fit[m] => state.lengths[m],
                _ => {
                    self.paths.evaluate_geometry(&self.state, m, &mut self.geometry);
                    self.geometry.length
                }
            };
        }
    }
}
