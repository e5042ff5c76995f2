//! Real-time computed muscle control: the target motion's accelerations corrected by
//! feedback, the generalized forces they need, muscle activations that make those forces by
//! static optimisation, and the excitations that reach those activations within the tick.
//!
//! At every tick, with `q`, `q̇` the simulation's state and `q_t`, `q̇_t`, `q̈_t` the target's
//! ([`TargetFrame`]):
//!
//! 1. desired accelerations `q̈* = q̈_t + Kv (q̇_t − q̇) + Kp (q_t − q)` (locked coordinates: 0);
//! 2. the generalized forces the muscles must supply, `τ* = (M + Jᵀ Λ J) q̈* + C + ∂V/∂q − Jᵀ f
//!    − τ_limits + c q̇`, with the loads the simulation holds from the last tick (contacts,
//!    replayed or streamed forces), the coordinate-limit springs and any extra damping `c`;
//!    a held object (its load's `payload`, the apparent mass Λ at the hand: a barbell's `m·I`;
//!    the room leaves a door's at zero) is anticipated as inertia the hand carries, and only the
//!    rest of its force (its weight) is taken from the last tick, low-passed over 5 ms;
//! 3. static optimisation ([`sinew_control::StaticOptimization`]): `min Σ aᵢ² + Σ (r_j/ρ)²`
//!    subject to `Σᵢ r_ji (F_i^a aᵢ + F_i^p) + r_j = τ*_j` and `aᵢ` within what one tick of
//!    activation dynamics can reach from the current activation
//!    ([`Simulation::activation_reach`]), where `r_ji` is the moment arm, `F^a` the force per
//!    unit activation at the current length and speed and `F^p` the passive force
//!    ([`Simulation::force_components`]). The residuals `r_j` are reserve actuators on every
//!    coordinate, weighted `1/ρ²` (ρ = [`CmcGains::residual_scale`], 0.01 N m: a residual of
//!    1 N m costs as much as 10⁴ muscles at full activation), so the problem is always feasible;
//!    they are **not applied** to the skeleton: they measure what the muscles could not make,
//!    and are recorded and reported;
//! 4. excitations by the inverse of activation dynamics ([`Simulation::excitation_reaching`]):
//!    the excitation whose Activation stage gives exactly the optimised activation, so the
//!    forces of this tick's MuscleForce stage are the optimised ones (up to the 1 ms-old moment
//!    arms and lengths the problem was built from).
//!
//! OpenSim's CMC differs in three ways: it plans over a look-ahead window of ~10 ms and
//! integrates forward to check, it applies its reserve actuators, and its muscles have
//! compliant tendons. Here the bounds on activation do the work of the window (the optimiser
//! cannot ask for more than a tick can give, and the feedback catches up), and a motion the
//! muscles cannot make shows as residuals instead of being made anyway.

use super::{MuscleController, TargetFrame};
use crate::Simulation;
use nalgebra::DMatrix;
use serde::{Deserialize, Serialize};
use sinew_control::{SoProblem, SoSolution, StaticOptimization};
use sinew_dynamics::Workspace;

/// Time constant (s) of the low-pass on a held object's non-inertial force (its weight): it
/// smooths the 1 ms differencing noise; longer lags the held barbell's bounce on its grasp
/// spring and throws the forearm off (validation.ron, pro_sup: 2.1° RMS at 5 ms, 10.9° at
/// 20 ms, 42° at 100 ms).
const PAYLOAD_FILTER: f64 = 0.005;

/// Gains of computed muscle control.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct CmcGains {
    /// Position gain `Kp` (1/s²).
    pub kp: f64,
    /// Velocity gain `Kv` (1/s).
    pub kv: f64,
    /// Scale `ρ` of the residual actuators (N m): the cost of a residual `r` is `(r/ρ)²`.
    pub residual_scale: f64,
    /// A residual larger than this (N m) on any coordinate flags the tick in the report.
    pub residual_flag: f64,
}

impl Default for CmcGains {
    /// `Kp` 1600/s², `Kv` 80/s (critically damped at 40 rad/s: a 10 rad/s elbow ramp in 30 Hz
    /// frames settles at once with 0.3% overshoot, where 400/40 lagged 59 ms; the validation,
    /// door and walker scenarios track as well or better), ρ = 0.01 N m, flagged above 1 N m.
    fn default() -> Self {
        CmcGains { kp: 1600.0, kv: 80.0, residual_scale: 0.01, residual_flag: 1.0 }
    }
}

/// Residual statistics of a run so far.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct ResidualSummary {
    /// Ticks solved.
    pub ticks: u64,
    /// Ticks where some coordinate's residual exceeded [`CmcGains::residual_flag`].
    pub flagged_ticks: u64,
    /// Per free coordinate: the largest residual magnitude (N m) and the time it happened (s).
    pub largest: Vec<(f64, f64)>,
    /// Per free coordinate: the sum of squared residuals (N² m²), for an RMS over `ticks`.
    pub sum_of_squares: Vec<f64>,
    /// Ticks whose optimisation failed (the excitations were held).
    pub failures: u64,
    /// The first failure's message.
    pub first_failure: Option<String>,
}

impl ResidualSummary {
    /// An empty summary for `n` free coordinates.
    pub fn new(n: usize) -> ResidualSummary {
        ResidualSummary { largest: vec![(0.0, 0.0); n], sum_of_squares: vec![0.0; n], ..ResidualSummary::default() }
    }

    /// A tick solved at `now` (s) with `residuals` (N m per free coordinate), flagged when one
    /// exceeds `flag` (N m).
    pub fn record(&mut self, residuals: &[f64], now: f64, flag: f64) {
        self.ticks += 1;
        let mut flagged = false;
        for (j, &r) in residuals.iter().enumerate() {
            self.sum_of_squares[j] += r * r;
            if r.abs() > self.largest[j].0 {
                self.largest[j] = (r.abs(), now);
            }
            flagged |= r.abs() > flag;
        }
        self.flagged_ticks += u64::from(flagged);
    }

    /// A tick at `now` (s) whose optimisation failed with `error` (the first one is kept).
    pub fn record_failure(&mut self, now: f64, error: &dyn std::fmt::Display) {
        self.ticks += 1;
        self.failures += 1;
        if self.first_failure.is_none() {
            self.first_failure = Some(format!("t = {now:.3} s: {error}"));
        }
    }
}

/// Real-time computed muscle control (see the module documentation).
pub struct ComputedMuscleControl {
    gains: CmcGains,
    optimizer: StaticOptimization,
    workspace: Workspace,
    arms: DMatrix<f64>,
    target: Vec<f64>,
    lower: Vec<f64>,
    upper: Vec<f64>,
    weights: Vec<f64>,
    scale: Vec<f64>,
    desired: Vec<f64>,
    demand: Vec<f64>,
    /// Speeds at the last tick (for the acceleration the payloads last felt) and `Jᵀ Λ J`.
    last_speeds: Option<(f64, Vec<f64>)>,
    payload_inertia: DMatrix<f64>,
    /// Generalized forces of the held objects' loads, and their non-inertial rest, filtered.
    held: Vec<f64>,
    held_filtered: Vec<f64>,
    was_holding: bool,
    external: Vec<f64>,
    solution: SoSolution,
    relaxed: Vec<bool>,
    summary: ResidualSummary,
}

impl ComputedMuscleControl {
    /// A controller for `sim`'s muscles and free coordinates.
    pub fn new(sim: &Simulation, gains: CmcGains) -> ComputedMuscleControl {
        let (n, m) = (sim.coordinates().len(), sim.muscle_names().len());
        ComputedMuscleControl {
            gains,
            optimizer: StaticOptimization::new(m, n),
            workspace: sim.bodies().workspace(sim.skeleton()),
            arms: DMatrix::zeros(n, m),
            target: vec![0.0; n],
            lower: vec![0.0; m],
            upper: vec![0.0; m],
            weights: vec![1.0; m],
            scale: vec![gains.residual_scale.max(1e-9); n],
            desired: vec![0.0; n],
            demand: vec![0.0; n],
            last_speeds: None,
            payload_inertia: DMatrix::zeros(n, n),
            held: vec![0.0; n],
            held_filtered: vec![0.0; n],
            was_holding: false,
            external: vec![0.0; n],
            solution: SoSolution { activations: vec![0.0; m], residuals: vec![0.0; n] },
            relaxed: vec![false; m],
            summary: ResidualSummary::new(n),
        }
    }

    /// The gains.
    pub fn gains(&self) -> CmcGains {
        self.gains
    }

    /// The generalized forces `τ*` the muscles were asked for at the last tick (N m; 0 on
    /// locked coordinates).
    pub fn demanded(&self) -> &[f64] {
        &self.demand
    }

    /// The activations the last optimisation chose.
    pub fn planned_activations(&self) -> &[f64] {
        &self.solution.activations
    }

    /// Steps 1 and 2: `q̈*` and `τ*` into `self.desired` and `self.target` (the latter before
    /// the passive forces are taken off).
    fn demand(&mut self, sim: &Simulation, target: &TargetFrame) {
        let (q, qdot, locked) = (sim.coordinates(), sim.speeds(), sim.locked());
        let n = q.len();
        for j in 0..n {
            let tracked = target.pose.get(j).copied().filter(|x| x.is_finite());
            self.desired[j] = match tracked {
                Some(pose) if !locked[j] => {
                    let velocity = target.velocity.get(j).copied().filter(|x| x.is_finite()).unwrap_or(0.0);
                    let acceleration = target.acceleration.get(j).copied().filter(|x| x.is_finite()).unwrap_or(0.0);
                    acceleration + self.gains.kv * (velocity - qdot[j]) + self.gains.kp * (pose - q[j])
                }
                _ => 0.0,
            };
        }
        let options = sim.options();
        let eom = sim.bodies().equations_of_motion(sim.skeleton(), q, qdot, &mut self.workspace);
        let (mass, bias, gravity) = (eom.mass_matrix(), eom.bias_forces(), eom.gravity_torque());
        // Loads: those without a payload as they acted last tick; those of held objects (a
        // barbell, a door) split into the payload's inertia, `−Jᵀ Λ J q̈` with Λ its apparent
        // mass at the hand, which is anticipated at q̈* below, and the rest (its weight, a
        // door's friction and latch), low-passed over PAYLOAD_FILTER seconds: that rest is
        // last tick's spring force plus the inertia it carried, `Jᵀ f + Jᵀ Λ J q̈_last`, with
        // q̈_last differenced from the speeds (noisy at 1 kHz, hence the filter).
        self.external.fill(0.0);
        self.payload_inertia.fill(0.0);
        self.held.fill(0.0);
        for load in sim.loads() {
            if load.payload == nalgebra::Matrix3::zeros() {
                load.add_generalized_forces(eom.state(), &mut self.external);
            } else {
                load.add_generalized_forces(eom.state(), &mut self.held);
                load.add_payload_inertia(eom.state(), &mut self.payload_inertia);
            }
        }
        let dt = options.dt;
        let holding = self.payload_inertia.iter().any(|x| *x != 0.0);
        let consecutive = self.last_speeds.as_ref().is_some_and(|(at, _)| (sim.time() - at - dt).abs() < 0.5 * dt);
        if holding {
            for j in 0..n {
                let mut rest = self.held[j];
                if let (true, Some((_, last))) = (consecutive, &self.last_speeds) {
                    for k in 0..n {
                        rest += self.payload_inertia[(j, k)] * (qdot[k] - last[k]) / dt;
                    }
                }
                self.held_filtered[j] =
                    if self.was_holding { self.held_filtered[j] + (rest - self.held_filtered[j]) * (dt / PAYLOAD_FILTER).min(1.0) } else { rest };
            }
        }
        self.was_holding = holding;
        for j in 0..n {
            let mut tau = bias[j] - self.external[j] + options.damping * qdot[j];
            if holding {
                tau -= self.held_filtered[j];
            }
            if options.gravity {
                tau += gravity[j];
            }
            for k in 0..n {
                tau += (mass[(j, k)] + self.payload_inertia[(j, k)]) * self.desired[k];
            }
            self.target[j] = tau;
        }
        match &mut self.last_speeds {
            Some((at, last)) => {
                *at = sim.time();
                last.copy_from_slice(qdot);
            }
            None => self.last_speeds = Some((sim.time(), qdot.to_vec())),
        }
        // The limit springs help (or hinder) as they will.
        self.external.fill(0.0);
        sim.add_limit_torques(&mut self.external);
        for j in 0..n {
            self.target[j] -= self.external[j];
        }
        self.demand.copy_from_slice(&self.target);
    }
}

impl MuscleController for ComputedMuscleControl {
    fn excite(&mut self, sim: &Simulation, target: &TargetFrame, excitations: &mut [f64]) {
        let (n, m) = (sim.coordinates().len(), sim.muscle_names().len());
        self.demand(sim, target);
        let locked = sim.locked();
        // Step 3: the muscles' share.
        for i in 0..m {
            let (active, passive) = sim.force_components(i);
            let arms = sim.moment_arms(i);
            for j in 0..n {
                if locked[j] {
                    self.arms[(j, i)] = 0.0;
                } else {
                    self.arms[(j, i)] = arms[j] * active;
                    self.target[j] -= arms[j] * passive;
                }
            }
            let [low, high] = sim.activation_reach(i);
            self.lower[i] = low;
            self.upper[i] = if self.relaxed[i] { low } else { high };
        }
        for j in 0..n {
            if locked[j] {
                self.target[j] = 0.0;
                self.demand[j] = 0.0;
            }
        }
        let problem =
            SoProblem { arms: &self.arms, target: &self.target, lower: &self.lower, upper: &self.upper, weights: &self.weights, residual_scale: &self.scale };
        let now = sim.time();
        match self.optimizer.solve(&problem, &mut self.solution) {
            Ok(_) => {
                // Step 4: excitations that reach the chosen activations.
                for i in 0..m {
                    excitations[i] = if self.relaxed[i] { 0.0 } else { sim.excitation_reaching(i, self.solution.activations[i]) };
                }
                self.summary.record(&self.solution.residuals, now, self.gains.residual_flag);
            }
            Err(error) => {
                // Hold the activations the muscles have (never a panic, never NaN).
                for i in 0..m {
                    excitations[i] = if self.relaxed[i] { 0.0 } else { sim.excitation_reaching(i, sim.activations()[i]) };
                }
                self.summary.record_failure(now, &error);
            }
        }
    }

    fn needs_lengths(&self) -> bool {
        false
    }

    fn reset(&mut self) {
        self.optimizer.reset();
        self.last_speeds = None;
        self.was_holding = false;
        let n = self.summary.largest.len();
        self.summary = ResidualSummary::new(n);
        self.solution.residuals.fill(0.0);
    }

    fn name(&self) -> &'static str {
        "computed muscle control"
    }

    fn residuals(&self) -> Option<&[f64]> {
        Some(&self.solution.residuals)
    }

    fn residual_summary(&self) -> Option<super::ResidualSummary> {
        Some(self.summary.clone())
    }

    fn set_relaxed(&mut self, relaxed: &[usize]) {
        self.relaxed.fill(false);
        for &i in relaxed {
            if let Some(flag) = self.relaxed.get_mut(i) {
                *flag = true;
            }
        }
    }
}
