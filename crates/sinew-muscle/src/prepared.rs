//! [`crate::tension_and_slopes`] with every division of a muscle's constants done once: the
//! engine's MuscleForce stage evaluates 50 muscles a tick, and their ten divisions each (the
//! normalisations and the curves' piece widths) were its largest cost. The same formulas with
//! reciprocals multiplied in: within a few roundings of [`crate::tension_and_slopes`]
//! (`tests/prepared.rs`).

use crate::{MuscleParameters, MIN_VALUE};

/// One muscle's curve constants, from its [`MuscleParameters`].
#[derive(Clone, Debug, PartialEq)]
pub struct PreparedMuscle {
    pub(crate) peak_force: f64,
    pub(crate) range_start: f64,
    pub(crate) length_start: f64,
    /// `1 / max(L0, MIN_VALUE)`.
    pub(crate) per_optimal: f64,
    /// `1 / max(L0·vmax, MIN_VALUE)` (the gain's speed) and `1 / max(max(L0, MIN)·vmax, MIN)`
    /// (the slopes'), equal unless `L0` is below `MIN_VALUE`.
    pub(crate) per_gain_speed: f64,
    pub(crate) per_speed_scale: f64,
    pub(crate) lmin: f64,
    pub(crate) lmax: f64,
    /// The active curve's knots `(lmin + 1)/2`, `(1 + lmax)/2` and its pieces' reciprocal widths.
    pub(crate) low_knot: f64,
    pub(crate) high_knot: f64,
    pub(crate) per_width: [f64; 4],
    pub(crate) fpmax: f64,
    pub(crate) fvmax: f64,
    /// `fvmax − 1` and its reciprocal.
    pub(crate) lengthening: f64,
    pub(crate) per_lengthening: f64,
}

impl PreparedMuscle {
    /// The constants of `p`.
    pub fn new(p: &MuscleParameters) -> PreparedMuscle {
        let optimal_length = p.optimal_length();
        let optimal = optimal_length.max(MIN_VALUE);
        let (low_knot, high_knot) = (0.5 * (p.lmin + 1.0), 0.5 * (1.0 + p.lmax));
        let widths = [low_knot - p.lmin, 1.0 - low_knot, high_knot - 1.0, p.lmax - high_knot];
        let lengthening = p.fvmax - 1.0;
        PreparedMuscle {
            peak_force: p.peak_force(),
            range_start: p.range[0],
            length_start: p.length_range[0],
            per_optimal: 1.0 / optimal,
            per_gain_speed: 1.0 / (optimal_length * p.vmax).max(MIN_VALUE),
            per_speed_scale: 1.0 / (optimal * p.vmax).max(MIN_VALUE),
            lmin: p.lmin,
            lmax: p.lmax,
            low_knot,
            high_knot,
            per_width: widths.map(|w| 1.0 / w.max(MIN_VALUE)),
            fpmax: p.fpmax,
            fvmax: p.fvmax,
            lengthening,
            per_lengthening: 1.0 / lengthening.max(MIN_VALUE),
        }
    }

    /// The active force-length multiplier and its slope at normalised length `l`.
    fn active(&self, l: f64) -> (f64, f64) {
        if !(self.lmin <= l && l <= self.lmax) {
            return (0.0, 0.0);
        }
        let w = &self.per_width;
        if l <= self.low_knot {
            let x = (l - self.lmin) * w[0];
            (0.5 * x * x, x * w[0])
        } else if l <= 1.0 {
            let x = (1.0 - l) * w[1];
            (1.0 - 0.5 * x * x, x * w[1])
        } else if l <= self.high_knot {
            let x = (l - 1.0) * w[2];
            (1.0 - 0.5 * x * x, -x * w[2])
        } else {
            let x = (self.lmax - l) * w[3];
            (0.5 * x * x, -x * w[3])
        }
    }

    /// The passive multiplier and its slope at normalised length `l`.
    fn passive(&self, l: f64) -> (f64, f64) {
        let per_width = self.per_width[2];
        if l <= 1.0 {
            (0.0, 0.0)
        } else if l <= self.high_knot {
            let x = (l - 1.0) * per_width;
            (self.fpmax * 0.5 * x * x, self.fpmax * x * per_width)
        } else {
            let x = (l - self.high_knot) * per_width;
            (self.fpmax * (0.5 + x), self.fpmax * per_width)
        }
    }

    /// The force-velocity multiplier at normalised speed `v`.
    fn velocity(&self, v: f64) -> f64 {
        let y = self.lengthening;
        if v <= -1.0 {
            0.0
        } else if v <= 0.0 {
            (v + 1.0) * (v + 1.0)
        } else if v <= y {
            self.fvmax - (y - v) * (y - v) * self.per_lengthening
        } else {
            self.fvmax
        }
    }

    /// Its slope.
    fn velocity_slope(&self, v: f64) -> f64 {
        let y = self.lengthening;
        if v <= -1.0 {
            0.0
        } else if v <= 0.0 {
            2.0 * (v + 1.0)
        } else if v <= y {
            2.0 * (y - v) * self.per_lengthening
        } else {
            0.0
        }
    }

    /// As [`crate::tension_and_slopes`]: `(T` in N, `∂T/∂l` in N/m, `∂T/∂l̇` in N s/m`)` at
    /// actuator `length` (m), `velocity` (m/s) and `activation`.
    pub fn tension_and_slopes(&self, length: f64, velocity: f64, activation: f64) -> (f64, f64, f64) {
        let l = self.range_start + (length - self.length_start) * self.per_optimal;
        let (fl, fl_slope) = self.active(l);
        let (fp, fp_slope) = self.passive(l);
        let gain_speed = velocity * self.per_gain_speed;
        let v = velocity * self.per_speed_scale;
        let gain_fv = self.velocity(gain_speed);
        let fv = if v.to_bits() == gain_speed.to_bits() { gain_fv } else { self.velocity(v) };
        let force = self.peak_force;
        let tension = force * fl * gain_fv * activation + force * fp;
        let by_length = force * (fl_slope * fv * activation + fp_slope) * self.per_optimal;
        let by_speed = force * fl * self.velocity_slope(v) * activation * self.per_speed_scale;
        (tension, by_length, by_speed)
    }
}
