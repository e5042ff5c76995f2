//! The least-squares problems of a frame's solve and their solver: the coordinates with the
//! thorax fixed, the thorax and the coordinates together, and the thorax's rigid fit.

use crate::markers::VirtualMarker;
use nalgebra::{DMatrix, DVector, Isometry3, Matrix3, Point3, Rotation3, Translation3, UnitQuaternion, Vector3};
use sinew_model::{KinematicState, Skeleton};

/// A model point and where it was measured, with the weight of its residual.
#[derive(Clone, Debug)]
pub(crate) struct PointTarget {
    /// The body the point is fixed on (`None`: the thorax).
    pub(crate) body: Option<usize>,
    /// Location in the body frame (m).
    pub(crate) location: Vector3<f64>,
    /// Whether it moves with the shoulder and elbow only ([`VirtualMarker::proximal`]).
    pub(crate) proximal: bool,
    /// The measured position (m; the thorax or the camera frame, as its set says).
    pub(crate) measured: Vector3<f64>,
    /// Its residual's scale: 1 for a Kinect joint, [`crate::IkSolver::hand_weight`] for a Leap
    /// point (the ratio of their noises, so that every residual reads in Kinect metres).
    pub(crate) weight: f64,
}

impl PointTarget {
    /// A Kinect joint at `measured`, weight 1.
    pub(crate) fn kinect(marker: &VirtualMarker, measured: Vector3<f64>) -> PointTarget {
        PointTarget { body: marker.body, location: marker.location, proximal: marker.proximal, measured, weight: 1.0 }
    }
}

/// One frame's fit targets, in the thorax frame.
pub(crate) struct Targets {
    /// Arm joint points (Kinect and Leap) and their tracked positions (m).
    pub(crate) points: Vec<PointTarget>,
    /// Bodies, their tracked orientations `R_thorax_body`, and whether they are proximal.
    pub(crate) frames: Vec<(usize, UnitQuaternion<f64>, bool)>,
}

impl Targets {
    pub(crate) fn blocks(&self) -> usize {
        self.points.len() + self.frames.len()
    }
}

/// One frame's measurements in the camera frame, for the thorax and the coordinates together.
pub(crate) struct CameraTargets {
    /// Trunk joint points and their tracked positions.
    pub(crate) trunk: Vec<PointTarget>,
    /// Arm joint points (Kinect and Leap) and their tracked positions.
    pub(crate) points: Vec<PointTarget>,
    /// Bodies (`None`: the thorax) and their tracked orientations `R_camera_body`.
    pub(crate) frames: Vec<(Option<usize>, UnitQuaternion<f64>)>,
}

impl CameraTargets {
    pub(crate) fn blocks(&self) -> usize {
        self.trunk.len() + self.points.len() + self.frames.len()
    }
}

/// A least-squares problem for [`levenberg_marquardt`].
pub(crate) trait LeastSquares {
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
    /// The unknowns held at a bound of the feasible set that `descent` pushes outwards (the
    /// active set): the step leaves them where they are. None by default.
    fn pinned(&self, _x: &Self::Point, _descent: &DVector<f64>) -> Vec<bool> {
        vec![false; self.unknowns()]
    }
}

/// Damped least squares from `x`: `(JᵀJ + λ·diag(JᵀJ)) δ = −Jᵀe`, λ divided by 3 after a step
/// that lowers the cost and multiplied by 4 otherwise; stops when a step moves less than 1e-9
/// or lowers the cost by less than 1e-10 of it, when no step helps, or after `max_iterations`. Returns the point, `|e|²` and the iterations.
///
/// Unknowns at a bound that the gradient pushes outwards ([`LeastSquares::pinned`]) are held
/// out of the system (their step 0): projecting a full step instead shortens every other
/// unknown's too, and a fit with a coordinate on its limit then crawls (seen on a real trial:
/// `deviation` at -10 deg, hundreds of iterations to OpenSim's optimum, 100 leaving its cost 1e-3 above).
pub(crate) fn levenberg_marquardt<P: LeastSquares>(problem: &mut P, mut x: P::Point, max_iterations: usize) -> (P::Point, f64, usize) {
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
        let mut gradient = jacobian.transpose() * &e;
        let pinned = problem.pinned(&x, &(-&gradient));
        let mut improved = false;
        for _ in 0..10 {
            let mut a = jtj.clone();
            for i in 0..n {
                a[(i, i)] += lambda * (jtj[(i, i)] + 1e-6);
            }
            for (i, _) in pinned.iter().enumerate().filter(|(_, &p)| p) {
                a.row_mut(i).fill(0.0);
                a.column_mut(i).fill(0.0);
                a[(i, i)] = 1.0;
                gradient[i] = 0.0;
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

/// A model point on its body (`None`: the thorax) and its body's origin, in the thorax frame.
fn model_point(state: &KinematicState, point: &PointTarget) -> (Vector3<f64>, Vector3<f64>) {
    match point.body {
        Some(b) => ((state.poses[b] * Point3::from(point.location)).coords, state.poses[b].translation.vector),
        None => (point.location, Vector3::zeros()),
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
pub(crate) struct CoordinateFit<'a> {
    pub(crate) skeleton: &'a Skeleton,
    pub(crate) state: &'a mut KinematicState,
    pub(crate) ranges: &'a [[f64; 2]],
    pub(crate) targets: &'a Targets,
    pub(crate) scale: f64,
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
        for (k, point) in self.targets.points.iter().enumerate() {
            let (position, origin) = model_point(self.state, point);
            e.fixed_rows_mut::<3>(3 * k).copy_from(&((position - point.measured) * point.weight));
            if let (Some(j), Some(b)) = (jac.as_deref_mut(), point.body) {
                for (c, twist) in self.state.twists(b).iter().enumerate() {
                    j.fixed_view_mut::<3, 1>(3 * k, c).copy_from(&(twist.point_rate(&position, &origin) * point.weight));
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
    fn pinned(&self, q: &Vec<f64>, descent: &DVector<f64>) -> Vec<bool> {
        (0..q.len()).map(|i| (q[i] <= self.ranges[i][0] && descent[i] < 0.0) || (q[i] >= self.ranges[i][1] && descent[i] > 0.0)).collect()
    }
}

/// The thorax pose `T` and the coordinates together, against every joint in the camera frame.
/// The measurements are taken into the thorax frame at `T` (a rotation, so the residuals'
/// norms are those in the camera frame) and compared as in [`CoordinateFit`], trunk joints
/// with fixed model points and the thorax's own frame. `T` moves as `T · D`, `D = (exp(ω),
/// τ)`: a measured point `b` in the thorax frame moves by `−ω × b − τ`, a measured
/// orientation's residual `s · log(E)` by `s · J_l⁻¹(−log E) · ω`.
pub(crate) struct JointFit<'a> {
    pub(crate) skeleton: &'a Skeleton,
    pub(crate) state: &'a mut KinematicState,
    pub(crate) ranges: &'a [[f64; 2]],
    pub(crate) targets: &'a CameraTargets,
    pub(crate) scale: f64,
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
        let mut k = 0;
        for point in self.targets.trunk.iter().chain(&self.targets.points) {
            let (position, origin) = model_point(self.state, point);
            let target = camera_from_thorax.inverse_transform_point(&Point3::from(point.measured)).coords;
            let w = point.weight;
            e.fixed_rows_mut::<3>(3 * k).copy_from(&((position - target) * w));
            if let Some(j) = jac.as_deref_mut() {
                if let Some(b) = point.body {
                    for (c, twist) in self.state.twists(b).iter().enumerate() {
                        j.fixed_view_mut::<3, 1>(3 * k, c).copy_from(&(twist.point_rate(&position, &origin) * w));
                    }
                }
                j.fixed_view_mut::<3, 3>(3 * k, n).copy_from(&(-target.cross_matrix() * w));
                j.fixed_view_mut::<3, 3>(3 * k, n + 3).copy_from(&(Matrix3::identity() * w));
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

/// The hand's orientation alone, the thorax and every coordinate but `fitted` held (a Leap
/// hand between body frames, [`crate::IkSolver::solve_hand`]). Residuals: per point, its offset
/// from the points' centroid on the model minus the same on the measurements, times its
/// weight, so a hand that has moved as a whole (the held shoulder and elbow being stale) does
/// not tilt the fit: `e_i = w·((p_i − p̄) − (b_i − b̄))`, rate `w·(ṗ_i − mean ṗ)`.
pub(crate) struct HandFit<'a> {
    pub(crate) skeleton: &'a Skeleton,
    pub(crate) state: &'a mut KinematicState,
    pub(crate) ranges: &'a [[f64; 2]],
    /// Points on the hand, measured in the thorax frame.
    pub(crate) points: &'a [PointTarget],
    /// The free coordinates fitted (indices).
    pub(crate) fitted: &'a [usize],
}

impl LeastSquares for HandFit<'_> {
    type Point = Vec<f64>;
    fn unknowns(&self) -> usize {
        self.fitted.len()
    }
    fn rows(&self) -> usize {
        3 * self.points.len()
    }
    fn residuals(&mut self, free: &Vec<f64>, jacobian: Option<&mut DMatrix<f64>>) -> DVector<f64> {
        self.skeleton.update(free, self.state);
        let count = self.points.len() as f64;
        let measured_mean = self.points.iter().map(|p| p.measured).sum::<Vector3<f64>>() / count;
        let mut model_mean = Vector3::zeros();
        let mut e = DVector::zeros(self.rows());
        let mut jac = jacobian;
        let mut mean_rate = vec![Vector3::zeros(); self.fitted.len()];
        for (k, point) in self.points.iter().enumerate() {
            let (position, origin) = model_point(self.state, point);
            model_mean += position / count;
            e.fixed_rows_mut::<3>(3 * k).copy_from(&((position - point.measured) * point.weight));
            if let (Some(j), Some(b)) = (jac.as_deref_mut(), point.body) {
                let twists = self.state.twists(b);
                for (c, &i) in self.fitted.iter().enumerate() {
                    let rate = twists[i].point_rate(&position, &origin) * point.weight;
                    mean_rate[c] += rate / count;
                    j.fixed_view_mut::<3, 1>(3 * k, c).copy_from(&rate);
                }
            }
        }
        for (k, point) in self.points.iter().enumerate() {
            let shift = (model_mean - measured_mean) * point.weight;
            let mut rows = e.fixed_rows_mut::<3>(3 * k);
            rows -= shift;
            if let Some(j) = jac.as_deref_mut() {
                for (c, rate) in mean_rate.iter().enumerate() {
                    let mut column = j.fixed_view_mut::<3, 1>(3 * k, c);
                    column -= rate;
                }
            }
        }
        e
    }
    fn step(&self, q: &Vec<f64>, step: &DVector<f64>) -> (Vec<f64>, f64) {
        let mut trial = q.clone();
        let mut moved = 0.0f64;
        for (c, &i) in self.fitted.iter().enumerate() {
            trial[i] = (q[i] + step[c]).clamp(self.ranges[i][0], self.ranges[i][1]);
            moved = moved.max((trial[i] - q[i]).abs());
        }
        (trial, moved)
    }
    fn pinned(&self, q: &Vec<f64>, descent: &DVector<f64>) -> Vec<bool> {
        let at_bound = |c: usize, i: usize| (q[i] <= self.ranges[i][0] && descent[c] < 0.0) || (q[i] >= self.ranges[i][1] && descent[c] > 0.0);
        self.fitted.iter().enumerate().map(|(c, &i)| at_bound(c, i)).collect()
    }
}

/// The rigid transform `T` minimising `Σ |T·a_i − b_i|²` over pairs `(a_i, b_i)` (Kabsch)
/// that also matches `T`'s rotation `R` to measured rotations `M_k`, each
/// weighing `s²θ_k²` (θ_k the angle between `R` and `M_k`) to first order: the three axis pairs
/// `(e_i, M_k e_i)` cost `w·Σ_i |R e_i − M_k e_i|² = 4w(1 − cos θ_k) ≈ 2w θ_k²`, so with
/// `w = s²/2` Kabsch's `H = Σ a′b′ᵀ` gains `(s²/2) M_kᵀ`, and the centroids are untouched.
pub(crate) fn rigid_fit_with_frames(pairs: &[(Vector3<f64>, Vector3<f64>)], rotations: &[UnitQuaternion<f64>], scale: f64) -> Isometry3<f64> {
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
