//! Force-length-velocity curves (MuJoCo's `mju_muscleGain` and `mju_muscleBias`).

use crate::MIN_VALUE;
use serde::{Deserialize, Serialize};

/// Parameters of one muscle, MuJoCo's `gainprm`/`biasprm` and the actuator's length range.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct MuscleParameters {
    /// Operating range of normalised fibre length `[r0, r1]` that the actuator's length range
    /// maps onto (MuJoCo's `range`).
    pub range: [f64; 2],
    /// Peak active force (N). Negative: derived as `scale / acc0`, as MuJoCo does.
    pub force: f64,
    /// Force scale used when `force` is negative.
    pub scale: f64,
    /// Lower end of the active force-length curve (normalised length).
    pub lmin: f64,
    /// Upper end of the active force-length curve (normalised length).
    pub lmax: f64,
    /// Maximum shortening velocity, in optimal lengths per second.
    pub vmax: f64,
    /// Passive force at `lmax`, relative to the peak active force.
    pub fpmax: f64,
    /// Force-velocity multiplier at maximal lengthening.
    pub fvmax: f64,
    /// The actuator's length range `[min, max]` (m).
    pub length_range: [f64; 2],
    /// MuJoCo's `acc0` (only used when `force` is negative).
    pub acc0: f64,
}

impl MuscleParameters {
    /// Peak active force (N).
    pub fn peak_force(&self) -> f64 {
        if self.force < 0.0 {
            self.scale / self.acc0.max(MIN_VALUE)
        } else {
            self.force
        }
    }

    /// Optimal length `L0` (m): the length range spread over the operating range.
    pub fn optimal_length(&self) -> f64 {
        (self.length_range[1] - self.length_range[0]) / (self.range[1] - self.range[0]).max(MIN_VALUE)
    }

    /// Normalised length `L = r0 + (length − length_range[0]) / L0`.
    pub fn normalised_length(&self, length: f64) -> f64 {
        self.range[0] + (length - self.length_range[0]) / self.optimal_length().max(MIN_VALUE)
    }
}

/// Active force-length multiplier at normalised length `l`: zero outside `[lmin, lmax]`, four
/// quadratic pieces meeting with zero slope at 1 (value 1) and at the midpoints
/// `(lmin + 1)/2`, `(1 + lmax)/2` (value ½).
pub fn active_force_length(l: f64, lmin: f64, lmax: f64) -> f64 {
    if !(lmin <= l && l <= lmax) {
        return 0.0;
    }
    let a = 0.5 * (lmin + 1.0);
    let b = 0.5 * (1.0 + lmax);
    if l <= a {
        let x = (l - lmin) / (a - lmin).max(MIN_VALUE);
        0.5 * x * x
    } else if l <= 1.0 {
        let x = (1.0 - l) / (1.0 - a).max(MIN_VALUE);
        1.0 - 0.5 * x * x
    } else if l <= b {
        let x = (l - 1.0) / (b - 1.0).max(MIN_VALUE);
        1.0 - 0.5 * x * x
    } else {
        let x = (lmax - l) / (lmax - b).max(MIN_VALUE);
        0.5 * x * x
    }
}

/// Force-velocity multiplier at normalised velocity `v` (optimal lengths per second over
/// `vmax`): 0 at `v ≤ −1`, `(v + 1)²` while shortening, rising to `fvmax` while lengthening.
pub fn force_velocity(v: f64, fvmax: f64) -> f64 {
    let y = fvmax - 1.0;
    if v <= -1.0 {
        0.0
    } else if v <= 0.0 {
        (v + 1.0) * (v + 1.0)
    } else if v <= y {
        fvmax - (y - v) * (y - v) / y.max(MIN_VALUE)
    } else {
        fvmax
    }
}

/// Passive force multiplier at normalised length `l`: zero to 1, quadratic to `(1 + lmax)/2`,
/// where it is `fpmax/2`, linear beyond.
pub fn passive_force_length(l: f64, lmax: f64, fpmax: f64) -> f64 {
    let b = 0.5 * (1.0 + lmax);
    if l <= 1.0 {
        0.0
    } else if l <= b {
        let x = (l - 1.0) / (b - 1.0).max(MIN_VALUE);
        fpmax * 0.5 * x * x
    } else {
        let x = (l - b) / (b - 1.0).max(MIN_VALUE);
        fpmax * (0.5 + x)
    }
}

/// `d FL/dl` of [`active_force_length`] (zero outside `[lmin, lmax]`; at a knot, the slope
/// of the piece the value was taken from).
pub fn active_force_length_slope(l: f64, lmin: f64, lmax: f64) -> f64 {
    if !(lmin <= l && l <= lmax) {
        return 0.0;
    }
    let a = 0.5 * (lmin + 1.0);
    let b = 0.5 * (1.0 + lmax);
    if l <= a {
        let w = (a - lmin).max(MIN_VALUE);
        (l - lmin) / (w * w)
    } else if l <= 1.0 {
        let w = (1.0 - a).max(MIN_VALUE);
        (1.0 - l) / (w * w)
    } else if l <= b {
        let w = (b - 1.0).max(MIN_VALUE);
        -(l - 1.0) / (w * w)
    } else {
        let w = (lmax - b).max(MIN_VALUE);
        -(lmax - l) / (w * w)
    }
}

/// `d FV/dv` of [`force_velocity`].
pub fn force_velocity_slope(v: f64, fvmax: f64) -> f64 {
    let y = fvmax - 1.0;
    if v <= -1.0 {
        0.0
    } else if v <= 0.0 {
        2.0 * (v + 1.0)
    } else if v <= y {
        2.0 * (y - v) / y.max(MIN_VALUE)
    } else {
        0.0
    }
}

/// `d FP/dl` of [`passive_force_length`].
pub fn passive_force_length_slope(l: f64, lmax: f64, fpmax: f64) -> f64 {
    let b = 0.5 * (1.0 + lmax);
    let w = (b - 1.0).max(MIN_VALUE);
    if l <= 1.0 {
        0.0
    } else if l <= b {
        fpmax * (l - 1.0) / (w * w)
    } else {
        fpmax / w
    }
}

/// The slopes of the pulling force [`crate::tension`] at actuator `length` (m), `velocity`
/// (m/s) and `activation`: `(∂T/∂l` in N/m, `∂T/∂l̇` in N s/m`)`, from the curves' own
/// derivatives.
pub fn tension_slopes(p: &MuscleParameters, length: f64, velocity: f64, activation: f64) -> (f64, f64) {
    let optimal = p.optimal_length().max(MIN_VALUE);
    let l = p.normalised_length(length);
    let speed_scale = (optimal * p.vmax).max(MIN_VALUE);
    let v = velocity / speed_scale;
    let force = p.peak_force();
    let (fl, fv) = (active_force_length(l, p.lmin, p.lmax), force_velocity(v, p.fvmax));
    let by_length = force * (active_force_length_slope(l, p.lmin, p.lmax) * fv * activation + passive_force_length_slope(l, p.lmax, p.fpmax)) / optimal;
    let by_speed = force * fl * force_velocity_slope(v, p.fvmax) * activation / speed_scale;
    (by_length, by_speed)
}

/// [`crate::tension`] and [`tension_slopes`] from one evaluation of the parameters and curves:
/// `(T` in N, `∂T/∂l` in N/m, `∂T/∂l̇` in N s/m`)`, the same numbers as the two (every operation
/// as they do it, in their order).
pub fn tension_and_slopes(p: &MuscleParameters, length: f64, velocity: f64, activation: f64) -> (f64, f64, f64) {
    let optimal_length = p.optimal_length();
    let l = p.normalised_length(length);
    let force = p.peak_force();
    let fl = active_force_length(l, p.lmin, p.lmax);
    // The gain's normalised speed, and the slopes' (equal unless the optimal length is below
    // MIN_VALUE).
    let gain_speed = velocity / (optimal_length * p.vmax).max(MIN_VALUE);
    let optimal = optimal_length.max(MIN_VALUE);
    let speed_scale = (optimal * p.vmax).max(MIN_VALUE);
    let v = velocity / speed_scale;
    let gain_fv = force_velocity(gain_speed, p.fvmax);
    let fv = if v.to_bits() == gain_speed.to_bits() { gain_fv } else { force_velocity(v, p.fvmax) };
    let gain = -force * fl * gain_fv;
    let bias = -force * passive_force_length(l, p.lmax, p.fpmax);
    let by_length = force * (active_force_length_slope(l, p.lmin, p.lmax) * fv * activation + passive_force_length_slope(l, p.lmax, p.fpmax)) / optimal;
    let by_speed = force * fl * force_velocity_slope(v, p.fvmax) * activation / speed_scale;
    (-(gain * activation + bias), by_length, by_speed)
}

/// MuJoCo's muscle gain at actuator `length` (m) and `velocity` (m/s): `−F0·FL(L)·FV(V)`,
/// negative (pulling).
pub fn gain(p: &MuscleParameters, length: f64, velocity: f64) -> f64 {
    let optimal = p.optimal_length();
    let l = p.normalised_length(length);
    let v = velocity / (optimal * p.vmax).max(MIN_VALUE);
    -p.peak_force() * active_force_length(l, p.lmin, p.lmax) * force_velocity(v, p.fvmax)
}

/// MuJoCo's muscle bias (the passive force) at actuator `length` (m): `−F0·FP(L)`.
pub fn bias(p: &MuscleParameters, length: f64) -> f64 {
    -p.peak_force() * passive_force_length(p.normalised_length(length), p.lmax, p.fpmax)
}
