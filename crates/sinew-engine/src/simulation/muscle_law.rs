//! The MuscleForce stage's muscle law, chosen per simulation ([`MuscleLaw`]): the article's
//! (MuJoCo's curves on the calibrated length ranges, the default) or OpenSim's own
//! `Millard2012EquilibriumMuscle` ([`sinew_muscle::millard`], equal to OpenSim 4.6 within 1e-6
//! at its isometric table), from the model's own curve parameters, with every tendon rigid or
//! with the model's elastic tendons (their fibres integrated in [`super::fibers`]).

use super::Simulation;
use crate::SimulationError;
use serde::{Deserialize, Serialize};
use sinew_model::Model;
use sinew_muscle::millard::{Millard2012, Tendon};
use sinew_muscle::tension_slopes;

/// Which muscle law turns length, lengthening speed and activation into force (in a scenario:
/// `muscle_law: MuJoCo`, `muscle_law: Millard2012Rigid` or `muscle_law: Millard2012Elastic`).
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
    /// OpenSim's `Millard2012EquilibriumMuscle` with the model's tendons (MoBL-ARMS: elastic,
    /// PECM1's rigid): each elastic tendon's fibre length is a state, its velocity the root of
    /// the damped force balance (Millard et al. 2013's damped equilibrium, OpenSim's default:
    /// OpenSim's own model, regular at zero activation), stepped by a linearly implicit
    /// (Rosenbrock-Euler) step, stable at the fixed 1 ms tick where a relaxed muscle's fibre is
    /// up to 30 times too stiff for explicit Euler (docs/millard.md). Fibres start at
    /// equilibrium ([`Simulation::equilibrate_muscles`]). Activation dynamics stay the engine's.
    Millard2012Elastic,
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
            MuscleLaw::Millard2012Rigid | MuscleLaw::Millard2012Elastic => model
                .muscles
                .iter()
                .map(|m| {
                    let tendon = if law == MuscleLaw::Millard2012Rigid { Tendon::Rigid } else { Tendon::of(m) };
                    Millard2012::new(m, tendon).map_err(|e| SimulationError::Model(format!("the Millard 2012 muscle law: {e}")))
                })
                .collect::<Result<Vec<_>, _>>()
                .map(LawMuscles::Millard),
        }
    }
}

/// Steps of the central differences of Millard's force (its Bézier curves are smooth).
const LENGTH_STEP: f64 = 1e-7;
const SPEED_STEP: f64 = 1e-6;

impl Simulation {
    /// Muscle `m`'s pulling force (N) at its musculotendon length, lengthening speed and
    /// activation into `tensions[m]`; an elastic tendon's force comes from its fibre length
    /// (the state) alone.
    pub(super) fn update_tension(&mut self, m: usize) {
        let (length, speed, activation) = (self.lengths[m], self.muscle_speeds[m], self.activations[m]);
        self.tensions[m] = match &self.arm.law_muscles {
            LawMuscles::MuJoCo => {
                // MuJoCo's formulas with the constants' divisions done once (within 1e-13 of
                // the peak force of `tension_and_slopes`: sinew-muscle's `tests/prepared.rs`).
                let (tension, by_length, by_speed) = self.arm.prepared[m].tension_and_slopes(length, speed, activation);
                self.tension_slopes[m] = (by_length, by_speed);
                tension
            }
            LawMuscles::Millard(muscles) => {
                let muscle = &muscles[m];
                match muscle.tendon {
                    Tendon::Rigid => {
                        let state = muscle.rigid(length, speed, activation);
                        self.fibers.lengths[m] = state.fiber_length;
                        state.tendon_force
                    }
                    Tendon::Elastic => muscle.tendon_force(self.fibers.lengths[m], length).0,
                }
            }
        };
    }

    /// [`Simulation::law_slopes`] at the length, speed and activation of muscle `m`'s last
    /// [`Simulation::update_tension`] (which are `length`, `speed`, `activation`): under
    /// [`MuscleLaw::MuJoCo`] those it computed with the tension.
    pub(super) fn held_law_slopes(&self, m: usize, length: f64, speed: f64, activation: f64) -> (f64, f64) {
        match &self.arm.law_muscles {
            LawMuscles::MuJoCo => self.tension_slopes[m],
            LawMuscles::Millard(_) => self.law_slopes(m, length, speed, activation),
        }
    }

    /// `(∂T/∂l, ∂T/∂l̇)` of muscle `m`'s tension (N/m, N s/m) at `length`, `speed` and
    /// `activation`, over the coming tick. An elastic tendon's comes from its fibre's last step
    /// (whose end is the current state): its tension depends on the fibre length, not on the
    /// musculotendon's speed, and changes with the length by the tendon's stiffness, less what
    /// the fibre gives within the tick.
    pub(super) fn law_slopes(&self, m: usize, length: f64, speed: f64, activation: f64) -> (f64, f64) {
        match &self.arm.law_muscles {
            LawMuscles::MuJoCo => tension_slopes(&self.arm.calibration.parameters[m], length, speed, activation),
            LawMuscles::Millard(muscles) if muscles[m].tendon == Tendon::Elastic => (self.elastic_stiffness_over_tick(m), 0.0),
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
    ///
    /// An elastic tendon's force does not depend on activation at an instant (activation moves
    /// the fibre, the fibre the tendon): the approximation here is the fibre's force along the
    /// tendon at its current length, `F0·(a·fal·fv + fpe + β·v̂)·cos φ`, which equals the
    /// tendon's at equilibrium, with the fibre velocity that `speed` gives when it is shared
    /// between tendon and fibre by their stiffnesses in series (OpenSim's heuristic of
    /// `estimateMuscleFiberState`; at `speed` 0, isometric). It is the force the muscle would
    /// settle on within its fibre's time constant (milliseconds for the short-tendon muscles at
    /// full activation, tens of milliseconds for the finger flexors).
    pub(super) fn law_components(&self, m: usize, length: f64, speed: f64) -> (f64, f64) {
        match &self.arm.law_muscles {
            LawMuscles::MuJoCo => {
                let p = &self.arm.calibration.parameters[m];
                (-sinew_muscle::gain(p, length, speed), -sinew_muscle::bias(p, length))
            }
            LawMuscles::Millard(muscles) if muscles[m].tendon == Tendon::Elastic => {
                let muscle = &muscles[m];
                let velocity = muscle.shared_fiber_velocity(&self.fibers.steps[m], speed);
                muscle.fiber_force_components(self.fibers.lengths[m], velocity)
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
