//! The MuscleForce stage's muscle law, chosen per simulation ([`MuscleLaw`]): the article's
//! (MuJoCo's curves on the calibrated length ranges, the default) or OpenSim's own
//! `Millard2012EquilibriumMuscle` with a rigid tendon ([`sinew_muscle::millard`], equal to
//! OpenSim 4.6 within 1e-6 at its isometric table), from the model's own curve parameters.

use super::Simulation;
use crate::SimulationError;
use serde::{Deserialize, Serialize};
use sinew_model::Model;
use sinew_muscle::millard::{Millard2012, Tendon};
use sinew_muscle::{tension, tension_slopes};

/// Which muscle law turns length, lengthening speed and activation into force (in a scenario:
/// `muscle_law: MuJoCo` or `muscle_law: Millard2012Rigid`).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub enum MuscleLaw {
    /// The article's (MuJoCo's) Hill-type curves on each muscle's calibrated length range
    /// ([`crate::MuscleCalibration`]).
    #[default]
    MuJoCo,
    /// OpenSim's `Millard2012EquilibriumMuscle` with a rigid tendon: the model's own curves,
    /// pennation and fibre damping, the fibre following the path (every muscle of the model
    /// must be a Millard muscle). Activation dynamics stay the engine's.
    Millard2012Rigid,
}

/// The per-muscle objects a law needs, built once.
#[derive(Clone, Debug, Default)]
pub(super) enum LawMuscles {
    /// Nothing beyond the calibration.
    #[default]
    MuJoCo,
    /// One Millard muscle per model muscle.
    Millard(Vec<Millard2012>),
}

impl LawMuscles {
    /// What `law` needs of `model`'s muscles; a muscle the law cannot describe is named.
    pub(super) fn new(law: MuscleLaw, model: &Model) -> Result<LawMuscles, SimulationError> {
        match law {
            MuscleLaw::MuJoCo => Ok(LawMuscles::MuJoCo),
            MuscleLaw::Millard2012Rigid => model
                .muscles
                .iter()
                .map(|m| Millard2012::new(m, Tendon::Rigid).map_err(|e| SimulationError::Model(format!("the Millard 2012 muscle law: {e}"))))
                .collect::<Result<Vec<_>, _>>()
                .map(LawMuscles::Millard),
        }
    }
}

/// Steps of the central differences of Millard's force (its Bézier curves are smooth).
const LENGTH_STEP: f64 = 1e-7;
const SPEED_STEP: f64 = 1e-6;

impl Simulation {
    /// Muscle `m`'s pulling force (N) at musculotendon length `length` (m), lengthening at
    /// `speed` (m/s), at `activation`.
    pub(super) fn law_tension(&self, m: usize, length: f64, speed: f64, activation: f64) -> f64 {
        match &self.arm.law_muscles {
            LawMuscles::MuJoCo => tension(&self.arm.calibration.parameters[m], length, speed, activation),
            LawMuscles::Millard(muscles) => muscles[m].rigid(length, speed, activation).tendon_force,
        }
    }

    /// `(∂T/∂l, ∂T/∂l̇)` of [`Simulation::law_tension`] (N/m, N s/m).
    pub(super) fn law_slopes(&self, m: usize, length: f64, speed: f64, activation: f64) -> (f64, f64) {
        match &self.arm.law_muscles {
            LawMuscles::MuJoCo => tension_slopes(&self.arm.calibration.parameters[m], length, speed, activation),
            LawMuscles::Millard(muscles) => {
                let force = |l: f64, v: f64| muscles[m].rigid(l, v, activation).tendon_force;
                let by_length = (force(length + LENGTH_STEP, speed) - force(length - LENGTH_STEP, speed)) / (2.0 * LENGTH_STEP);
                let by_speed = (force(length, speed + SPEED_STEP) - force(length, speed - SPEED_STEP)) / (2.0 * SPEED_STEP);
                (by_length, by_speed)
            }
        }
    }

    /// Muscle `m`'s force per unit activation and its activation-free part (N) at `length` and
    /// `speed`: the tension is `active·a + passive`. Millard's force with a rigid tendon is
    /// linear in activation above the muscle's minimum activation, so both follow from the
    /// force at full and at minimum activation.
    pub(super) fn law_components(&self, m: usize, length: f64, speed: f64) -> (f64, f64) {
        match &self.arm.law_muscles {
            LawMuscles::MuJoCo => {
                let p = &self.arm.calibration.parameters[m];
                (-sinew_muscle::gain(p, length, speed), -sinew_muscle::bias(p, length))
            }
            LawMuscles::Millard(muscles) => {
                let muscle = &muscles[m];
                let least = muscle.clamp_activation(0.0);
                let full = muscle.rigid(length, speed, 1.0).tendon_force;
                let low = muscle.rigid(length, speed, least).tendon_force;
                let active = if least < 1.0 { (full - low) / (1.0 - least) } else { 0.0 };
                (active, full - active)
            }
        }
    }
}
