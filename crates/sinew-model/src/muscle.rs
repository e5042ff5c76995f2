//! Musculotendon actuators and their parameters.

use crate::path::GeometryPath;
use serde::{Deserialize, Serialize};

/// A Hill-type musculotendon unit.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Muscle {
    /// Unique name.
    pub name: String,
    /// Peak isometric force F0 (N).
    pub max_isometric_force: f64,
    /// Optimal fibre length l0 (m).
    pub optimal_fiber_length: f64,
    /// Tendon slack length (m).
    pub tendon_slack_length: f64,
    /// Pennation angle at the optimal fibre length (rad).
    pub pennation_angle_at_optimal: f64,
    /// Maximum contraction velocity, in optimal fibre lengths per second.
    pub max_contraction_velocity: f64,
    /// Activation time constant (s).
    pub activation_time_constant: f64,
    /// Deactivation time constant (s).
    pub deactivation_time_constant: f64,
    /// Lower bound on activation.
    pub minimum_activation: f64,
    /// Activation at the default state.
    pub default_activation: f64,
    /// Whether the source model treats the tendon as rigid.
    pub ignore_tendon_compliance: bool,
    /// The source model's muscle class and its curve parameters.
    pub model: MuscleModel,
    /// Origin-to-insertion path.
    pub path: GeometryPath,
}

/// The muscle class of the source model, with its class-specific parameters kept as they were.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "type", rename_all = "snake_case")]
pub enum MuscleModel {
    /// OpenSim's `Millard2012EquilibriumMuscle`.
    Millard2012 {
        /// `ActiveForceLengthCurve`.
        active_force_length: ActiveForceLengthCurve,
        /// `ForceVelocityCurve`.
        force_velocity: ForceVelocityCurve,
        /// `FiberForceLengthCurve`.
        fiber_force_length: FiberForceLengthCurve,
        /// `TendonForceLengthCurve`.
        tendon_force_length: TendonForceLengthCurve,
    },
    /// OpenSim's `Thelen2003Muscle`.
    Thelen2003(Thelen2003Parameters),
}

/// Millard 2012 active force-length curve parameters (normalised fibre lengths).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[allow(missing_docs)]
pub struct ActiveForceLengthCurve {
    pub min_norm_active_fiber_length: f64,
    pub transition_norm_fiber_length: f64,
    pub max_norm_active_fiber_length: f64,
    pub shallow_ascending_slope: f64,
    pub minimum_value: f64,
}

/// Millard 2012 force-velocity curve parameters.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[allow(missing_docs)]
pub struct ForceVelocityCurve {
    pub concentric_slope_at_vmax: f64,
    pub concentric_slope_near_vmax: f64,
    pub isometric_slope: f64,
    pub eccentric_slope_at_vmax: f64,
    pub eccentric_slope_near_vmax: f64,
    pub max_eccentric_velocity_force_multiplier: f64,
}

/// Millard 2012 passive fibre force-length curve parameters.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[allow(missing_docs)]
pub struct FiberForceLengthCurve {
    pub strain_at_zero_force: f64,
    pub strain_at_one_norm_force: f64,
    pub stiffness_at_low_force: f64,
    pub stiffness_at_one_norm_force: f64,
    pub curviness: f64,
}

/// Millard 2012 tendon force-length curve parameters.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[allow(missing_docs)]
pub struct TendonForceLengthCurve {
    pub strain_at_one_norm_force: f64,
    pub stiffness_at_one_norm_force: f64,
    pub norm_force_at_toe_end: f64,
    pub curviness: f64,
}

/// Thelen 2003 muscle parameters (OpenSim property names).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[allow(missing_docs, non_snake_case)]
pub struct Thelen2003Parameters {
    pub FmaxTendonStrain: f64,
    pub FmaxMuscleStrain: f64,
    pub KshapeActive: f64,
    pub KshapePassive: f64,
    pub Af: f64,
    pub Flen: f64,
}
