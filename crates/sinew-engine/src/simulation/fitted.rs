//! The MuscleForce stage on fitted paths ([`sinew_path::fit`]): every muscle's length and
//! moment arms from its polynomial at every tick, no exact wrapping in the loop.

use super::Simulation;
use sinew_path::PathGeometry;

impl Simulation {
    /// Whether muscle `m`'s length and moment arms come from the path fit (see
    /// [`super::PathModel`]); otherwise they come from exact wrapping.
    pub fn is_fitted(&self, m: usize) -> bool {
        self.options.path_model == super::PathModel::Fitted && self.arm.fitted.as_ref().is_some_and(|f| f.is_reliable(m))
    }

    /// Lengths, speeds, tensions and generalized forces of the fitted muscles at the current pose.
    pub(super) fn evaluate_fitted_muscles(&mut self) {
        let Some(fit) = self.arm.fitted.clone() else { return };
        if self.options.path_model != super::PathModel::Fitted {
            return;
        }
        let n = self.q.len();
        let enabled = &self.enabled;
        fit.evaluate_where(&self.q, &mut self.fitted_state, |m| enabled[m] && fit.is_reliable(m));
        for m in 0..self.lengths.len() {
            if !self.enabled[m] || !fit.is_reliable(m) {
                continue;
            }
            let arms = &self.fitted_state.moment_arms[m * n..(m + 1) * n];
            self.applied_arms[m].copy_from_slice(arms);
            self.lengths[m] = self.fitted_state.lengths[m];
            self.muscle_speeds[m] = -arms.iter().zip(&self.qdot).map(|(r, v)| r * v).sum::<f64>();
            self.update_tension(m);
            for (torque, arm) in self.muscle_torques.iter_mut().zip(&self.applied_arms[m]) {
                *torque += arm * self.tensions[m];
            }
        }
    }

    /// How many muscles take their lengths and moment arms from the path fit (see
    /// [`super::PathModel`]); the others are evaluated exactly.
    pub fn fitted_muscle_count(&self) -> usize {
        (0..self.lengths.len()).filter(|&m| self.is_fitted(m)).count()
    }

    /// The path fit in use (in [`super::PathModel::Fitted`] mode, when the model has one), for
    /// computing lengths consistent with the simulation's, as target lengths must be.
    pub fn path_fit(&self) -> Option<std::sync::Arc<sinew_path::fit::FittedPaths>> {
        (self.options.path_model == super::PathModel::Fitted).then(|| self.arm.fitted.clone()).flatten()
    }

    /// Uses `fit` for this simulation's paths (in [`super::PathModel::Fitted`] mode); it must
    /// have been fitted to this simulation's model.
    pub fn set_path_fit(&mut self, fit: std::sync::Arc<sinew_path::fit::FittedPaths>) -> Result<(), crate::SimulationError> {
        if fit.muscle_count() != self.lengths.len() {
            return Err(crate::SimulationError::BadInput(format!("the path fit has {} muscles, the model {}", fit.muscle_count(), self.lengths.len())));
        }
        self.fitted_state = fit.new_state();
        // The model is shared: this person gets a copy of it with the new fit.
        std::sync::Arc::make_mut(&mut self.arm).fitted = Some(fit);
        Ok(())
    }

    /// Muscle `index`'s path evaluated exactly (OpenSim's wrapping) at the current pose: its
    /// nodes, for drawing, whichever path model drives the dynamics.
    pub fn exact_muscle_path(&self, index: usize) -> PathGeometry {
        let mut geometry = PathGeometry::default();
        self.arm.paths.evaluate_geometry(&self.kinematics, index, &mut geometry);
        geometry
    }
}
