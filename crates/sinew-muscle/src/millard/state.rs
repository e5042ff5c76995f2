//! A Millard muscle's lengths, velocities and forces at one instant (OpenSim's
//! `calcMuscleLengthInfo`, `calcFiberVelocityInfo` and `calcMuscleDynamicsInfo`).

use super::{Millard2012, MillardError, Tendon, SIGNIFICANT_REAL};

/// Everything OpenSim reports of a Millard muscle at one instant.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct MillardState {
    /// Fibre length l (m).
    pub fiber_length: f64,
    /// l / l0.
    pub norm_fiber_length: f64,
    /// Pennation angle φ (rad).
    pub pennation_angle: f64,
    /// `l·cos φ` (m).
    pub fiber_length_along_tendon: f64,
    /// Tendon length (m).
    pub tendon_length: f64,
    /// Tendon length / slack length − 1.
    pub tendon_strain: f64,
    /// Active force-length multiplier `fal`.
    pub active_force_length_multiplier: f64,
    /// Passive force-length multiplier `fpe`.
    pub passive_force_length_multiplier: f64,
    /// Force-velocity multiplier `fv`.
    pub force_velocity_multiplier: f64,
    /// `dfv/dv̂`, the force-velocity curve's slope at the normalised fibre velocity (0 where
    /// the fibre is clamped).
    pub force_velocity_slope: f64,
    /// Fibre velocity (m/s, lengthening positive).
    pub fiber_velocity: f64,
    /// Fibre velocity / (l0·vmax).
    pub norm_fiber_velocity: f64,
    /// Tendon velocity (m/s).
    pub tendon_velocity: f64,
    /// Activation used (clamped to `[minimum_activation, 1]`).
    pub activation: f64,
    /// `F0·a·fal·fv` (N).
    pub active_fiber_force: f64,
    /// `F0·fpe` (N).
    pub passive_elastic_fiber_force: f64,
    /// `F0·β·v/(l0·vmax)` (N).
    pub passive_damping_fiber_force: f64,
    /// Elastic plus damping (N).
    pub passive_fiber_force: f64,
    /// Active plus passive (N).
    pub fiber_force: f64,
    /// `fiber_force·cos φ` (N).
    pub fiber_force_along_tendon: f64,
    /// The tendon's force (N): `F0·fse` for an elastic tendon, the fibre's along the tendon for
    /// a rigid one. This is the force the musculotendon applies to its path.
    pub tendon_force: f64,
    /// d(fibre force along tendon)/d(fibre length along tendon) (N/m).
    pub fiber_stiffness_along_tendon: f64,
    /// d(tendon force)/d(tendon length) (N/m; infinite for a rigid tendon).
    pub tendon_stiffness: f64,
    /// The fibre is at its minimum length and not lengthening: its velocity and forces are zero.
    pub fiber_clamped: bool,
}

/// The length-level part: fibre geometry and the length multipliers with their slopes.
struct Lengths {
    fiber: f64,
    norm_fiber: f64,
    angle: f64,
    cos: f64,
    sin: f64,
    tendon: f64,
    fal: (f64, f64),
    fpe: (f64, f64),
}

impl Millard2012 {
    fn lengths(&self, fiber_length: f64, mtu_length: f64) -> Lengths {
        let fiber = self.clamp_fiber_length(fiber_length);
        let norm_fiber = fiber / self.optimal_fiber_length;
        let angle = self.pennation.angle(fiber);
        let (sin, cos) = angle.sin_cos();
        Lengths {
            fiber,
            norm_fiber,
            angle,
            cos,
            sin,
            tendon: mtu_length - fiber * cos,
            fal: self.active_force_length.value_and_slope(norm_fiber),
            fpe: self.fiber_force_length.value_and_slope(norm_fiber),
        }
    }

    /// The muscle with a rigid tendon at musculotendon length `mtu_length` (m), lengthening at
    /// `mtu_speed` (m/s), at `activation`: the fibre spans what the slack tendon leaves, and
    /// moves with the musculotendon (at rest when the tendon would be slack).
    pub fn rigid(&self, mtu_length: f64, mtu_speed: f64, activation: f64) -> MillardState {
        let lengths = self.lengths(self.pennation.fiber_length(mtu_length, self.tendon_slack_length), mtu_length);
        let (velocity, fv) = if lengths.tendon < self.tendon_slack_length - SIGNIFICANT_REAL {
            (0.0, self.force_velocity.value_and_slope(0.0))
        } else {
            let velocity = mtu_speed * lengths.cos;
            (velocity, self.force_velocity.value_and_slope(velocity / self.velocity_unit()))
        };
        self.finish(&lengths, velocity, fv, mtu_speed, activation, None)
    }

    /// The muscle with an elastic tendon whose fibre is `fiber_length` long (m, the state; raised
    /// to the minimum), at musculotendon length `mtu_length` lengthening at `mtu_speed`, at
    /// `activation`. The fibre velocity is the one that balances fibre and tendon forces: a
    /// Newton solve with the damper (OpenSim's `calcDampedNormFiberVelocity`), or the inverse
    /// force-velocity curve without it.
    pub fn elastic(&self, fiber_length: f64, mtu_length: f64, mtu_speed: f64, activation: f64) -> Result<MillardState, MillardError> {
        self.elastic_from(fiber_length, mtu_length, mtu_speed, activation, None)
    }

    /// [`Self::elastic`], the damped velocity solve started from `norm_velocity_guess` (a
    /// normalised fibre velocity, e.g. the last tick's) instead of OpenSim's undamped estimate
    /// (`None`). The root is the same (the balance is monotone in the velocity), found to the
    /// same tolerance, in fewer curve evaluations when the guess is close.
    pub fn elastic_from(
        &self,
        fiber_length: f64,
        mtu_length: f64,
        mtu_speed: f64,
        activation: f64,
        norm_velocity_guess: Option<f64>,
    ) -> Result<MillardState, MillardError> {
        let lengths = self.lengths(fiber_length, mtu_length);
        let fse = self.tendon_force_length.value_and_slope(lengths.tendon / self.tendon_slack_length);
        let a = self.clamp_activation(activation);
        let (norm_velocity, fv) = if self.is_damped() {
            self.damped_norm_fiber_velocity(a, lengths.fal.0, lengths.fpe.0, fse.0, lengths.cos, norm_velocity_guess)?
        } else {
            if lengths.cos <= SIGNIFICANT_REAL || a <= SIGNIFICANT_REAL || lengths.fal.0 <= SIGNIFICANT_REAL {
                return Err(MillardError::NoConvergence("the undamped elastic-tendon model is singular at zero activation, fal or cos(pennation)".into()));
            }
            let fv = (fse.0 / lengths.cos - lengths.fpe.0) / (a * lengths.fal.0);
            let norm_velocity = self.force_velocity_inverse.value(fv);
            (norm_velocity, (fv, self.force_velocity.value_and_slope(norm_velocity).1))
        };
        Ok(self.finish(&lengths, norm_velocity * self.velocity_unit(), fv, mtu_speed, activation, Some(fse)))
    }

    /// `l0·vmax` (m/s): the unit of normalised fibre velocity.
    pub fn velocity_unit(&self) -> f64 {
        self.optimal_fiber_length * self.max_contraction_velocity
    }

    /// The velocity and force levels, from the lengths, the fibre velocity and its `fv` with
    /// `dfv/dv̂`; `fse` is the tendon curve's value and slope (elastic) or `None` (rigid).
    fn finish(&self, l: &Lengths, velocity: f64, fv: (f64, f64), mtu_speed: f64, activation: f64, fse: Option<(f64, f64)>) -> MillardState {
        let f0 = self.max_isometric_force;
        let mut velocity = velocity;
        let (mut fv, mut fv_slope) = fv;
        let clamped = (l.fiber <= self.minimum_fiber_length && velocity <= 0.0) || l.fiber < self.minimum_fiber_length;
        let tendon_velocity = match fse {
            _ if clamped => mtu_speed,
            Some(_) => {
                let angular = self.pennation.angular_velocity(l.sin / l.cos, l.fiber, velocity);
                mtu_speed - velocity * l.cos + l.fiber * l.sin * angular
            }
            None => 0.0,
        };
        if clamped {
            velocity = 0.0;
            fv = 1.0;
            fv_slope = 0.0;
        }
        let norm_velocity = velocity / self.velocity_unit();
        let a = self.clamp_activation(activation);
        let mut state = MillardState {
            fiber_length: l.fiber,
            norm_fiber_length: l.norm_fiber,
            pennation_angle: l.angle,
            fiber_length_along_tendon: l.fiber * l.cos,
            tendon_length: l.tendon,
            tendon_strain: l.tendon / self.tendon_slack_length - 1.0,
            active_force_length_multiplier: l.fal.0,
            passive_force_length_multiplier: l.fpe.0,
            force_velocity_multiplier: fv,
            force_velocity_slope: fv_slope,
            fiber_velocity: velocity,
            norm_fiber_velocity: norm_velocity,
            tendon_velocity,
            activation: a,
            fiber_clamped: clamped,
            ..MillardState::default()
        };
        if !clamped {
            let active = f0 * a * l.fal.0 * fv;
            let elastic = f0 * l.fpe.0;
            let mut damping = f0 * self.fiber_damping * norm_velocity;
            let mut fiber = active + elastic + damping;
            // A rigid tendon cannot push: the damper saturates so the fibre only pulls.
            if fse.is_none() && fiber < 0.0 {
                fiber = 0.0;
                damping = -active - elastic;
            }
            let stiffness = f0 * (a * l.fal.1 * fv + l.fpe.1) / self.optimal_fiber_length;
            let angle_slope = self.pennation.angle_slope(l.fiber);
            let along_slope = stiffness * l.cos - fiber * l.sin * angle_slope;
            state.active_fiber_force = active;
            state.passive_elastic_fiber_force = elastic;
            state.passive_damping_fiber_force = damping;
            state.passive_fiber_force = elastic + damping;
            state.fiber_force = fiber;
            state.fiber_force_along_tendon = fiber * l.cos;
            state.fiber_stiffness_along_tendon = along_slope / (l.cos - l.fiber * l.sin * angle_slope);
        }
        match fse {
            Some((value, slope)) => {
                state.tendon_force = f0 * value;
                state.tendon_stiffness = if clamped { 0.0 } else { slope * f0 / self.tendon_slack_length };
            }
            None => {
                state.tendon_force = state.fiber_force_along_tendon;
                state.tendon_stiffness = f64::INFINITY;
            }
        }
        state
    }

    /// The normalised fibre velocity, and its `fv` with `dfv/dv̂`, at which the damped fibre's
    /// force along the tendon equals the tendon's: Newton on `F0·(a·fal·fv(v) + fpe + β·v)·cos φ
    /// = F0·fse`, started from `guess` or else from the undamped solution through the inverse
    /// force-velocity curve (OpenSim's `calcDampedNormFiberVelocity`: tolerance 1e-10·F0, at
    /// most 20 steps).
    pub(crate) fn damped_norm_fiber_velocity(
        &self,
        a: f64,
        fal: f64,
        fpe: f64,
        fse: f64,
        cos: f64,
        guess: Option<f64>,
    ) -> Result<(f64, (f64, f64)), MillardError> {
        let f0 = self.max_isometric_force;
        let beta = self.fiber_damping;
        let tolerance = (1e-10 * f0).max(SIGNIFICANT_REAL * 100.0);
        let mut v = match guess {
            Some(v) if v.is_finite() => v.clamp(-1.0, 1.0),
            _ => {
                let undamped = (fse / cos.max(0.01) - fpe) / (a.max(0.01) * fal.max(0.01));
                self.force_velocity_inverse.value(undamped).clamp(-1.0, 1.0)
            }
        };
        let mut fv = 1.0;
        for _ in 0..20 {
            let (value, slope) = self.force_velocity.value_and_slope(v);
            fv = value;
            let error = f0 * (a * fal * fv + fpe + beta * v) * cos - fse * f0;
            if error.abs() <= tolerance {
                return Ok((v, (fv, slope)));
            }
            let derivative = f0 * (a * fal * slope + beta) * cos;
            if derivative.abs() > SIGNIFICANT_REAL {
                v -= error / derivative;
            } else {
                // Rank lost (cannot happen with β > 0 and fv increasing): nudge and retry.
                v += 0.05;
            }
        }
        Err(MillardError::NoConvergence(format!("damped fibre velocity at fal {fal}, fpe {fpe}, fse {fse}, activation {a}; last fv {fv}")))
    }

    /// The muscle at `fiber_length` (elastic tendon) or at `mtu_length` alone (rigid), by the
    /// tendon it was built for.
    pub fn state(&self, fiber_length: f64, mtu_length: f64, mtu_speed: f64, activation: f64) -> Result<MillardState, MillardError> {
        match self.tendon {
            Tendon::Rigid => Ok(self.rigid(mtu_length, mtu_speed, activation)),
            Tendon::Elastic => self.elastic(fiber_length, mtu_length, mtu_speed, activation),
        }
    }
}
