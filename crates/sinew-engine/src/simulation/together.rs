//! Many people of one model stepped together: their fitted paths evaluated eight people to a
//! SIMD block ([`sinew_path::fit::FittedPaths::evaluate_batch`], people in the lanes, the
//! polynomials' coefficients shared), and at the end of the tick their equations of motion
//! (kinematics, `M`, `C`, `∂V/∂q`, [`sinew_dynamics::RigidBodies::equations_of_motion_lanes`])
//! eight to a block too; the rest of each tick person by person. Each person's tick is then
//! [`Simulation::step`] with its paths already evaluated at its pose (the MuscleForce stage
//! finds every group of muscles evaluated where the person stands and takes the batch's
//! values, `SimulationOptions::fitted_max_drift`'s rule), and its end state's equations, which
//! the next tick starts from, taken from its lane instead of evaluated alone.

use super::muscles_together::{muscles_in_lanes, MuscleLanes};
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
    /// Whether the people's MuscleForce stage runs in lanes too (where each person's allows).
    muscles_in_lanes: bool,
    muscles: MuscleLanes,
}

impl PeopleBatch {
    /// For up to `people` people on `fit` (the one their simulations run, [`Simulation::path_fit`]).
    pub fn new(fit: Arc<FittedPaths>, people: usize) -> PeopleBatch {
        let state = fit.new_batch_state(people.max(1));
        PeopleBatch { free: Vec::new(), state, fit, equations: None, q: Vec::new(), qdot: Vec::new(), muscles_in_lanes: true, muscles: MuscleLanes::default() }
    }

    /// Whether [`step_together`] runs the people's MuscleForce stage in lanes of people (the
    /// default) or person by person on the batch's paths, as [`Simulation::step`] does: the same
    /// numbers either way, so this is for tests and benchmarks that compare the two.
    pub fn set_muscles_in_lanes(&mut self, in_lanes: bool) {
        self.muscles_in_lanes = in_lanes;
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
    let together = !people.is_empty() && people.len() <= batch.state.people() && people.iter().all(|p| p.borrow().takes_batched_paths(&batch.fit));
    // The MuscleForce stage in lanes of people too, where every person's allows it.
    let in_lanes = together && batch.muscles_in_lanes && people.iter().all(|p| p.borrow().takes_muscles_in_lanes(&batch.fit));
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
        if in_lanes {
            for person in people.iter_mut() {
                person.borrow_mut().advance_activations();
            }
            muscles_in_lanes(people, &batch.fit, &batch.state, &mut batch.muscles);
        } else {
            for (p, person) in people.iter_mut().enumerate() {
                person.borrow_mut().take_batched_paths(&batch.fit, &batch.state, p);
            }
        }
    }
    // Each person's tick, its end state's equations of motion left to the blocks below when
    // every person is on one arm model.
    let arm = people.first().map(|p| p.borrow().arm.clone());
    let blocks = arm.as_ref().is_some_and(|arm| people.iter().all(|p| Arc::ptr_eq(&p.borrow().arm, arm)));
    let mut failed = None;
    for (p, person) in people.iter_mut().enumerate() {
        let person = person.borrow_mut();
        person.end_equations_deferred = blocks;
        // With the MuscleForce stage done in lanes, the rest of the tick.
        let ticked = if in_lanes { person.check_muscle_forces().and_then(|()| person.integrate()) } else { person.step() };
        person.end_equations_deferred = false;
        if let Err(e) = ticked {
            failed = Some((p, e));
            break;
        }
    }
    let stepped = failed.as_ref().map_or(people.len(), |(p, _)| *p);
    if in_lanes {
        // The people after a failed one were not stepped: their activations as before the
        // tick, and their muscles evaluated again at their state.
        for person in people.iter_mut().skip(stepped + 1) {
            let person = person.borrow_mut();
            person.activations.clone_from(&person.saved_activations);
            person.evaluate_muscles();
        }
    }
    // The people stepped (all, or those before the one that failed, whose state is as before
    // its tick) get their end state's equations, a block of eight at a time.
    if let (true, Some(arm)) = (blocks, arm) {
        finish_together(&mut people[..stepped], &arm, batch);
    }
    match failed {
        Some(failure) => Err(failure),
        None => Ok(if together { people.len() } else { 0 }),
    }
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
        buffers.equations.take_lane(lanes, l, &self.q, &self.qdot);
        self.read_out_kinematics();
    }

    /// Whether this person's paths can come from a batch on `fit`: fitted paths on that very
    /// fit, muscles on, every muscle's fit reliable.
    fn takes_batched_paths(&self, fit: &Arc<FittedPaths>) -> bool {
        self.options.path_model == PathModel::Fitted
            && self.options.muscles
            && self.arm.fitted.as_ref().is_some_and(|own| Arc::ptr_eq(own, fit))
            && (0..self.lengths.len()).all(|m| fit.is_reliable(m))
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
    }
}
