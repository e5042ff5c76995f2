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
        /// `fiber_damping`: the parallel damper's coefficient, in units of the maximum isometric
        /// force per normalised fibre velocity (OpenSim's default 0.1; below 0.001 OpenSim uses
        /// the undamped model). Left out of the JSON when it is the default.
        #[serde(default = "default_fiber_damping", skip_serializing_if = "is_default_fiber_damping")]
        fiber_damping: f64,
        /// `maximum_pennation_angle` (rad) of the constant-thickness pennation model (OpenSim's
        /// default acos(0.1)). Left out of the JSON when it is the default.
        #[serde(default = "default_maximum_pennation_angle", skip_serializing_if = "is_default_maximum_pennation_angle")]
        maximum_pennation_angle: f64,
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
    /// Bend of the concentric side, 0 (linear) to 1 (OpenSim's default 0.6); left out of the
    /// JSON when it is the default.
    #[serde(default = "default_concentric_curviness", skip_serializing_if = "is_default_concentric_curviness")]
    pub concentric_curviness: f64,
    /// Bend of the eccentric side, 0 (linear) to 1 (OpenSim's default 0.9); left out of the
    /// JSON when it is the default.
    #[serde(default = "default_eccentric_curviness", skip_serializing_if = "is_default_eccentric_curviness")]
    pub eccentric_curviness: f64,
}

/// OpenSim 4's defaults of the Millard 2012 properties that sinew's JSON may leave out.
pub mod millard_defaults {
    /// `Millard2012EquilibriumMuscle.fiber_damping`.
    pub const FIBER_DAMPING: f64 = 0.1;
    /// `ForceVelocityCurve.concentric_curviness`.
    pub const CONCENTRIC_CURVINESS: f64 = 0.6;
    /// `ForceVelocityCurve.eccentric_curviness`.
    pub const ECCENTRIC_CURVINESS: f64 = 0.9;
    /// `Millard2012EquilibriumMuscle.maximum_pennation_angle`: acos(0.1) rad.
    pub fn maximum_pennation_angle() -> f64 {
        0.1f64.acos()
    }
}

fn default_fiber_damping() -> f64 {
    millard_defaults::FIBER_DAMPING
}
fn is_default_fiber_damping(value: &f64) -> bool {
    *value == millard_defaults::FIBER_DAMPING
}
fn default_maximum_pennation_angle() -> f64 {
    millard_defaults::maximum_pennation_angle()
}
fn is_default_maximum_pennation_angle(value: &f64) -> bool {
    *value == millard_defaults::maximum_pennation_angle()
}
fn default_concentric_curviness() -> f64 {
    millard_defaults::CONCENTRIC_CURVINESS
}
fn is_default_concentric_curviness(value: &f64) -> bool {
    *value == millard_defaults::CONCENTRIC_CURVINESS
}
fn default_eccentric_curviness() -> f64 {
    millard_defaults::ECCENTRIC_CURVINESS
}
fn is_default_eccentric_curviness(value: &f64) -> bool {
    *value == millard_defaults::ECCENTRIC_CURVINESS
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

#[cfg(test)]
mod tests {
    use super::*;

    fn force_velocity(concentric_curviness: f64) -> ForceVelocityCurve {
        ForceVelocityCurve {
            concentric_slope_at_vmax: 0.0,
            concentric_slope_near_vmax: 0.25,
            isometric_slope: 5.0,
            eccentric_slope_at_vmax: 0.0,
            eccentric_slope_near_vmax: 0.15,
            max_eccentric_velocity_force_multiplier: 1.4,
            concentric_curviness,
            eccentric_curviness: millard_defaults::ECCENTRIC_CURVINESS,
        }
    }

    /// OpenSim's defaults are left out of the JSON (so files written before these fields
    /// existed are unchanged) and come back on reading; other values are written and read.
    #[test]
    fn optional_millard_properties_round_trip() {
        let default = serde_json::to_string(&force_velocity(millard_defaults::CONCENTRIC_CURVINESS)).unwrap();
        assert!(!default.contains("curviness"), "{default}");
        let read: ForceVelocityCurve = serde_json::from_str(&default).unwrap();
        assert_eq!(read, force_velocity(millard_defaults::CONCENTRIC_CURVINESS));
        let other = serde_json::to_string(&force_velocity(0.3)).unwrap();
        assert!(other.contains("\"concentric_curviness\":0.3") && !other.contains("eccentric_curviness"), "{other}");
        assert_eq!(serde_json::from_str::<ForceVelocityCurve>(&other).unwrap(), force_velocity(0.3));
    }
}
