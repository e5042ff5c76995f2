//! One tick's dynamics for the integrator: the smooth forces evaluated where it asks, the
//! stiff ones (limit springs, muscle and spring-load stiffness and damping) applied implicitly;
//! the limit springs' force at the tick's start is held in the smooth forces and the kick
//! applies its change, as for the muscles.
//! The dampers join the smooth forces in a tick where an explicit step is stable against them
//! ([`SplitDynamics::take_dampers_where_stable`]).

use super::{ArmModel, Simulation};
use crate::integrator::{AlphaParameters, SplitDynamics};
use crate::limits::LimitLinearization;
use nalgebra::DMatrix;
use sinew_dynamics::{cholesky, Workspace};
use sinew_model::KinematicState;

/// One tick's dynamics for the integrator: the tick's muscle torques held, everything else
/// evaluated where the integrator asks.
pub(super) struct TickDynamics<'a> {
    pub(super) simulation: &'a Simulation,
    pub(super) buffers: TickBuffers,
    /// Whether the dampers (the limit forces' `−c·q̇` terms and the extra damping) act in the
    /// smooth forces this tick rather than in the kick.
    pub(super) explicit_dampers: bool,
    /// The substep length for which the next smooth evaluation decides `explicit_dampers`
    /// ([`SplitDynamics::take_dampers_where_stable`]).
    pub(super) deciding: Option<f64>,
}

/// What [`TickDynamics`] evaluates into: sized once, reused every stage and tick.
#[derive(Clone, Debug)]
pub(super) struct TickBuffers {
    /// Kinematics, `M`, `C` and `∂V/∂q` at the stage being evaluated (or at the end of the
    /// last tick, where the next one starts).
    pub(super) equations: CachedEquations,
    limits: LimitLinearization,
    /// The free coordinates not locked.
    moving: Vec<usize>,
    /// All coordinates (the limits read coupled ones too).
    all: Vec<f64>,
    /// `n × n`: the implicit step's matrix `M − h·D − h²·K`.
    jacobian: DMatrix<f64>,
    /// Per free coordinate: generalized forces, right-hand side, Newton iterate and step.
    tau: Vec<f64>,
    rhs: Vec<f64>,
    change: Vec<f64>,
    step: Vec<f64>,
    qk: Vec<f64>,
    vk: Vec<f64>,
    /// Cholesky factor scratch.
    factor: Vec<f64>,
    /// The diagonal of `M⁻¹` (the dampers' rate bound).
    inverse_diagonal: Vec<f64>,
    /// `∂τ/∂q` and `∂τ/∂q̇` of the forces held over the tick (muscles, spring loads).
    pub(super) stiffness: DMatrix<f64>,
    pub(super) damping: DMatrix<f64>,
    /// Coordinates and speeds at the tick's start, where the muscle torques were evaluated.
    pub(super) start_q: Vec<f64>,
    pub(super) start_v: Vec<f64>,
    /// The limit springs at the tick's start, held in the smooth forces where not stiff.
    pub(super) start_springs: HeldSprings,
    /// [`Integrator::GeneralizedAlpha`]'s algorithmic accelerations, carried between ticks.
    ///
    /// [`Integrator::GeneralizedAlpha`]: crate::Integrator::GeneralizedAlpha
    pub(super) alpha: AlphaState,
}

/// The generalized-α method's algorithmic accelerations at the end of its last step, and the
/// state they belong to: a tick starting anywhere else (the first, after RK4's substeps, after
/// [`Simulation::set_state`]) starts from the true accelerations `M⁻¹ f` there.
#[derive(Clone, Debug)]
pub(super) struct AlphaState {
    pub(super) accelerations: Vec<f64>,
    pub(super) q: Vec<f64>,
    pub(super) v: Vec<f64>,
    pub(super) valid: bool,
    /// The last step's length, mass matrix, inertial and gravity forces `C + ∂V/∂q` at its
    /// start, and the balance's acceleration `(1−α_m)·a₁ + α_m·a₀`: what the next step needs to
    /// see how far the forces the step does not linearize moved over it.
    pub(super) step: f64,
    pub(super) mass: DMatrix<f64>,
    pub(super) nonlinear: Vec<f64>,
    pub(super) balance: Vec<f64>,
    /// That change, `Δ(−C − ∂V/∂q) − ΔM·ā` over the last step, taken again over this one.
    pub(super) extrapolated: Vec<f64>,
}

impl AlphaState {
    /// Whether these accelerations were left at exactly `q`, `v`.
    pub(super) fn holds_at(&self, q: &[f64], v: &[f64]) -> bool {
        self.valid && same_bits(&self.q, q) && same_bits(&self.v, v)
    }
}

/// Whether `a` and `b` hold the same numbers to the bit (a state a cache was made at).
fn same_bits(a: &[f64], b: &[f64]) -> bool {
    // Every pair compared, without an early exit (a few coordinates: no branch per pair).
    a.len() == b.len() && a.iter().zip(b).fold(true, |same, (x, y)| same & (x.to_bits() == y.to_bits()))
}

/// The limit springs' generalized forces `τ_s(q₀)` at the tick's start and their stiffness
/// there: held in the RK4 stages for the coordinates where `h²·|k|·(M⁻¹)ᵢᵢ ≤ 1`, the kick
/// applying their change; wholly in the kick elsewhere (MoBL-ARMS's 1.6·10⁶ N m/rad wrist
/// limits deep in, whose held force would change far within a tick) and under semi-implicit
/// Euler (whose `q += h·v` after the speed leaves no position error to the split).
#[derive(Clone, Debug, Default)]
pub(super) struct HeldSprings {
    /// Forces and stiffness at the tick's start (speeds zero: the springs alone).
    at_start: LimitLinearization,
    zeros: Vec<f64>,
    /// The forces held this tick (zero where not).
    pub(super) held: Vec<f64>,
}

impl HeldSprings {
    /// None held, sized for `n` free coordinates.
    pub(super) fn clear(&mut self, n: usize) {
        self.held.clear();
        self.held.resize(n, 0.0);
    }

    /// The springs of `limits` at `state`, none held until [`HeldSprings::hold_where_stable`].
    pub(super) fn linearize(&mut self, limits: &crate::limits::LimitForces, state: &sinew_model::KinematicState) {
        let n = self.held.len();
        self.zeros.clear();
        self.zeros.resize(n, 0.0);
        limits.linearize_coordinates(&state.q, &state.dependence, &self.zeros, &mut self.at_start);
        self.clear(n);
    }

    /// Holds the springs where `h²·|k_i|·inverse_diagonal_i ≤ 1`.
    fn hold_where_stable(&mut self, h: f64, inverse_diagonal: &[f64]) {
        for i in 0..self.held.len().min(self.at_start.forces.len()) {
            let stiff = h * h * self.at_start.stiffness[i].abs() * inverse_diagonal[i] > 1.0;
            self.held[i] = if stiff { 0.0 } else { self.at_start.forces[i] };
        }
    }
}

impl TickBuffers {
    pub(super) fn new(sim: &Simulation) -> TickBuffers {
        let n = sim.q.len();
        TickBuffers {
            equations: CachedEquations {
                workspace: sim.arm.bodies.workspace(sim.arm.paths.skeleton()),
                one: sim.arm.bodies.lane_workspace(sim.arm.paths.skeleton()),
                q1: vec![sinew_model::lanes::Lanes([0.0]); n],
                v1: vec![sinew_model::lanes::Lanes([0.0]); n],
                q: vec![0.0; n],
                v: vec![0.0; n],
                valid: false,
                state_elsewhere: false,
            },
            limits: LimitLinearization::default(),
            moving: Vec::with_capacity(n),
            all: sim.arm.paths.skeleton().default_coordinates(),
            jacobian: DMatrix::zeros(n, n),
            tau: vec![0.0; n],
            rhs: vec![0.0; n],
            change: vec![0.0; n],
            step: vec![0.0; n],
            qk: vec![0.0; n],
            vk: vec![0.0; n],
            factor: Vec::new(),
            inverse_diagonal: vec![0.0; n],
            stiffness: DMatrix::zeros(n, n),
            damping: DMatrix::zeros(n, n),
            start_q: vec![0.0; n],
            start_v: vec![0.0; n],
            start_springs: HeldSprings { held: vec![0.0; n], ..HeldSprings::default() },
            alpha: AlphaState {
                accelerations: vec![0.0; n],
                q: vec![0.0; n],
                v: vec![0.0; n],
                valid: false,
                step: 0.0,
                mass: DMatrix::zeros(n, n),
                nonlinear: vec![0.0; n],
                balance: vec![0.0; n],
                extrapolated: vec![0.0; n],
            },
        }
    }
}

/// The equations of motion with the state they were evaluated at, so that the end of one tick
/// (evaluated for the kinematic read-out) serves the start of the next.
#[derive(Clone, Debug)]
pub(super) struct CachedEquations {
    workspace: Workspace,
    /// The same evaluated as a block of one person ([`RigidBodies::equations_of_motion_lanes`]:
    /// the model's structure worked out once, so faster than the general pass by a third)
    /// and copied into `workspace`, with the coordinates and speeds as lanes of one.
    ///
    /// [`RigidBodies::equations_of_motion_lanes`]: sinew_dynamics::RigidBodies::equations_of_motion_lanes
    one: sinew_dynamics::WorkspaceLanes<1>,
    q1: Vec<sinew_model::lanes::Lanes<1>>,
    v1: Vec<sinew_model::lanes::Lanes<1>>,
    /// The free coordinates and speeds `workspace` holds the equations of motion at.
    q: Vec<f64>,
    v: Vec<f64>,
    /// Whether it holds them (false after [`RigidBodies::mass_matrix_at`] overwrote `C`).
    ///
    /// [`RigidBodies::mass_matrix_at`]: sinew_dynamics::RigidBodies::mass_matrix_at
    valid: bool,
    /// Whether the kinematic state they were evaluated with is not in `workspace` but in the
    /// person's read-out (taken from a block's lane, [`CachedEquations::take_lane`]): valid
    /// while the read-out is at `q`, and put back into `workspace` before it is used there.
    state_elsewhere: bool,
}

/// A person's read-out kinematics and the coordinates they are at (`Simulation::kinematics`,
/// `Simulation::kinematics_at`).
pub(super) type ReadOut<'a> = (&'a KinematicState, &'a [f64]);

impl CachedEquations {
    /// The kinematic state the held equations were evaluated with, unless it is in the
    /// person's read-out ([`CachedEquations::kinematics_elsewhere`]).
    pub(super) fn state(&self) -> &KinematicState {
        self.workspace.state()
    }

    /// Whether the held equations' kinematic state is in the person's read-out.
    pub(super) fn kinematics_elsewhere(&self) -> bool {
        self.state_elsewhere
    }

    /// The kinematic state of the held equations: `read_out` when they left it there.
    pub(super) fn kinematic_state<'a>(&'a self, read_out: &'a KinematicState) -> &'a KinematicState {
        if self.state_elsewhere {
            read_out
        } else {
            self.workspace.state()
        }
    }

    /// The mass matrix held (whatever state it is at).
    pub(super) fn mass_matrix(&self) -> &DMatrix<f64> {
        self.workspace.mass_matrix()
    }

    /// The held equations when they are at exactly `q`, `v` (what [`CachedEquations::at`]
    /// would give without evaluating), their kinematic state [`CachedEquations::kinematic_state`]
    /// (with the person's read-out at `read_out_at`).
    pub(super) fn held_at(&self, q: &[f64], v: &[f64], read_out_at: &[f64]) -> Option<&Workspace> {
        let state_there = !self.state_elsewhere || same_bits(read_out_at, &self.q);
        (self.valid && state_there && same_bits(&self.q, q) && same_bits(&self.v, v)).then_some(&self.workspace)
    }

    /// Lane `l` of `lanes` (the equations of motion of a block of people, evaluated together)
    /// as this person's, held at `q`, `v` (the lane's state), its kinematics written into
    /// `read_out` (the person's, which then is at `q`) and not into the workspace.
    pub(super) fn take_lane<const L: usize>(
        &mut self,
        lanes: &sinew_dynamics::WorkspaceLanes<L>,
        l: usize,
        q: &[f64],
        v: &[f64],
        read_out: &mut KinematicState,
    ) {
        lanes.copy_person_split_into(l, &mut self.workspace, read_out);
        self.q.copy_from_slice(q);
        self.v.copy_from_slice(v);
        self.valid = true;
        self.state_elsewhere = true;
    }

    /// The kinematic state back from the person's read-out into the workspace, when the held
    /// equations left it there; when the read-out has moved on, the equations are no longer
    /// held.
    fn take_state_back(&mut self, (read_out, read_out_at): ReadOut) {
        if self.state_elsewhere {
            if self.valid && same_bits(read_out_at, &self.q) {
                self.workspace.state_mut().clone_from(read_out);
            } else {
                self.valid = false;
            }
            self.state_elsewhere = false;
        }
    }

    /// Kinematics, `M`, `C` and `∂V/∂q` at `q`, `v`: evaluated unless already held (the same
    /// bits of `q` and `v`), `read_out` the person's kinematics (where they may be held).
    pub(super) fn at(&mut self, arm: &ArmModel, q: &[f64], v: &[f64], read_out: ReadOut) -> &mut Workspace {
        self.take_state_back(read_out);
        if !(self.valid && same_bits(&self.q, q) && same_bits(&self.v, v)) {
            // The same numbers as `equations_of_motion` into the workspace (sinew-dynamics's
            // `tests/lanes_match.rs`: lane by lane equal, `copy_person_into` included).
            set_lanes_of_one(&mut self.q1, q);
            set_lanes_of_one(&mut self.v1, v);
            arm.bodies.equations_of_motion_lanes(arm.paths.skeleton(), &self.q1, &self.v1, &mut self.one);
            self.one.copy_person_into(0, &mut self.workspace);
            self.q.copy_from_slice(q);
            self.v.copy_from_slice(v);
            self.valid = true;
        }
        &mut self.workspace
    }

    /// Kinematics and `M` at `q` (for the implicit kick): the equations of motion held when they
    /// are at `q` (whatever their speeds), else [`RigidBodies::mass_matrix_at`] into the
    /// workspace, which then no longer holds them.
    ///
    /// [`RigidBodies::mass_matrix_at`]: sinew_dynamics::RigidBodies::mass_matrix_at
    fn mass_at(&mut self, arm: &ArmModel, q: &[f64], read_out: ReadOut) -> &Workspace {
        self.take_state_back(read_out);
        if !(self.valid && same_bits(&self.q, q)) {
            self.valid = false;
            // As a block of one, like `at` (the same `M` and `∂V/∂q` as `mass_matrix_at`; the
            // body motions, which nothing reads until `at` evaluates again, at rest).
            set_lanes_of_one(&mut self.q1, q);
            arm.bodies.mass_matrix_at_lanes(arm.paths.skeleton(), &self.q1, &mut self.one);
            self.one.copy_person_into(0, &mut self.workspace);
        }
        &self.workspace
    }
}

/// `values` as lanes of one person.
fn set_lanes_of_one(lanes: &mut [sinew_model::lanes::Lanes<1>], values: &[f64]) {
    for (lane, &value) in lanes.iter_mut().zip(values) {
        lane.0[0] = value;
    }
}

/// Copies the poses, Jacobians, coordinates and their dependence of `from` into `to` (of the
/// same skeleton), without allocating: what [`sinew_model::Skeleton::update`] would compute.
pub(super) fn copy_kinematics(from: &KinematicState, to: &mut KinematicState) {
    to.q.copy_from_slice(&from.q);
    to.poses.copy_from_slice(&from.poses);
    to.jacobians.copy_from_slice(&from.jacobians);
    to.dependence.copy_from_slice(&from.dependence);
}

/// The forces a one-solve step starts from at `eom`'s state and speeds `v`: into `tau` the
/// muscles' held torques with `elastic_share` of an elastic tendon's held change over the tick,
/// and the loads'; into `limits` the limit forces, stiffness and damping (zero with the limits
/// off).
fn held_forces(sim: &Simulation, eom: &Workspace, v: &[f64], elastic_share: f64, tau: &mut [f64], limits: &mut LimitLinearization) {
    tau.copy_from_slice(&sim.muscle_torques);
    if sim.options.muscles {
        for (tau, held) in tau.iter_mut().zip(&sim.fibers.held_torques) {
            *tau += elastic_share * held;
        }
    }
    for load in &sim.loads {
        load.add_generalized_forces(eom.state(), tau);
    }
    if sim.options.limits {
        sim.arm.limits.linearize_coordinates(&eom.state().q, &eom.state().dependence, v, limits);
    } else {
        for part in [&mut limits.forces, &mut limits.stiffness, &mut limits.damping] {
            part.clear();
            part.resize(tau.len(), 0.0);
        }
    }
}

/// Most Newton iterations of the implicit part of a step.
const KICK_ITERATIONS: usize = 6;

/// The largest `h·ρ` at which the dampers go into the explicit step, `ρ` a bound on their
/// fastest rate: the classical Runge-Kutta method is stable for `h·λ` down to −2.79 on the
/// real axis, and at `h·λ = −1` its `e^{−1}` is 2 % high.
const EXPLICIT_DAMPING_RATE: f64 = 1.0;

impl SplitDynamics for TickDynamics<'_> {
    /// `M q̈ = τ_m + τ_s(q₀) + Jᵀf − C − ∂V/∂q`, locked coordinates held still, `τ_s(q₀)` the
    /// limit springs held at the tick's start; with the dampers' forces when they are explicit
    /// this tick.
    ///
    /// Held here, a spring pressing a coordinate onto its limit balances the forces it holds
    /// back in the stages too. Left wholly to the kick, it did not: the stages accelerated the
    /// coordinate at `a` into the limit, the kick took the speed back and with it `h²·a` of
    /// position where the stages had moved `h²·a/2`, and the coordinate sat still at a speed
    /// of `h·a/2` (the real lab trial's elbow on its limit: pro_sup held at −0.7 rad/s and 10°
    /// off its target, the controller reading that speed as motion).
    fn smooth_acceleration(&mut self, q: &[f64], v: &[f64], out: &mut [f64]) -> bool {
        let sim = self.simulation;
        let b = &mut self.buffers;
        let eom = b.equations.at(&sim.arm, q, v, (&sim.kinematics, &sim.kinematics_at));
        b.tau.copy_from_slice(&sim.muscle_torques);
        // An elastic tendon's force over the tick: its trapezoidal mean's held part (none
        // while the muscles are off: the prediction is not refreshed then).
        if sim.options.muscles {
            for (tau, held) in b.tau.iter_mut().zip(&sim.fibers.held_torques) {
                *tau += held;
            }
        }
        for load in &sim.loads {
            load.add_generalized_forces(eom.state(), &mut b.tau);
        }
        let (bias, gravity) = (eom.bias_forces(), eom.gravity_torque());
        let n = b.rhs.len();
        for i in 0..n {
            b.rhs[i] = b.tau[i] - bias[i];
            if sim.options.gravity {
                b.rhs[i] -= gravity[i];
            }
        }
        sim.moving_into(&mut b.moving);
        if self.explicit_dampers || self.deciding.is_some() {
            // The limits' dampers are `∂τ/∂q̇·q̇`, exactly linear in the speed.
            let state = eom.state();
            sim.arm.limits.damping_coordinates(&state.q, &state.dependence, n, &mut b.limits.damping);
            if !sim.options.limits {
                b.limits.damping.fill(0.0);
            }
        }
        if let Some(h) = self.deciding.take() {
            // h·tr(M⁻¹ D) ≤ 1 (`take_dampers_where_stable`); at a singular pose the dampers
            // stay implicit, and the solve below fails.
            let factored = (sim.options.limits || sim.options.damping != 0.0)
                && cholesky::inverse_diagonal_subset(eom.mass_matrix(), &b.moving, &mut b.inverse_diagonal, &mut b.factor);
            self.explicit_dampers =
                factored && h * (0..n).map(|i| b.inverse_diagonal[i] * (sim.options.damping - b.limits.damping[i])).sum::<f64>() <= EXPLICIT_DAMPING_RATE;
            if factored && sim.options.limits {
                b.start_springs.hold_where_stable(h, &b.inverse_diagonal);
            }
        }
        if self.explicit_dampers {
            for i in 0..n {
                b.rhs[i] += (b.limits.damping[i] - sim.options.damping) * v[i];
            }
        }
        for i in 0..n {
            b.rhs[i] += b.start_springs.held[i];
        }
        b.equations.at(&sim.arm, q, v, (&sim.kinematics, &sim.kinematics_at)).solve(&b.moving, &b.rhs, out)
    }

    /// Decided at the next smooth evaluation, from its state and mass matrix: explicit when
    /// `h·tr(M⁻¹ D) ≤ 1`, with `D ≥ 0` the dampers' diagonal there (the limits' damping plus
    /// the extra damping): `tr(D^{1/2} M⁻¹ D^{1/2})` bounds the fastest rate of
    /// `M q̈ = −D q̇`. MoBL-ARMS's always-on limit dampers (0.1 N m s/rad, 0.025 on flexion) on
    /// the forearm and hand give 480 to 730 s⁻¹ in issue 18's arm run: explicit at 1 ms.
    fn take_dampers_where_stable(&mut self, h: f64) {
        self.explicit_dampers = false;
        self.deciding = Some(h);
    }

    /// The limit dampers, the extra damping, and the change of the limit springs' and the
    /// muscles' held forces over the step, implicitly: `(M − h·D − h²·K) Δv = h·(τ_limits −
    /// τ_s(q₀) − c·v + K_m (q − q₀) + D_m (v − v₀))`, `D`, `K` the sums of the limits' and
    /// muscles' parts; without the dampers when they act in the smooth forces this tick.
    fn implicit_kick(&mut self, q: &mut [f64], v: &mut [f64], h: f64) -> bool {
        let (sim, explicit_dampers) = (self.simulation, self.explicit_dampers);
        let n = q.len();
        if !sim.options.limits && (sim.options.damping == 0.0 || explicit_dampers) && !sim.options.muscles {
            return true;
        }
        let skeleton = sim.arm.paths.skeleton();
        let TickBuffers {
            equations,
            limits,
            moving,
            all,
            jacobian,
            rhs: residual,
            change,
            step,
            qk,
            vk,
            factor,
            stiffness,
            damping,
            start_q: q0,
            start_v: v0,
            start_springs,
            ..
        } = &mut self.buffers;
        sim.moving_into(moving);
        let eom = equations.mass_at(&sim.arm, q, (&sim.kinematics, &sim.kinematics_at));
        let (mass, dependence) = (eom.mass_matrix(), &eom.state().dependence);
        // Newton's method on the implicit equation; the limit springs are strongly nonlinear
        // where they ramp in, and one linearization alone overshoots from tick to tick.
        change.fill(0.0);
        for _ in 0..KICK_ITERATIONS {
            for i in 0..n {
                qk[i] = q[i] + h * change[i];
                vk[i] = v[i] + change[i];
            }
            if sim.options.limits {
                // Coordinates only (no poses): the limits depend on nothing else, and the
                // slopes of the couplings barely change within a step.
                for (&i, &x) in skeleton.free_coordinates().iter().zip(qk.iter()) {
                    all[i] = x;
                }
                skeleton.apply_couplings(all);
                sim.arm.limits.linearize_coordinates(all, dependence, vk, limits);
            } else {
                for part in [&mut limits.forces, &mut limits.stiffness, &mut limits.damping] {
                    part.clear();
                    part.resize(n, 0.0);
                }
            }
            for i in 0..n {
                let (mut force, mut inertia) = (0.0, 0.0);
                for j in 0..n {
                    force += stiffness[(i, j)] * (qk[j] - q0[j]) + damping[(i, j)] * (vk[j] - v0[j]);
                    inertia += mass[(i, j)] * change[j];
                    jacobian[(i, j)] = mass[(i, j)] - damping[(i, j)] * h - stiffness[(i, j)] * (h * h);
                }
                force += limits.forces[i] - start_springs.held[i];
                jacobian[(i, i)] -= h * h * limits.stiffness[i];
                if explicit_dampers {
                    force -= limits.damping[i] * vk[i];
                } else {
                    force -= sim.options.damping * vk[i];
                    jacobian[(i, i)] -= h * (limits.damping[i] - sim.options.damping);
                }
                residual[i] = force * h - inertia;
            }
            if !cholesky::solve_subset(jacobian, moving, residual, step, factor) {
                return false;
            }
            let size = step.iter().fold(0.0f64, |m, x| m.max(x.abs()));
            for i in 0..n {
                change[i] += step[i];
            }
            if size < 1e-10 {
                break;
            }
        }
        for i in 0..n {
            v[i] += change[i];
            q[i] += h * change[i];
        }
        true
    }

    /// Everything in one linear solve at `q`, `v`: `f = τ_m + K_m (q − q₀) + D_m (v − v₀) +
    /// τ_loads + τ_limits − c·v − C − ∂V/∂q` (the held muscle torques carried to the substep by
    /// their slopes), `K`, `D` the sums of the muscles', spring loads', limits' and the extra
    /// damping's parts, and `(M − h·D − h²·K) Δv = h·(f + h·K·v)`: backward Euler's
    /// `M Δv = h·f(q + h·(v + Δv), v + Δv)` with `f` linearized at the start.
    fn linearly_implicit_step(&mut self, q: &mut [f64], v: &mut [f64], h: f64) -> bool {
        let sim = self.simulation;
        let n = q.len();
        let TickBuffers { equations, limits, moving, jacobian, tau, rhs, step, factor, stiffness, damping, start_q: q0, start_v: v0, .. } = &mut self.buffers;
        sim.moving_into(moving);
        let eom = &*equations.at(&sim.arm, q, v, (&sim.kinematics, &sim.kinematics_at));
        held_forces(sim, eom, v, 1.0, tau, limits);
        let (mass, bias, gravity) = (eom.mass_matrix(), eom.bias_forces(), eom.gravity_torque());
        let c = sim.options.damping;
        for i in 0..n {
            let mut force = tau[i] - bias[i] + limits.forces[i] - c * v[i] + h * limits.stiffness[i] * v[i];
            if sim.options.gravity {
                force -= gravity[i];
            }
            for j in 0..n {
                force += stiffness[(i, j)] * (q[j] - q0[j] + h * v[j]) + damping[(i, j)] * (v[j] - v0[j]);
                jacobian[(i, j)] = mass[(i, j)] - h * damping[(i, j)] - h * h * stiffness[(i, j)];
            }
            jacobian[(i, i)] -= h * (limits.damping[i] - c) + h * h * limits.stiffness[i];
            rhs[i] = h * force;
        }
        if !cholesky::solve_subset(jacobian, moving, rhs, step, factor) {
            return false;
        }
        for i in 0..n {
            v[i] += step[i];
            q[i] += h * v[i];
        }
        true
    }

    /// One linearized generalized-α step: `f`, `K`, `D` as for
    /// [`SplitDynamics::linearly_implicit_step`] (the inertial forces' own derivatives left
    /// out), the balance `M·((1−α_m)·a₁ + α_m·a₀) = f + (1−α_f)·(K·Δq + D·Δv)` with Newmark's
    /// `Δq = h·v + h²·((½−β)·a₀ + β·a₁)`, `Δv = h·((1−γ)·a₀ + γ·a₁)`, solved for `a₁` in one
    /// Cholesky solve of `(1−α_m)·M − (1−α_f)·(h²β·K + hγ·D)`.
    fn generalized_alpha_step(&mut self, q: &mut [f64], v: &mut [f64], h: f64, span: (f64, f64), parameters: AlphaParameters) -> bool {
        let sim = self.simulation;
        let n = q.len();
        let AlphaParameters { alpha_m, alpha_f, gamma, beta } = parameters;
        let TickBuffers {
            equations,
            limits,
            moving,
            jacobian,
            tau,
            rhs,
            step,
            change,
            factor,
            stiffness,
            damping,
            start_q: q0,
            start_v: v0,
            alpha,
            qk: free_q,
            vk: free_v,
            ..
        } = &mut self.buffers;
        sim.moving_into(moving);
        let eom = &*equations.at(&sim.arm, q, v, (&sim.kinematics, &sim.kinematics_at));
        // An elastic tendon's change over the tick (the trapezoid's end value, see `fibers.rs`)
        // where the balance takes it: at the step's start and by `1 − α_f` of the step's share.
        held_forces(sim, eom, v, span.0 + (1.0 - alpha_f) * (span.1 - span.0), tau, limits);
        let (mass, bias, gravity) = (eom.mass_matrix(), eom.bias_forces(), eom.gravity_torque());
        let c = sim.options.damping;
        // `f` at the start, into `change`.
        for i in 0..n {
            let mut force = tau[i] - bias[i] + limits.forces[i] - c * v[i];
            if sim.options.gravity {
                force -= gravity[i];
            }
            for j in 0..n {
                force += stiffness[(i, j)] * (q[j] - q0[j]) + damping[(i, j)] * (v[j] - v0[j]);
            }
            change[i] = force;
        }
        // The forces the step does not linearize (gravity's and the inertial forces' pose and
        // speed dependence, the mass matrix's change): their change over the last step, seen
        // from this step's start, is taken again over this one (zero after any other start).
        let continues = alpha.holds_at(q, v) && alpha.step == h;
        for i in 0..n {
            let nonlinear = bias[i] + if sim.options.gravity { gravity[i] } else { 0.0 };
            alpha.extrapolated[i] = if continues {
                let inertial: f64 = (0..n).map(|j| (mass[(i, j)] - alpha.mass[(i, j)]) * alpha.balance[j]).sum();
                alpha.nonlinear[i] - nonlinear - inertial
            } else {
                0.0
            };
            alpha.nonlinear[i] = nonlinear;
        }
        if !alpha.holds_at(q, v) && !cholesky::solve_subset(mass, moving, change, &mut alpha.accelerations, factor) {
            return false;
        }
        let a0 = &alpha.accelerations;
        let (position_weight, speed_weight) = (h * h * beta, h * gamma);
        // The step's motion at `a₁ = 0` (Newmark's predictors), once per coordinate.
        for j in 0..n {
            free_q[j] = h * v[j] + h * h * (0.5 - beta) * a0[j];
            free_v[j] = h * (1.0 - gamma) * a0[j];
        }
        for i in 0..n {
            let mut force = change[i] + (1.0 - alpha_f) * alpha.extrapolated[i];
            for j in 0..n {
                let (free_q, free_v) = (free_q[j], free_v[j]);
                let (k, d) = (stiffness[(i, j)], damping[(i, j)]);
                force += (1.0 - alpha_f) * (k * free_q + d * free_v) - alpha_m * mass[(i, j)] * a0[j];
                jacobian[(i, j)] = (1.0 - alpha_m) * mass[(i, j)] - (1.0 - alpha_f) * (position_weight * k + speed_weight * d);
            }
            let (k, d) = (limits.stiffness[i], limits.damping[i] - c);
            force += (1.0 - alpha_f) * (k * (h * v[i] + h * h * (0.5 - beta) * a0[i]) + d * h * (1.0 - gamma) * a0[i]);
            jacobian[(i, i)] -= (1.0 - alpha_f) * (position_weight * k + speed_weight * d);
            rhs[i] = force;
        }
        if !cholesky::solve_subset(jacobian, moving, rhs, step, factor) {
            return false;
        }
        for i in 0..n {
            q[i] += h * v[i] + h * h * ((0.5 - beta) * a0[i] + beta * step[i]);
            v[i] += h * ((1.0 - gamma) * a0[i] + gamma * step[i]);
            alpha.balance[i] = (1.0 - alpha_m) * step[i] + alpha_m * a0[i];
        }
        alpha.mass.copy_from(mass);
        alpha.step = h;
        alpha.accelerations.copy_from_slice(step);
        alpha.q.copy_from_slice(q);
        alpha.v.copy_from_slice(v);
        alpha.valid = true;
        true
    }
}
