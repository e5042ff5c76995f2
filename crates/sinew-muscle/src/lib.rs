//! Muscle models. At the crate's root, the muscle model of the article (its Eqs. 1-10), which is MuJoCo's: a rigid tendon, an
//! active force-length curve made of four quadratic pieces, a force-velocity curve, a passive
//! force that is quadratic then linear, and first-order activation dynamics with
//! activation-dependent time constants (Millard et al. 2013).
//!
//! Units: lengths in m, velocities in m/s, forces in N, times in s. Following MuJoCo, the
//! actuator's force is `gain·activation + bias`, both negative when pulling; [`tension`] gives
//! the positive pulling force.
//!
//! [`millard`]: OpenSim's `Millard2012EquilibriumMuscle` (the muscle of MoBL-ARMS), with a rigid
//! or an elastic tendon, as OpenSim 4.6 computes it.

#![warn(missing_docs)]

mod activation;
mod curves;
pub mod millard;
mod prepared;
mod prepared_lanes;

pub use activation::{activation_rate, ActivationDynamics};
pub use curves::{
    active_force_length, active_force_length_slope, bias, force_velocity, force_velocity_slope, gain, passive_force_length, passive_force_length_slope,
    tension_and_slopes, tension_slopes, MuscleParameters,
};
pub use prepared::PreparedMuscle;
pub use prepared_lanes::PreparedMuscles;

/// MuJoCo's `mjMINVAL`: the floor of every divisor.
pub const MIN_VALUE: f64 = 1e-15;

/// The pulling force (N, ≥ 0 for an active muscle) of a muscle at `activation`:
/// `−(gain·activation + bias)`.
pub fn tension(parameters: &MuscleParameters, length: f64, velocity: f64, activation: f64) -> f64 {
    -(gain(parameters, length, velocity) * activation + bias(parameters, length))
}
