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
}

impl Default for Integrator {
    /// Runge-Kutta with substeps of at most 0.02 rad, at most 64 per tick.
    fn default() -> Self {
        Integrator::RungeKutta4 { max_angle: 0.02, max_substeps: 64 }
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
    let StageVectors { k, stage_v, qs, vs } = stages;
    match integrator {
        Integrator::SemiImplicitEuler => {
            let a = &mut k[0];
            if !dynamics.smooth_acceleration(q, v, a) {
                return None;
            }
            for i in 0..n {
                v[i] += dt * a[i];
                q[i] += dt * v[i];
            }
            dynamics.implicit_kick(q, v, dt).then_some(1)
        }
        Integrator::RungeKutta4 { max_angle, max_substeps } => {
            let fastest = v.iter().fold(0.0f64, |m, x| m.max(x.abs()));
            let substeps = ((fastest * dt / max_angle.max(1e-9)).ceil() as usize).clamp(1, max_substeps.max(1));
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
    }
}
