//! The MuscleForce stage on exact paths ([`super::PathModel::Exact`], and muscles without a
//! reliable fit): OpenSim's wrapping evaluated per muscle on the [`super::PathRefresh`]
//! schedule, carried to first order between evaluations, jumps to non-physiological branches
//! refused.

use super::Simulation;

impl Simulation {
    /// Lengths, speeds, tensions and generalized forces of the muscles not taken from the fit.
    pub(super) fn evaluate_exact_muscles(&mut self) {
        let refresh = self.options.path_refresh;
        let tick = self.evaluations;
        self.evaluations += 1;
        if (0..self.results.len()).all(|m| !self.enabled[m] || self.is_fitted(m)) {
            return; // every muscle that pulls comes from the fit
        }
        let mut due = std::mem::take(&mut self.exact_due);
        due.clear();
        due.extend((0..self.results.len()).map(|m| {
            self.enabled[m]
                && !self.is_fitted(m)
                && match &self.exact_at[m] {
                    None => true,
                    Some((q0, _)) => {
                        refresh.every <= 1
                            || (tick + m).is_multiple_of(refresh.every)
                            || (0..q0.len()).any(|j| self.applied_arms[m][j].abs() > SPANNED && (q0[j] - self.q[j]).abs() > refresh.max_drift)
                    }
                }
        }));
        // Threads pay for their start-up (tens of µs per tick) only when every path is due
        // (spawning for the ~17 paths due in a tick of `sinew bench` gave 774 instead of 2,771
        // steps/s, measured with other builds running on the 2 cores).
        let threads = if due.iter().all(|&d| d) { self.options.path_threads } else { 1 };
        self.arm.paths.evaluate_geometry_where(&self.kinematics, &mut self.results, threads, |m| due[m]);
        let mut arms = std::mem::take(&mut self.exact_arms);
        arms.resize(self.q.len(), 0.0);
        for (m, &is_due) in due.iter().enumerate() {
            if !self.enabled[m] || self.is_fitted(m) {
                continue;
            }
            let carried = self.exact_at[m]
                .as_ref()
                .map(|(q0, length)| length - self.applied_arms[m].iter().zip(q0.iter().zip(&self.q)).map(|(r, (a, b))| r * (b - a)).sum::<f64>());
            let range = self.arm.calibration.parameters[m].length_range;
            let plausible = self.results[m].length > 0.5 * range[0] && self.results[m].length < 1.5 * range[1];
            let jumped = is_due
                && match carried {
                    // A jump is refused unless it persists on a plausible length for a while:
                    // then the path has really moved (a conditional point, a wrap lifting off).
                    Some(carried) => {
                        let step = (self.results[m].length - carried).abs();
                        (step.is_nan() || step > self.options.max_length_jump) && !(plausible && self.refusals[m] >= PERSISTENT_JUMP)
                    }
                    None => !self.results[m].length.is_finite(),
                };
            if jumped {
                self.path_glitches[m] += 1;
                self.refusals[m] += 1;
                if let Some(carried) = carried {
                    // Carry on from here, so the refused branch is not re-tried every tick.
                    self.mark_exact(m, carried);
                }
            } else if is_due {
                self.refusals[m] = 0;
            }
            if is_due && !jumped {
                self.exact_evaluations += 1;
                let geometry = &self.results[m];
                // Moment arms as OpenSim applies a tension: the generalized force of 1 N.
                arms.fill(0.0);
                geometry.add_generalized_forces(&self.kinematics, 1.0, &mut arms);
                let plausible = arms.iter().all(|r| r.abs() <= self.options.max_moment_arm);
                let speed = geometry.lengthening_speed(&self.kinematics, &self.qdot);
                if plausible && speed.is_finite() {
                    self.applied_arms[m].copy_from_slice(&arms);
                    self.muscle_speeds[m] = speed;
                } else {
                    self.path_glitches[m] += 1;
                    self.muscle_speeds[m] = -self.applied_arms[m].iter().zip(&self.qdot).map(|(r, v)| r * v).sum::<f64>();
                }
                self.lengths[m] = geometry.length;
                let length = geometry.length;
                self.mark_exact(m, length);
            } else if let Some(carried) = carried {
                self.lengths[m] = carried;
                self.muscle_speeds[m] = -self.applied_arms[m].iter().zip(&self.qdot).map(|(r, v)| r * v).sum::<f64>();
            }
            self.update_tension(m);
            for (torque, arm) in self.muscle_torques.iter_mut().zip(&self.applied_arms[m]) {
                *torque += arm * self.tensions[m];
            }
        }
        self.exact_due = due;
        self.exact_arms = arms;
    }

    /// Muscle `m`'s length is `length` at the current pose, carried from here (its pose buffer
    /// reused: no allocation after the first).
    fn mark_exact(&mut self, m: usize, length: f64) {
        match &mut self.exact_at[m] {
            Some((q0, l0)) => {
                q0.clone_from(&self.q);
                *l0 = length;
            }
            slot => *slot = Some((self.q.clone(), length)),
        }
    }
}

/// A moment arm above this (m) means the muscle spans the coordinate (one it does not span
/// gives exactly zero: the bodies at both ends of every segment move together).
const SPANNED: f64 = 1e-12;

/// Refused jumps in a row after which a plausible new length is accepted (a path that has
/// really changed, not a passing glitch).
const PERSISTENT_JUMP: usize = 10;
