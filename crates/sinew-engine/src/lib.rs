//! Muscle-driven forward dynamics of a sinew skeleton, stepped at 1 kHz.
//!
//! [`Simulation`] owns the state of one person: the free coordinates and their speeds, every
//! muscle's excitation and activation, and the external loads on the bones. One
//! [`Simulation::step`] is one tick of the article's loop, the pipeline's last stages in order:
//!
//! 1. Activation: `a ← a + dt·ȧ(u, a)` (Eq. 9);
//! 2. MuscleForce: paths at the current pose, each muscle's length `l`, lengthening speed `l̇`
//!    and moment arms `r = −∂l/∂q` ([`sinew_path`]: by default the model's path fit, polynomials
//!    fitted to OpenSim's wrapping, [`PathModel`]; or the exact wrapping, staggered); tension
//!    `T = −(gain(l, l̇)·a + bias(l))` (the article's Eqs. 1-8, [`sinew_muscle`]) and its
//!    generalized forces `τ_m = Σ r·T`;
//! 3. Step: the skeleton's equations of motion `M(q) q̈ + C(q, q̇) + ∂V/∂q = τ_m + τ_limits + Jᵀ f`
//!    ([`sinew_dynamics`]) integrated over `dt` by the linearized generalized-α method
//!    ([`Integrator::GENERALIZED_ALPHA`], the default: one evaluation of the dynamics and one
//!    solve a step, the muscles', limits' and loads' stiffness and damping implicit, one or two
//!    steps a tick, classical Runge-Kutta's substeps when the skeleton whips round; RK4 with an
//!    implicit kick, Verlet and linearly implicit Euler as options, [`Integrator`]): the muscle
//!    torques are held over the tick and carried by their slopes.
//!
//! The skeleton is integrated in its reduced (free) coordinates by sinew's own solver rather
//! than as a rapier multibody: couplings, including the nonlinear wrist spline, are then exact
//! by construction, and the step costs a fraction of rapier's (see the README's performance
//! table). Environment bodies live in rapier (the `sinew-lab` crate) and exchange forces with the
//! skeleton through [`ExternalLoad`]s.

#![warn(missing_docs)]

mod calibration;
mod control;
mod error;
mod integrator;
mod inverse;
mod limits;
mod loads;
pub mod mjcf;
mod simulation;
mod stage;

pub use calibration::{LengthCalibration, MuscleCalibration};
pub use control::{ClampCount, CmcGains, ComputedMuscleControl, ControllerChoice, MuscleController, ResidualSummary, TargetFrame, TargetGuard};
pub use error::SimulationError;
pub use integrator::Integrator;
pub use inverse::inverse_dynamics;
pub use limits::{LimitForces, LimitLinearization};
pub use loads::{ExternalLoad, LoadFrame};
pub use simulation::{
    isometric_forces, isometric_strength, step_together, ActivationModel, ArmModel, CoordinateStrength, MuscleLaw, MuscleTorqueMap, PathModel, PathRefresh,
    PeopleBatch, Simulation, SimulationOptions, StaticOptimizationSettings, StrengthProbe, PEOPLE_PER_BLOCK,
};
/// People the fitted paths' batch evaluates at once (16 with AVX-512, else 8): a batch of
/// people stepped together ([`step_together`]) is best a multiple of it.
pub use sinew_path::fit::batch_block_size;
pub use stage::Stage;
