//! Integrating the skeleton's equations of motion over one tick.
//!
//! The coordinate-limit springs and dampers are split off and applied after each (sub)step by
//! linearly implicit Euler, `(M − h·D − h²·K) Δv = h·τ_limits`, `v += Δv`, `q += h·Δv`, with
//! `K`, `D` their diagonal stiffness and damping in the free coordinates. MoBL-ARMS's wrist
//! limits (1.6·10⁶ N m/rad and 5.7 N m s/rad on ~10⁻⁴ kg m²: OpenSim reads the file's radians as
//! degrees) are far too stiff for any explicit step of 1 ms; as `K → ∞` this kick puts the
//! coordinate on its limit and stops it there, like a joint-limit constraint.
//!
//! That kick is first order, and applied after each step it leaves the smooth forces blind to
//! the velocity it removes (Lie splitting). For the limit dampers, which act at every angle in
//! MoBL-ARMS (0.1 N m s/rad on every coordinate), that error is large against the forearm's
//! and hand's small inertias (0.48° of deviation at 0.1 s off a 0.01 ms run, muscles off). They
//! are not stiff at 1 ms, so [`Integrator::RungeKutta4`] moves them into its smooth forces in a
//! tick where `h·tr(M⁻¹D) ≤ 1` (1.5e-5° then); the springs, which are, stay in the kick.
//!
//! The springs' force at the tick's start, `τ_s(q₀)`, is held in the smooth forces too, and
//! the kick applies only its change, `τ_s(q) − τ_s(q₀)` (as for the muscles' held torques):
//! a spring left wholly to the kick is unseen by the stages, which then accelerate a coordinate
//! resting on its limit at the `a` of the forces it holds back; the kick takes that speed
//! back with `h²·a` of position where the stages moved `h²·a/2`, and the coordinate sits still
//! at a speed of `h·a/2` (`tests/resting_on_a_limit.rs`).
//!
//! [`Integrator::ImplicitFast`] does everything in that one solve instead: one evaluation of
//! the dynamics and one Cholesky factorization per (sub)step, MuJoCo's `implicitfast` with the
//! stiffness taken implicitly too. [`Integrator::VerletKick`] takes the smooth
//! forces by velocity Verlet (two evaluations a tick) before the kick. `docs/implicit_fast.md`
//! compares them.

/// How [`crate::Simulation::step`] advances the free coordinates and speeds over a tick.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Integrator {
    /// Classical fourth-order Runge-Kutta on the smooth forces (muscles, gravity, inertia,
    /// external loads), split into equal substeps so that no free coordinate
    /// moves more than `max_angle` (rad, or m) in one (at most `max_substeps`). A free arm
    /// keeps one substep per tick at ordinary speeds; the substeps take over when a light
    /// segment whips round (MoBL-ARMS's wrist beyond its range moves 1e-5 kg m² at hundreds of
    /// rad/s), where a fixed 1 ms step gains energy.
    RungeKutta4 {
        /// Largest change of a coordinate in one substep.
        max_angle: f64,
        /// Most substeps in one tick.
        max_substeps: usize,
    },
    /// Semi-implicit (symplectic) Euler on the smooth forces, MuJoCo's default: `q̇ += dt·q̈; q += dt·q̇`. One
    /// evaluation of the dynamics per tick: cheapest, and stable while the fastest segment's
    /// period is many ticks long.
    SemiImplicitEuler,
    /// Linearly implicit Euler on everything at once, MuJoCo's `implicitfast` extended to
    /// positions: one evaluation of kinematics, `M`, `C`, `∂V/∂q` and the generalized forces `f`
    /// at the tick's start, with `K = ∂f/∂q`, `D = ∂f/∂q̇` (muscles, limit springs, spring
    /// loads, extra damping; the inertial forces' own derivatives left out, as `implicitfast`
    /// leaves them), then one solve `(M − h·D − h²·K) Δv = h·(f + h·K·v)`, `v += Δv`,
    /// `q += h·v`. A tick in which some free coordinate would move more than `max_angle` is
    /// taken by [`Integrator::RungeKutta4`] instead, in substeps of at most `max_angle` (at
    /// most `max_substeps`): a first-order step gains energy where a light segment whips round
    /// (the free-swing energy test's wrist beyond its range, hundreds of rad/s), even in
    /// substeps of 0.001 rad (+0.13 J over 10 s, against RK4's +0.014).
    ImplicitFast {
        /// Largest change of a coordinate in a tick taken by one linearly implicit step, and
        /// in one Runge-Kutta substep beyond it.
        max_angle: f64,
        /// Most Runge-Kutta substeps in one tick.
        max_substeps: usize,
    },
    /// Velocity Verlet on the smooth forces (Heun's trapezoid on the speeds, the speed-dependent
    /// forces at the predicted speed), then the implicit kick, the default:
    /// `q₁ = q + h·v + ½h²·a(q, v)`, `v₁ = v + ½h·(a(q, v) + a(q₁, v + h·a(q, v)))`, the kick at
    /// `q₁` with the mass matrix of that second evaluation. Second order on the smooth forces in
    /// two evaluations of the dynamics a tick (the first, at the tick's start, is the last tick's
    /// end, kept); ticks in which a coordinate would move more than `max_angle` go to
    /// [`Integrator::RungeKutta4`] as under [`Integrator::ImplicitFast`].
    VerletKick {
        /// Largest change of a coordinate in a tick taken by one Verlet step, and in one
        /// Runge-Kutta substep beyond it.
        max_angle: f64,
        /// Most Runge-Kutta substeps in one tick.
        max_substeps: usize,
    },
    /// The generalized-α method (Chung and Hulbert 1993), linearized as
    /// [`Integrator::ImplicitFast`] is: one evaluation of the dynamics and one solve a step,
    /// the high frequencies (the stiff limits, the light wrist under its muscles' damping)
    /// damped by `ρ∞`, the spectral radius as `h·ω → ∞` (0: annihilated as backward Euler
    /// does; 1: none, the trapezoid). Second order: the forces the linearization leaves out
    /// (gravity's and the inertial forces' dependence on the pose and speeds, the mass
    /// matrix's change) are taken to change over a step as they did over the last one. The
    /// algorithmic accelerations are carried from step to step. A tick is taken in as many
    /// equal steps as keep every coordinate within `max_angle` a step, up to `max_steps`;
    /// beyond, by [`Integrator::RungeKutta4`]'s substeps of `max_angle` (at most
    /// `max_substeps`), which hold the free-swing energy test's whip.
    GeneralizedAlpha {
        /// The spectral radius at infinite frequency, in `[0, 1]`.
        rho_infinity: f64,
        /// Largest change of a coordinate in one step, and in one Runge-Kutta substep.
        max_angle: f64,
        /// Most generalized-α steps in one tick.
        max_steps: usize,
        /// Most Runge-Kutta substeps in one tick.
        max_substeps: usize,
    },
}

impl Integrator {
    /// [`Integrator::VerletKick`] up to 0.01 rad a tick (10 rad/s at 1 ms), Runge-Kutta's
    /// substeps of at most 0.01 rad beyond, at most 128 per tick: the default.
    pub const VERLET_KICK: Integrator = Integrator::VerletKick { max_angle: 0.01, max_substeps: 128 };
    /// [`Integrator::RungeKutta4`] with substeps of at most 0.02 rad, at most 64 per tick.
    pub const RUNGE_KUTTA_4: Integrator = Integrator::RungeKutta4 { max_angle: 0.02, max_substeps: 64 };
    /// [`Integrator::ImplicitFast`] up to 0.01 rad a tick (10 rad/s at 1 ms), Runge-Kutta's
    /// substeps of at most 0.01 rad beyond, at most 128 per tick.
    pub const IMPLICIT_FAST: Integrator = Integrator::ImplicitFast { max_angle: 0.01, max_substeps: 128 };
    /// [`Integrator::GeneralizedAlpha`] with `ρ∞ = ½`, one or two steps of at most 0.01 rad a
    /// tick (20 rad/s at 1 ms), Runge-Kutta's substeps of at most 0.01 rad beyond, at most 128
    /// per tick: the default.
    pub const GENERALIZED_ALPHA: Integrator = Integrator::GeneralizedAlpha { rho_infinity: 0.5, max_angle: 0.01, max_steps: 2, max_substeps: 128 };
}

impl Integrator {
    /// Whether a tick of `dt` from speeds `v` is taken by [`Integrator::GeneralizedAlpha`]'s
    /// steps, which balance the forces at each step's end rather than integrating them over it.
    pub(crate) fn balances_at_end(&self, v: &[f64], dt: f64) -> bool {
        matches!(*self, Integrator::GeneralizedAlpha { max_angle, max_steps, max_substeps, .. } if substeps_for(v, dt, max_angle, max_substeps) <= max_steps)
    }
}

/// The generalized-α method's parameters for a spectral radius `ρ∞` at infinite frequency
/// (Chung and Hulbert 1993): `α_m`, `α_f`, `γ`, `β`, second order for every `ρ∞ ∈ [0, 1]`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct AlphaParameters {
    /// Weight of the start's acceleration in the balance.
    pub(crate) alpha_m: f64,
    /// Weight of the start's state in the forces of the balance.
    pub(crate) alpha_f: f64,
    /// Newmark's `γ` (speeds) and `β` (positions).
    pub(crate) gamma: f64,
    pub(crate) beta: f64,
}

impl AlphaParameters {
    /// For `ρ∞`, clamped to `[0, 1]`.
    pub(crate) fn new(rho_infinity: f64) -> AlphaParameters {
        let rho = rho_infinity.clamp(0.0, 1.0);
        let alpha_m = (2.0 * rho - 1.0) / (rho + 1.0);
        let alpha_f = rho / (rho + 1.0);
        let gamma = 0.5 - alpha_m + alpha_f;
        AlphaParameters { alpha_m, alpha_f, gamma, beta: 0.25 * (1.0 - alpha_m + alpha_f).powi(2) }
    }
}

impl Default for Integrator {
    /// [`Integrator::GENERALIZED_ALPHA`]: one evaluation of the dynamics a tick, second order
    /// (the forearm falling alone within 0.015° of OpenSim's after 0.2 s, its error a quarter
    /// at half the step), the stiff limits and the light wrist's muscle damping annihilated as
    /// backward Euler does, RK4's substeps where a coordinate would move over 0.01 rad
    /// (`docs/implicit_fast.md`). [`Integrator::RUNGE_KUTTA_4`] was the default before it.
    fn default() -> Self {
        Integrator::GENERALIZED_ALPHA
    }
}

/// The skeleton's dynamics split in two for [`advance`]: smooth forces integrated explicitly,
/// and stiff coordinate-local springs and dampers applied implicitly after each substep.
pub(crate) trait SplitDynamics {
    /// `q̈` from the smooth forces at `q`, `v` into `out`; `false` when it cannot be computed.
    fn smooth_acceleration(&mut self, q: &[f64], v: &[f64], out: &mut [f64]) -> bool;
    /// Applies the stiff forces over `h` by linearly implicit Euler, changing `v` by `Δv` and
    /// `q` by `h·Δv`; `false` when it cannot be computed.
    fn implicit_kick(&mut self, q: &mut [f64], v: &mut [f64], h: f64) -> bool;
    /// Moves the dampers from the kick into the smooth forces for the rest of the tick when an
    /// explicit step of `h` is stable against them at the state of the next
    /// [`SplitDynamics::smooth_acceleration`].
    fn take_dampers_where_stable(&mut self, h: f64);
    /// One step of [`Integrator::ImplicitFast`] over `h` from `q`, `v`; `false` when it cannot
    /// be computed.
    fn linearly_implicit_step(&mut self, q: &mut [f64], v: &mut [f64], h: f64) -> bool;
    /// One step of [`Integrator::GeneralizedAlpha`] over `h` from `q`, `v`, over the fractions
    /// `span` (from, to) of the tick; `false` when it cannot be computed.
    fn generalized_alpha_step(&mut self, q: &mut [f64], v: &mut [f64], h: f64, span: (f64, f64), parameters: AlphaParameters) -> bool;
}

/// Equal substeps of `dt` so that no speed in `v` moves its coordinate more than `max_angle` in
/// one, between 1 and `max_substeps`.
pub(crate) fn substeps_for(v: &[f64], dt: f64, max_angle: f64, max_substeps: usize) -> usize {
    let fastest = v.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    ((fastest * dt / max_angle.max(1e-9)).ceil() as usize).clamp(1, max_substeps.max(1))
}

/// The stage vectors of [`advance`], sized once for `n` free coordinates and reused every tick
/// (a tick allocates nothing).
#[derive(Clone, Debug)]
pub(crate) struct StageVectors {
    /// The stages' accelerations (`k`) and speeds.
    k: [Vec<f64>; 4],
    stage_v: [Vec<f64>; 4],
    /// The state at the stage being evaluated.
    qs: Vec<f64>,
    vs: Vec<f64>,
}

impl StageVectors {
    /// Sized for `n` free coordinates.
    pub(crate) fn new(n: usize) -> StageVectors {
        let four = || [vec![0.0; n], vec![0.0; n], vec![0.0; n], vec![0.0; n]];
        StageVectors { k: four(), stage_v: four(), qs: vec![0.0; n], vs: vec![0.0; n] }
    }
}

/// Advances `q`, `v` by `dt`, with `stages` sized for them. Returns the number of substeps
/// taken, or `None` when the dynamics could not be evaluated.
pub(crate) fn advance(
    integrator: Integrator,
    q: &mut [f64],
    v: &mut [f64],
    dt: f64,
    stages: &mut StageVectors,
    dynamics: &mut dyn SplitDynamics,
) -> Option<usize> {
    let n = q.len();
    match integrator {
        Integrator::SemiImplicitEuler => {
            let a = &mut stages.k[0];
            if !dynamics.smooth_acceleration(q, v, a) {
                return None;
            }
            for i in 0..n {
                v[i] += dt * a[i];
                q[i] += dt * v[i];
            }
            dynamics.implicit_kick(q, v, dt).then_some(1)
        }
        Integrator::ImplicitFast { max_angle, max_substeps } => match substeps_for(v, dt, max_angle, max_substeps) {
            1 => dynamics.linearly_implicit_step(q, v, dt).then_some(1),
            substeps => runge_kutta_4(q, v, dt, substeps, stages, dynamics),
        },
        Integrator::VerletKick { max_angle, max_substeps } => match substeps_for(v, dt, max_angle, max_substeps) {
            1 => verlet_kick(q, v, dt, stages, dynamics),
            substeps => runge_kutta_4(q, v, dt, substeps, stages, dynamics),
        },
        Integrator::GeneralizedAlpha { rho_infinity, max_angle, max_steps, max_substeps } => match substeps_for(v, dt, max_angle, max_substeps) {
            steps if steps <= max_steps => {
                let h = dt / steps as f64;
                for step in 0..steps {
                    let span = (step as f64 / steps as f64, (step + 1) as f64 / steps as f64);
                    if !dynamics.generalized_alpha_step(q, v, h, span, AlphaParameters::new(rho_infinity)) {
                        return None;
                    }
                }
                Some(steps)
            }
            substeps => runge_kutta_4(q, v, dt, substeps, stages, dynamics),
        },
        Integrator::RungeKutta4 { max_angle, max_substeps } => runge_kutta_4(q, v, dt, substeps_for(v, dt, max_angle, max_substeps), stages, dynamics),
    }
}

/// One [`Integrator::VerletKick`] step of `dt`; `Some(1)`, or `None` when the dynamics could
/// not be evaluated.
fn verlet_kick(q: &mut [f64], v: &mut [f64], dt: f64, stages: &mut StageVectors, dynamics: &mut dyn SplitDynamics) -> Option<usize> {
    let StageVectors { k, qs, vs, .. } = stages;
    let (start, rest) = k.split_at_mut(1);
    let (start, end) = (&mut start[0], &mut rest[0]);
    if !dynamics.smooth_acceleration(q, v, start) {
        return None;
    }
    for i in 0..q.len() {
        qs[i] = q[i] + dt * v[i] + 0.5 * dt * dt * start[i];
        vs[i] = v[i] + dt * start[i];
    }
    if !dynamics.smooth_acceleration(qs, vs, end) {
        return None;
    }
    q.copy_from_slice(qs);
    for i in 0..v.len() {
        v[i] += 0.5 * dt * (start[i] + end[i]);
    }
    dynamics.implicit_kick(q, v, dt).then_some(1)
}

/// Advances `q`, `v` by `dt` in `substeps` equal Runge-Kutta 4 substeps, each ended by the
/// implicit kick; returns `substeps`, or `None` when the dynamics could not be evaluated.
fn runge_kutta_4(q: &mut [f64], v: &mut [f64], dt: f64, substeps: usize, stages: &mut StageVectors, dynamics: &mut dyn SplitDynamics) -> Option<usize> {
    let n = q.len();
    let StageVectors { k, stage_v, qs, vs } = stages;
    let h = dt / substeps as f64;
    dynamics.take_dampers_where_stable(h);
    for _ in 0..substeps {
        for stage in 0..4 {
            let weight = [0.0, 0.5, 0.5, 1.0][stage] * h;
            for i in 0..n {
                let (dq, dv) = if stage == 0 { (0.0, 0.0) } else { (stage_v[stage - 1][i], k[stage - 1][i]) };
                qs[i] = q[i] + weight * dq;
                vs[i] = v[i] + weight * dv;
            }
            stage_v[stage].copy_from_slice(vs);
            if !dynamics.smooth_acceleration(qs, vs, &mut k[stage]) {
                return None;
            }
        }
        for i in 0..n {
            q[i] += h / 6.0 * (stage_v[0][i] + 2.0 * stage_v[1][i] + 2.0 * stage_v[2][i] + stage_v[3][i]);
            v[i] += h / 6.0 * (k[0][i] + 2.0 * k[1][i] + 2.0 * k[2][i] + k[3][i]);
        }
        if !dynamics.implicit_kick(q, v, h) {
            return None;
        }
    }
    Some(substeps)
}
