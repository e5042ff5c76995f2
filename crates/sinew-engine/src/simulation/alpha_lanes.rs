//! The Step stage of a block of people stepped together ([`super::step_together`]), in lanes
//! of people: a tick that [`Integrator::GeneralizedAlpha`] takes in one step, for the people
//! whose tick continues the last one's (the algorithmic accelerations and the equations of
//! motion held at the state the tick starts from), assembled and solved for [`LANES`] people at
//! once (the Cholesky solve of the step's matrix on lanes, [`sinew_dynamics::solve_subset_lanes`]).
//!
//! Every lane does `tick.rs`'s `generalized_alpha_step`'s operations in its order, so each
//! person's new state is the same bits as its own step (`tests/people_together.rs` compares
//! them). A person the lanes do not take (another integrator, two steps or RK4's substeps this
//! tick, locks, loads, a tick that does not continue the last) is stepped alone.

use super::muscles_together::{MuscleLanes, LANES};
use super::Simulation;
use crate::integrator::{substeps_for, AlphaParameters};
use crate::{Integrator, SimulationError};
use sinew_dynamics::{solve_subset_lanes, FactorLanes};
use sinew_model::lanes::Lanes;
use std::borrow::BorrowMut;
use std::sync::Arc;

type Block = Lanes<LANES>;

/// The scratch of the lanes' step, sized at its first use.
#[derive(Clone, Debug, Default)]
pub(super) struct AlphaLanes {
    /// Per free coordinate (`n` of them; `n × n` column-major for the matrices): the people's
    /// state, forces and held equations gathered, then the step's results.
    q: Vec<Block>,
    v: Vec<Block>,
    tau: Vec<Block>,
    bias: Vec<Block>,
    gravity: Vec<Block>,
    limit_forces: Vec<Block>,
    limit_stiffness: Vec<Block>,
    limit_damping: Vec<Block>,
    mass: Vec<Block>,
    last_mass: Vec<Block>,
    accelerations: Vec<Block>,
    last_balance: Vec<Block>,
    last_nonlinear: Vec<Block>,
    change: Vec<Block>,
    nonlinear: Vec<Block>,
    extrapolated: Vec<Block>,
    free_q: Vec<Block>,
    free_v: Vec<Block>,
    jacobian: Vec<Block>,
    rhs: Vec<Block>,
    step: Vec<Block>,
    balance: Vec<Block>,
    factor: Option<FactorLanes<LANES>>,
    everyone: Vec<usize>,
    /// For the limits: every coordinate's values and slope on the free one it follows
    /// (`columns`), the free speeds, and the forces, stiffness and damping.
    all_q: Vec<[f64; LANES]>,
    slopes: Vec<[f64; LANES]>,
    columns: Vec<Option<usize>>,
    speeds: Vec<[f64; LANES]>,
    limits: [Vec<[f64; LANES]>; 3],
    /// Which lanes the step took, and which of those it solved (a positive definite matrix).
    taken: [bool; LANES],
    solved: [bool; LANES],
}

impl AlphaLanes {
    /// Whether lane `l`'s person was stepped here (its new state for [`take_alpha_lane`]).
    pub(super) fn stepped(&self, l: usize) -> bool {
        self.taken[l] && self.solved[l]
    }
}

impl Simulation {
    /// Whether this person's tick can be taken by the lanes' step: one generalized-α step from
    /// where the last one ended (its accelerations and equations of motion held there), no
    /// loads, no locked coordinate.
    fn takes_alpha_in_lanes(&self) -> bool {
        let dt = self.options.dt;
        let one_step = matches!(self.options.integrator, Integrator::GeneralizedAlpha { max_angle, max_substeps, .. } if substeps_for(&self.qdot, dt, max_angle, max_substeps) == 1);
        one_step
            && self.loads.is_empty()
            && !self.locked.iter().any(|&l| l)
            && self.tick_buffers.as_ref().is_some_and(|b| {
                b.equations.held_at(&self.q, &self.qdot, &self.kinematics_at).is_some() && b.alpha.holds_at(&self.q, &self.qdot) && b.alpha.step == dt
            })
    }
}

/// Sizes `v` for `len` lanes (every entry is written before it is read).
fn sized(v: &mut Vec<Block>, len: usize) {
    if v.len() != len {
        v.resize(len, Block::ZERO);
    }
}

/// Steps the people of `block` whose tick the lanes take (see
/// [`Simulation::takes_alpha_in_lanes`]; with the first person's options, their MuscleForce
/// stage done in `muscles`, whose stiffness and damping the step reads) into `s`, without
/// touching them: [`take_alpha_lane`] then gives each its new state.
pub(super) fn alpha_in_lanes<P: BorrowMut<Simulation>>(block: &[P], muscles: &MuscleLanes, s: &mut AlphaLanes) {
    let count = block.len().min(LANES);
    let options = block[0].borrow().options;
    s.taken = [false; LANES];
    s.solved = [false; LANES];
    let Integrator::GeneralizedAlpha { rho_infinity, .. } = options.integrator else { return };
    for (l, taken) in s.taken.iter_mut().enumerate().take(count) {
        let person = block[l].borrow();
        // One arm model for the lanes (its limits).
        *taken = person.options == options && Arc::ptr_eq(&person.arm, &block[0].borrow().arm) && person.takes_alpha_in_lanes();
    }
    let Some(donor) = s.taken.iter().position(|&t| t) else { return };
    let n = block[0].borrow().q.len();
    for v in [
        &mut s.q,
        &mut s.v,
        &mut s.tau,
        &mut s.bias,
        &mut s.gravity,
        &mut s.limit_forces,
        &mut s.limit_stiffness,
        &mut s.limit_damping,
        &mut s.accelerations,
        &mut s.last_balance,
        &mut s.last_nonlinear,
        &mut s.change,
        &mut s.nonlinear,
        &mut s.extrapolated,
        &mut s.free_q,
        &mut s.free_v,
        &mut s.rhs,
        &mut s.step,
        &mut s.balance,
    ] {
        sized(v, n);
    }
    for v in [&mut s.mass, &mut s.last_mass, &mut s.jacobian] {
        sized(v, n * n);
    }
    // Every coordinate's value and slope on its free one, the free one each follows (the
    // skeleton's, the same for every person: the donor's).
    let donor_state = {
        let person = block[donor].borrow();
        let buffers = person.tick_buffers.as_ref().expect("a person taken has ticked");
        s.columns.clear();
        s.columns.extend(buffers.equations.kinematic_state(&person.kinematics).dependence.iter().map(|d| d.map(|(j, _)| j)));
        s.columns.len()
    };
    s.all_q.resize(donor_state, [0.0; LANES]);
    s.slopes.resize(donor_state, [0.0; LANES]);
    s.speeds.resize(n, [0.0; LANES]);
    for part in &mut s.limits {
        part.resize(n, [0.0; LANES]);
    }
    let parameters = AlphaParameters::new(rho_infinity);
    // The tendons' share of the step (`tick.rs`'s `held_forces` for the one step's span 0..1).
    let share = 0.0 + (1.0 - parameters.alpha_f) * (1.0 - 0.0);
    for l in 0..LANES {
        // A lane not taken repeats a taken one, so that its numbers stay ordinary.
        let person = block[if s.taken[l] { l } else { donor }].borrow();
        let buffers = person.tick_buffers.as_ref().expect("a person taken has ticked");
        let eom = buffers.equations.held_at(&person.q, &person.qdot, &person.kinematics_at).expect("a person taken has its equations held");
        let state = buffers.equations.kinematic_state(&person.kinematics);
        let alpha = &buffers.alpha;
        for (i, lanes) in s.tau.iter_mut().enumerate() {
            let mut tau = person.muscle_torques[i];
            // (Held torques only where the law has elastic tendons; none under MuJoCo's.)
            if let (true, Some(held)) = (person.options.muscles, person.fibers.held_torques.get(i)) {
                tau += share * held;
            }
            lanes.0[l] = tau;
        }
        for (c, dependence) in state.dependence.iter().enumerate() {
            s.all_q[c][l] = state.q[c];
            s.slopes[c][l] = dependence.map_or(0.0, |(_, slope)| slope);
        }
        let (bias, gravity) = (eom.bias_forces(), eom.gravity_torque());
        for i in 0..n {
            s.q[i].0[l] = person.q[i];
            s.v[i].0[l] = person.qdot[i];
            s.bias[i].0[l] = bias[i];
            s.gravity[i].0[l] = gravity[i];
            s.speeds[i][l] = person.qdot[i];
            s.accelerations[i].0[l] = alpha.accelerations[i];
            s.last_balance[i].0[l] = alpha.balance[i];
            s.last_nonlinear[i].0[l] = alpha.nonlinear[i];
        }
        for (k, (&mass, &last)) in eom.mass_matrix().as_slice().iter().zip(alpha.mass.as_slice()).enumerate() {
            s.mass[k].0[l] = mass;
            s.last_mass[k].0[l] = last;
        }
    }
    let limits = options.limits.then(|| &block[donor].borrow().arm.limits);
    let (h, c, gravity) = (options.dt, options.damping, options.gravity);
    if s.everyone.len() != n {
        s.everyone = (0..n).collect();
    }
    // The limits, the step's assembly, its solve and the new state, compiled for the chosen
    // registers (the closure and what it calls inlined into one function).
    sinew_model::lanes::in_registers(
        #[inline(always)]
        || {
            // The limit forces, stiffness and damping of the block at once (zero with the
            // limits off).
            match limits {
                Some(limits) => {
                    let [forces, stiffness, damping] = &mut s.limits;
                    limits.linearize_lanes(&s.all_q, &s.columns, &s.slopes, &s.speeds, [forces, stiffness, damping]);
                }
                None => s.limits.iter_mut().for_each(|part| part.fill([0.0; LANES])),
            }
            for i in 0..n {
                (s.limit_forces[i], s.limit_stiffness[i], s.limit_damping[i]) = (Lanes(s.limits[0][i]), Lanes(s.limits[1][i]), Lanes(s.limits[2][i]));
            }
            assemble(s, muscles, n, h, c, gravity, parameters);
            let factor = s.factor.get_or_insert_with(|| FactorLanes::new(n));
            s.solved = solve_subset_lanes(&s.jacobian, n, &s.everyone, &s.rhs, &mut s.step, factor);
            finish(s, n, h, parameters);
        },
    );
}

/// The step's right-hand side and matrix, lane by lane `generalized_alpha_step`'s (its
/// `q₀ = q`, `v₀ = v`: the tick's start), from the gathered lanes and the muscles' stiffness
/// and damping (`K(i, j)`, `D(i, j)`: the upper triangles in `muscles`, mirrored).
#[inline(always)]
fn assemble(s: &mut AlphaLanes, muscles: &MuscleLanes, n: usize, h: f64, c: f64, gravity: bool, p: AlphaParameters) {
    let AlphaParameters { alpha_m, alpha_f, gamma, beta } = p;
    let (stiffness, damping) = muscles.stiffness_and_damping();
    let entry = |i: usize, j: usize| i.max(j) * n + i.min(j);
    let (stiffness, damping) = (|k: usize| Lanes(stiffness[k]), |k: usize| Lanes(damping[k]));
    let mass = |i: usize, j: usize| s.mass[i + j * n];
    // `f` at the start, into `change`; with the held forces' change since the tick's start,
    // which is this step's start (`K·0 + D·0`, kept for the single step's bits).
    let (start_q, start_v) = (&s.q, &s.v);
    for i in 0..n {
        let mut force = s.tau[i] - s.bias[i] + s.limit_forces[i] - c * s.v[i];
        if gravity {
            force -= s.gravity[i];
        }
        for j in 0..n {
            let (k, d) = (stiffness(entry(i, j)), damping(entry(i, j)));
            force += k * (s.q[j] - start_q[j]) + d * (s.v[j] - start_v[j]);
        }
        s.change[i] = force;
    }
    for i in 0..n {
        let nonlinear = s.bias[i] + if gravity { s.gravity[i] } else { Block::ZERO };
        let mut inertial = Block::splat(-0.0);
        for j in 0..n {
            inertial += (mass(i, j) - s.last_mass[i + j * n]) * s.last_balance[j];
        }
        s.extrapolated[i] = s.last_nonlinear[i] - nonlinear - inertial;
        s.nonlinear[i] = nonlinear;
    }
    let a0 = &s.accelerations;
    let (position_weight, speed_weight) = (h * h * beta, h * gamma);
    for j in 0..n {
        s.free_q[j] = h * s.v[j] + h * h * (0.5 - beta) * a0[j];
        s.free_v[j] = h * (1.0 - gamma) * a0[j];
    }
    for i in 0..n {
        let mut force = s.change[i] + (1.0 - alpha_f) * s.extrapolated[i];
        for j in 0..n {
            let (free_q, free_v) = (s.free_q[j], s.free_v[j]);
            let (k, d) = (stiffness(entry(i, j)), damping(entry(i, j)));
            force += (1.0 - alpha_f) * (k * free_q + d * free_v) - alpha_m * mass(i, j) * a0[j];
            s.jacobian[i + j * n] = (1.0 - alpha_m) * mass(i, j) - (1.0 - alpha_f) * (position_weight * k + speed_weight * d);
        }
        let (k, d) = (s.limit_stiffness[i], s.limit_damping[i] - c);
        force += (1.0 - alpha_f) * (k * (h * s.v[i] + h * h * (0.5 - beta) * a0[i]) + d * h * (1.0 - gamma) * a0[i]);
        s.jacobian[i + i * n] -= (1.0 - alpha_f) * (position_weight * k + speed_weight * d);
        s.rhs[i] = force;
    }
}

/// The new state and the balance from the solve's accelerations (into `q`, `v`, `balance`).
#[inline(always)]
fn finish(s: &mut AlphaLanes, n: usize, h: f64, p: AlphaParameters) {
    let AlphaParameters { alpha_m, gamma, beta, .. } = p;
    for i in 0..n {
        let (a0, a1) = (s.accelerations[i], s.step[i]);
        s.q[i] += h * s.v[i] + h * h * ((0.5 - beta) * a0 + beta * a1);
        s.v[i] += h * ((1.0 - gamma) * a0 + gamma * a1);
        s.balance[i] = (1.0 - alpha_m) * a1 + alpha_m * a0;
    }
}

/// Lane `l`'s step (taken and solved, [`AlphaLanes::stepped`]) as `person`'s tick: its
/// algorithmic accelerations carried, and the end of [`Simulation::integrate`] on its new state.
pub(super) fn take_alpha_lane(person: &mut Simulation, s: &AlphaLanes, l: usize) -> Result<(), SimulationError> {
    let n = person.q.len();
    let (mut q, mut qdot) = (std::mem::take(&mut person.next_q), std::mem::take(&mut person.next_qdot));
    q.resize(n, 0.0);
    qdot.resize(n, 0.0);
    for i in 0..n {
        (q[i], qdot[i]) = (s.q[i].0[l], s.v[i].0[l]);
    }
    let buffers = person.tick_buffers.as_mut().expect("a person taken has ticked");
    let mass = buffers.equations.mass_matrix();
    let alpha = &mut buffers.alpha;
    alpha.mass.copy_from(mass);
    for i in 0..n {
        alpha.extrapolated[i] = s.extrapolated[i].0[l];
        alpha.nonlinear[i] = s.nonlinear[i].0[l];
        alpha.balance[i] = s.balance[i].0[l];
        alpha.accelerations[i] = s.step[i].0[l];
    }
    alpha.step = person.options.dt;
    alpha.q.copy_from_slice(&q);
    alpha.v.copy_from_slice(&qdot);
    alpha.valid = true;
    person.end_step(q, qdot, Some(1))
}
