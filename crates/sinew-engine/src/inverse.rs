//! Inverse dynamics: the generalized forces a motion needs (the article's Eq. 16).

use crate::ExternalLoad;
use nalgebra::DVector;
use sinew_dynamics::RigidBodies;
use sinew_model::Skeleton;

/// `τ = M(q) q̈ + C(q, q̇) + ∂V/∂q − Jᵀ f`: the generalized forces (N m, free coordinates) that
/// produce accelerations `qddot` at coordinates `q` and speeds `qdot` with external `loads`
/// acting. What muscles and limit springs together must supply.
pub fn inverse_dynamics(skeleton: &Skeleton, bodies: &RigidBodies, q: &[f64], qdot: &[f64], qddot: &[f64], loads: &[ExternalLoad]) -> Vec<f64> {
    let mut state = skeleton.new_state();
    skeleton.update(q, &mut state);
    let jets = skeleton.frame_jets(q, qdot);
    let tau = bodies.mass_matrix(&state) * DVector::from_column_slice(qddot) + bodies.bias_forces(&state, &jets) + bodies.gravity_torque(&state);
    let mut external = vec![0.0; q.len()];
    for load in loads {
        load.add_generalized_forces(&state, &mut external);
    }
    tau.iter().zip(&external).map(|(t, e)| t - e).collect()
}
