//! Many people of one model stepped together: their fitted paths evaluated eight people to a
//! SIMD block ([`sinew_path::fit::FittedPaths::evaluate_batch`], people in the lanes, the
//! polynomials' coefficients shared), the rest of each tick person by person. Each person's
//! tick is then [`Simulation::step`] with its paths already evaluated at its pose: the
//! MuscleForce stage finds every group of muscles evaluated where the person stands and takes
//! the batch's values (`SimulationOptions::fitted_max_drift`'s rule).

use super::{PathModel, Simulation};
use crate::SimulationError;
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
}

impl PeopleBatch {
    /// For up to `people` people on `fit` (the one their simulations run, [`Simulation::path_fit`]).
    pub fn new(fit: Arc<FittedPaths>, people: usize) -> PeopleBatch {
        let state = fit.new_batch_state(people.max(1));
        PeopleBatch { free: Vec::new(), state, fit }
    }
}

/// Steps every one of `people` (simulations, or anything holding one) by one tick ([`Simulation::step`]), their fitted paths evaluated
/// together in `batch` when every one runs on `batch`'s fit with all its muscles fitted (else
/// each evaluates its own, as `step` does). Results are each person's own tick to rounding:
/// the batch sums each muscle's terms in another order (`crates/sinew-path/tests/fitted_batch.rs`).
/// Gives how many people's paths came from the batch (all of them, or none); stops at the
/// first person whose tick fails, giving its index and error.
pub fn step_together<P: BorrowMut<Simulation>>(people: &mut [P], batch: &mut PeopleBatch) -> Result<usize, (usize, SimulationError)> {
    let together = people.len() <= batch.state.people() && people.iter().all(|p| p.borrow().takes_batched_paths(&batch.fit));
    if together && !people.is_empty() {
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
        for (p, person) in people.iter_mut().enumerate() {
            person.borrow_mut().take_batched_paths(&batch.fit, &batch.state, p);
        }
    }
    for (p, person) in people.iter_mut().enumerate() {
        person.borrow_mut().step().map_err(|e| (p, e))?;
    }
    Ok(if together { people.len() } else { 0 })
}

impl Simulation {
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
