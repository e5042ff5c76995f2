//! The Control stage: what a controller reads ([`TargetFrame`]) and the one trait every
//! controller implements ([`MuscleController`]), chosen once per person.
//!
//! Two controllers ship: the article's length PID ([`sinew_control::LengthPid`], reproduction
//! mode: target musculotendon lengths in, excitations out) and real-time computed muscle
//! control ([`ComputedMuscleControl`], the default: target motion in, desired accelerations,
//! the generalized forces they need, activations by static optimisation, excitations through
//! the inverse of activation dynamics).

mod cmc;
mod guard;

pub use cmc::{CmcGains, ComputedMuscleControl, ResidualSummary};
pub use guard::{ClampCount, TargetGuard};

use crate::Simulation;
use serde::{Deserialize, Serialize};
use sinew_control::{Controller, LengthPid, PidGains};

/// The target state at one tick, as the Targets stage gives it to the controller (free
/// coordinates in model order; rad, rad/s, rad/s²; lengths in m, one per muscle).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct TargetFrame {
    /// Target free coordinates `q_t`.
    pub pose: Vec<f64>,
    /// Target speeds `q̇_t`.
    pub velocity: Vec<f64>,
    /// Target accelerations `q̈_t`.
    pub acceleration: Vec<f64>,
    /// Target musculotendon lengths at `pose` (filled only for controllers whose
    /// [`MuscleController::needs_lengths`] is true).
    pub lengths: Vec<f64>,
}

impl TargetFrame {
    /// A frame holding `pose` still (zero speeds and accelerations, no lengths).
    pub fn still(pose: &[f64]) -> TargetFrame {
        TargetFrame { pose: pose.to_vec(), velocity: vec![0.0; pose.len()], acceleration: vec![0.0; pose.len()], lengths: Vec::new() }
    }
}

/// A muscle controller in the Control stage: excitations from the simulation's state and the
/// tick's target. One per person, chosen once ([`ControllerChoice`]).
pub trait MuscleController: Send {
    /// Excitations in [0, 1] (one per muscle) for the coming tick.
    fn excite(&mut self, sim: &Simulation, target: &TargetFrame, excitations: &mut [f64]);

    /// Whether the controller reads [`TargetFrame::lengths`] (the Targets stage then computes
    /// them from the paths).
    fn needs_lengths(&self) -> bool;

    /// Forgets the past (integrals, warm starts, residual statistics).
    fn reset(&mut self);

    /// The controller's name, for reports.
    fn name(&self) -> &'static str;

    /// The residual generalized forces of the last tick (N m per free coordinate): what the
    /// muscles could not supply, for controllers that know it.
    fn residuals(&self) -> Option<&[f64]> {
        None
    }

    /// Residual statistics over the run so far, for controllers that compute residuals.
    fn residual_summary(&self) -> Option<ResidualSummary> {
        None
    }

    /// Takes these muscles out of the controller's hands (held at zero excitation).
    fn set_relaxed(&mut self, relaxed: &[usize]);
}

/// The article's length PID in the Control stage: `u = clamp(Kp·e + Ki·∫e + Kd·ė, 0, 1)` on
/// each muscle's length error `e = l − l_T` against [`TargetFrame::lengths`].
impl MuscleController for LengthPid {
    fn excite(&mut self, sim: &Simulation, target: &TargetFrame, excitations: &mut [f64]) {
        Controller::excite(self, sim.muscle_lengths(), &target.lengths, sim.options().dt, excitations);
    }

    fn needs_lengths(&self) -> bool {
        true
    }

    fn reset(&mut self) {
        Controller::reset(self);
    }

    fn name(&self) -> &'static str {
        "length PID"
    }

    fn set_relaxed(&mut self, _relaxed: &[usize]) {
        // The PID drives each muscle on its own: a relaxed muscle's channel is simply overridden.
    }
}

/// Which controller a person has, as scenario files, the live configuration and Python name it.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub enum ControllerChoice {
    /// Real-time computed muscle control (the default).
    Cmc(CmcGains),
    /// The article's length PID (reproduction mode), gains per metre of length error.
    LengthPid(PidGains),
}

impl Default for ControllerChoice {
    fn default() -> Self {
        ControllerChoice::Cmc(CmcGains::default())
    }
}

impl ControllerChoice {
    /// The controller for `sim`'s muscles and coordinates.
    pub fn build(&self, sim: &Simulation) -> Box<dyn MuscleController> {
        match *self {
            ControllerChoice::Cmc(gains) => Box::new(ComputedMuscleControl::new(sim, gains)),
            ControllerChoice::LengthPid(gains) => Box::new(LengthPid::new(sim.muscle_names().len(), gains)),
        }
    }
}
