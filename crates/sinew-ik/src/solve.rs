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
    /// Whether to end each frame by fitting the thorax pose and the coordinates together.
    pub fit_thorax: bool,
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

/// One frame's measurements in the camera frame, for the thorax and the coordinates together.
struct CameraTargets {
    /// Trunk joint points and their tracked positions.
    trunk: Vec<(VirtualMarker, Vector3<f64>)>,
    /// Arm joint points and their tracked positions.
    points: Vec<(VirtualMarker, Vector3<f64>)>,
    /// Bodies (`None`: the thorax) and their tracked orientations `R_camera_body`.
    frames: Vec<(Option<usize>, UnitQuaternion<f64>)>,
}

impl CameraTargets {
    fn blocks(&self) -> usize {
        self.trunk.len() + self.points.len() + self.frames.len()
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
            fit_thorax: true,
        })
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
        // The measurements; a joint without a position or orientation in this frame is left
        // out of that part of the fit.
        let tracked = |m: &VirtualMarker| frame.joints[m.joint].map(|p| (m.clone(), p));
        let trunk: Vec<(VirtualMarker, Vector3<f64>)> = self.markers.trunk.iter().filter_map(tracked).collect();
        if trunk.len() < 3 {
            return Err(IkError::TooFewTrunkJoints { found: trunk.len() });
        }
        let points: Vec<(VirtualMarker, Vector3<f64>)> = self.markers.arm.iter().filter_map(tracked).collect();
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
        let pairs: Vec<(Vector3<f64>, Vector3<f64>)> = measured.trunk.iter().map(|(m, p)| (m.location, *p)).collect();
        let spine: Vec<UnitQuaternion<f64>> = measured.frames.iter().filter(|(b, _)| b.is_none()).map(|(_, r)| *r).collect();
        let mut camera_from_thorax = rigid_fit_with_frames(&pairs, &spine, self.orientation_scale);
        // 2. The coordinates, the arm's joints in that thorax frame.
        let thorax_from_camera = camera_from_thorax.rotation.inverse();
        let targets = Targets {
            points: measured.points.iter().map(|(m, p)| (m.clone(), camera_from_thorax.inverse_transform_point(&Point3::from(*p)).coords)).collect(),
            frames: measured
                .frames
                .iter()
                .filter_map(|(b, r)| b.map(|b| (b, thorax_from_camera * r, self.markers.orientations.iter().any(|m| m.body == Some(b) && m.proximal))))
                .collect(),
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
        // 3. Thorax and coordinates together: the arm's joints (CLAVICLE_RIGHT and
        // SHOULDER_RIGHT on the right, opposite the trunk's left-side joints) also hold the
        // thorax.
        if self.fit_thorax {
            let ((t, q), r, i) = self.fit_with_thorax(&measured, (camera_from_thorax, free));
            (camera_from_thorax, free, rms) = (t, q, r);
            iterations += i;
        }
        self.previous.clone_from(&free);
        Ok(IkSolution {
            camera_from_thorax,
            free,
            rms_residual: rms,
            joints_used: measured.trunk.len() + measured.points.len(),
            orientations_used: measured.frames.len(),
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

/// A least-squares problem for [`levenberg_marquardt`].
trait LeastSquares {
    /// A point of the search space.
    type Point: Clone;
    /// The number of unknowns (the Jacobian's columns).
    fn unknowns(&self) -> usize;
    /// The number of residuals (the Jacobian's rows).
    fn rows(&self) -> usize;
    /// Residuals at `x`, and their Jacobian into `jacobian` when given.
    fn residuals(&mut self, x: &Self::Point, jacobian: Option<&mut DMatrix<f64>>) -> DVector<f64>;
    /// `x` moved by `step` (projected into the feasible set), and the largest change.
    fn step(&self, x: &Self::Point, step: &DVector<f64>) -> (Self::Point, f64);
}

/// Damped least squares from `x`: `(JᵀJ + λ·diag(JᵀJ)) δ = −Jᵀe`, λ divided by 3 after a step
/// that lowers the cost and multiplied by 4 otherwise; stops when a step moves less than 1e-9
/// or lowers the cost by less than 1e-10 of it, when no step helps, or after `max_iterations`. Returns the point, `|e|²` and the iterations.
fn levenberg_marquardt<P: LeastSquares>(problem: &mut P, mut x: P::Point, max_iterations: usize) -> (P::Point, f64, usize) {
    let n = problem.unknowns();
    let mut jacobian = DMatrix::zeros(problem.rows(), n);
    let mut e = problem.residuals(&x, Some(&mut jacobian));
    let mut cost = e.norm_squared();
    let mut lambda = 1e-3;
    let mut iterations = 0;
    let mut converged = false;
    while iterations < max_iterations && !converged {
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
            let (trial, moved) = problem.step(&x, &step);
            let trial_cost = problem.residuals(&trial, None).norm_squared();
            if trial_cost < cost {
                let gain = cost - trial_cost;
                x = trial;
                cost = trial_cost;
                lambda = (lambda / 3.0).max(1e-9);
                improved = true;
                e = problem.residuals(&x, Some(&mut jacobian));
                converged = moved < 1e-9 || gain < 1e-10 * cost;
                break;
            }
            lambda *= 4.0;
        }
        if !improved {
            break;
        }
    }
    (x, cost, iterations)
}

/// A model point on `body` (`None`: the thorax) and its body's origin, in the thorax frame.
fn model_point(state: &KinematicState, marker: &VirtualMarker) -> (Vector3<f64>, Vector3<f64>) {
    match marker.body {
        Some(b) => ((state.poses[b] * Point3::from(marker.location)).coords, state.poses[b].translation.vector),
        None => (marker.location, Vector3::zeros()),
    }
}

/// The inverse of SO(3)'s left Jacobian at rotation vector `phi`: `log(exp(δ)·exp(φ)) ≈ φ +
/// J_l⁻¹(φ)·δ`, `J_l⁻¹ = I − ½[φ]× + (1/θ² − (1 + cos θ)/(2θ sin θ))[φ]×²`. The right one,
/// for `log(exp(φ)·exp(δ))`, is `J_l⁻¹(−φ)`.
fn left_jacobian_inverse(phi: &Vector3<f64>) -> Matrix3<f64> {
    let theta = phi.norm();
    let k = phi.cross_matrix();
    let c = if theta < 1e-4 { 1.0 / 12.0 } else { 1.0 / (theta * theta) - (1.0 + theta.cos()) / (2.0 * theta * theta.sin()) };
    Matrix3::identity() - k * 0.5 + k * k * c
}

/// A body's orientation in the thorax frame (`None`: the thorax).
fn model_rotation(state: &KinematicState, body: Option<usize>) -> UnitQuaternion<f64> {
    body.map_or(UnitQuaternion::identity(), |b| state.poses[b].rotation)
}

/// The coordinates with the thorax fixed. Residuals: per point, model point − target (m); per
/// orientation, `s · log(R_body · R_target⁻¹)` (the rotation vector in the thorax frame, `s` =
/// [`IkSolver::orientation_scale`]), whose rate is `s · J_l⁻¹(log) · ω_body`.
struct CoordinateFit<'a> {
    skeleton: &'a Skeleton,
    state: &'a mut KinematicState,
    ranges: &'a [[f64; 2]],
    targets: &'a Targets,
    scale: f64,
}

impl LeastSquares for CoordinateFit<'_> {
    type Point = Vec<f64>;
    fn unknowns(&self) -> usize {
        self.ranges.len()
    }
    fn rows(&self) -> usize {
        3 * self.targets.blocks()
    }
    fn residuals(&mut self, free: &Vec<f64>, jacobian: Option<&mut DMatrix<f64>>) -> DVector<f64> {
        self.skeleton.update(free, self.state);
        let mut e = DVector::zeros(self.rows());
        let mut jac = jacobian;
        for (k, (marker, target)) in self.targets.points.iter().enumerate() {
            let (position, origin) = model_point(self.state, marker);
            e.fixed_rows_mut::<3>(3 * k).copy_from(&(position - target));
            if let (Some(j), Some(b)) = (jac.as_deref_mut(), marker.body) {
                for (c, twist) in self.state.twists(b).iter().enumerate() {
                    j.fixed_view_mut::<3, 1>(3 * k, c).copy_from(&twist.point_rate(&position, &origin));
                }
            }
        }
        let offset = self.targets.points.len();
        for (k, (body, target, _)) in self.targets.frames.iter().enumerate() {
            let row = 3 * (offset + k);
            let log = (self.state.poses[*body].rotation * target.inverse()).scaled_axis();
            e.fixed_rows_mut::<3>(row).copy_from(&(log * self.scale));
            if let Some(j) = jac.as_deref_mut() {
                let rate = left_jacobian_inverse(&log) * self.scale;
                for (c, twist) in self.state.twists(*body).iter().enumerate() {
                    j.fixed_view_mut::<3, 1>(row, c).copy_from(&(rate * twist.angular));
                }
            }
        }
        e
    }
    fn step(&self, q: &Vec<f64>, step: &DVector<f64>) -> (Vec<f64>, f64) {
        let trial: Vec<f64> = (0..q.len()).map(|i| (q[i] + step[i]).clamp(self.ranges[i][0], self.ranges[i][1])).collect();
        let moved = trial.iter().zip(q).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max);
        (trial, moved)
    }
}

/// The thorax pose `T` and the coordinates together, against every joint in the camera frame.
/// The measurements are taken into the thorax frame at `T` (a rotation, so the residuals'
/// norms are those in the camera frame) and compared as in [`CoordinateFit`], trunk joints
/// with fixed model points and the thorax's own frame. `T` moves as `T · D`, `D = (exp(ω),
/// τ)`: a measured point `b` in the thorax frame moves by `−ω × b − τ`, a measured
/// orientation's residual `s · log(E)` by `s · J_l⁻¹(−log E) · ω`.
struct JointFit<'a> {
    skeleton: &'a Skeleton,
    state: &'a mut KinematicState,
    ranges: &'a [[f64; 2]],
    targets: &'a CameraTargets,
    scale: f64,
}

impl LeastSquares for JointFit<'_> {
    type Point = (Isometry3<f64>, Vec<f64>);
    fn unknowns(&self) -> usize {
        self.ranges.len() + 6
    }
    fn rows(&self) -> usize {
        3 * self.targets.blocks()
    }
    fn residuals(&mut self, (camera_from_thorax, free): &Self::Point, jacobian: Option<&mut DMatrix<f64>>) -> DVector<f64> {
        self.skeleton.update(free, self.state);
        let n = self.ranges.len();
        let mut e = DVector::zeros(self.rows());
        let mut jac = jacobian;
        let thorax_from_camera = camera_from_thorax.rotation.inverse();
        let all_points = self.targets.trunk.iter().map(|(m, p)| (m, p)).chain(self.targets.points.iter().map(|(m, p)| (m, p)));
        let mut k = 0;
        for (marker, measured) in all_points {
            let (position, origin) = model_point(self.state, marker);
            let target = camera_from_thorax.inverse_transform_point(&Point3::from(*measured)).coords;
            e.fixed_rows_mut::<3>(3 * k).copy_from(&(position - target));
            if let Some(j) = jac.as_deref_mut() {
                if let Some(b) = marker.body {
                    for (c, twist) in self.state.twists(b).iter().enumerate() {
                        j.fixed_view_mut::<3, 1>(3 * k, c).copy_from(&twist.point_rate(&position, &origin));
                    }
                }
                j.fixed_view_mut::<3, 3>(3 * k, n).copy_from(&(-target.cross_matrix()));
                j.fixed_view_mut::<3, 3>(3 * k, n + 3).copy_from(&Matrix3::identity());
            }
            k += 1;
        }
        for (body, measured) in &self.targets.frames {
            let target = thorax_from_camera * measured;
            let log = (model_rotation(self.state, *body) * target.inverse()).scaled_axis();
            e.fixed_rows_mut::<3>(3 * k).copy_from(&(log * self.scale));
            if let Some(j) = jac.as_deref_mut() {
                if let Some(b) = body {
                    let rate = left_jacobian_inverse(&log) * self.scale;
                    for (c, twist) in self.state.twists(*b).iter().enumerate() {
                        j.fixed_view_mut::<3, 1>(3 * k, c).copy_from(&(rate * twist.angular));
                    }
                }
                j.fixed_view_mut::<3, 3>(3 * k, n).copy_from(&(left_jacobian_inverse(&-log) * self.scale));
            }
            k += 1;
        }
        e
    }
    fn step(&self, (camera_from_thorax, q): &Self::Point, step: &DVector<f64>) -> (Self::Point, f64) {
        let n = q.len();
        let trial: Vec<f64> = (0..n).map(|i| (q[i] + step[i]).clamp(self.ranges[i][0], self.ranges[i][1])).collect();
        let moved = trial.iter().zip(q).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max);
        let omega = Vector3::new(step[n], step[n + 1], step[n + 2]);
        let tau = Vector3::new(step[n + 3], step[n + 4], step[n + 5]);
        let moved = moved.max(omega.amax()).max(tau.amax());
        ((camera_from_thorax * Isometry3::new(tau, omega), trial), moved)
    }
}

/// The rigid transform `T` minimising `Σ |T·a_i − b_i|²` over pairs `(a_i, b_i)` (Kabsch)
/// that also matches `T`'s rotation `R` to measured rotations `M_k`, each
/// weighing `s²θ_k²` (θ_k the angle between `R` and `M_k`) to first order: the three axis pairs
/// `(e_i, M_k e_i)` cost `w·Σ_i |R e_i − M_k e_i|² = 4w(1 − cos θ_k) ≈ 2w θ_k²`, so with
/// `w = s²/2` Kabsch's `H = Σ a′b′ᵀ` gains `(s²/2) M_kᵀ`, and the centroids are untouched.
fn rigid_fit_with_frames(pairs: &[(Vector3<f64>, Vector3<f64>)], rotations: &[UnitQuaternion<f64>], scale: f64) -> Isometry3<f64> {
    let count = pairs.len() as f64;
    let ca = pairs.iter().map(|(a, _)| a).sum::<Vector3<f64>>() / count;
    let cb = pairs.iter().map(|(_, b)| b).sum::<Vector3<f64>>() / count;
    let mut h = Matrix3::zeros();
    for (a, b) in pairs {
        h += (a - ca) * (b - cb).transpose();
    }
    for m in rotations {
        h += m.to_rotation_matrix().matrix().transpose() * (scale * scale / 2.0);
    }
    let svd = h.svd(true, true);
    let (u, v_t) = (svd.u.expect("requested"), svd.v_t.expect("requested"));
    let mut correction = Matrix3::identity();
    correction[(2, 2)] = (v_t.transpose() * u.transpose()).determinant().signum();
    let rotation = v_t.transpose() * correction * u.transpose();
    let rotation = UnitQuaternion::from_rotation_matrix(&Rotation3::from_matrix_unchecked(rotation));
    Isometry3::from_parts(Translation3::from(cb - rotation * ca), rotation)
}
