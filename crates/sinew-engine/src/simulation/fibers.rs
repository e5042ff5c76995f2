//! The fibre lengths of [`MuscleLaw::Millard2012Elastic`]: a state per elastic-tendon muscle,
//! integrated inside the tick by a backward-Euler step of Millard's damped equilibrium
//! ([`sinew_muscle::millard::Millard2012::step_fiber`], docs/millard.md), and set at
//! equilibrium as OpenSim's `equilibrateMuscles` does.
//!
//! The MuscleForce stage takes each elastic muscle's tendon force at its fibre length,
//! `F0·fse(L − l·cos φ)`, which is what the path carries. The Step stage integrates the skeleton
//! with that force held and its stiffness over the tick
//! ([`sinew_muscle::millard::Millard2012::tendon_stiffness_over_step`]: the tendon's for a slow
//! fibre, tendon and fibre in series for a fast one) applied implicitly, then steps every fibre
//! to the musculotendon length the skeleton's step reached, `L + ΔL` with `ΔL = −r·Δq`, at the
//! tick's activation.

use super::muscle_law::LawMuscles;
use super::{MuscleLaw, Simulation};
use crate::SimulationError;
use sinew_muscle::millard::{FiberStep, Tendon};

/// Each Millard muscle's fibre: its length and its velocity's linearisation at the last
/// evaluation (empty for the MuJoCo law).
#[derive(Clone, Debug, Default)]
pub(super) struct Fibers {
    /// Fibre lengths (m): the state of an elastic tendon's fibre; what the path leaves a
    /// rigid tendon's fibre.
    pub(super) lengths: Vec<f64>,
    /// Per muscle, the last step of its fibre (its velocity, and the partials at its end;
    /// default for a rigid tendon).
    pub(super) steps: Vec<FiberStep>,
    /// The next tick's fibres, computed before the skeleton's new state is taken.
    next_lengths: Vec<f64>,
    next_steps: Vec<FiberStep>,
}

impl Fibers {
    /// Sized for `muscles` muscles of `law` (nothing for the MuJoCo law).
    pub(super) fn new(law: MuscleLaw, muscles: usize) -> Fibers {
        match law {
            MuscleLaw::MuJoCo => Fibers::default(),
            MuscleLaw::Millard2012Rigid | MuscleLaw::Millard2012Elastic => {
                let steps = vec![FiberStep::default(); muscles];
                Fibers { lengths: vec![0.0; muscles], next_lengths: vec![0.0; muscles], next_steps: steps.clone(), steps }
            }
        }
    }
}

impl Simulation {
    /// Each muscle's fibre length (m) under a Millard law: the state of an elastic tendon's
    /// fibre, or the fibre a rigid tendon leaves at the path's length, at the last evaluation;
    /// empty under the MuJoCo law.
    pub fn fiber_lengths(&self) -> &[f64] {
        &self.fibers.lengths
    }

    /// Sets every elastic-tendon fibre at its static equilibrium at the current pose, speeds and
    /// activations (OpenSim's `Model::equilibrateMuscles`: `estimateMuscleFiberState`, the
    /// musculotendon speed shared between tendon and fibre by their stiffnesses), and
    /// re-evaluates the muscles there. A new simulation, [`Simulation::set_state`] and
    /// [`Simulation::reset`] do this; after [`Simulation::set_activations`], call it to start
    /// from equilibrium at the new activations. Nothing to do under the other laws.
    pub fn equilibrate_muscles(&mut self) -> Result<(), SimulationError> {
        if self.arm.muscle_law != MuscleLaw::Millard2012Elastic || !self.options.muscles {
            return Ok(());
        }
        self.evaluate_muscles();
        let LawMuscles::Millard(muscles) = &self.arm.law_muscles else { return Ok(()) };
        for (m, muscle) in muscles.iter().enumerate() {
            if !self.enabled[m] || muscle.tendon != Tendon::Elastic {
                continue;
            }
            let equilibrium = muscle.equilibrium(self.lengths[m], self.muscle_speeds[m], self.activations[m]).map_err(|e| {
                SimulationError::BadInput(format!(
                    "muscle `{}` has no fibre-tendon equilibrium at musculotendon length {} m, speed {} m/s, activation {}: {e}",
                    self.arm.paths.names()[m],
                    self.lengths[m],
                    self.muscle_speeds[m],
                    self.activations[m]
                ))
            })?;
            let fiber = equilibrium.state.fiber_length;
            self.fibers.lengths[m] = fiber;
            // A step from equilibrium stays there: its partials are those at equilibrium.
            self.fibers.steps[m] = muscle
                .step_fiber(fiber, self.lengths[m], self.activations[m], self.options.dt, 0.0)
                .map_err(|e| SimulationError::BadInput(format!("muscle `{}` at its equilibrium fibre length {fiber} m: {e}", self.arm.paths.names()[m])))?;
            self.fibers.steps[m].fiber_velocity = equilibrium.state.fiber_velocity;
        }
        self.evaluate_muscles();
        Ok(())
    }

    /// Steps every elastic-tendon fibre over the tick being integrated, the skeleton moving from
    /// the current coordinates to `next_q` (see the module documentation), into the next
    /// tick's buffers; a fibre whose step does not converge is named.
    pub(super) fn step_fibers(&mut self, next_q: &[f64]) -> Result<(), String> {
        if self.arm.muscle_law != MuscleLaw::Millard2012Elastic || !self.options.muscles {
            return Ok(());
        }
        let LawMuscles::Millard(muscles) = &self.arm.law_muscles else { return Ok(()) };
        let dt = self.options.dt;
        let fibers = &mut self.fibers;
        for (m, muscle) in muscles.iter().enumerate() {
            if !self.enabled[m] || muscle.tendon != Tendon::Elastic {
                (fibers.next_lengths[m], fibers.next_steps[m]) = (fibers.lengths[m], fibers.steps[m]);
                continue;
            }
            let arms = &self.applied_arms[m];
            let path_change = -(0..arms.len()).map(|j| arms[j] * (next_q[j] - self.q[j])).sum::<f64>();
            let step = muscle
                .step_fiber(fibers.lengths[m], self.lengths[m] + path_change, self.activations[m], dt, fibers.steps[m].fiber_velocity)
                .map_err(|e| format!("muscle `{}`'s fibre (length {} m): {e}", self.arm.paths.names()[m], fibers.lengths[m]))?;
            fibers.next_lengths[m] = step.fiber_length;
            fibers.next_steps[m] = step;
        }
        Ok(())
    }

    /// Takes the fibres [`Simulation::step_fibers`] computed (the tick's skeleton step taken).
    pub(super) fn take_stepped_fibers(&mut self) {
        if self.arm.muscle_law == MuscleLaw::Millard2012Elastic && self.options.muscles {
            let fibers = &mut self.fibers;
            std::mem::swap(&mut fibers.lengths, &mut fibers.next_lengths);
            std::mem::swap(&mut fibers.steps, &mut fibers.next_steps);
        }
    }
}
