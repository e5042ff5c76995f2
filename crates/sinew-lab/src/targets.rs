//! Targets from input frames: poses sampled at the input rate (30 Hz, as the article's
//! camera), and the target state at any tick between them.
//!
//! Between frames `k` (at `t_k`) and `k + 1`:
//! - the pose, for the length PID, is linear between the two frames and the target lengths
//!   are those of the two frames' poses, linear between them (the article's reading);
//! - for computed muscle control, pose, speed and acceleration come from the cubic Hermite
//!   (Catmull-Rom) spline through the frames, with tangents `(q_{k+1} − q_{k−1}) / 2T` at frame
//!   `k`: the spline passes through every frame, its speed is continuous, its acceleration
//!   piecewise linear. It needs one frame of look-ahead beyond `k + 1`: a script or a recording
//!   knows it; a live stream does not, and uses [`crate::live`]'s held pose instead.
//!
//! Scripted keyframes are sampled like a camera's frames (their `3s² − 2s³` ease is smooth
//! enough that the spline through 30 Hz samples gives its speed within 0.2% and its
//! acceleration within a few percent away from keyframes).

use crate::lab::Lab;
use crate::motion::{TargetLengths, TargetMotion};
use crate::pipeline::TargetSource;
use crate::scenario::{LoadedScenario, Motion};
use crate::LabError;
use nalgebra::{Point3, Vector3};
use rapier3d_f64::prelude::Vector;
use sinew_engine::TargetFrame;
use sinew_model::Skeleton;
use std::collections::VecDeque;

/// Poses at frame times and the target state between them.
pub struct FrameTargets {
    period: f64,
    /// The frame at or before the current time.
    index: usize,
    /// Poses of frames `index − 1 ..= index + lookahead` (the first repeated at the start).
    poses: VecDeque<Vec<f64>>,
    /// Target lengths at frames `index` and `index + 1` (for controllers that read them).
    lengths: Option<(Vec<f64>, Vec<f64>)>,
    spline: bool,
}

impl FrameTargets {
    /// Frames every `period` seconds, the first one's pose `first`; `spline`: speeds and
    /// accelerations from the spline (computed muscle control), else linear poses (the length
    /// PID). `pose_at(k)` gives frame `k`'s pose; the frames up to the look-ahead are taken now.
    pub fn new(period: f64, spline: bool, first: Vec<f64>, mut pose_at: impl FnMut(usize) -> Vec<f64>) -> FrameTargets {
        let mut poses = VecDeque::from([first.clone(), first]);
        poses.push_back(pose_at(1));
        if spline {
            poses.push_back(pose_at(2));
        }
        FrameTargets { period, index: 0, poses, lengths: None, spline }
    }

    /// The frame index at time `t`.
    pub fn frame_at(&self, t: f64) -> usize {
        (t / self.period).floor().max(0.0) as usize
    }

    /// Moves to the frame containing `t`, taking new frames from `pose_at` as needed.
    pub fn advance(&mut self, t: f64, mut pose_at: impl FnMut(usize) -> Vec<f64>, lengths: Option<&mut TargetLengths>) {
        let frame = self.frame_at(t);
        let mut moved = false;
        while self.index < frame {
            self.index += 1;
            self.poses.pop_front();
            let ahead = self.index + if self.spline { 2 } else { 1 };
            self.poses.push_back(pose_at(ahead));
            moved = true;
        }
        if let Some(lengths) = lengths {
            match &mut self.lengths {
                None => self.lengths = Some((lengths.at(&self.poses[1]), lengths.at(&self.poses[2]))),
                Some(pair) if moved => *pair = (std::mem::take(&mut pair.1), lengths.at(&self.poses[2])),
                Some(_) => {}
            }
        }
    }

    /// The target state at `t` (within the current frame) into `frame`.
    pub fn fill(&self, t: f64, frame: &mut TargetFrame) {
        let (a, b) = (&self.poses[1], &self.poses[2]);
        let n = a.len();
        let s = (t / self.period - self.index as f64).clamp(0.0, 1.0);
        frame.pose.resize(n, 0.0);
        frame.velocity.resize(n, 0.0);
        frame.acceleration.resize(n, 0.0);
        if self.spline {
            let (before, after) = (&self.poses[0], &self.poses[3]);
            let h = self.period;
            let (s2, s3) = (s * s, s * s * s);
            for j in 0..n {
                let (p0, p1) = (a[j], b[j]);
                let (m0, m1) = ((b[j] - before[j]) / 2.0, (after[j] - a[j]) / 2.0); // per frame
                frame.pose[j] = (2.0 * s3 - 3.0 * s2 + 1.0) * p0 + (s3 - 2.0 * s2 + s) * m0 + (-2.0 * s3 + 3.0 * s2) * p1 + (s3 - s2) * m1;
                frame.velocity[j] = ((6.0 * s2 - 6.0 * s) * p0 + (3.0 * s2 - 4.0 * s + 1.0) * m0 + (-6.0 * s2 + 6.0 * s) * p1 + (3.0 * s2 - 2.0 * s) * m1) / h;
                frame.acceleration[j] = ((12.0 * s - 6.0) * p0 + (6.0 * s - 4.0) * m0 + (-12.0 * s + 6.0) * p1 + (6.0 * s - 2.0) * m1) / (h * h);
            }
        } else {
            for j in 0..n {
                frame.pose[j] = a[j] + (b[j] - a[j]) * s;
                frame.velocity[j] = (b[j] - a[j]) / self.period;
                frame.acceleration[j] = 0.0;
            }
        }
        match &self.lengths {
            Some((la, lb)) => {
                frame.lengths.resize(la.len(), 0.0);
                for (m, out) in frame.lengths.iter_mut().enumerate() {
                    *out = la[m] + (lb[m] - la[m]) * s;
                }
            }
            None => frame.lengths.clear(),
        }
    }

    /// The pose between the current frames at `t` (what a recording shows as the target).
    pub fn pose_at(&self, t: f64) -> Vec<f64> {
        let mut frame = TargetFrame::default();
        self.fill(t, &mut frame);
        frame.pose
    }
}

/// A scenario's motion as a tick's targets: its poses at the input rate (`sensors.rate`), or,
/// for a reaching motion while the hand holds its object, the pose nearest the motion's that
/// keeps the hand on the object's grasp point.
pub struct ScenarioTargets {
    motion: TargetMotion,
    frames: Option<FrameTargets>,
    period: f64,
    spline: bool,
    reach_object: Option<String>,
    first: Option<Vec<f64>>,
    skeleton: Skeleton,
    hand: usize,
    hand_local: Vector3<f64>,
    ranges: Vec<[f64; 2]>,
    /// The farthest the reaching motion left the hand from its target (m; counted above 2 cm).
    pub unreached: f64,
}

impl ScenarioTargets {
    /// The targets of `loaded`'s motion for `lab`; `spline` as [`FrameTargets::new`].
    pub fn new(loaded: &LoadedScenario, motion: TargetMotion, lab: &Lab, spline: bool) -> ScenarioTargets {
        let reach_object = match &loaded.scenario.motion {
            Motion::Reach { object, .. } => Some(object.clone()),
            _ => None,
        };
        let (hand, hand_local) = lab.hand();
        let sim = lab.simulation();
        ScenarioTargets {
            motion,
            frames: None,
            period: 1.0 / loaded.scenario.sensors.rate,
            spline,
            reach_object,
            first: None,
            skeleton: sim.skeleton().clone(),
            hand,
            hand_local,
            ranges: sim.coordinate_ranges().to_vec(),
            unreached: 0.0,
        }
    }

    /// The target pose at `time`, the room as `lab` has it now.
    pub fn pose(&mut self, time: f64, lab: &Lab) -> Vec<f64> {
        let posture = self.motion.at(time);
        let Some(object) = &self.reach_object else { return posture };
        let (thorax, heading) = lab.trunk(time);
        let mut state = self.skeleton.new_state();
        self.skeleton.update(&posture, &mut state);
        let hand_model = (state.poses[self.hand] * Point3::from(self.hand_local)).coords;
        let posture_hand = Vector::from(thorax + heading * hand_model);
        let point = match lab.held_anchor(object) {
            // Held: where the posture would take the handle along its rail (a door: the hand
            // leads and the grasp pulls the door), else where the object is.
            Some(anchor) => lab.scene().along_rail(&anchor, posture_hand).unwrap_or_else(|| lab.scene().anchor_state(&anchor).0),
            // Not held yet: reach for where it would be held, from the posture's hand.
            None => match lab.scene().grasp_point(object, posture_hand) {
                Some(p) => p,
                None => return posture,
            },
        };
        let local = heading.inverse() * (Vector3::from(point) - thorax);
        let (pose, distance) = crate::reach::reach(&self.skeleton, self.hand, &self.hand_local, &local, &posture, &self.ranges);
        if distance > 0.02 {
            self.unreached = self.unreached.max(distance);
        }
        pose
    }

    /// The first frame's pose (where a run starts, at rest), kept as frame 0's.
    pub fn first_pose(&mut self, lab: &Lab) -> Vec<f64> {
        let pose = self.pose(0.0, lab);
        self.first = Some(pose.clone());
        pose
    }

    /// The frames (after the first tick's targets).
    pub fn frames(&self) -> Option<&FrameTargets> {
        self.frames.as_ref()
    }
}

impl TargetSource for ScenarioTargets {
    fn targets(&mut self, lab: &Lab, lengths: Option<&mut TargetLengths>, frame: &mut TargetFrame) -> Result<(), LabError> {
        let t = lab.simulation().time();
        let period = self.period;
        let mut frames = match self.frames.take() {
            Some(frames) => frames,
            None => {
                let first = match self.first.take() {
                    Some(first) => first,
                    None => self.pose(0.0, lab),
                };
                FrameTargets::new(period, self.spline, first, |k| self.pose(k as f64 * period, lab))
            }
        };
        frames.advance(t, |k| self.pose(k as f64 * period, lab), lengths);
        frames.fill(t, frame);
        self.frames = Some(frames);
        Ok(())
    }
}
