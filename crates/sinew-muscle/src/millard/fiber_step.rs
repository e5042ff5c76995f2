//! Integrating an elastic-tendon fibre at a fixed step: backward Euler on the fibre length, and
//! what the skeleton's implicit step needs of it.
//!
//! The fibre length `l` is the state; its rate is the root of the damped force balance
//! (Millard et al. 2013's damped equilibrium, OpenSim's default formulation)
//!
//! ```text
//! r(l, v; L) = F0·(a·fal(l)·fv(v̂) + fpe(l) + β·v̂)·cos φ(l) − F0·fse((L − l·cos φ(l))/l_Ts) = 0
//! ```
//!
//! A step of `h` seconds solves `r(l₁, (l₁ − l₀)/h; L₁) = 0` for the new fibre length `l₁` at the
//! step's end musculotendon length `L₁`: a 1-D Newton iteration with derivative
//! `∂r/∂l + (∂r/∂v)/h = c·(K_M + K_T) + r_v/h`, where `c = d(l cos φ)/dl`, `K_M` is the fibre's
//! stiffness along the tendon, `K_T` the tendon's, and `r_v = F0·cos φ·(a·fal·fv' + β)/(l0·vmax)`
//! (the damper keeps it positive at zero activation). The step is L-stable: a relaxed muscle's
//! passively loaded tendon makes the fibre's rate `λ = −c·(K_M + K_T)/r_v` reach −30,000 s⁻¹
//! (docs/millard.md), far beyond explicit Euler's bound of −2,000 s⁻¹ at 1 ms, and the step
//! damps such a mode to equilibrium in one tick. It is solved, not linearised, because the
//! tendon's stiffness changes by four orders of magnitude between slack and taut: a linearly
//! implicit step taken at a slack tendon overshoots into a tendon force several times too large
//! when activation rises.

use super::{Millard2012, MillardError, SIGNIFICANT_REAL};

/// One backward-Euler step of an elastic-tendon fibre, and the partials at its end.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct FiberStep {
    /// The fibre length at the step's end (m).
    pub fiber_length: f64,
    /// `(l₁ − l₀)/h` (m/s; 0 when the fibre is clamped at its minimum length).
    pub fiber_velocity: f64,
    /// `dl₁/dL₁`: how the step's fibre length follows the musculotendon length.
    pub by_path_length: f64,
    /// `c = d(l cos φ)/dl` at the end.
    pub along_tendon: f64,
    /// `K_T`, the tendon's stiffness at the end (N/m).
    pub tendon_stiffness: f64,
    /// `K_M`, the fibre's stiffness along the tendon at the end (N/m).
    pub fiber_stiffness: f64,
    /// The fibre would be shorter than its minimum: it is held there (OpenSim's clamp).
    pub clamped: bool,
    /// Newton iterations taken.
    pub iterations: usize,
}

/// Newton stops when the force balance is off by less than this fraction of F0 (OpenSim's
/// fibre-velocity solve stops at 1e-10·F0, its equilibrium at 1e-8·F0)...
const FORCE_TOLERANCE: f64 = 1e-9;
/// ...or when its step is below this fraction of the optimal fibre length (the residual left is
/// then of the order of the step squared).
const LENGTH_TOLERANCE: f64 = 1e-11;
/// Newton iterations before giving up.
const MAX_ITERATIONS: usize = 40;

/// The balance and its partials at one fibre length.
struct Balance {
    residual: f64,
    slope: f64,
    along_tendon: f64,
    tendon_stiffness: f64,
    fiber_stiffness: f64,
}

impl Millard2012 {
    /// The tendon's force (N) and stiffness (N/m) with the fibre `fiber_length` long (raised to
    /// the minimum) in a musculotendon `mtu_length` long: `F0·fse((L − l·cos φ)/l_Ts)`.
    pub fn tendon_force(&self, fiber_length: f64, mtu_length: f64) -> (f64, f64) {
        let fiber = self.clamp_fiber_length(fiber_length);
        let tendon = mtu_length - fiber * self.pennation.sin_cos(fiber).1;
        let (value, slope) = self.tendon_force_length.value_and_slope(tendon / self.tendon_slack_length);
        (self.max_isometric_force * value, self.max_isometric_force * slope / self.tendon_slack_length)
    }

    /// The fibre after a backward-Euler step of `h` seconds from `fiber_length`, the
    /// musculotendon `mtu_length` long at the step's end, at `activation` (see the module
    /// documentation); Newton starts from the fibre moving at `velocity_guess` (m/s, e.g. the
    /// last step's).
    pub fn step_fiber(&self, fiber_length: f64, mtu_length: f64, activation: f64, h: f64, velocity_guess: f64) -> Result<FiberStep, MillardError> {
        self.solve_step(self.clamp_fiber_length(fiber_length), mtu_length, activation, h, velocity_guess)
    }

    /// Solves `r(l, (l − anchor)/h; L) = 0` for `l` by Newton from `anchor + h·velocity_guess`.
    fn solve_step(&self, start: f64, mtu_length: f64, activation: f64, h: f64, velocity_guess: f64) -> Result<FiberStep, MillardError> {
        let a = self.clamp_activation(activation);
        let tolerance = FORCE_TOLERANCE * self.max_isometric_force;
        let mut l = self.clamp_fiber_length(start + h * if velocity_guess.is_finite() { velocity_guess } else { 0.0 });
        let mut balance = self.balance(l, start, mtu_length, a, h);
        // The residual before the last full Newton step, for the convergence rate.
        let mut previous_residual: Option<f64> = None;
        for iteration in 1..=MAX_ITERATIONS {
            if balance.residual.abs() <= tolerance {
                return Ok(self.finished(l, start, h, &balance, iteration - 1));
            }
            if balance.residual > 0.0 && l <= self.minimum_fiber_length {
                // The balance wants a fibre shorter than the shortest: held there.
                return Ok(FiberStep {
                    fiber_length: l,
                    clamped: true,
                    iterations: iteration - 1,
                    along_tendon: balance.along_tendon,
                    tendon_stiffness: balance.tendon_stiffness,
                    ..FiberStep::default()
                });
            }
            if balance.slope.is_nan() || balance.slope <= SIGNIFICANT_REAL {
                return Err(MillardError::NoConvergence(format!("fibre step: the balance's slope is {} at fibre length {l} m", balance.slope)));
            }
            let step = -balance.residual / balance.slope;
            // Newton converges quadratically here, `r_next ≈ C·r²`, with `C` measured on the last
            // full step: when the next residual it predicts is a tenth of the tolerance, the step
            // is taken without evaluating the balance at its end, if it is under 1e-9·l0 (the
            // partials are then those here, that close: in the tendon's toe region `dl₁/dL₁`
            // changes by half over 0.1 mm, so by under 1e-6 relative; a residual bound alone is
            // not enough, since a slack tendon's balance slope can be a few F0 per metre).
            if let Some(before) = previous_residual {
                let rate = balance.residual.abs() / (before * before);
                let next = self.clamp_fiber_length(l + step);
                if step.abs() <= 1e-9 * self.optimal_fiber_length && rate * balance.residual * balance.residual <= 0.1 * tolerance && next == l + step {
                    return Ok(self.finished(next, start, h, &balance, iteration));
                }
            }
            // Halve the step until the imbalance shrinks (the balance is monotone where the
            // active force-length curve's fall is not steeper than the tendon and damper).
            let mut scale = 1.0;
            loop {
                let next = self.clamp_fiber_length(l + scale * step);
                let trial = self.balance(next, start, mtu_length, a, h);
                if trial.residual.abs() < balance.residual.abs() || scale < 1e-6 {
                    previous_residual = (scale == 1.0).then_some(balance.residual);
                    let moved = (next - l).abs();
                    l = next;
                    balance = trial;
                    if moved <= LENGTH_TOLERANCE * self.optimal_fiber_length {
                        return Ok(self.finished(l, start, h, &balance, iteration));
                    }
                    break;
                }
                scale *= 0.5;
            }
        }
        Err(MillardError::NoConvergence(format!(
            "fibre step: force imbalance {:.3e} N after {MAX_ITERATIONS} iterations at fibre length {l} m (musculotendon {mtu_length} m, activation {a})",
            balance.residual
        )))
    }

    /// `∂T/∂L` over a step (N/m): the tendon force's change per unit of musculotendon
    /// lengthening, the fibre's response within the step included, `K_T·(1 − c·dl₁/dL₁)`. It is
    /// the tendon's stiffness for a slow fibre and the series stiffness of tendon and fibre,
    /// `K_T·K_M/(K_T + K_M)`, for a fast one.
    pub fn tendon_stiffness_over_step(&self, step: &FiberStep) -> f64 {
        step.tendon_stiffness * (1.0 - step.along_tendon * step.by_path_length)
    }

    /// The fibre velocity (m/s) when the musculotendon lengthens at `mtu_speed` and the speed is
    /// shared between tendon and fibre in proportion to their compliances in series, at the
    /// stiffnesses of `step` (OpenSim's heuristic in `estimateMuscleFiberState`; a slack tendon
    /// takes it all): the fibre's along the tendon is `K_T/(K_T + K_M)·mtu_speed`.
    pub fn shared_fiber_velocity(&self, step: &FiberStep, mtu_speed: f64) -> f64 {
        let FiberStep { tendon_stiffness, fiber_stiffness, along_tendon, .. } = *step;
        let series = tendon_stiffness + fiber_stiffness;
        if tendon_stiffness.is_nan() || tendon_stiffness <= 0.0 || series.is_nan() || series <= 0.0 || along_tendon <= 0.0 {
            return 0.0;
        }
        (tendon_stiffness / series).min(1.0) * mtu_speed / along_tendon
    }

    /// The fibre's force along the tendon per unit activation and its activation-free part (N)
    /// at fibre length `fiber_length` (m) lengthening at `fiber_velocity` (m/s), the fibre
    /// held there: `F0·fal·fv·cos φ` and `F0·(fpe + β·v̂)·cos φ`. With the fibre at equilibrium
    /// this is the tendon's force.
    pub fn fiber_force_components(&self, fiber_length: f64, fiber_velocity: f64) -> (f64, f64) {
        let fiber = self.clamp_fiber_length(fiber_length);
        let norm_fiber = fiber / self.optimal_fiber_length;
        let cos = self.pennation.sin_cos(fiber).1;
        let norm_velocity = fiber_velocity / self.velocity_unit();
        let f0 = self.max_isometric_force;
        let active = f0 * self.active_force_length.value(norm_fiber) * self.force_velocity.value(norm_velocity) * cos;
        let passive = f0 * (self.fiber_force_length.value(norm_fiber) + self.fiber_damping * norm_velocity) * cos;
        (active, passive)
    }

    /// The step's result at fibre length `l`, from `start`, with the balance there.
    fn finished(&self, l: f64, start: f64, h: f64, balance: &Balance, iterations: usize) -> FiberStep {
        FiberStep {
            fiber_length: l,
            fiber_velocity: (l - start) / h,
            by_path_length: balance.tendon_stiffness / balance.slope,
            along_tendon: balance.along_tendon,
            tendon_stiffness: balance.tendon_stiffness,
            fiber_stiffness: balance.fiber_stiffness,
            clamped: false,
            iterations,
        }
    }

    /// The backward-Euler balance `r(l, (l − l₀)/h; L)` and its derivative in `l`.
    fn balance(&self, l: f64, start: f64, mtu_length: f64, a: f64, h: f64) -> Balance {
        let f0 = self.max_isometric_force;
        let norm_fiber = l / self.optimal_fiber_length;
        let (sin, cos) = self.pennation.sin_cos(l);
        let angle_slope = if sin > 0.0 { self.pennation.angle_slope(l) } else { 0.0 };
        let along_tendon = cos - l * sin * angle_slope;
        let norm_velocity = (l - start) / h / self.velocity_unit();
        let (fal, fal_slope) = self.active_force_length.value_and_slope(norm_fiber);
        let (fpe, fpe_slope) = self.fiber_force_length.value_and_slope(norm_fiber);
        let (fv, fv_slope) = self.force_velocity.value_and_slope(norm_velocity);
        let (fse, fse_slope) = self.tendon_force_length.value_and_slope((mtu_length - l * cos) / self.tendon_slack_length);
        let fiber_force = f0 * (a * fal * fv + fpe + self.fiber_damping * norm_velocity);
        let tendon_stiffness = f0 * fse_slope / self.tendon_slack_length;
        let along_slope = f0 * (a * fal_slope * fv + fpe_slope) / self.optimal_fiber_length * cos - fiber_force * sin * angle_slope;
        let by_velocity = f0 * cos * (a * fal * fv_slope + self.fiber_damping) / self.velocity_unit();
        Balance {
            residual: fiber_force * cos - f0 * fse,
            slope: along_slope + by_velocity / h + tendon_stiffness * along_tendon,
            along_tendon,
            tendon_stiffness,
            fiber_stiffness: along_slope / along_tendon,
        }
    }
}
