//! Many people of one model stepped together: their fitted paths evaluated eight people to a
//! SIMD block ([`sinew_path::fit::FittedPaths::evaluate_batch`], people in the lanes, the
//! polynomials' coefficients shared), and at the end of the tick their equations of motion
//! (kinematics, `M`, `C`, `∂V/∂q`, [`sinew_dynamics::RigidBodies::equations_of_motion_lanes`])
//! eight to a block too; the rest of each tick person by person. Each person's tick is then
//! [`Simulation::step`] with its paths already evaluated at its pose (the MuscleForce stage
//! finds every group of muscles evaluated where the person stands and takes the batch's
//! values, `SimulationOptions::fitted_max_drift`'s rule), and its end state's equations, which
//! the next tick starts from, taken from its lane instead of evaluated alone.

use super::alpha_lanes::{alpha_in_lanes, take_alpha_lane, AlphaLanes};
use super::muscles_together::{block_in_lanes, give_muscle_stiffness, MuscleLanes, WIDEST_GROUP};
use super::{ArmModel, PathModel, Simulation};
use crate::SimulationError;
use sinew_dynamics::WorkspaceLanes;
use sinew_model::lanes::{Lanes, Sines};
use sinew_path::fit::{BatchState, FittedPaths};
use std::borrow::BorrowMut;
use std::sync::Arc;

/// People per SIMD block of [`step_together`]'s paths (a batch of more is evaluated block by
/// block): group people in blocks of this many for the best use of the lanes.
pub const PEOPLE_PER_BLOCK: usize = sinew_path::fit::LANES;

/// The scratch space of [`step_together`]: the batch's free coordinates (person fastest) and
/// its results, sized for a number of people of one fit.
#[derive(Clone, Debug)]
pub struct PeopleBatch {
    fit: Arc<FittedPaths>,
    free: Vec<f64>,
    state: BatchState,
    /// The equations of motion of a block, for the arm model they were made for (made at the
    /// first tick), and the block's coordinates and speeds.
    equations: Option<(Arc<ArmModel>, WorkspaceLanes<PEOPLE_PER_BLOCK>)>,
    q: Vec<Lanes<PEOPLE_PER_BLOCK>>,
    qdot: Vec<Lanes<PEOPLE_PER_BLOCK>>,
    /// Whether the people's MuscleForce and Step stages run in lanes too (where each person's
    /// allow), and their scratch.
    tick_in_lanes: bool,
    muscles: MuscleLanes,
    alpha: AlphaLanes,
    /// Whether every muscle's fit is reliable, and every group narrow enough for the lanes'
    /// stiffness blocks (of the fit, worked out once).
    all_reliable: bool,
    narrow_groups: bool,
    /// Person-ticks whose Step stage the lanes took, and all person-ticks, so far.
    steps_in_lanes: u64,
    steps: u64,
}

impl PeopleBatch {
    /// For up to `people` people on `fit` (the one their simulations run, [`Simulation::path_fit`]).
    pub fn new(fit: Arc<FittedPaths>, people: usize) -> PeopleBatch {
        let state = fit.new_batch_state(people.max(1));
        let all_reliable = (0..fit.muscle_count()).all(|m| fit.is_reliable(m));
        let narrow_groups = (0..fit.group_count()).all(|g| fit.group_coordinates(g).len() <= WIDEST_GROUP);
        PeopleBatch {
            all_reliable,
            narrow_groups,
            free: Vec::new(),
            state,
            fit,
            equations: None,
            q: Vec::new(),
            qdot: Vec::new(),
            tick_in_lanes: true,
            muscles: MuscleLanes::default(),
            alpha: AlphaLanes::default(),
            steps_in_lanes: 0,
            steps: 0,
        }
    }

    /// Whether [`step_together`] runs the people's MuscleForce and Step stages in lanes of
    /// people (the default; the Step stage for the ticks generalized-α takes in one step) or
    /// person by person on the batch's paths, as [`Simulation::step`] does: the same numbers
    /// either way, so this is for tests and benchmarks that compare the two.
    pub fn set_tick_in_lanes(&mut self, in_lanes: bool) {
        self.tick_in_lanes = in_lanes;
    }

    /// Of the person-ticks [`step_together`] has taken with this batch (the second number),
    /// how many had their Step stage in lanes (the first): the others were stepped alone
    /// (two generalized-α steps or RK4's substeps that tick, another integrator, locks, loads,
    /// a tick not continuing the last).
    pub fn steps_in_lanes(&self) -> (u64, u64) {
        (self.steps_in_lanes, self.steps)
    }
}

/// Steps every one of `people` (simulations, or anything holding one) by one tick ([`Simulation::step`]), their fitted paths evaluated
/// together in `batch` when every one runs on `batch`'s fit with all its muscles fitted (else
/// each evaluates its own, as `step` does), and, when all are on one arm model, their end
/// states' equations of motion evaluated together too, [`PEOPLE_PER_BLOCK`] to a block (lane by
/// lane the single-person numbers). Results are each person's own tick to rounding: the batch
/// sums each muscle's terms in another order (`crates/sinew-path/tests/fitted_batch.rs`).
/// Gives how many people's paths came from the batch (all of them, or none); stops at the
/// first person whose tick fails, giving its index and error.
pub fn step_together<P: BorrowMut<Simulation>>(people: &mut [P], batch: &mut PeopleBatch) -> Result<usize, (usize, SimulationError)> {
    let together =
        !people.is_empty() && people.len() <= batch.state.people() && people.iter().all(|p| p.borrow().takes_batched_paths(&batch.fit, batch.all_reliable));
    // The MuscleForce and Step stages in lanes of people too, where every person's allow it.
    let in_lanes = together && batch.tick_in_lanes && batch.narrow_groups && people.iter().all(|p| p.borrow().takes_muscles_in_lanes());
    if together {
        let n = people[0].borrow().q.len();
        let count = batch.state.people();
        batch.free.clear();
        batch.free.resize(n * count, 0.0);
        for (p, person) in people.iter().enumerate() {
            for (j, &q) in person.borrow().q.iter().enumerate() {
                batch.free[j * count + p] = q;
            }
        }
        // People past the given ones (a batch sized larger) sit at the first one's pose.
        for p in people.len()..count {
            for j in 0..n {
                batch.free[j * count + p] = batch.free[j * count];
            }
        }
        batch.fit.evaluate_batch(&batch.free, &mut batch.state);
        if !in_lanes {
            for (p, person) in people.iter_mut().enumerate() {
                person.borrow_mut().take_batched_paths(&batch.fit, &batch.state, p);
            }
        }
    }
    // Each person's tick, its end state's equations of motion left to the blocks below when
    // every person is on one arm model.
    let arm = people.first().map(|p| p.borrow().arm.clone());
    let blocks = arm.as_ref().is_some_and(|arm| people.iter().all(|p| Arc::ptr_eq(&p.borrow().arm, arm)));
    let failed = if in_lanes { tick_in_lanes(people, blocks, batch) } else { tick_one_by_one(people, blocks) };
    // The people stepped (all, or those before the one that failed, whose state is as before
    // its tick) get their end state's equations, a block of eight at a time.
    let stepped = failed.as_ref().map_or(people.len(), |(p, _)| *p);
    if let (true, Some(arm)) = (blocks, arm) {
        finish_together(&mut people[..stepped], &arm, batch);
    }
    match failed {
        Some(failure) => Err(failure),
        None => Ok(if together { people.len() } else { 0 }),
    }
}

/// Each person's tick ([`Simulation::step`]) in turn, up to the first that fails (its index
/// and error); the end state's equations left to [`finish_together`] when `deferred`.
fn tick_one_by_one<P: BorrowMut<Simulation>>(people: &mut [P], deferred: bool) -> Option<(usize, SimulationError)> {
    for (p, person) in people.iter_mut().enumerate() {
        let person = person.borrow_mut();
        person.end_equations_deferred = deferred;
        let ticked = person.step();
        person.end_equations_deferred = false;
        if let Err(e) = ticked {
            return Some((p, e));
        }
    }
    None
}

/// Each block's tick with its MuscleForce stage in lanes ([`block_in_lanes`], on the batch's
/// paths) and its Step stage in lanes for the people that step takes ([`alpha_in_lanes`]; the
/// others alone, [`Simulation::integrate`]), person by person in order up to the first whose
/// tick fails (its index and error). The people after it (not stepped) keep their state from
/// before the tick, their muscles evaluated there again.
fn tick_in_lanes<P: BorrowMut<Simulation>>(people: &mut [P], deferred: bool, batch: &mut PeopleBatch) -> Option<(usize, SimulationError)> {
    let PeopleBatch { fit, state, muscles, alpha, steps_in_lanes, steps, .. } = batch;
    let mut failed = None;
    for (b, block) in people.chunks_mut(PEOPLE_PER_BLOCK).enumerate() {
        for person in block.iter_mut() {
            person.borrow_mut().advance_activations();
        }
        block_in_lanes(block, b * PEOPLE_PER_BLOCK, fit, state, muscles);
        alpha_in_lanes(block, muscles, alpha);
        for (l, person) in block.iter_mut().enumerate() {
            let person = person.borrow_mut();
            if failed.is_some() {
                // After a failed one: as before the tick.
                person.activations.clone_from(&person.saved_activations);
                person.evaluate_muscles();
                continue;
            }
            person.end_equations_deferred = deferred;
            *steps += 1;
            *steps_in_lanes += u64::from(alpha.stepped(l));
            let ticked = person.check_muscle_forces().and_then(|()| {
                if alpha.stepped(l) {
                    take_alpha_lane(person, alpha, l)
                } else {
                    give_muscle_stiffness(person, muscles, l);
                    person.integrate()
                }
            });
            person.end_equations_deferred = false;
            if let Err(e) = ticked {
                failed = Some((b * PEOPLE_PER_BLOCK + l, e));
            }
        }
        if failed.is_some() {
            break;
        }
    }
    failed
}

/// The equations of motion at every one of `people`'s current state (all on `arm`), evaluated
/// [`PEOPLE_PER_BLOCK`] people at a time and handed to each: what the end of its own tick would
/// have evaluated alone (lane by lane the same numbers, `sinew-dynamics`'s `tests/lanes_match.rs`).
fn finish_together<P: BorrowMut<Simulation>>(people: &mut [P], arm: &Arc<ArmModel>, batch: &mut PeopleBatch) {
    let skeleton = arm.paths.skeleton();
    if !batch.equations.as_ref().is_some_and(|(made_for, _)| Arc::ptr_eq(made_for, arm)) {
        let mut lanes = arm.bodies.lane_workspace(skeleton);
        // The sines and cosines of a block's joint angles on all lanes at once (within 2.55
        // ulp of libm's, `sinew-model`'s `tests/sines.rs`): people stepped together agree with
        // their lone selves to rounding, which the batch's paths already ask of them.
        lanes.set_sines(Sines::Polynomial);
        batch.equations = Some((arm.clone(), lanes));
    }
    let Some((_, lanes)) = batch.equations.as_mut() else { return };
    for block in people.chunks_mut(PEOPLE_PER_BLOCK) {
        let n = block[0].borrow().q.len();
        batch.q.clear();
        batch.qdot.clear();
        for j in 0..n {
            // Lanes past the block's people repeat its first person.
            let at = |l: usize, of: fn(&Simulation) -> &[f64]| of(block.get(l).unwrap_or(&block[0]).borrow())[j];
            batch.q.push(Lanes(std::array::from_fn(|l| at(l, |s| &s.q))));
            batch.qdot.push(Lanes(std::array::from_fn(|l| at(l, |s| &s.qdot))));
        }
        arm.bodies.equations_of_motion_lanes(skeleton, &batch.q, &batch.qdot, lanes);
        for (l, person) in block.iter_mut().enumerate() {
            person.borrow_mut().take_equations_lane(lanes, l);
        }
    }
}

impl Simulation {
    /// The equations of motion at the current state from lane `l` of `lanes`, held for the
    /// next tick, and the kinematics read out from them (what [`Simulation::integrate`]'s end
    /// does alone). Before the first tick (no tick buffers yet) nothing is taken.
    fn take_equations_lane(&mut self, lanes: &WorkspaceLanes<PEOPLE_PER_BLOCK>, l: usize) {
        let Some(buffers) = self.tick_buffers.as_mut() else { return };
        buffers.equations.take_lane(lanes, l, &self.q, &self.qdot, &mut self.kinematics);
        self.kinematics_at.clone_from(&self.q);
    }

    /// Whether this person's paths can come from a batch on `fit`: fitted paths on that very
    /// fit, muscles on, every muscle's fit reliable (`all_reliable`, of the fit).
    fn takes_batched_paths(&self, fit: &Arc<FittedPaths>, all_reliable: bool) -> bool {
        self.options.path_model == PathModel::Fitted
            && self.options.muscles
            && all_reliable
            && self.arm.fitted.as_ref().is_some_and(|own| Arc::ptr_eq(own, fit))
    }

    /// This person's lengths and moment arms from `state` (person `p` of the batch), recorded
    /// as evaluated at the current pose.
    fn take_batched_paths(&mut self, fit: &FittedPaths, state: &BatchState, p: usize) {
        let n = self.q.len();
        for m in 0..self.lengths.len() {
            self.fitted_state.lengths[m] = state.length(p, m);
            for j in 0..n {
                self.fitted_state.moment_arms[m * n + j] = state.moment_arm(p, m, j);
            }
        }
        for (g, at) in self.fitted_at.iter_mut().enumerate() {
            for (x, &c) in at.iter_mut().zip(fit.group_coordinates(g)) {
                *x = self.q[c];
            }
        }
        self.fitted_poses_stale = false;
    }
}
