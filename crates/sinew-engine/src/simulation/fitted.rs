//! The MuscleForce stage on fitted paths ([`sinew_path::fit`]): every muscle's length and
//! moment arms from its polynomial at every tick, no exact wrapping in the loop.

use super::muscle_law::LawMuscles;
use super::Simulation;
use sinew_path::PathGeometry;

impl Simulation {
    /// Whether muscle `m`'s length and moment arms come from the path fit (see
    /// [`super::PathModel`]); otherwise they come from exact wrapping.
    pub fn is_fitted(&self, m: usize) -> bool {
        self.options.path_model == super::PathModel::Fitted && self.arm.fitted.as_ref().is_some_and(|f| f.is_reliable(m))
    }

    /// Lengths, speeds, tensions and generalized forces of the fitted muscles at the current
    /// pose: each group of muscles evaluated where [`super::SimulationOptions::fitted_max_drift`]
    /// says it is due, the others carried to first order from their last evaluation.
    pub(super) fn evaluate_fitted_muscles(&mut self) {
        let Some(fit) = self.arm.fitted.clone() else { return };
        if self.options.path_model != super::PathModel::Fitted {
            return;
        }
        let n = self.q.len();
        if std::mem::take(&mut self.fitted_poses_stale) {
            self.forget_fitted_poses();
        }
        let drift = self.options.fitted_max_drift.max(0.0);
        // Due: any coordinate moved by more than the drift (NaN: never evaluated).
        let q = &self.q;
        let due = |g: usize, at: &[f64]| fit.group_coordinates(g).iter().zip(at).any(|(&c, &x)| x.is_nan() || (q[c] - x).abs() > drift);
        let mut groups_due = std::mem::take(&mut self.fitted_groups_due);
        groups_due.clear();
        groups_due.extend((0..fit.group_count()).map(|g| due(g, &self.fitted_at[g])));
        let enabled = &self.enabled;
        fit.evaluate_groups_where(&self.q, &mut self.fitted_state, |g| groups_due[g], |m| enabled[m] && fit.is_reliable(m));
        for (g, at) in self.fitted_at.iter_mut().enumerate() {
            if groups_due[g] {
                for (x, &c) in at.iter_mut().zip(fit.group_coordinates(g)) {
                    *x = self.q[c];
                }
            }
        }
        // Under the MuJoCo law the tensions come all at once, four muscles to a register.
        let together = matches!(self.arm.law_muscles, LawMuscles::MuJoCo);
        let every = (0..self.lengths.len()).all(|m| self.enabled[m] && fit.is_reliable(m));
        if every {
            // One copy of them all (one per muscle was a library call each).
            self.applied_arms.values.copy_from_slice(&self.fitted_state.moment_arms);
        }
        for m in 0..self.lengths.len() {
            if !self.enabled[m] || !fit.is_reliable(m) {
                continue;
            }
            let g = fit.muscle_group(m);
            let arms = &self.fitted_state.moment_arms[m * n..(m + 1) * n];
            if !every {
                self.applied_arms[m].copy_from_slice(arms);
            }
            self.lengths[m] = self.fitted_state.lengths[m];
            if !groups_due[g] {
                // l(q) ≈ l(q₀) − r(q₀)·(q − q₀) since the group's last evaluation.
                for (&c, &x) in fit.group_coordinates(g).iter().zip(&self.fitted_at[g]) {
                    self.lengths[m] -= arms[c] * (self.q[c] - x);
                }
            }
            self.muscle_speeds[m] = -arms.iter().zip(&self.qdot).map(|(r, v)| r * v).sum::<f64>();
            if !together {
                self.update_tension(m);
            }
        }
        if together {
            self.arm.prepared_together.tensions_and_slopes(&self.lengths, &self.muscle_speeds, &self.activations, &mut self.law_outputs);
        }
        // The torques coordinate by coordinate, each a sum in a register over the muscles in
        // order (the muscles not taken here adding zero): the same sums as muscle by muscle.
        for m in 0..self.lengths.len() {
            self.taken_tensions[m] = 0.0;
            if !self.enabled[m] || !fit.is_reliable(m) {
                continue;
            }
            if together {
                let (tension, by_length, by_speed) = self.law_outputs[m];
                self.tensions[m] = tension;
                self.tension_slopes[m] = (by_length, by_speed);
            }
            self.taken_tensions[m] = self.tensions[m];
        }
        add_torques(&self.fitted_state.moment_arms, &self.taken_tensions, &mut self.muscle_torques);
        self.fitted_groups_due = groups_due;
    }

    /// Marks every group of fitted muscles due at the next evaluation (a muscle enabled again,
    /// a new fit).
    pub(super) fn forget_fitted_poses(&mut self) {
        for at in &mut self.fitted_at {
            at.fill(f64::NAN);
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
        self.fitted_at = (0..fit.group_count()).map(|g| vec![f64::NAN; fit.group_coordinates(g).len()]).collect();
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

/// `torques[j] += Σ_m arms[m · n + j] · tensions[m]` (`n = torques.len()`), each sum taken over
/// the muscles in order from zero, four coordinates at a time (four sums in one register, so
/// that no sum waits on another; the last four overlapping the ones before when `n` is not a
/// multiple of four).
fn add_torques(arms: &[f64], tensions: &[f64], torques: &mut [f64]) {
    let n = torques.len();
    let sums = |first: usize| {
        let mut sums = [0.0; 4];
        for (m, &tension) in tensions.iter().enumerate() {
            let row = &arms[m * n + first..m * n + first + 4];
            for k in 0..4 {
                sums[k] += row[k] * tension;
            }
        }
        sums
    };
    if n < 4 {
        for (j, torque) in torques.iter_mut().enumerate() {
            *torque += tensions.iter().enumerate().fold(0.0, |sum, (m, &tension)| sum + arms[m * n + j] * tension);
        }
        return;
    }
    let mut first = 0;
    while first < n {
        let start = first.min(n - 4);
        let block = sums(start);
        for j in first..start + 4 {
            torques[j] += block[j - start];
        }
        first = start + 4;
    }
}
