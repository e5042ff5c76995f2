//! OpenSim's `MuscleFixedWidthPennationModel`: the fibres keep a constant thickness
//! `h = l0·sin φ0`, so `l·sin φ = h`, up to a maximum pennation angle (which sets the shortest
//! fibre, `h / sin φmax`).

use super::MillardError;

/// The constant-thickness pennation model of one muscle.
#[derive(Clone, Debug, PartialEq)]
pub struct FixedWidthPennation {
    /// Pennation angle at the optimal fibre length φ0 (rad).
    pennation_at_optimal: f64,
    /// Largest pennation angle φmax (rad).
    maximum_pennation_angle: f64,
    /// `h = l0·sin φ0` (m).
    height: f64,
    /// `sin φmax`.
    maximum_sin: f64,
    /// `cos φmax`.
    maximum_cos: f64,
    /// `h / sin φmax`, or 1% of `l0` when φmax is zero (m).
    minimum_fiber_length: f64,
    /// `minimum_fiber_length · cos φmax` (m).
    minimum_fiber_length_along_tendon: f64,
}

impl FixedWidthPennation {
    /// The model for optimal fibre length `l0` (m), pennation `φ0` there and maximum `φmax` (rad).
    pub fn new(optimal_fiber_length: f64, pennation_at_optimal: f64, maximum_pennation_angle: f64) -> Result<Self, MillardError> {
        let significant = f64::EPSILON.powf(0.875);
        if optimal_fiber_length <= 0.0 {
            return Err(MillardError::parameter(format!("optimal fibre length {optimal_fiber_length} must be positive")));
        }
        if !(0.0..=std::f64::consts::FRAC_PI_2 - significant).contains(&pennation_at_optimal) {
            return Err(MillardError::parameter(format!("pennation at optimal {pennation_at_optimal} is not in [0, π/2)")));
        }
        if !(0.0..=std::f64::consts::FRAC_PI_2).contains(&maximum_pennation_angle) {
            return Err(MillardError::parameter(format!("maximum pennation angle {maximum_pennation_angle} is not in [0, π/2]")));
        }
        let height = optimal_fiber_length * pennation_at_optimal.sin();
        let (maximum_sin, maximum_cos) = maximum_pennation_angle.sin_cos();
        let minimum_fiber_length = if maximum_pennation_angle > significant { height / maximum_sin } else { 0.01 * optimal_fiber_length };
        Ok(FixedWidthPennation {
            pennation_at_optimal,
            maximum_pennation_angle,
            height,
            maximum_sin,
            maximum_cos,
            minimum_fiber_length,
            minimum_fiber_length_along_tendon: minimum_fiber_length * maximum_cos,
        })
    }

    /// The shortest fibre the pennation model allows (m).
    pub fn minimum_fiber_length(&self) -> f64 {
        self.minimum_fiber_length
    }

    /// The pennation angle φ (rad) of a fibre of length `l`: `asin(h / l)`, capped at φmax;
    /// exactly 0 for an unpennated muscle.
    pub fn angle(&self, fiber_length: f64) -> f64 {
        if self.pennation_at_optimal <= f64::EPSILON {
            return 0.0;
        }
        if fiber_length > self.minimum_fiber_length {
            let sin = self.height / fiber_length;
            if sin < self.maximum_sin {
                return sin.asin();
            }
        }
        self.maximum_pennation_angle
    }

    /// `(sin φ, cos φ)` of a fibre of length `l` without the angle itself: `(h/l, √(1 − (h/l)²))`,
    /// `(sin φmax, cos φmax)` where [`Self::angle`] caps it, `(0, 1)` for an unpennated muscle
    /// (equal to `angle(l).sin_cos()` within an ulp, without its `asin`, `sin` and `cos`).
    #[inline]
    pub fn sin_cos(&self, fiber_length: f64) -> (f64, f64) {
        if self.pennation_at_optimal <= f64::EPSILON {
            return (0.0, 1.0);
        }
        if fiber_length > self.minimum_fiber_length {
            let sin = self.height / fiber_length;
            if sin < self.maximum_sin {
                return (sin, (1.0 - sin * sin).sqrt());
            }
        }
        (self.maximum_sin, self.maximum_cos)
    }

    /// The fibre length when the tendon is `tendon_length` long in a musculotendon of length
    /// `mtu_length`: `√(h² + (lmt − lt)²)`, or the shortest fibre when that leaves too little.
    pub fn fiber_length(&self, mtu_length: f64, tendon_length: f64) -> f64 {
        let along_tendon = mtu_length - tendon_length;
        if along_tendon >= self.minimum_fiber_length_along_tendon {
            (self.height * self.height + along_tendon * along_tendon).sqrt()
        } else {
            self.minimum_fiber_length
        }
    }

    /// `dφ/dl` at fibre length `l`: `−(h/l²) / √(1 − (h/l)²)`.
    pub fn angle_slope(&self, fiber_length: f64) -> f64 {
        let h_over_l = self.height / fiber_length;
        (-h_over_l / fiber_length) / (1.0 - h_over_l * h_over_l).sqrt()
    }

    /// The pennation angle's rate `dφ/dt = −(v/l)·tan φ` (zero for an unpennated muscle).
    pub fn angular_velocity(&self, tan_angle: f64, fiber_length: f64, fiber_velocity: f64) -> f64 {
        if self.pennation_at_optimal > f64::EPSILON {
            -(fiber_velocity / fiber_length) * tan_angle
        } else {
            0.0
        }
    }
}
