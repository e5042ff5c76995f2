//! The per-frame solve: thorax pose by a rigid fit, free coordinates by damped least squares.

use crate::fit::{levenberg_marquardt, rigid_fit_with_frames, CameraTargets, CoordinateFit, HandFit, JointFit, LeastSquares, PointTarget, Targets};
use crate::hand::{LeapHandMarkers, LeapPoint};
use crate::markers::{KinectArmMarkers, OrientationMarker, VirtualMarker};
use nalgebra::{Isometry3, Point3, UnitQuaternion, Vector3};
use sinew_input::{LeapHand, Side, SkeletonFrame};
use sinew_model::{KinematicState, Model, ModelError, Skeleton};
use thiserror::Error;

/// Why a frame could not be solved.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum IkError {
    /// Fewer than three trunk joints were tracked: the thorax pose is undetermined.
    #[error("only {found} trunk joints tracked (need 3 to place the thorax)")]
    TooFewTrunkJoints {
        /// How many were tracked.
        found: usize,
    },
    /// Too few arm joints were tracked to determine the coordinates.
    #[error("only {found} arm joints tracked (need 3)")]
    TooFewArmJoints {
        /// How many were tracked.
        found: usize,
    },
    /// A hand alone was given before any body frame was solved: the thorax, the shoulder and
    /// the elbow are not observable from a hand.
    #[error("a hand alone cannot place the arm: no body frame has been solved yet")]
    NoBodyPose,
    /// A hand was given but the solver has no hand mapping ([`IkSolver::with_hand_markers`]).
    #[error("no hand mapping for this model")]
    NoHandMarkers,
    /// A Leap frame without a right hand (none in view, or only the left).
    #[error("no right hand in the Leap frame")]
    NoRightHand,
    /// The hand is the wrong one (the model's arm is on the other side).
    #[error("a {found:?} hand; the model's arm is the {wanted:?} one")]
    WrongHand {
        /// The hand given.
        found: Side,
        /// The model's side.
        wanted: Side,
    },
    /// Too few of the hand's mapped points were tracked (missing, not finite or below
    /// [`IkSolver::min_hand_confidence`]) to give its orientation.
    #[error("only {found} hand points usable (need 3)")]
    TooFewHandPoints {
        /// How many were usable.
        found: usize,
    },
    /// The model cannot be compiled.
    #[error(transparent)]
    Model(#[from] ModelError),
}

/// The result of one frame.
#[derive(Clone, Debug, PartialEq)]
pub struct IkSolution {
    /// The thorax (ground) frame in the camera frame: `x_camera = camera_from_thorax · x_thorax`.
    pub camera_from_thorax: Isometry3<f64>,
    /// The free coordinates (model order of the skeleton's free coordinates).
    pub free: Vec<f64>,
    /// RMS residual per 3-vector (m): joint positions as distances to their model points,
    /// joint orientations as the angle to their model frames times
    /// [`IkSolver::orientation_scale`].
    pub rms_residual: f64,
    /// Tracked joint positions used (trunk + arm).
    pub joints_used: usize,
    /// Tracked joint orientations used (arm).
    pub orientations_used: usize,
    /// Leap hand points used.
    pub hand_points_used: usize,
    /// Iterations of the coordinate fit.
    pub iterations: usize,
}

/// Inverse kinematics for a model and a joint mapping; keeps the last solution as the next
/// frame's starting point.
pub struct IkSolver {
    skeleton: Skeleton,
    markers: KinectArmMarkers,
    ranges: Vec<[f64; 2]>,
    previous: Vec<f64>,
    state: KinematicState,
    /// Most iterations per fit.
    pub max_iterations: usize,
    /// RMS residual (m, see [`IkSolution::rms_residual`]) above which a frame's fit is
    /// restarted from spread-out starts.
    pub restart_residual: f64,
    /// How much a joint orientation weighs against a position (m per rad): an orientation
    /// residual is its rotation vector times this. The ratio of the noises, 10 mm / 5° =
    /// 0.115 m/rad by default, weighs both as their noise does (maximum likelihood for
    /// isotropic Gaussian noise). 0 leaves orientations out.
    pub orientation_scale: f64,
    /// Whether to end each frame by fitting the thorax pose and the coordinates together.
    pub fit_thorax: bool,
    /// How much a Leap point weighs against a Kinect joint: its residual is scaled by this, the
    /// ratio of their noises (Kinect 10 mm over Leap 2.5 mm at the hand: 4 by default, each Leap
    /// point then counting as 16 Kinect joints, maximum likelihood for isotropic Gaussian
    /// noise). A real set-up should count the Leap-to-camera calibration's error in the Leap's
    /// noise. Weighted residuals read in Kinect metres ([`IkSolution::rms_residual`]).
    pub hand_weight: f64,
    /// Leap points whose confidence (the hand's, [`sinew_input::Landmark::confidence`]) is
    /// below this are left out (0.5 by default); points without a confidence are used.
    pub min_hand_confidence: f64,
    hand: Option<LeapHandMarkers>,
    /// The thorax pose of the last body frame solved (what a hand alone is fitted against).
    last_thorax: Option<Isometry3<f64>>,
}

impl IkSolver {
    /// A solver for `model` with `markers`, starting from the model's default pose.
    pub fn new(model: &Model, markers: KinectArmMarkers) -> Result<IkSolver, IkError> {
        let skeleton = Skeleton::new(model)?;
        let ranges = skeleton.free_coordinates().iter().map(|&i| model.coordinates[i].range).collect();
        let previous = skeleton.free_coordinates().iter().map(|&i| model.coordinates[i].default_value).collect();
        let state = skeleton.new_state();
        Ok(IkSolver {
            skeleton,
            markers,
            ranges,
            previous,
            state,
            max_iterations: 50,
            restart_residual: 0.02,
            orientation_scale: 0.01 / 5f64.to_radians(),
            fit_thorax: true,
            hand_weight: 4.0,
            min_hand_confidence: 0.5,
            hand: None,
            last_thorax: None,
        })
    }

    /// The solver with a Leap hand mapping, for [`IkSolver::solve_with_hand`] and
    /// [`IkSolver::solve_hand`]. The model's arm is the right one (MoBL-ARMS).
    pub fn with_hand_markers(mut self, markers: LeapHandMarkers) -> IkSolver {
        self.hand = Some(markers);
        self
    }

    /// The hand mapping, if any.
    pub fn hand_markers(&self) -> Option<&LeapHandMarkers> {
        self.hand.as_ref()
    }

    /// The thorax pose of the last body frame solved (`None` before the first).
    pub fn last_thorax(&self) -> Option<Isometry3<f64>> {
        self.last_thorax
    }

    /// The hand's usable points as fit targets in the camera frame: right hands only; a point
    /// missing, not finite or below [`IkSolver::min_hand_confidence`] is left out.
    fn hand_points(&self, hand: &LeapHand) -> Result<Vec<PointTarget>, IkError> {
        self.hand_points_where(hand, |_| true)
    }

    /// [`IkSolver::hand_points`] of the markers `keep` accepts.
    fn hand_points_where(&self, hand: &LeapHand, keep: impl Fn(&LeapPoint) -> bool) -> Result<Vec<PointTarget>, IkError> {
        let markers = self.hand.as_ref().ok_or(IkError::NoHandMarkers)?;
        if hand.side != Side::Right {
            return Err(IkError::WrongHand { found: hand.side, wanted: Side::Right });
        }
        let usable = |m: &crate::hand::LeapMarker| {
            let landmark = match m.point {
                LeapPoint::Wrist => hand.wrist,
                LeapPoint::Palm => hand.palm,
                LeapPoint::Joint(j) => hand.joints.get(j).copied().flatten(),
            }?;
            let confident = landmark.confidence.is_none_or(|c| c >= self.min_hand_confidence);
            (confident && landmark.position.iter().all(|x| x.is_finite())).then_some(PointTarget {
                body: Some(m.body),
                location: m.location,
                proximal: false,
                measured: landmark.position,
                weight: self.hand_weight,
            })
        };
        Ok(markers.points.iter().filter(|m| keep(&m.point)).filter_map(usable).collect())
    }

    /// Starts the next solve from `free` (e.g. after a tracking loss).
    pub fn reset(&mut self, free: &[f64]) {
        self.previous.copy_from_slice(free);
    }

    /// Solves one frame: the thorax pose from the trunk's joints (a rigid fit of their
    /// positions and the spine's orientations), the coordinates from the arm's joints with the
    /// thorax held there (restarted from a coarse search when the fit is poor), then both
    /// together from all joints when [`IkSolver::fit_thorax`].
    pub fn solve(&mut self, frame: &SkeletonFrame) -> Result<IkSolution, IkError> {
        self.solve_with_hand(frame, None)
    }

    /// Solves one body frame with a Leap hand's points besides (already in the camera frame:
    /// `sinew_input::LeapOptions::transform` set to the Leap's pose in the depth camera's
    /// frame), as [`IkSolver::solve`] does: the hand's points join the arm's joints, each
    /// weighing [`IkSolver::hand_weight`] against a Kinect joint, in the coordinate fit and in
    /// the final fit with the thorax. A hand with too few usable points adds what it has; a
    /// hand with none, or `None`, leaves the Kinect's joints alone. Errors as [`IkSolver::solve`],
    /// and [`IkError::NoHandMarkers`] / [`IkError::WrongHand`] for a hand that cannot be mapped.
    pub fn solve_with_hand(&mut self, frame: &SkeletonFrame, hand: Option<&LeapHand>) -> Result<IkSolution, IkError> {
        // The measurements; a joint without a position or orientation in this frame is left
        // out of that part of the fit.
        let finite = |p: &Vector3<f64>| p.iter().all(|x| x.is_finite());
        let tracked = |m: &VirtualMarker| frame.joints[m.joint].filter(finite).map(|p| PointTarget::kinect(m, p));
        let trunk: Vec<PointTarget> = self.markers.trunk.iter().filter_map(tracked).collect();
        if trunk.len() < 3 {
            return Err(IkError::TooFewTrunkJoints { found: trunk.len() });
        }
        let mut points: Vec<PointTarget> = self.markers.arm.iter().filter_map(tracked).collect();
        let hand_points = match hand {
            Some(hand) => self.hand_points(hand)?,
            None => Vec::new(),
        };
        let hand_points_used = hand_points.len();
        points.extend(hand_points);
        if points.len() < 3 {
            return Err(IkError::TooFewArmJoints { found: points.len() });
        }
        let frames: Vec<(Option<usize>, UnitQuaternion<f64>)> = if self.orientation_scale > 0.0 {
            let body_rotation = |m: &OrientationMarker| frame.orientations[m.joint].map(|r| (m.body, r * m.body_from_joint.inverse()));
            self.markers.orientations.iter().filter_map(body_rotation).collect()
        } else {
            Vec::new()
        };
        let measured = CameraTargets { trunk, points, frames };
        // 1. Thorax pose (Kabsch, the spine's frames as weighted axis pairs).
        let pairs: Vec<(Vector3<f64>, Vector3<f64>)> = measured.trunk.iter().map(|p| (p.location, p.measured)).collect();
        let spine: Vec<UnitQuaternion<f64>> = measured.frames.iter().filter(|(b, _)| b.is_none()).map(|(_, r)| *r).collect();
        let mut camera_from_thorax = rigid_fit_with_frames(&pairs, &spine, self.orientation_scale);
        // 2. The coordinates, the arm's joints in that thorax frame.
        let thorax_from_camera = camera_from_thorax.rotation.inverse();
        let targets = Targets {
            points: measured
                .points
                .iter()
                .map(|p| PointTarget { measured: camera_from_thorax.inverse_transform_point(&Point3::from(p.measured)).coords, ..p.clone() })
                .collect(),
            frames: measured
                .frames
                .iter()
                .filter_map(|(b, r)| b.map(|b| (b, thorax_from_camera * r, self.markers.orientations.iter().any(|m| m.body == Some(b) && m.proximal))))
                .collect(),
        };
        // With a hand, this stage runs on the Kinect's joints first (when it has 3 on the arm)
        // and the hand's points join after: from a cold start their pull into the wrist's and
        // the forearm's rotations otherwise holds the shoulder in a wrong valley (the recovery
        // test found shoulder_rot 14° RMS off over regular poses that way, 5° this way).
        let full = targets;
        let kinect_first = hand_points_used > 0 && full.points.len() - hand_points_used >= 3;
        let targets = if kinect_first {
            Targets { points: full.points[..full.points.len() - hand_points_used].to_vec(), frames: full.frames.clone() }
        } else {
            Targets { points: full.points.clone(), frames: full.frames.clone() }
        };
        let (mut free, mut rms, mut iterations) = self.fit(&targets);
        if rms > self.restart_residual {
            // Lost (a cold start far from the pose, or a jump in the input): start again from
            // the best point of a coarse search over the ranges, then from spread-out starts,
            // and keep the best fit.
            let start = self.previous.clone();
            let mut starts = vec![self.grid_start(&targets, &start)];
            starts.extend(self.seeds(&start));
            for seed in starts {
                self.previous = seed;
                let (q, r, i) = self.fit(&targets);
                iterations += i;
                if r < rms {
                    (free, rms) = (q, r);
                }
                if rms <= self.restart_residual {
                    break;
                }
            }
        }
        if kinect_first {
            self.previous.clone_from(&free);
            let (q, r, i) = self.fit(&full);
            (free, rms) = (q, r);
            iterations += i;
        }
        // 3. Thorax and coordinates together: the arm's joints (CLAVICLE_RIGHT and
        // SHOULDER_RIGHT on the right, opposite the trunk's left-side joints) also hold the
        // thorax.
        if self.fit_thorax {
            let ((t, q), r, i) = self.fit_with_thorax(&measured, (camera_from_thorax, free));
            (camera_from_thorax, free, rms) = (t, q, r);
            iterations += i;
        }
        self.previous.clone_from(&free);
        self.last_thorax = Some(camera_from_thorax);
        Ok(IkSolution {
            camera_from_thorax,
            free,
            rms_residual: rms,
            joints_used: measured.trunk.len() + measured.points.len() - hand_points_used,
            orientations_used: measured.frames.len(),
            hand_points_used,
            iterations,
        })
    }

    /// A Leap hand alone (between body frames, or when the body is lost): the thorax, the
    /// shoulder and the elbow cannot be seen from a hand, so they stay as the last body frame
    /// (the thorax pose) and the last solution (the coordinates) left them, and only the
    /// mapping's [`LeapHandMarkers::hand_only`] coordinates (MoBL-ARMS: `pro_sup`, `deviation`,
    /// `flexion`) are fitted, to the hand's orientation: the points' offsets from their centroid,
    /// so that a hand displaced as a whole (the held arm being stale) does not tilt the fit.
    /// The held forearm's orientation is taken as current: when the arm has moved since the last
    /// body frame, its change goes into the wrist's coordinates. Needs 3 usable hand points and
    /// a body frame solved before ([`IkError::NoBodyPose`]); the solution's
    /// `camera_from_thorax` is the held one, `joints_used` 0.
    pub fn solve_hand(&mut self, hand: &LeapHand) -> Result<IkSolution, IkError> {
        let measured = self.hand_points(hand)?;
        let camera_from_thorax = self.last_thorax.ok_or(IkError::NoBodyPose)?;
        if measured.len() < 3 {
            return Err(IkError::TooFewHandPoints { found: measured.len() });
        }
        let to_thorax = |p: PointTarget| PointTarget { measured: camera_from_thorax.inverse_transform_point(&Point3::from(p.measured)).coords, ..p };
        let points: Vec<PointTarget> = measured.into_iter().map(to_thorax).collect();
        let (fitted, fingers) = self.hand.as_ref().map(|h| (h.hand_only.clone(), h.fingers.clone())).unwrap_or_default();
        let mut q = self.previous.clone();
        for (v, r) in q.iter_mut().zip(&self.ranges) {
            *v = v.clamp(r[0], r[1]);
        }
        let mut problem = HandFit { skeleton: &self.skeleton, state: &mut self.state, ranges: &self.ranges, points: &points, fitted: &fitted };
        let (mut free, mut cost, mut iterations) = levenberg_marquardt(&mut problem, q.clone(), self.max_iterations);
        if (cost / points.len() as f64).sqrt() > self.restart_residual {
            // Lost (a jump, or stuck at a range's end): start again from the best point of a
            // 12 × 4 × 7 grid over the wrist's coordinates' ranges (for MoBL-ARMS: 15° of
            // pro_sup, 9° of deviation, 20° of flexion apart) against the palm's points, the
            // digits held, then fit everything from there.
            let wrist: Vec<usize> = fitted.iter().copied().filter(|i| !fingers.contains(i)).collect();
            let palm: Vec<PointTarget> = self.hand_points_where(hand, LeapPoint::on_palm)?.into_iter().map(to_thorax).collect();
            let search = if palm.len() >= 3 { &palm } else { &points };
            let mut grid_problem = HandFit { skeleton: &self.skeleton, state: &mut self.state, ranges: &self.ranges, points: search, fitted: &wrist };
            let best = grid_search(&mut grid_problem, &self.ranges, &wrist, &q);
            let mut problem = HandFit { skeleton: &self.skeleton, state: &mut self.state, ranges: &self.ranges, points: &points, fitted: &fitted };
            let (q2, c2, i2) = levenberg_marquardt(&mut problem, best, self.max_iterations);
            iterations += i2;
            if c2 < cost {
                (free, cost) = (q2, c2);
            }
        }
        self.previous.clone_from(&free);
        Ok(IkSolution {
            camera_from_thorax,
            free,
            rms_residual: (cost / points.len() as f64).sqrt(),
            joints_used: 0,
            orientations_used: 0,
            hand_points_used: points.len(),
            iterations,
        })
    }

    /// A solver for a Leap hand alone on `model` with `hand` (no body tracker: the body's pose
    /// is given by [`IkSolver::place_body`] before the first [`IkSolver::solve_hand`]).
    pub fn for_hand(model: &Model, hand: LeapHandMarkers) -> Result<IkSolver, IkError> {
        let empty = KinectArmMarkers { trunk: Vec::new(), arm: Vec::new(), orientations: Vec::new() };
        Ok(IkSolver::new(model, empty)?.with_hand_markers(hand))
    }

    /// Places the body as a solved body frame would: the thorax (the model's ground) at
    /// `camera_from_thorax` in the hand's frame and the free coordinates at `free`, for a hand
    /// tracked without a body tracker (a seated subject, the forearm resting, a Leap on the
    /// table). [`IkSolver::solve_hand`] then fits the hand's coordinates from there.
    pub fn place_body(&mut self, camera_from_thorax: Isometry3<f64>, free: &[f64]) {
        self.previous.copy_from_slice(free);
        self.last_thorax = Some(camera_from_thorax);
    }

    /// Places the body at `free` and finds the hand's frame from one Leap frame (a calibration:
    /// the subject holds the wrist and the forearm at their values in `free` for that frame,
    /// the digits as they like): the rigid fit of the palm's measured points
    /// ([`LeapPoint::on_palm`]) onto the model's at `free`. Returns the thorax (the model's
    /// ground) in the hand's frame, as [`IkSolver::place_body`] takes it, and the fit's RMS
    /// residual (m). Needs 3 usable palm points ([`IkError::TooFewHandPoints`]).
    pub fn place_body_from_hand(&mut self, hand: &LeapHand, free: &[f64]) -> Result<(Isometry3<f64>, f64), IkError> {
        let palm = self.hand_points_where(hand, LeapPoint::on_palm)?;
        if palm.len() < 3 {
            return Err(IkError::TooFewHandPoints { found: palm.len() });
        }
        self.skeleton.update(free, &mut self.state);
        let pairs: Vec<(Vector3<f64>, Vector3<f64>)> =
            palm.iter().map(|p| (p.body.map_or(p.location, |b| (self.state.poses[b] * Point3::from(p.location)).coords), p.measured)).collect();
        let camera_from_thorax = rigid_fit_with_frames(&pairs, &[], 0.0);
        let squared = pairs.iter().map(|(a, b)| (camera_from_thorax * Point3::from(*a) - Point3::from(*b)).norm_squared()).sum::<f64>();
        self.place_body(camera_from_thorax, free);
        Ok((camera_from_thorax, (squared / pairs.len() as f64).sqrt()))
    }

    /// Starts at ¼, ½ and ¾ of the ranges of the first four free coordinates (the shoulder's
    /// three and the elbow, for MoBL-ARMS), the others as in `base`.
    fn seeds(&self, base: &[f64]) -> Vec<Vec<f64>> {
        let spread = base.len().min(4);
        let mut seeds = vec![base.to_vec()];
        for j in 0..spread {
            let range = self.ranges[j];
            seeds = seeds
                .into_iter()
                .flat_map(|s| {
                    [0.25, 0.5, 0.75].map(|f| {
                        let mut t = s.clone();
                        t[j] = range[0] + f * (range[1] - range[0]);
                        t
                    })
                })
                .collect();
        }
        seeds
    }

    /// The best pose of a coarse search: first the first four free coordinates (MoBL-ARMS's
    /// shoulder and elbow) on an 8×8×8×6 grid against the joints on bodies up to the forearm,
    /// then the remaining ones on a 12×3×5 grid against all joints (orientations alike).
    fn grid_start(&mut self, targets: &Targets, base: &[f64]) -> Vec<f64> {
        let n = base.len();
        let proximal = Targets {
            points: targets.points.iter().filter(|p| p.proximal).cloned().collect(),
            frames: targets.frames.iter().filter(|f| f.2).cloned().collect(),
        };
        let mut poses = vec![Isometry3::identity(); self.state.poses.len()];
        let scale = self.orientation_scale;
        let mut cost_of = |skeleton: &Skeleton, q: &[f64], set: &Targets| {
            skeleton.body_poses_into(&skeleton.complete(q), &mut poses);
            let points = set
                .points
                .iter()
                .map(|t| {
                    let p = t.body.map_or(t.location, |b| (poses[b] * Point3::from(t.location)).coords);
                    ((p - t.measured) * t.weight).norm_squared()
                })
                .sum::<f64>();
            let frames = set.frames.iter().map(|(b, target, _)| (scale * poses[*b].rotation.angle_to(target)).powi(2)).sum::<f64>();
            points + frames
        };
        let grid =
            |range: [f64; 2], count: usize| -> Vec<f64> { (0..count).map(|k| range[0] + (range[1] - range[0]) * (k as f64 + 0.5) / count as f64).collect() };
        let mut best = (f64::INFINITY, base.to_vec());
        if n >= 4 && !proximal.points.is_empty() {
            let (g0, g1, g2, g3) = (grid(self.ranges[0], 8), grid(self.ranges[1], 8), grid(self.ranges[2], 8), grid(self.ranges[3], 6));
            let mut q = base.to_vec();
            for &a in &g0 {
                for &b in &g1 {
                    for &c in &g2 {
                        for &d in &g3 {
                            q[0] = a;
                            q[1] = b;
                            q[2] = c;
                            q[3] = d;
                            let cost = cost_of(&self.skeleton, &q, &proximal);
                            if cost < best.0 {
                                best = (cost, q.clone());
                            }
                        }
                    }
                }
            }
        }
        if n >= 7 {
            let mut q = best.1.clone();
            let mut best_distal = (f64::INFINITY, q.clone());
            for &a in &grid(self.ranges[4], 12) {
                for &b in &grid(self.ranges[5], 3) {
                    for &c in &grid(self.ranges[6], 5) {
                        q[4] = a;
                        q[5] = b;
                        q[6] = c;
                        let cost = cost_of(&self.skeleton, &q, targets);
                        if cost < best_distal.0 {
                            best_distal = (cost, q.clone());
                        }
                    }
                }
            }
            best = best_distal;
        }
        best.1
    }

    /// Levenberg-Marquardt for the coordinates from the previous solution, the thorax fixed.
    fn fit(&mut self, targets: &Targets) -> (Vec<f64>, f64, usize) {
        let mut q = self.previous.clone();
        for (v, r) in q.iter_mut().zip(&self.ranges) {
            *v = v.clamp(r[0], r[1]);
        }
        let mut problem = CoordinateFit { skeleton: &self.skeleton, state: &mut self.state, ranges: &self.ranges, targets, scale: self.orientation_scale };
        let (q, cost, iterations) = levenberg_marquardt(&mut problem, q, self.max_iterations);
        (q, (cost / targets.blocks() as f64).sqrt(), iterations)
    }

    /// Levenberg-Marquardt for the thorax pose and the coordinates together, from `start`.
    fn fit_with_thorax(&mut self, targets: &CameraTargets, start: (Isometry3<f64>, Vec<f64>)) -> ((Isometry3<f64>, Vec<f64>), f64, usize) {
        let mut problem = JointFit { skeleton: &self.skeleton, state: &mut self.state, ranges: &self.ranges, targets, scale: self.orientation_scale };
        let (x, cost, iterations) = levenberg_marquardt(&mut problem, start, self.max_iterations);
        (x, (cost / targets.blocks() as f64).sqrt(), iterations)
    }
}

/// The best point of a grid over the `wrist` coordinates' ranges (12, 4, 7 cells for the first
/// three, 3 for any more), the others as in `base`.
fn grid_search(problem: &mut HandFit, ranges: &[[f64; 2]], wrist: &[usize], base: &[f64]) -> Vec<f64> {
    let counts = [12, 4, 7];
    let grids: Vec<Vec<f64>> = wrist
        .iter()
        .enumerate()
        .map(|(k, &i)| {
            let (r, count) = (ranges[i], counts.get(k).copied().unwrap_or(3));
            (0..count).map(|c| r[0] + (r[1] - r[0]) * (c as f64 + 0.5) / count as f64).collect()
        })
        .collect();
    let mut best = (f64::INFINITY, base.to_vec());
    let mut index = vec![0usize; wrist.len()];
    'grid: loop {
        let mut trial = base.to_vec();
        for (k, &i) in wrist.iter().enumerate() {
            trial[i] = grids[k][index[k]];
        }
        let c = problem.residuals(&trial, None).norm_squared();
        if c < best.0 {
            best = (c, trial);
        }
        for k in 0..index.len() {
            index[k] += 1;
            if index[k] < grids[k].len() {
                continue 'grid;
            }
            index[k] = 0;
        }
        break;
    }
    best.1
}
