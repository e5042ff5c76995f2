//! The fibre lengths of [`MuscleLaw::Millard2012Elastic`]: a state per elastic-tendon muscle,
//! integrated inside the tick by a backward-Euler step of Millard's damped equilibrium
//! ([`sinew_muscle::millard::Millard2012::step_fiber`], docs/millard.md), and set at
//! equilibrium as OpenSim's `equilibrateMuscles` does.
//!
//! The MuscleForce stage takes each elastic muscle's tendon force at its fibre length,
//! `T₀ = F0·fse(L₀ − l₀·cos φ)`, which is what the path carries, and predicts the tick: the
//! fibre stepped to the musculotendon length its current speed reaches, `L₀ + h·L̇₀`, giving
//! `l̃₁`, `T̃₁` and the tendon force's stiffness over the step `K`
//! ([`sinew_muscle::millard::Millard2012::tendon_stiffness_over_step`]: the tendon's for a slow
//! fibre, tendon and fibre in series for a fast one). The Step stage integrates the skeleton
//! under the trapezoidal mean of the tendon force over the tick,
//!
//! ```text
//! T̄ = ½·(T₀ + T̃₁ + K·(ΔL − h·L̇₀)),   ΔL = −r·Δq,
//! ```
//!
//! the part `½·(T₀ + T̃₁ − K·h·L̇₀)` held and `½·K·ΔL` applied implicitly. Holding `T₀` over the
//! tick (backward Euler in the force), as the first version did, lags every changing tendon
//! force by half a tick, and the elbow, which a net torque of a few N·m drives, drifted from
//! OpenSim's by 10.7° RMS over a second (docs/millard.md, "The elbow drift"). After the
//! skeleton's step each fibre is moved from its prediction to the length the skeleton reached,
//! `l₁ = l̃₁ + (dl₁/dL₁)·(ΔL − h·L̇₀)` (the difference, `½·r·q̈·h²`, is micrometres, and the
//! correction's error is its square).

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
    /// The next tick's fibres: predicted by the MuscleForce stage, corrected once the
    /// skeleton's step is known.
    next_lengths: Vec<f64>,
    next_steps: Vec<FiberStep>,
    /// Per muscle, the musculotendon lengthening the prediction assumed, `h·L̇₀` (m).
    predicted_change: Vec<f64>,
    /// Per free coordinate, the generalized force the tick holds beyond `Σ r·T₀`:
    /// `Σ r·½·(T̃₁ − T₀ − K·h·L̇₀)` (N m; empty but for the elastic law).
    pub(super) held_torques: Vec<f64>,
    /// The first muscle whose predicted fibre step failed, named (the tick cannot be taken).
    prediction_error: Option<String>,
    /// [`Simulation::tendon_end_weight`] for the tick predicted: the share of the change the
    /// held torques and the stiffness over the tick both carry.
    end_weight: f64,
}

impl Fibers {
    /// Sized for `muscles` muscles of `law` and `coordinates` free coordinates (nothing for the
    /// MuJoCo law).
    pub(super) fn new(law: MuscleLaw, muscles: usize, coordinates: usize) -> Fibers {
        match law {
            MuscleLaw::MuJoCo => Fibers::default(),
            MuscleLaw::Millard2012Rigid | MuscleLaw::Millard2012Elastic => {
                let steps = vec![FiberStep::default(); muscles];
                let held = if law == MuscleLaw::Millard2012Elastic { coordinates } else { 0 };
                Fibers {
                    lengths: vec![0.0; muscles],
                    next_lengths: vec![0.0; muscles],
                    next_steps: steps.clone(),
                    steps,
                    predicted_change: vec![0.0; muscles],
                    held_torques: vec![0.0; held],
                    prediction_error: None,
                    end_weight: 0.5,
                }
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

    /// Predicts every elastic-tendon fibre's step over the coming tick at its musculotendon's
    /// current speed, and the torques the tick holds for the trapezoidal mean of the tendon
    /// force (see the module documentation). Part of evaluating the muscles, after the
    /// tensions; a fibre whose step does not converge is kept for the tick to report.
    pub(super) fn predict_fibers(&mut self) {
        if self.arm.muscle_law != MuscleLaw::Millard2012Elastic || !self.options.muscles {
            return;
        }
        let LawMuscles::Millard(muscles) = &self.arm.law_muscles else { return };
        let dt = self.options.dt;
        let weight = self.tendon_end_weight();
        let fibers = &mut self.fibers;
        fibers.end_weight = weight;
        fibers.held_torques.fill(0.0);
        fibers.prediction_error = None;
        for (m, muscle) in muscles.iter().enumerate() {
            if !self.enabled[m] || muscle.tendon != Tendon::Elastic {
                (fibers.next_steps[m], fibers.predicted_change[m]) = (fibers.steps[m], 0.0);
                continue;
            }
            let change = dt * self.muscle_speeds[m];
            let end = self.lengths[m] + change;
            match muscle.step_fiber(fibers.lengths[m], end, self.activations[m], dt, fibers.steps[m].fiber_velocity) {
                Ok(step) => {
                    let predicted_force = muscle.tendon_force(step.fiber_length, end).0;
                    let held = weight * (predicted_force - self.tensions[m] - muscle.tendon_stiffness_over_step(&step) * change);
                    for (torque, arm) in fibers.held_torques.iter_mut().zip(&self.applied_arms[m]) {
                        *torque += arm * held;
                    }
                    (fibers.next_steps[m], fibers.predicted_change[m]) = (step, change);
                }
                Err(e) => {
                    (fibers.next_steps[m], fibers.predicted_change[m]) = (fibers.steps[m], 0.0);
                    if fibers.prediction_error.is_none() {
                        fibers.prediction_error = Some(format!("muscle `{}`'s fibre (length {} m): {e}", self.arm.paths.names()[m], fibers.lengths[m]));
                    }
                }
            }
        }
    }

    /// The failure of the last prediction, if a fibre's step did not converge.
    pub(super) fn fiber_prediction_error(&self) -> Option<&str> {
        self.fibers.prediction_error.as_deref()
    }

    /// The tendon force's stiffness over the coming tick that the skeleton's implicit step
    /// applies (N/m): the predicted step's, times the prediction's [`Simulation::tendon_end_weight`].
    pub(super) fn elastic_stiffness_over_tick(&self, m: usize) -> f64 {
        let LawMuscles::Millard(muscles) = &self.arm.law_muscles else { return 0.0 };
        self.fibers.end_weight * muscles[m].tendon_stiffness_over_step(&self.fibers.next_steps[m])
    }

    /// The share of the tendon force's change over the coming tick the skeleton's step takes:
    /// ½ where the step integrates the force over the tick (the trapezoidal mean: RK4, Verlet,
    /// implicit Euler), 1 where it balances the forces at the tick's end (a tick taken by
    /// [`Integrator::GeneralizedAlpha`]'s steps, which weigh that end force by `1 − α_f` and
    /// share it out over the steps themselves).
    ///
    /// [`Integrator::GeneralizedAlpha`]: crate::Integrator::GeneralizedAlpha
    pub(super) fn tendon_end_weight(&self) -> f64 {
        if self.options.integrator.balances_at_end(&self.qdot, self.options.dt) {
            1.0
        } else {
            0.5
        }
    }

    /// Moves every elastic-tendon fibre from its predicted step to the musculotendon length the
    /// skeleton's step reached, the skeleton moving from the current coordinates to `next_q`
    /// (see the module documentation), into the next tick's buffers; fails when the
    /// prediction did.
    pub(super) fn step_fibers(&mut self, next_q: &[f64]) -> Result<(), String> {
        if self.arm.muscle_law != MuscleLaw::Millard2012Elastic || !self.options.muscles {
            return Ok(());
        }
        if let Some(e) = &self.fibers.prediction_error {
            return Err(e.clone());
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
            let step = &mut fibers.next_steps[m];
            if !step.clamped {
                step.fiber_length = muscle.clamp_fiber_length(step.fiber_length + step.by_path_length * (path_change - fibers.predicted_change[m]));
                step.fiber_velocity = (step.fiber_length - fibers.lengths[m]) / dt;
            }
            fibers.next_lengths[m] = step.fiber_length;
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
