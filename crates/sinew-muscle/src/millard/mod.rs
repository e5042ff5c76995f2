//! OpenSim's `Millard2012EquilibriumMuscle` (Millard, Uchida, Seth, Delp 2013, *J Biomech Eng*
//! 135(2):021005), as OpenSim 4.6 computes it: the curves ([`curves`]), the constant-thickness
//! pennation model ([`FixedWidthPennation`]), and the muscle's state with a rigid or an elastic
//! tendon ([`Millard2012::rigid`], [`Millard2012::elastic`]), including OpenSim's static
//! equilibrium of fibre and tendon ([`Millard2012::equilibrium`], `computeInitialFiberEquilibrium`),
//! and the backward-Euler step of an elastic-tendon fibre at a fixed time step
//! ([`Millard2012::step_fiber`]).
//!
//! Forces in N, lengths in m, velocities in m/s (lengthening positive); "normalised" lengths are
//! in optimal fibre lengths (fibre) or tendon slack lengths (tendon), normalised fibre velocity
//! in maximum contraction velocities `l0·vmax`.
//!
//! Like OpenSim, the muscle's parameters depend on its formulation (`extendFinalizeFromProperties`):
//! with a rigid tendon or a damped elastic one (`fiber_damping ≥ 0.001`, OpenSim's default 0.1)
//! the active force-length curve's minimum is set to 0 and the force-velocity curve's slopes at
//! ±vmax to 0; with an undamped elastic tendon (the classic Hill formulation, which divides by
//! activation, `fal` and `cos φ`) the minimum is raised to 0.1, the slopes at ±vmax to at least
//! half the near-vmax ones, and a minimum activation below 0.01 is refused.

pub mod bezier;
pub mod curve_table;
pub mod curves;
mod equilibrium;
mod fiber_step;
mod pennation;
mod state;

pub use bezier::SegmentedCurve;
pub use equilibrium::{Equilibrium, EquilibriumSettings};
pub use fiber_step::FiberStep;
pub use pennation::FixedWidthPennation;
pub use state::MillardState;

use sinew_model::{Muscle, MuscleModel};

/// `SimTK::SignificantReal`, ε^(7/8) ≈ 2e-14: OpenSim's threshold for "numerically zero".
pub(crate) const SIGNIFICANT_REAL: f64 = 2.0097183471152322e-14;

/// OpenSim's `MIN_NONZERO_DAMPING_COEFFICIENT`: a smaller `fiber_damping` means no damping.
pub const MIN_NONZERO_DAMPING: f64 = 0.001;

/// Why a Millard muscle cannot be built or evaluated.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum MillardError {
    /// A curve's parameters are out of the range OpenSim accepts.
    #[error("Millard curve: {0}")]
    Curve(String),
    /// A muscle parameter is out of range, or the muscle is not a Millard muscle.
    #[error("Millard muscle: {0}")]
    Parameter(String),
    /// A Newton iteration (fibre-tendon equilibrium or damped fibre velocity) did not converge.
    #[error("Millard muscle did not converge: {0}")]
    NoConvergence(String),
}

impl MillardError {
    pub(crate) fn curve(message: impl Into<String>) -> Self {
        MillardError::Curve(message.into())
    }
    pub(crate) fn parameter(message: impl Into<String>) -> Self {
        MillardError::Parameter(message.into())
    }
}

/// The tendon of a Millard muscle.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Tendon {
    /// Inextensible: the fibre length follows from the musculotendon length.
    Rigid,
    /// Elastic (`TendonForceLengthCurve`): the fibre length is a state.
    Elastic,
}

impl Tendon {
    /// The tendon the source model asks for (`ignore_tendon_compliance`).
    pub fn of(muscle: &Muscle) -> Tendon {
        if muscle.ignore_tendon_compliance {
            Tendon::Rigid
        } else {
            Tendon::Elastic
        }
    }
}

/// One `Millard2012EquilibriumMuscle`, its curves built, ready to evaluate.
#[derive(Clone, Debug, PartialEq)]
pub struct Millard2012 {
    /// Peak isometric force F0 (N).
    pub max_isometric_force: f64,
    /// Optimal fibre length l0 (m).
    pub optimal_fiber_length: f64,
    /// Tendon slack length (m).
    pub tendon_slack_length: f64,
    /// Maximum contraction velocity vmax, in optimal fibre lengths per second.
    pub max_contraction_velocity: f64,
    /// Parallel damping β (in F0 per normalised fibre velocity); 0 when the source's is below
    /// [`MIN_NONZERO_DAMPING`].
    pub fiber_damping: f64,
    /// Lower bound of activation (`minimum_activation`, clamped to [0, 1]).
    pub minimum_activation: f64,
    /// The tendon this muscle was built for.
    pub tendon: Tendon,
    /// Active force-length multiplier of normalised fibre length.
    pub active_force_length: SegmentedCurve,
    /// Passive (parallel elastic) force-length multiplier of normalised fibre length.
    pub fiber_force_length: SegmentedCurve,
    /// Force-velocity multiplier of normalised fibre velocity.
    pub force_velocity: SegmentedCurve,
    /// Normalised fibre velocity of a force-velocity multiplier (end slopes finite).
    pub force_velocity_inverse: SegmentedCurve,
    /// Tendon force-length multiplier of normalised tendon length.
    pub tendon_force_length: SegmentedCurve,
    /// The constant-thickness pennation model.
    pub pennation: FixedWidthPennation,
    /// The shortest fibre (m): the larger of the active force-length curve's lower end and
    /// the pennation model's minimum.
    pub minimum_fiber_length: f64,
}

impl Millard2012 {
    /// Builds the muscle from sinew's model description of a `Millard2012EquilibriumMuscle`,
    /// with the given tendon, adjusting the curves as OpenSim does for that formulation.
    pub fn new(muscle: &Muscle, tendon: Tendon) -> Result<Self, MillardError> {
        let MuscleModel::Millard2012 { active_force_length, force_velocity, fiber_force_length, tendon_force_length, fiber_damping, maximum_pennation_angle } =
            &muscle.model
        else {
            return Err(MillardError::parameter(format!("{} is not a Millard2012EquilibriumMuscle", muscle.name)));
        };
        let named = |e: MillardError| match e {
            MillardError::Curve(m) => MillardError::Curve(format!("{}: {m}", muscle.name)),
            MillardError::Parameter(m) => MillardError::Parameter(format!("{}: {m}", muscle.name)),
            other => other,
        };
        let damped = *fiber_damping >= MIN_NONZERO_DAMPING;
        let sqrt_eps = f64::EPSILON.sqrt();
        if force_velocity.concentric_slope_near_vmax < sqrt_eps || force_velocity.eccentric_slope_near_vmax < sqrt_eps {
            return Err(named(MillardError::parameter("the force-velocity slopes near vmax must be at least 1.49e-8")));
        }
        let mut active = active_force_length.clone();
        let near = [force_velocity.concentric_slope_near_vmax, force_velocity.eccentric_slope_near_vmax];
        let mut slopes_at_vmax = [force_velocity.concentric_slope_at_vmax, force_velocity.eccentric_slope_at_vmax];
        let minimum_activation;
        if tendon == Tendon::Elastic && !damped {
            if muscle.minimum_activation < 0.01 {
                return Err(named(MillardError::parameter(format!(
                    "minimum activation {} is below 0.01, which the undamped elastic-tendon model cannot take",
                    muscle.minimum_activation
                ))));
            }
            minimum_activation = muscle.minimum_activation.min(1.0);
            active.minimum_value = active.minimum_value.max(0.1);
            for (slope, near) in slopes_at_vmax.iter_mut().zip(near) {
                *slope = slope.max(0.5 * near);
            }
        } else {
            if muscle.minimum_activation < 0.0 {
                return Err(named(MillardError::parameter(format!("minimum activation {} is negative", muscle.minimum_activation))));
            }
            minimum_activation = muscle.minimum_activation.min(1.0);
            active.minimum_value = active.minimum_value.min(0.0);
            for slope in &mut slopes_at_vmax {
                *slope = slope.min(0.0);
            }
        }
        let pennation = FixedWidthPennation::new(muscle.optimal_fiber_length, muscle.pennation_angle_at_optimal, *maximum_pennation_angle).map_err(named)?;
        let minimum_fiber_length =
            SIGNIFICANT_REAL.max(active.min_norm_active_fiber_length * muscle.optimal_fiber_length).max(pennation.minimum_fiber_length());
        Ok(Millard2012 {
            max_isometric_force: muscle.max_isometric_force,
            optimal_fiber_length: muscle.optimal_fiber_length,
            tendon_slack_length: muscle.tendon_slack_length,
            max_contraction_velocity: muscle.max_contraction_velocity,
            fiber_damping: if damped { *fiber_damping } else { 0.0 },
            minimum_activation,
            tendon,
            active_force_length: curves::active_force_length(&active).map_err(named)?,
            fiber_force_length: curves::fiber_force_length(fiber_force_length).map_err(named)?,
            force_velocity: curves::force_velocity(force_velocity, slopes_at_vmax).map_err(named)?,
            force_velocity_inverse: curves::force_velocity_inverse(force_velocity).map_err(named)?,
            tendon_force_length: curves::tendon_force_length(tendon_force_length).map_err(named)?,
            pennation,
            minimum_fiber_length,
        })
    }

    /// Whether the parallel damper is part of the model (`fiber_damping ≥ 0.001`).
    pub fn is_damped(&self) -> bool {
        self.fiber_damping > 0.0
    }

    /// Activation clamped to `[minimum_activation, 1]`, as OpenSim's activation model does.
    pub fn clamp_activation(&self, activation: f64) -> f64 {
        activation.clamp(self.minimum_activation, 1.0)
    }

    /// The fibre length, raised to [`Self::minimum_fiber_length`].
    pub fn clamp_fiber_length(&self, fiber_length: f64) -> f64 {
        fiber_length.max(self.minimum_fiber_length)
    }
}
