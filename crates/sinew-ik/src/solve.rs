//! The per-frame solve: thorax pose by a rigid fit, free coordinates by damped least squares.

use crate::markers::{KinectArmMarkers, OrientationMarker, VirtualMarker};
use nalgebra::{DMatrix, DVector, Isometry3, Matrix3, Point3, Rotation3, Translation3, UnitQuaternion, Vector3};
use sinew_input::SkeletonFrame;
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
}

/// One frame's fit targets, in the thorax frame.
struct Targets {
    /// Arm joint points and their tracked positions (m).
    points: Vec<(VirtualMarker, Vector3<f64>)>,
    /// Bodies, their tracked orientations `R_thorax_body`, and whether they are proximal.
    frames: Vec<(usize, UnitQuaternion<f64>, bool)>,
}

impl Targets {
    fn blocks(&self) -> usize {
        self.points.len() + self.frames.len()
    }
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
        })
    }

    /// Starts the next solve from `free` (e.g. after a tracking loss).
    pub fn reset(&mut self, free: &[f64]) {
        self.previous.copy_from_slice(free);
    }

    /// Solves one frame.
    pub fn solve(&mut self, frame: &SkeletonFrame) -> Result<IkSolution, IkError> {
        let tracked = |m: &VirtualMarker| frame.joints[m.joint];
        // 1. Thorax pose from the trunk joints (Kabsch).
        let pairs: Vec<(Vector3<f64>, Vector3<f64>)> =
            self.markers.trunk.iter().filter_map(|m| tracked(m).map(|measured| (m.location, measured))).collect();
        if pairs.len() < 3 {
            return Err(IkError::TooFewTrunkJoints { found: pairs.len() });
        }
        let camera_from_thorax = rigid_fit(&pairs);
        // 2. The arm's joints in the thorax frame.
        let points: Vec<(VirtualMarker, Vector3<f64>)> = self
            .markers
            .arm
            .iter()
            .filter_map(|m| tracked(m).map(|p| (m.clone(), camera_from_thorax.inverse_transform_point(&Point3::from(p)).coords)))
            .collect();
        if points.len() < 3 {
            return Err(IkError::TooFewArmJoints { found: points.len() });
        }
        // The arm's joint frames as body orientations in the thorax frame; a joint without an
        // orientation in this frame is left out, as a missing position is.
        let frames = if self.orientation_scale > 0.0 {
            let thorax_from_camera = camera_from_thorax.rotation.inverse();
            let target = |m: &OrientationMarker| {
                frame.orientations[m.joint].map(|r| (m.body, thorax_from_camera * r * m.body_from_joint.inverse(), m.proximal))
            };
            self.markers.orientations.iter().filter_map(target).collect()
        } else {
            Vec::new()
        };
        let targets = Targets { points, frames };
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
        self.previous.clone_from(&free);
        Ok(IkSolution {
            camera_from_thorax,
            free,
            rms_residual: rms,
            joints_used: pairs.len() + targets.points.len(),
            orientations_used: targets.frames.len(),
            iterations,
        })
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
            points: targets.points.iter().filter(|(m, _)| m.proximal).cloned().collect(),
            frames: targets.frames.iter().filter(|f| f.2).cloned().collect(),
        };
        let mut poses = vec![Isometry3::identity(); self.state.poses.len()];
        let scale = self.orientation_scale;
        let mut cost_of = |skeleton: &Skeleton, q: &[f64], set: &Targets| {
            skeleton.body_poses_into(&skeleton.complete(q), &mut poses);
            let points = set
                .points
                .iter()
                .map(|(m, target)| {
                    let p = m.body.map_or(m.location, |b| (poses[b] * Point3::from(m.location)).coords);
                    (p - target).norm_squared()
                })
                .sum::<f64>();
            let frames = set.frames.iter().map(|(b, target, _)| (scale * poses[*b].rotation.angle_to(target)).powi(2)).sum::<f64>();
            points + frames
        };
        let grid = |range: [f64; 2], count: usize| -> Vec<f64> {
            (0..count).map(|k| range[0] + (range[1] - range[0]) * (k as f64 + 0.5) / count as f64).collect()
        };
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

    /// Residuals and their Jacobian at `free`: per point, model point − target (m); per
    /// orientation, `s · log(R_body · R_target⁻¹)` (the rotation vector in the thorax frame,
    /// `s` = [`IkSolver::orientation_scale`]), whose rate is `s · ω_body` (exact at the solution,
    /// first order in the residual's angle elsewhere).
    fn residuals(&mut self, free: &[f64], targets: &Targets, jacobian: Option<&mut DMatrix<f64>>) -> DVector<f64> {
        self.skeleton.update(free, &mut self.state);
        let mut e = DVector::zeros(3 * targets.blocks());
        let mut jac = jacobian;
        let scale = self.orientation_scale;
        let offset = targets.points.len();
        for (k, (body, target, _)) in targets.frames.iter().enumerate() {
            let row = 3 * (offset + k);
            e.fixed_rows_mut::<3>(row).copy_from(&((self.state.poses[*body].rotation * target.inverse()).scaled_axis() * scale));
            if let Some(j) = jac.as_deref_mut() {
                for (c, twist) in self.state.twists(*body).iter().enumerate() {
                    j.fixed_view_mut::<3, 1>(row, c).copy_from(&(twist.angular * scale));
                }
            }
        }
        for (k, (marker, target)) in targets.points.iter().enumerate() {
            let (position, origin) = match marker.body {
                Some(b) => ((self.state.poses[b] * Point3::from(marker.location)).coords, self.state.poses[b].translation.vector),
                None => (marker.location, Vector3::zeros()),
            };
            e.fixed_rows_mut::<3>(3 * k).copy_from(&(position - target));
            if let (Some(j), Some(b)) = (jac.as_deref_mut(), marker.body) {
                for (c, twist) in self.state.twists(b).iter().enumerate() {
                    j.fixed_view_mut::<3, 1>(3 * k, c).copy_from(&twist.point_rate(&position, &origin));
                }
            }
        }
        e
    }

    /// Levenberg-Marquardt from the previous solution, steps projected into the ranges.
    fn fit(&mut self, targets: &Targets) -> (Vec<f64>, f64, usize) {
        let n = self.previous.len();
        let mut q = self.previous.clone();
        for (v, r) in q.iter_mut().zip(&self.ranges) {
            *v = v.clamp(r[0], r[1]);
        }
        let mut jacobian = DMatrix::zeros(3 * targets.blocks(), n);
        let mut e = self.residuals(&q, targets, Some(&mut jacobian));
        let mut cost = e.norm_squared();
        let mut lambda = 1e-3;
        let mut iterations = 0;
        while iterations < self.max_iterations {
            iterations += 1;
            let jtj = jacobian.transpose() * &jacobian;
            let gradient = jacobian.transpose() * &e;
            let mut improved = false;
            for _ in 0..10 {
                let mut a = jtj.clone();
                for i in 0..n {
                    a[(i, i)] += lambda * (jtj[(i, i)] + 1e-6);
                }
                let Some(step) = a.cholesky().map(|c| c.solve(&(-&gradient))) else {
                    lambda *= 10.0;
                    continue;
                };
                let trial: Vec<f64> = (0..n).map(|i| (q[i] + step[i]).clamp(self.ranges[i][0], self.ranges[i][1])).collect();
                let trial_e = self.residuals(&trial, targets, None);
                let trial_cost = trial_e.norm_squared();
                if trial_cost < cost {
                    let moved = trial.iter().zip(&q).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max);
                    q = trial;
                    cost = trial_cost;
                    lambda = (lambda / 3.0).max(1e-9);
                    improved = true;
                    e = self.residuals(&q, targets, Some(&mut jacobian));
                    if moved < 1e-9 {
                        iterations = self.max_iterations; // converged
                    }
                    break;
                }
                lambda *= 4.0;
            }
            if !improved {
                break;
            }
        }
        (q, (cost / targets.blocks() as f64).sqrt(), iterations)
    }
}

/// The rigid transform `T` minimising `Σ |T·a_i − b_i|²` over pairs `(a_i, b_i)` (Kabsch).
pub fn rigid_fit(pairs: &[(Vector3<f64>, Vector3<f64>)]) -> Isometry3<f64> {
    let count = pairs.len() as f64;
    let ca = pairs.iter().map(|(a, _)| a).sum::<Vector3<f64>>() / count;
    let cb = pairs.iter().map(|(_, b)| b).sum::<Vector3<f64>>() / count;
    let mut h = Matrix3::zeros();
    for (a, b) in pairs {
        h += (a - ca) * (b - cb).transpose();
    }
    let svd = h.svd(true, true);
    let (u, v_t) = (svd.u.expect("requested"), svd.v_t.expect("requested"));
    let mut correction = Matrix3::identity();
    correction[(2, 2)] = (v_t.transpose() * u.transpose()).determinant().signum();
    let rotation = v_t.transpose() * correction * u.transpose();
    let rotation = UnitQuaternion::from_rotation_matrix(&Rotation3::from_matrix_unchecked(rotation));
    Isometry3::from_parts(Translation3::from(cb - rotation * ca), rotation)
}
