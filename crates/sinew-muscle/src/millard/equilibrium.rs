//! The static equilibrium of an elastic-tendon Millard muscle: the fibre length at which the
//! fibre's force along the tendon equals the tendon's (OpenSim's `estimateMuscleFiberState`,
//! which `computeInitialFiberEquilibrium` and `Model::equilibrateMuscles` call).

use super::{Millard2012, MillardError, MillardState, Tendon, SIGNIFICANT_REAL};

/// How hard the equilibrium Newton iteration works.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct EquilibriumSettings {
    /// Stop when |fibre force along tendon − tendon force| is below this fraction of F0
    /// (OpenSim's `computeFiberEquilibrium`: 1e-8).
    pub force_tolerance: f64,
    /// Newton iterations before giving up (OpenSim: 200).
    pub max_iterations: usize,
}

impl Default for EquilibriumSettings {
    /// OpenSim 4.6's settings.
    fn default() -> Self {
        EquilibriumSettings { force_tolerance: 1e-8, max_iterations: 200 }
    }
}

/// The muscle in equilibrium.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Equilibrium {
    /// The muscle's state at the equilibrium fibre length (its fibre velocity from
    /// [`Millard2012::elastic`], which absorbs the solver's residual force).
    pub state: MillardState,
    /// Newton iterations taken (0 for a rigid tendon).
    pub iterations: usize,
    /// Fibre force along the tendon minus tendon force at the solution (N).
    pub residual: f64,
    /// No equilibrium above the minimum fibre length: the fibre is at its minimum (the
    /// tendon slack), as OpenSim's `Warning_FiberAtLowerBound`.
    pub at_minimum_fiber_length: bool,
}

/// The Newton iterate: every quantity `estimateMuscleFiberState` carries between steps.
struct Iterate {
    fiber: f64,
    cos: f64,
    sin: f64,
    fal: f64,
    fpe: f64,
    fse: f64,
    fv: f64,
    norm_velocity: f64,
    fiber_force: f64,
    error: f64,
    /// d(fibre force along tendon)/d(fibre length), at fixed velocity.
    along_slope: f64,
    /// d(fibre force along tendon)/d(fibre length along tendon).
    along_stiffness: f64,
    /// d(tendon force)/d(tendon length).
    tendon_stiffness: f64,
    /// d(tendon force)/d(fibre length).
    tendon_slope: f64,
    norm_tendon: f64,
}

impl Millard2012 {
    /// The muscle at equilibrium at musculotendon length `mtu_length` (m), lengthening at
    /// `mtu_speed` (m/s), at `activation`, with OpenSim's settings: for a rigid tendon, the
    /// rigid state; for an elastic one, OpenSim's `estimateMuscleFiberState`.
    pub fn equilibrium(&self, mtu_length: f64, mtu_speed: f64, activation: f64) -> Result<Equilibrium, MillardError> {
        self.equilibrium_with(mtu_length, mtu_speed, activation, EquilibriumSettings::default())
    }

    /// [`Self::equilibrium`] with the given settings.
    ///
    /// Newton on the fibre length, each step halved until the force error shrinks, from the
    /// fibre length that a tendon stretched 1% leaves. When `mtu_speed` is not zero the
    /// musculotendon's velocity is shared between fibre and tendon in proportion to their
    /// stiffnesses in series (OpenSim's heuristic, which sets the force-velocity multiplier).
    pub fn equilibrium_with(&self, mtu_length: f64, mtu_speed: f64, activation: f64, settings: EquilibriumSettings) -> Result<Equilibrium, MillardError> {
        if self.tendon == Tendon::Rigid {
            let state = self.rigid(mtu_length, mtu_speed, activation);
            return Ok(Equilibrium { state, iterations: 0, residual: 0.0, at_minimum_fiber_length: state.fiber_clamped });
        }
        let a = self.clamp_activation(activation);
        let tolerance = (settings.force_tolerance * self.max_isometric_force).max(SIGNIFICANT_REAL * 10.0);
        let is_static = mtu_speed.abs() < SIGNIFICANT_REAL;
        let start = self.clamp_fiber_length(self.pennation.fiber_length(mtu_length, 1.01 * self.tendon_slack_length));
        let mut it = self.iterate_at(start, mtu_length, 1.0, 0.0);
        it.error = self.force_error(&mut it, a);
        self.update_slopes(&mut it, a);
        if !is_static {
            self.share_velocity(&mut it, mtu_speed);
        }
        it.error = self.force_error(&mut it, a);
        self.update_slopes(&mut it, a);

        let mut iterations = 0;
        while it.error.abs() > tolerance && iterations < settings.max_iterations {
            let slope = it.along_slope - it.tendon_slope;
            let (previous_fiber, previous_error) = (it.fiber, it.error);
            let mut h = 1.0;
            loop {
                let step = -h * previous_error / slope;
                let fiber = if step.abs() > SIGNIFICANT_REAL {
                    previous_fiber + step
                } else {
                    // Stalled: try the other side, and stop halving.
                    h = 0.0;
                    let sign = if step == 0.0 { 0.0 } else { step.signum() };
                    previous_fiber - sign * f64::EPSILON.sqrt()
                };
                it = self.iterate_at(fiber.max(self.minimum_fiber_length), mtu_length, it.fv, it.norm_velocity);
                it.error = self.force_error(&mut it, a);
                if h <= f64::EPSILON.sqrt() || it.error.abs() < previous_error.abs() {
                    break;
                }
                h *= 0.5;
            }
            self.update_slopes(&mut it, a);
            if !is_static {
                self.share_velocity(&mut it, mtu_speed);
            }
            iterations += 1;
        }

        let (fiber, at_minimum) = if it.error.abs() < tolerance {
            (self.clamp_fiber_length(it.fiber), false)
        } else if it.fiber <= self.minimum_fiber_length {
            (self.minimum_fiber_length, true)
        } else {
            return Err(MillardError::NoConvergence(format!(
                "fibre-tendon equilibrium: force error {:.3e} N after {iterations} iterations (tolerance {tolerance:.3e} N) at fibre length {} m",
                it.error, it.fiber
            )));
        };
        let state = self.elastic(fiber, mtu_length, mtu_speed, activation)?;
        Ok(Equilibrium { state, iterations, residual: it.error, at_minimum_fiber_length: at_minimum })
    }

    /// Lengths and length multipliers at fibre length `fiber`, keeping `fv` and the velocity.
    fn iterate_at(&self, fiber: f64, mtu_length: f64, fv: f64, norm_velocity: f64) -> Iterate {
        let angle = self.pennation.angle(fiber);
        let (sin, cos) = angle.sin_cos();
        let norm_fiber = fiber / self.optimal_fiber_length;
        let norm_tendon = (mtu_length - fiber * cos) / self.tendon_slack_length;
        Iterate {
            fiber,
            cos,
            sin,
            fal: self.active_force_length.value(norm_fiber),
            fpe: self.fiber_force_length.value(norm_fiber),
            fse: self.tendon_force_length.value(norm_tendon),
            fv,
            norm_velocity,
            fiber_force: 0.0,
            error: 0.0,
            along_slope: 0.0,
            along_stiffness: 0.0,
            tendon_stiffness: 0.0,
            tendon_slope: 0.0,
            norm_tendon,
        }
    }

    /// Fibre force along the tendon minus tendon force (N); stores the fibre force.
    fn force_error(&self, it: &mut Iterate, a: f64) -> f64 {
        let f0 = self.max_isometric_force;
        it.fiber_force = f0 * (a * it.fal * it.fv + it.fpe + self.fiber_damping * it.norm_velocity);
        it.fiber_force * it.cos - it.fse * f0
    }

    /// The stiffnesses of fibre and tendon at the iterate (OpenSim's `partialsFunc`).
    fn update_slopes(&self, it: &mut Iterate, a: f64) {
        let f0 = self.max_isometric_force;
        let norm_fiber = it.fiber / self.optimal_fiber_length;
        let dfpe = self.fiber_force_length.value_and_slope(norm_fiber).1;
        let dfal = self.active_force_length.value_and_slope(norm_fiber).1;
        let fiber_stiffness = f0 * (a * dfal * it.fv + dfpe) / self.optimal_fiber_length;
        let angle_slope = self.pennation.angle_slope(it.fiber);
        it.along_slope = fiber_stiffness * it.cos - it.fiber_force * it.sin * angle_slope;
        it.along_stiffness = it.along_slope / (it.cos - it.fiber * it.sin * angle_slope);
        it.tendon_stiffness = self.tendon_force_length.value_and_slope(it.norm_tendon).1 * f0 / self.tendon_slack_length;
        let tendon_length_slope = it.fiber * it.sin * angle_slope - it.cos;
        it.tendon_slope = it.tendon_stiffness * tendon_length_slope;
    }

    /// Shares `mtu_speed` between tendon and fibre by their series stiffnesses and updates
    /// the fibre velocity and `fv` (OpenSim's `velocityFunc`).
    fn share_velocity(&self, it: &mut Iterate, mtu_speed: f64) {
        let series = it.along_stiffness + it.tendon_stiffness;
        let tendon_speed = if series.abs() > SIGNIFICANT_REAL && it.norm_tendon > 1.0 { it.along_stiffness / series * mtu_speed } else { mtu_speed };
        it.norm_velocity = (mtu_speed - tendon_speed) * it.cos / self.velocity_unit();
        it.fv = self.force_velocity.value(it.norm_velocity);
    }
}
