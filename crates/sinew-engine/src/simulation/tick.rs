//! One tick's dynamics for the integrator: the smooth forces evaluated where it asks, the
//! stiff ones (limit springs, muscle and spring-load stiffness and damping) applied implicitly.

use super::{ArmModel, Simulation};
use crate::integrator::SplitDynamics;
use crate::limits::LimitLinearization;
use nalgebra::DMatrix;
use sinew_dynamics::{cholesky, Workspace};
use sinew_model::KinematicState;

/// One tick's dynamics for the integrator: the tick's muscle torques held, everything else
/// evaluated where the integrator asks.
pub(super) struct TickDynamics<'a> {
    pub(super) simulation: &'a Simulation,
    pub(super) buffers: TickBuffers,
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
    /// `∂τ/∂q` and `∂τ/∂q̇` of the forces held over the tick (muscles, spring loads).
    pub(super) stiffness: DMatrix<f64>,
    pub(super) damping: DMatrix<f64>,
    /// Coordinates and speeds at the tick's start, where the muscle torques were evaluated.
    pub(super) start_q: Vec<f64>,
    pub(super) start_v: Vec<f64>,
}

impl TickBuffers {
    pub(super) fn new(sim: &Simulation) -> TickBuffers {
        let n = sim.q.len();
        TickBuffers {
            equations: CachedEquations { workspace: sim.arm.bodies.workspace(sim.arm.paths.skeleton()), q: vec![0.0; n], v: vec![0.0; n], valid: false },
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
            stiffness: DMatrix::zeros(n, n),
            damping: DMatrix::zeros(n, n),
            start_q: vec![0.0; n],
            start_v: vec![0.0; n],
        }
    }
}

/// The equations of motion with the state they were evaluated at, so that the end of one tick
/// (evaluated for the kinematic read-out) serves the start of the next.
#[derive(Clone, Debug)]
pub(super) struct CachedEquations {
    workspace: Workspace,
    /// The free coordinates and speeds `workspace` holds the equations of motion at.
    q: Vec<f64>,
    v: Vec<f64>,
    /// Whether it holds them (false after [`RigidBodies::mass_matrix_at`] overwrote `C`).
    ///
    /// [`RigidBodies::mass_matrix_at`]: sinew_dynamics::RigidBodies::mass_matrix_at
    valid: bool,
}

impl CachedEquations {
    /// Kinematics, `M`, `C` and `∂V/∂q` at `q`, `v`: evaluated unless already held (the same
    /// bits of `q` and `v`).
    pub(super) fn at(&mut self, arm: &ArmModel, q: &[f64], v: &[f64]) -> &mut Workspace {
        let same = |a: &[f64], b: &[f64]| a.iter().zip(b).all(|(x, y)| x.to_bits() == y.to_bits());
        if !(self.valid && same(&self.q, q) && same(&self.v, v)) {
            arm.bodies.equations_of_motion(arm.paths.skeleton(), q, v, &mut self.workspace);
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
    fn mass_at(&mut self, arm: &ArmModel, q: &[f64]) -> &Workspace {
        if !(self.valid && self.q.iter().zip(q).all(|(x, y)| x.to_bits() == y.to_bits())) {
            self.valid = false;
            arm.bodies.mass_matrix_at(arm.paths.skeleton(), q, &mut self.workspace);
        }
        &self.workspace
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

/// Most Newton iterations of the implicit part of a step.
const KICK_ITERATIONS: usize = 6;

impl SplitDynamics for TickDynamics<'_> {
    /// `M q̈ = τ_m + Jᵀf − C − ∂V/∂q`, locked coordinates held still.
    fn smooth_acceleration(&mut self, q: &[f64], v: &[f64], out: &mut [f64]) -> bool {
        let sim = self.simulation;
        let b = &mut self.buffers;
        let eom = b.equations.at(&sim.arm, q, v);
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
        for i in 0..b.rhs.len() {
            b.rhs[i] = b.tau[i] - bias[i];
            if sim.options.gravity {
                b.rhs[i] -= gravity[i];
            }
        }
        sim.moving_into(&mut b.moving);
        b.equations.at(&sim.arm, q, v).solve(&b.moving, &b.rhs, out)
    }

    /// The limit springs and dampers, the extra damping, and the change of the muscles' held
    /// torques over the step, implicitly: `(M − h·D − h²·K) Δv = h·(τ_limits − c·v +
    /// K_m (q − q₀) + D_m (v − v₀))`, `D`, `K` the sums of the limits' and muscles' parts.
    fn implicit_kick(&mut self, q: &mut [f64], v: &mut [f64], h: f64) -> bool {
        let sim = self.simulation;
        let n = q.len();
        if !sim.options.limits && sim.options.damping == 0.0 && !sim.options.muscles {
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
            ..
        } = &mut self.buffers;
        sim.moving_into(moving);
        let eom = equations.mass_at(&sim.arm, q);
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
                force += limits.forces[i] - sim.options.damping * vk[i];
                jacobian[(i, i)] -= h * (limits.damping[i] - sim.options.damping) + h * h * limits.stiffness[i];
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
        let eom = &*equations.at(&sim.arm, q, v);
        tau.copy_from_slice(&sim.muscle_torques);
        if sim.options.muscles {
            for (tau, held) in tau.iter_mut().zip(&sim.fibers.held_torques) {
                *tau += held;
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
                part.resize(n, 0.0);
            }
        }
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
}
