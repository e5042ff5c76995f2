//! A Kinect recording (and a Leap recording beside it) as the motion an MJCF model follows:
//! IK per Kinect frame on MyoArm (`KinectArmMarkers::myoarm`, `LeapHandMarkers::myoarm`,
//! `ArmTracker`), resampled onto evenly spaced frames for the targets' spline.

use nalgebra::Vector3;
use sinew_ik::{ArmTracker, IkSolver, KinectArmMarkers, LeapHandMarkers};
use sinew_input::storage::CoordinateMotion;
use sinew_input::{KinectRecording, LeapOptions, LeapRecording};
use sinew_mjcf::MjcfModel;
use sinew_model::Skeleton;
use std::path::Path;

/// A Leap recording of the same session: its file, the reader's options (the Leap's pose in
/// the camera's frame) and `t_kinect = t_leap + offset` (`None`: first frames together).
pub struct HandInput<'a> {
    /// The Leap JSON-lines file.
    pub file: &'a Path,
    /// The Leap-to-camera transform.
    pub options: LeapOptions,
    /// The clock offset (s).
    pub offset: Option<f64>,
}

/// The motion the recording shows: every coordinate of `mjcf`'s model at evenly spaced times
/// (the Kinect's mean frame period), linear between the solved frames. A frame that cannot be
/// solved holds the last pose (a warning each).
pub fn kinect_motion(mjcf: &MjcfModel, file: &Path, hand: Option<HandInput>, warnings: &mut Vec<String>) -> anyhow::Result<CoordinateMotion> {
    let model = &mjcf.model;
    let recording = KinectRecording::read(file, None)?;
    warnings.extend(recording.warnings.iter().cloned());
    anyhow::ensure!(recording.frames.len() >= 2, "{}: a motion needs two frames at least", file.display());
    let site = |name: &str| mjcf.sites.iter().find(|s| s.name == name).map(|s| (s.body, Vector3::from(s.position)));
    let markers = KinectArmMarkers::myoarm(model, site)
        .ok_or_else(|| anyhow::anyhow!("model {}: no Kinect mapping (MyoArm's marker sites and joint bodies)", model.name))?;
    let mut solver = IkSolver::new(model, markers)?;
    let leap = match &hand {
        Some(hand) => {
            let markers = LeapHandMarkers::myoarm(model).ok_or_else(|| anyhow::anyhow!("model {}: no Leap hand mapping (MyoArm's hand)", model.name))?;
            solver = solver.with_hand_markers(markers);
            let leap = LeapRecording::read(hand.file, &hand.options)?;
            let offset = hand.offset.unwrap_or_else(|| recording.frames[0].time - leap.frames.first().map_or(0.0, |f| f.time));
            Some((leap, offset))
        }
        None => None,
    };
    let mut tracker = ArmTracker::new(solver);
    let skeleton = Skeleton::new(model)?;
    let mut next_hand = 0;
    let (mut times, mut poses): (Vec<f64>, Vec<Vec<f64>>) = (Vec::new(), Vec::new());
    for frame in &recording.frames {
        if let Some((leap, offset)) = &leap {
            while next_hand < leap.frames.len() && leap.frames[next_hand].time + offset <= frame.time {
                // A hand before the first body frame, or without a right hand, is only kept or
                // forgotten: the body frame reports what it used.
                let _ = tracker.hand(&leap.frames[next_hand], leap.frames[next_hand].time + offset);
                next_hand += 1;
            }
        }
        match tracker.body(frame, frame.time) {
            Ok(body) => {
                times.push(frame.time);
                poses.push(body.solution.free);
            }
            Err(error) => match poses.last().cloned() {
                Some(last) => {
                    warnings.push(format!("{}: frame {} (t = {} s): {error}; the last pose is held", file.display(), frame.frame_id, frame.time));
                    times.push(frame.time);
                    poses.push(last);
                }
                None => {
                    warnings.push(format!("{}: frame {} (t = {} s): {error}; skipped (no earlier pose to hold)", file.display(), frame.frame_id, frame.time))
                }
            },
        }
    }
    anyhow::ensure!(poses.len() >= 2, "{}: fewer than two frames could be solved", file.display());
    let (start, end) = (times[0], times[times.len() - 1]);
    let count = times.len();
    let period = (end - start) / (count - 1) as f64;
    let uniform: Vec<f64> = (0..count).map(|k| start + period * k as f64).collect();
    let resampled: Vec<Vec<f64>> = uniform
        .iter()
        .map(|&t| {
            let k = times.partition_point(|&x| x <= t).clamp(1, count - 1);
            let s = ((t - times[k - 1]) / (times[k] - times[k - 1]).max(1e-12)).clamp(0.0, 1.0);
            let free: Vec<f64> = poses[k - 1].iter().zip(&poses[k]).map(|(a, b)| a + (b - a) * s).collect();
            skeleton.complete(&free)
        })
        .collect();
    let coordinates = (0..model.coordinates.len()).map(|c| Some(resampled.iter().map(|row| row[c]).collect())).collect();
    Ok(CoordinateMotion { times: uniform, coordinates, unused_columns: Vec::new(), warnings: Vec::new() })
}
