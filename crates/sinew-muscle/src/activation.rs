//! Activation dynamics (the article's Eq. 9; MuJoCo's `mju_muscleDynamics`).

use crate::MIN_VALUE;
use serde::{Deserialize, Serialize};

/// Time constants of activation dynamics.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct ActivationDynamics {
    /// Activation time constant (s) at activation 1/3 (scaled by `0.5 + 1.5·a`).
    pub tau_activation: f64,
    /// Deactivation time constant (s) at activation 1/3 (scaled by `1/(0.5 + 1.5·a)`).
    pub tau_deactivation: f64,
    /// Width of the smooth switch between the two (0: a hard switch on the sign of `u − a`).
    pub smoothing_width: f64,
}

impl Default for ActivationDynamics {
    /// MuJoCo's defaults: 10 ms, 40 ms, hard switch.
    fn default() -> Self {
        ActivationDynamics { tau_activation: 0.01, tau_deactivation: 0.04, smoothing_width: 0.0 }
    }
}

/// `da/dt` for excitation `u` and activation `a`:
/// `(clamp(u) − a) / τ`, with `τ_act = τa·(0.5 + 1.5ā)`, `τ_deact = τd/(0.5 + 1.5ā)`
/// (`ā = clamp(a)` to [0, 1]), `τ = τ_act` when the clamped excitation exceeds `a` and `τ_deact`
/// otherwise, blended by a quintic smoothstep of width `smoothing_width` when that is positive.
pub fn activation_rate(dynamics: &ActivationDynamics, excitation: f64, activation: f64) -> f64 {
    let u = excitation.clamp(0.0, 1.0);
    let a = activation.clamp(0.0, 1.0);
    let tau_act = dynamics.tau_activation * (0.5 + 1.5 * a);
    let tau_deact = dynamics.tau_deactivation / (0.5 + 1.5 * a);
    let difference = u - activation;
    let tau = if dynamics.smoothing_width < MIN_VALUE {
        if difference > 0.0 {
            tau_act
        } else {
            tau_deact
        }
    } else {
        tau_deact + (tau_act - tau_deact) * smoothstep(difference / dynamics.smoothing_width + 0.5)
    };
    difference / tau.max(MIN_VALUE)
}

/// `x³(3x(2x − 5) + 10)` on [0, 1], 0 below, 1 above (MuJoCo's `mju_sigmoid`).
fn smoothstep(x: f64) -> f64 {
    if x <= 0.0 {
        0.0
    } else if x >= 1.0 {
        1.0
    } else {
        x * x * x * (3.0 * x * (2.0 * x - 5.0) + 10.0)
    }
}
