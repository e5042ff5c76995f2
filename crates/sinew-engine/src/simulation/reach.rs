//! What a tick's Activation stage can do: the activations reachable within one tick, and the
//! excitation that reaches a chosen one (the inverse of activation dynamics, as OpenSim's CMC
//! uses it to turn the activations static optimisation wants into excitations).

use super::{ActivationModel, Simulation};
use sinew_muscle::activation_rate;

impl Simulation {
    /// The activation of muscle `m` after the next Activation stage, if its excitation were `u`
    /// (the engine's own update: `clamp(a + dt·ȧ(u, a), 0, 1)`).
    pub fn activation_after(&self, m: usize, u: f64) -> f64 {
        let (dt, a) = (self.options.dt, self.activations[m]);
        let dynamics = &self.arm.calibration.activation[m];
        let u = u.clamp(0.0, 1.0);
        let rate = match self.options.activation {
            ActivationModel::MuJoCo => activation_rate(dynamics, u, a),
            ActivationModel::Article => {
                let tau = if u > a { dynamics.tau_activation } else { dynamics.tau_deactivation };
                (u - a) / tau.max(1e-6)
            }
        };
        (a + dt * rate).clamp(0.0, 1.0)
    }

    /// The activations muscle `m` can have after the next Activation stage: `[a(u = 0),
    /// a(u = 1)]` (0 and 0 for a disabled muscle).
    pub fn activation_reach(&self, m: usize) -> [f64; 2] {
        if !self.enabled[m] {
            return [0.0, 0.0];
        }
        [self.activation_after(m, 0.0), self.activation_after(m, 1.0)]
    }

    /// The excitation in [0, 1] that makes muscle `m`'s activation `target` after the next
    /// Activation stage (the nearest end of [`Simulation::activation_reach`] when `target` is
    /// outside it). Closed form for the hard-switched dynamics; bisection on the monotone map
    /// `u ↦ a(u)` when MuJoCo's smooth switch is on.
    pub fn excitation_reaching(&self, m: usize, target: f64) -> f64 {
        let (dt, a) = (self.options.dt, self.activations[m]);
        let dynamics = &self.arm.calibration.activation[m];
        let [low, high] = self.activation_reach(m);
        if target <= low {
            return 0.0;
        }
        if target >= high {
            return 1.0;
        }
        let closed = match self.options.activation {
            ActivationModel::Article => {
                let tau = if target > a { dynamics.tau_activation } else { dynamics.tau_deactivation };
                Some(a + (target - a) * tau.max(1e-6) / dt)
            }
            ActivationModel::MuJoCo if dynamics.smoothing_width < sinew_muscle::MIN_VALUE => {
                let ac = a.clamp(0.0, 1.0);
                let tau = if target > a { dynamics.tau_activation * (0.5 + 1.5 * ac) } else { dynamics.tau_deactivation / (0.5 + 1.5 * ac) };
                Some(a + (target - a) * tau.max(sinew_muscle::MIN_VALUE) / dt)
            }
            ActivationModel::MuJoCo => None,
        };
        if let Some(u) = closed {
            return u.clamp(0.0, 1.0);
        }
        let (mut lo, mut hi) = (0.0, 1.0);
        for _ in 0..48 {
            let mid = 0.5 * (lo + hi);
            if self.activation_after(m, mid) < target {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        0.5 * (lo + hi)
    }

    /// Muscle `m`'s pulling force per unit activation and its passive force (N, both ≥ 0 where
    /// the curves are) at its current length and at the lengthening speed the current
    /// coordinate speeds give, `l̇ = −r·q̇`: the tension is `active·a + passive`.
    pub fn force_components(&self, m: usize) -> (f64, f64) {
        if !self.enabled[m] {
            return (0.0, 0.0);
        }
        let speed = -self.applied_arms[m].iter().zip(&self.qdot).map(|(r, v)| r * v).sum::<f64>();
        self.law_components(m, self.lengths[m], speed)
    }

    /// The coordinate-limit springs' generalized forces at the current state (N m), added to
    /// `tau` (nothing when limits are off).
    pub fn add_limit_torques(&self, tau: &mut [f64]) {
        if self.options.limits {
            self.arm.limits.add_generalized_forces(&self.kinematics, &self.qdot, tau);
        }
    }
}
