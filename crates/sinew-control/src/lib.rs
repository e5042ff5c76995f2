//! Muscle controllers: from each muscle's current and target musculotendon length to an
//! excitation in [0, 1].
//!
//! [`LengthPid`] is the article's controller (its Eqs. 11-14): with the length error
//! `e = l_mt − l_T` (positive when the muscle is longer than it should be, so it must pull),
//! `u = clamp(Kp·e + Ki·∫e dt + Kd·de/dt, 0, 1)`, defaults Kp 50, Kd 100, Ki 0.01 (per metre).
//!
//! [`StaticOptimization`] is the inner solve of a computed-muscle controller: once per tick the
//! least-effort activations (within what each can reach in the tick) that produce the desired
//! joint torques, with penalised reserve torques for what they cannot (see
//! [`static_optimization`]).

#![warn(missing_docs)]

pub mod static_optimization;

pub use static_optimization::{SoError, SoProblem, SoSolution, SoStats, StaticOptimization};

use serde::{Deserialize, Serialize};

/// A controller of `n` muscles, stepped at the dynamics rate.
pub trait Controller {
    /// Excitations (in [0, 1]) into `excitations` for the muscles' current lengths `lengths`
    /// and target lengths `targets` (m), after a step of `dt` seconds.
    fn excite(&mut self, lengths: &[f64], targets: &[f64], dt: f64, excitations: &mut [f64]);

    /// Forgets the past (integrals, previous errors).
    fn reset(&mut self);
}

/// Gains of the length PID (per metre of length error, per metre-second, per metre per second).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct PidGains {
    /// Proportional gain (1/m).
    pub kp: f64,
    /// Integral gain (1/(m s)).
    pub ki: f64,
    /// Derivative gain (s/m).
    pub kd: f64,
}

impl Default for PidGains {
    /// The article's gains: Kp 50, Ki 0.01, Kd 100.
    fn default() -> Self {
        PidGains { kp: 50.0, ki: 0.01, kd: 100.0 }
    }
}

/// The article's PID on musculotendon length error, one channel per muscle.
///
/// The derivative is the backward difference of the error between steps (zero on a channel's
/// first step, so a new target does not kick). Anti-windup by conditional integration: the
/// integral only accumulates while the output is not saturated in the direction the error
/// pushes it, so a muscle held at 0 or 1 does not store up error it must later unwind. A
/// non-finite length or target leaves that channel's excitation and state as they were (and is
/// counted in [`LengthPid::rejected`]).
#[derive(Clone, Debug, PartialEq)]
pub struct LengthPid {
    /// The gains (shared by every muscle).
    pub gains: PidGains,
    integral: Vec<f64>,
    previous: Vec<Option<f64>>,
    last: Vec<f64>,
    /// How many channel updates were rejected for non-finite input.
    pub rejected: usize,
}

impl LengthPid {
    /// A controller of `muscles` channels with `gains`.
    pub fn new(muscles: usize, gains: PidGains) -> LengthPid {
        LengthPid { gains, integral: vec![0.0; muscles], previous: vec![None; muscles], last: vec![0.0; muscles], rejected: 0 }
    }
}

impl Controller for LengthPid {
    fn excite(&mut self, lengths: &[f64], targets: &[f64], dt: f64, excitations: &mut [f64]) {
        let PidGains { kp, ki, kd } = self.gains;
        for m in 0..self.integral.len() {
            let error = lengths[m] - targets[m];
            if !error.is_finite() || dt.is_nan() || dt <= 0.0 {
                self.rejected += 1;
                excitations[m] = self.last[m];
                continue;
            }
            let rate = self.previous[m].map_or(0.0, |previous| (error - previous) / dt);
            let trial_integral = self.integral[m] + error * dt;
            let raw = kp * error + ki * trial_integral + kd * rate;
            let output = raw.clamp(0.0, 1.0);
            // Conditional integration: keep the new integral unless saturation would grow it.
            let winding_up = (raw > 1.0 && error > 0.0) || (raw < 0.0 && error < 0.0);
            if !winding_up {
                self.integral[m] = trial_integral;
            }
            self.previous[m] = Some(error);
            self.last[m] = output;
            excitations[m] = output;
        }
    }

    fn reset(&mut self) {
        self.integral.fill(0.0);
        self.previous.fill(None);
        self.last.fill(0.0);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn proportional_integral_and_derivative_terms_add_up() {
        // A ramping error e(t) = 1 mm + 2 mm/s · t, stepped at 1 ms: after k steps,
        // u = Kp·e_k + Ki·Σ e_i·dt + Kd·(e_k − e_{k−1})/dt, computed by hand.
        let mut pid = LengthPid::new(1, PidGains { kp: 50.0, ki: 0.5, kd: 0.1 });
        let (dt, mut u) = (1e-3, [0.0]);
        let mut sum = 0.0;
        for k in 0..5 {
            let e = 1e-3 + 2e-3 * k as f64 * dt;
            sum += e * dt;
            pid.excite(&[0.3 + e], &[0.3], dt, &mut u);
            let rate = if k == 0 { 0.0 } else { 2e-3 };
            let expected = 50.0 * e + 0.5 * sum + 0.1 * rate;
            assert!((u[0] - expected).abs() < 1e-12, "step {k}: {} vs {expected}", u[0]);
        }
    }

    #[test]
    fn output_is_clamped_and_the_integral_does_not_wind_up() {
        let mut pid = LengthPid::new(1, PidGains { kp: 50.0, ki: 10.0, kd: 0.0 });
        let mut u = [0.0];
        // 10 cm too long for a second: saturated at 1 throughout, integral frozen.
        for _ in 0..1000 {
            pid.excite(&[0.4], &[0.3], 1e-3, &mut u);
            assert_eq!(u[0], 1.0);
        }
        // Every step was saturated, so nothing was integrated: exactly on target the output is
        // 0 at once, with no stored windup to unwind.
        pid.excite(&[0.3], &[0.3], 1e-3, &mut u);
        assert_eq!(u[0], 0.0);
        // Too short: a muscle cannot push; excitation 0.
        pid.excite(&[0.2], &[0.3], 1e-3, &mut u);
        assert_eq!(u[0], 0.0);
    }

    #[test]
    fn non_finite_input_keeps_the_last_excitation() {
        let mut pid = LengthPid::new(2, PidGains::default());
        let mut u = [0.0; 2];
        pid.excite(&[0.305, 0.2], &[0.3, 0.2], 1e-3, &mut u);
        let before = u;
        pid.excite(&[f64::NAN, 0.2], &[0.3, f64::INFINITY], 1e-3, &mut u);
        assert_eq!(u, before);
        assert_eq!(pid.rejected, 2);
    }

    #[test]
    fn defaults_are_the_articles() {
        assert_eq!(PidGains::default(), PidGains { kp: 50.0, ki: 0.01, kd: 100.0 });
    }
}
