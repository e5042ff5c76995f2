//! The MuscleForce stage of a block of people stepped together ([`super::step_together`]), in
//! lanes of people: from the batch's fitted lengths and moment arms, each muscle's lengthening
//! speed, the generalized forces of the tensions and the muscles' stiffness and damping summed
//! for [`LANES`] people at once; the tensions themselves person by person
//! ([`sinew_muscle::PreparedMuscles`], four muscles to a register).
//!
//! Every sum is the one-person stage's own, term for term in the same order, so each person's
//! numbers are the same bits as its own [`Simulation::compute_muscle_forces`] on the batch's
//! paths (`tests/people_together.rs` compares them).

use super::muscle_law::LawMuscles;
use super::stiffness::{implicit_slopes, mirror_upper_triangle};
use super::Simulation;
use sinew_path::fit::{BatchState, FittedPaths};
use std::borrow::BorrowMut;

/// People in the lanes of one pass.
pub(super) const LANES: usize = super::PEOPLE_PER_BLOCK;

/// Most coordinates a group of fitted muscles may span for its stiffness block here, as
/// `linearize_muscles`'s blocks (MoBL-ARMS's groups span up to 5); a fit with wider groups is
/// stepped person by person.
pub(super) const WIDEST_GROUP: usize = 7;

type Lanes = [f64; LANES];

/// The scratch of the lanes' pass, sized at its first use.
#[derive(Clone, Debug)]
pub(super) struct MuscleLanes {
    /// `arms[m · n + j]`: moment arms; per free coordinate: speeds; per muscle: lengthening
    /// speeds, tensions and the slopes taken implicitly.
    arms: Vec<Lanes>,
    qdot: Vec<Lanes>,
    speeds: Vec<Lanes>,
    tensions: Vec<Lanes>,
    by_length: Vec<Lanes>,
    by_speed: Vec<Lanes>,
    /// `n × n` column-major: the upper triangles of the stiffness and damping.
    stiffness: Vec<Lanes>,
    damping: Vec<Lanes>,
    torques: Vec<Lanes>,
    /// One group's blocks being summed.
    block_stiffness: [[Lanes; WIDEST_GROUP]; WIDEST_GROUP],
    block_damping: [[Lanes; WIDEST_GROUP]; WIDEST_GROUP],
}

impl MuscleLanes {
    /// The last block's muscle stiffness and damping, upper triangles column-major
    /// (`[column · n + row]`, `row ≤ column`; the entries below are not written).
    pub(super) fn stiffness_and_damping(&self) -> (&[Lanes], &[Lanes]) {
        (&self.stiffness, &self.damping)
    }
}

impl Default for MuscleLanes {
    fn default() -> MuscleLanes {
        let block = [[[0.0; LANES]; WIDEST_GROUP]; WIDEST_GROUP];
        MuscleLanes {
            arms: Vec::new(),
            qdot: Vec::new(),
            speeds: Vec::new(),
            tensions: Vec::new(),
            by_length: Vec::new(),
            by_speed: Vec::new(),
            stiffness: Vec::new(),
            damping: Vec::new(),
            torques: Vec::new(),
            block_stiffness: block,
            block_damping: block,
        }
    }
}

impl Simulation {
    /// Whether this person's MuscleForce stage can run in lanes with others (its paths from the
    /// batch, [`Simulation::takes_batched_paths`], on a fit whose groups are at most
    /// [`WIDEST_GROUP`] wide): every muscle enabled, MuJoCo's law (no fibre states).
    pub(super) fn takes_muscles_in_lanes(&self) -> bool {
        matches!(self.arm.law_muscles, LawMuscles::MuJoCo) && !self.enabled.contains(&false)
    }

    /// The first part of [`Simulation::evaluate_muscles`] before the paths: the kinematics at
    /// the current pose, the torques cleared.
    fn start_muscles_in_lanes(&mut self) {
        self.refresh_kinematics();
        self.muscle_torques.fill(0.0);
        // The batch's paths are not kept in this person's own fitted state: evaluated alone
        // next, every group is due.
        self.fitted_poses_stale = true;
        // What the exact muscles' pass counts (it has nothing to do here).
        self.evaluations += 1;
    }
}

/// Lane `l` of a block of `count` people: lanes past the last person repeat the first.
fn lane(l: usize, count: usize) -> usize {
    if l < count {
        l
    } else {
        0
    }
}

/// The MuscleForce stage of `block` (people `first..` of the batch `state` of their fitted
/// paths, on `fit`, each [`Simulation::takes_muscles_in_lanes`], their activations advanced,
/// at most [`LANES`] of them), in lanes: what each person's own stage leaves that it reads out
/// or checks (lengths, speeds, applied moment arms, tensions, torques), not the check of its
/// tensions. The tensions' slopes and the stiffness and damping stay in `s`'s lanes for the
/// Step stage; a person stepped alone takes its own stiffness and damping with
/// [`give_muscle_stiffness`].
pub(super) fn block_in_lanes<P: BorrowMut<Simulation>>(block: &mut [P], first: usize, fit: &FittedPaths, state: &BatchState, s: &mut MuscleLanes) {
    let count = block.len();
    let n = block[0].borrow().q.len();
    let muscles = block[0].borrow().lengths.len();
    let people = state.people();
    for person in block.iter_mut() {
        person.borrow_mut().start_muscles_in_lanes();
    }
    // The block's moment arms and speeds, lanes past the last person repeating the first.
    s.arms.resize(muscles * n, [0.0; LANES]);
    for (k, lanes) in s.arms.iter_mut().enumerate() {
        let row = &state.moment_arms[k * people + first..];
        if count == LANES {
            lanes.copy_from_slice(&row[..LANES]);
        } else {
            *lanes = std::array::from_fn(|l| row[lane(l, count)]);
        }
    }
    s.qdot.clear();
    s.qdot.extend((0..n).map(|j| -> Lanes { std::array::from_fn(|l| block[lane(l, count)].borrow().qdot[j]) }));
    s.speeds.resize(muscles, [0.0; LANES]);
    run_pass(Pass::Speeds, fit, n, muscles, s);
    for (l, person) in block.iter_mut().enumerate() {
        let person = person.borrow_mut();
        for (length, &batch) in person.lengths.iter_mut().zip(state.lengths[first + l..].iter().step_by(people)) {
            *length = batch;
        }
        for (arm, lanes) in person.applied_arms.values.iter_mut().zip(&s.arms) {
            *arm = lanes[l];
        }
        for (speed, lanes) in person.muscle_speeds.iter_mut().zip(&s.speeds) {
            *speed = lanes[l];
        }
    }
    // The tensions and their slopes, person by person.
    s.tensions.resize(muscles, [0.0; LANES]);
    s.by_length.resize(muscles, [0.0; LANES]);
    s.by_speed.resize(muscles, [0.0; LANES]);
    for l in 0..LANES {
        let person = block[lane(l, count)].borrow_mut();
        if l < count {
            person.arm.prepared_together.tensions_and_slopes(&person.lengths, &person.muscle_speeds, &person.activations, &mut person.law_outputs);
            // The person's read-out; the slopes stay in the lanes (this tick's stiffness and
            // damping come from them, here or in `give_muscle_stiffness`).
            for (tension, &(law, _, _)) in person.tensions.iter_mut().zip(&person.law_outputs) {
                *tension = law;
            }
        }
        let lanes = s.tensions.iter_mut().zip(s.by_length.iter_mut().zip(s.by_speed.iter_mut()));
        for (&(tension, by_length, by_speed), (lane_tension, (lane_length, lane_speed))) in person.law_outputs.iter().zip(lanes) {
            let (k_l, k_v) = implicit_slopes(by_length, by_speed);
            (lane_tension[l], lane_length[l], lane_speed[l]) = (tension, k_l, k_v);
        }
    }
    s.torques.resize(n, [0.0; LANES]);
    s.stiffness.resize(n * n, [0.0; LANES]);
    s.damping.resize(n * n, [0.0; LANES]);
    run_pass(Pass::Forces, fit, n, muscles, s);
    for (l, person) in block.iter_mut().enumerate() {
        let person = person.borrow_mut();
        for (torque, lanes) in person.muscle_torques.iter_mut().zip(&s.torques) {
            *torque += lanes[l];
        }
    }
}

/// Lane `l`'s muscle stiffness and damping from the last block's lanes in `s`, mirrored, as
/// `person`'s (what its Step stage reads when it steps alone).
pub(super) fn give_muscle_stiffness(person: &mut Simulation, s: &MuscleLanes, l: usize) {
    let n = person.q.len();
    let (stiffness, damping) = (person.muscle_stiffness.as_mut_slice(), person.muscle_damping.as_mut_slice());
    for column in 0..n {
        for row in 0..=column {
            stiffness[column * n + row] = s.stiffness[column * n + row][l];
            damping[column * n + row] = s.damping[column * n + row][l];
        }
    }
    mirror_upper_triangle(stiffness, n);
    mirror_upper_triangle(damping, n);
}

/// The speeds ([`speeds_in_lanes`]), or the torques and the stiffness and damping
/// ([`torques_in_lanes`], [`stiffness_in_lanes`]), compiled for the registers
/// [`sinew_model::lanes::registers`] chooses: the same IEEE operations in the same order in
/// every version (Rust fuses no multiply with an add).
#[derive(Clone, Copy)]
enum Pass {
    Speeds,
    Forces,
}

fn run_pass(pass: Pass, fit: &FittedPaths, n: usize, muscles: usize, s: &mut MuscleLanes) {
    sinew_model::lanes::in_registers(
        #[inline(always)]
        || run_pass_here(pass, fit, n, muscles, s),
    )
}

#[inline(always)]
fn run_pass_here(pass: Pass, fit: &FittedPaths, n: usize, muscles: usize, s: &mut MuscleLanes) {
    match pass {
        Pass::Speeds => speeds_in_lanes(s, n),
        Pass::Forces => {
            torques_in_lanes(s, n, muscles);
            stiffness_in_lanes(fit, n, s);
        }
    }
}

/// The speeds `l̇ = −rᵀq̇`, each summed from −0 over every coordinate in order (as
/// `Iterator::sum` sums them).
#[inline(always)]
fn speeds_in_lanes(s: &mut MuscleLanes, n: usize) {
    for (speed, arms) in s.speeds.iter_mut().zip(s.arms.chunks_exact(n)) {
        let mut sum = [-0.0; LANES];
        for (r, v) in arms.iter().zip(&s.qdot) {
            for l in 0..LANES {
                sum[l] += r[l] * v[l];
            }
        }
        *speed = sum.map(|x| -x);
    }
}

/// The torques coordinate by coordinate, each summed from zero over the muscles in order (as
/// `fitted.rs`'s `add_torques`).
#[inline(always)]
fn torques_in_lanes(s: &mut MuscleLanes, n: usize, muscles: usize) {
    for (j, torque) in s.torques.iter_mut().enumerate() {
        let mut sum = [0.0; LANES];
        for (m, tension) in s.tensions.iter().enumerate().take(muscles) {
            let r = &s.arms[m * n + j];
            for l in 0..LANES {
                sum[l] += r[l] * tension[l];
            }
        }
        *torque = sum;
    }
}

/// The upper triangles of `−Σ k_l r rᵀ` and `−Σ k_v r rᵀ`, group by group as
/// `linearize_muscles`'s blocks (each block summed from zero over its muscles in order, then
/// subtracted from the triangle, which starts at zero).
#[inline(always)]
fn stiffness_in_lanes(fit: &FittedPaths, n: usize, s: &mut MuscleLanes) {
    s.stiffness.fill([0.0; LANES]);
    s.damping.fill([0.0; LANES]);
    for g in 0..fit.group_count() {
        let (coordinates, muscles) = (fit.group_coordinates(g), fit.group_muscles(g));
        let d = coordinates.len().min(WIDEST_GROUP);
        let (stiffness, damping) = (&mut s.block_stiffness, &mut s.block_damping);
        for j in 0..d {
            for i in 0..=j {
                stiffness[j][i] = [0.0; LANES];
                damping[j][i] = [0.0; LANES];
            }
        }
        for &m in muscles {
            let arms = &s.arms[m * n..(m + 1) * n];
            let (k_l, k_v) = (&s.by_length[m], &s.by_speed[m]);
            for j in 0..d {
                let r_j = &arms[coordinates[j]];
                for i in 0..=j {
                    let r_i = &arms[coordinates[i]];
                    for l in 0..LANES {
                        // A muscle without slopes adds zeros, which leave every sum as it is
                        // (none of them is −0: each starts at +0).
                        let rr = r_i[l] * r_j[l];
                        stiffness[j][i][l] += k_l[l] * rr;
                        damping[j][i][l] += k_v[l] * rr;
                    }
                }
            }
        }
        for j in 0..d {
            for i in 0..=j {
                let (row, column) = (coordinates[i].min(coordinates[j]), coordinates[i].max(coordinates[j]));
                for l in 0..LANES {
                    s.stiffness[column * n + row][l] -= stiffness[j][i][l];
                    s.damping[column * n + row][l] -= damping[j][i][l];
                }
            }
        }
    }
}
