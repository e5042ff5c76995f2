//! Target motions of the arm: scripted keyframes or a recorded `.mot` file, as free-coordinate
//! targets at any time; and the trunk's path.

use crate::scenario::{Keyframe, LoadedScenario, Motion, Waypoint};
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
            TargetMotion::Recorded { motion, free, defaults } => {
                free.iter().zip(defaults).map(|(&c, &d)| motion.value_at(c, t).unwrap_or(d)).collect()
            }
        }
    }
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
