//! Reaching: the arm pose that puts the hand on a point, closest to a preferred posture.
//!
//! Damped least squares on the hand point's Jacobian (`Δq = Jᵀ(JJᵀ + λ²I)⁻¹ e`, λ = 0.05 m),
//! plus a pull towards the posture in the Jacobian's null space (`(I − J⁺J)·k(q_p − q)`), each
//! iteration clamped to the joint ranges. Used for grasps of objects that move (the walker's
//! handle as the person rises): the scripted keyframes give the posture, this gives the pose.

use nalgebra::{DMatrix, DVector, Matrix3, Point3, Vector3};
use sinew_model::Skeleton;

/// Iterations at most.
const ITERATIONS: usize = 60;
/// Damping (m).
const DAMPING: f64 = 0.05;
/// Null-space pull towards the posture per iteration.
const POSTURE_PULL: f64 = 0.2;

/// Free coordinates that put point `local` of body `body` at `target` (model frame), starting
/// from and drawn towards `posture`, within `ranges`. Returns the pose and the remaining
/// distance (m).
pub fn reach(skeleton: &Skeleton, body: usize, local: &Vector3<f64>, target: &Vector3<f64>, posture: &[f64], ranges: &[[f64; 2]]) -> (Vec<f64>, f64) {
    let n = posture.len();
    let mut q = posture.to_vec();
    let mut state = skeleton.new_state();
    let mut distance = f64::INFINITY;
    for _ in 0..ITERATIONS {
        skeleton.update(&q, &mut state);
        let pose = state.poses[body];
        let point = (pose * Point3::from(*local)).coords;
        let error = target - point;
        distance = error.norm();
        if distance < 1e-4 {
            break;
        }
        let mut jacobian = DMatrix::zeros(3, n);
        for (j, twist) in state.twists(body).iter().enumerate() {
            let rate = twist.point_rate(&point, &pose.translation.vector);
            jacobian.fixed_view_mut::<3, 1>(0, j).copy_from(&rate);
        }
        let jjt: Matrix3<f64> = (&jacobian * jacobian.transpose()).fixed_view::<3, 3>(0, 0).into_owned() + Matrix3::identity() * (DAMPING * DAMPING);
        let Some(inverse) = jjt.try_inverse() else { break };
        let pseudo = jacobian.transpose() * DMatrix::from_column_slice(3, 3, inverse.as_slice());
        let step = &pseudo * DVector::from_column_slice(error.as_slice());
        let null = DMatrix::identity(n, n) - &pseudo * &jacobian;
        let pull = DVector::from_iterator(n, (0..n).map(|j| POSTURE_PULL * (posture[j] - q[j])));
        let change = step + null * pull;
        for j in 0..n {
            q[j] = (q[j] + change[j]).clamp(ranges[j][0], ranges[j][1]);
        }
    }
    (q, distance)
}
