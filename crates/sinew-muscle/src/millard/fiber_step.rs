//! Integrating an elastic-tendon fibre at a fixed step: the linearly implicit (Rosenbrock-Euler)
//! step of `docs/millard.md`, and what the skeleton's implicit step needs of it.
//!
//! The fibre length `l` is the state; its rate `v(l; L, a)` is the root of the damped force
//! balance `r(l, v; L) = F0·(a·fal(l)·fv(v̂) + fpe(l) + β·v̂)·cos φ(l) − F0·fse(L − l·cos φ(l))
//! = 0` ([`Millard2012::elastic`]). Linearising `v` in `l` and in the path length `L` over a step
//! of length `h` that changes `L` by `ΔL`:
//!
//! ```text
//! Δl = h·(v + v_L·ΔL) / (1 − h·λ),   λ = ∂v/∂l = −c·(K_M + K_T)/r_v,   v_L = ∂v/∂L = K_T/r_v
//! ```
//!
//! with `c = d(l cos φ)/dl`, `K_M` the fibre's stiffness along the tendon, `K_T` the tendon's, and
//! `r_v = ∂r/∂v = F0·cos φ·(a·fal·fv' + β)/(l0·vmax) > 0` (the damper keeps it positive at zero
//! activation). The step is stable for every `λ < 0` (a relaxed muscle's passively loaded tendon
//! reaches `|λ| = 30,000 s⁻¹`, 30 times explicit Euler's bound at 1 ms), and equilibrium is a
//! fixed point.

use super::{Millard2012, MillardState};

/// The fibre velocity's linearisation at one state (zeros where the fibre is clamped at its
/// minimum length, which then stays put until the balance lengthens it).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct FiberLinearization {
    /// The fibre velocity `v` (m/s, lengthening positive).
    pub velocity: f64,
    /// `λ = ∂v/∂l` (1/s): the fibre's own rate; negative for a stable fibre.
    pub by_fiber_length: f64,
    /// `v_L = ∂v/∂L` (1/s): how the fibre follows the musculotendon length.
    pub by_path_length: f64,
    /// `c = d(l cos φ)/dl`: how much of a fibre lengthening reaches the tendon's axis.
    pub along_tendon: f64,
    /// `K_T`, the tendon's stiffness (N/m).
    pub tendon_stiffness: f64,
}

/// A fibre whose own balance is unstable (`λ > 0`: the falling active force-length limb steeper
/// than the tendon) is stepped at most this many times faster than explicit Euler would.
const MAX_AMPLIFICATION: f64 = 2.0;

impl Millard2012 {
    /// The linearisation of `state`'s fibre velocity (an elastic-tendon state from
    /// [`Millard2012::elastic`]).
    pub fn linearize_fiber(&self, state: &MillardState) -> FiberLinearization {
        if state.fiber_clamped || !state.tendon_stiffness.is_finite() {
            return FiberLinearization { along_tendon: 1.0, ..FiberLinearization::default() };
        }
        let cos = state.pennation_angle.cos();
        let sin = state.pennation_angle.sin();
        let along_tendon = cos - state.fiber_length * sin * self.pennation.angle_slope(state.fiber_length);
        let a = state.activation;
        let by_velocity = self.max_isometric_force * cos * (a * state.active_force_length_multiplier * state.force_velocity_slope + self.fiber_damping)
            / self.velocity_unit();
        if by_velocity.is_nan() || by_velocity <= 0.0 {
            return FiberLinearization {
                velocity: state.fiber_velocity,
                along_tendon,
                tendon_stiffness: state.tendon_stiffness,
                ..FiberLinearization::default()
            };
        }
        let stiffness = state.fiber_stiffness_along_tendon + state.tendon_stiffness;
        FiberLinearization {
            velocity: state.fiber_velocity,
            by_fiber_length: -along_tendon * stiffness / by_velocity,
            by_path_length: state.tendon_stiffness / by_velocity,
            along_tendon,
            tendon_stiffness: state.tendon_stiffness,
        }
    }

    /// The fibre length after a linearly implicit step of `h` seconds from `fiber_length`, over
    /// which the musculotendon lengthens by `path_change` (m): `l + h·(v + v_L·ΔL)/(1 − h·λ)`,
    /// raised to the minimum fibre length.
    pub fn step_fiber(&self, fiber_length: f64, linearization: &FiberLinearization, h: f64, path_change: f64) -> f64 {
        let FiberLinearization { velocity, by_path_length, .. } = *linearization;
        let change = h * (velocity + by_path_length * path_change) / step_denominator(linearization, h);
        self.clamp_fiber_length(fiber_length + change)
    }

    /// `∂T/∂L` over a step of `h` seconds (N/m): the tendon force's change per unit of
    /// musculotendon lengthening, the fibre's response within the step included, `K_T·(1 −
    /// c·h·v_L/(1 − h·λ))`. It is the tendon's stiffness for a slow fibre (`h·|λ| ≪ 1`) and the
    /// series stiffness of tendon and fibre, `K_T·K_M/(K_T + K_M)`, for a fast one.
    pub fn tendon_stiffness_over_step(&self, linearization: &FiberLinearization, h: f64) -> f64 {
        let FiberLinearization { by_path_length, along_tendon, tendon_stiffness, .. } = *linearization;
        tendon_stiffness * (1.0 - along_tendon * h * by_path_length / step_denominator(linearization, h))
    }

    /// The fibre's force along the tendon per unit activation and its activation-free part (N)
    /// at fibre length `fiber_length` (m) lengthening at `fiber_velocity` (m/s), the fibre
    /// held there: `F0·fal·fv·cos φ` and `F0·(fpe + β·v̂)·cos φ`. With the fibre at equilibrium
    /// this is the tendon's force; what an elastic tendon's force would be at another
    /// activation before the fibre moves.
    pub fn fiber_force_components(&self, fiber_length: f64, fiber_velocity: f64) -> (f64, f64) {
        let fiber = self.clamp_fiber_length(fiber_length);
        let norm_fiber = fiber / self.optimal_fiber_length;
        let cos = self.pennation.angle(fiber).cos();
        let norm_velocity = fiber_velocity / self.velocity_unit();
        let f0 = self.max_isometric_force;
        let active = f0 * self.active_force_length.value(norm_fiber) * self.force_velocity.value(norm_velocity) * cos;
        let passive = f0 * (self.fiber_force_length.value(norm_fiber) + self.fiber_damping * norm_velocity) * cos;
        (active, passive)
    }
}

/// `1 − h·λ`, kept at least `1/MAX_AMPLIFICATION`.
fn step_denominator(linearization: &FiberLinearization, h: f64) -> f64 {
    (1.0 - h * linearization.by_fiber_length).max(1.0 / MAX_AMPLIFICATION)
}
