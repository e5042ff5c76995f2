//! Computed muscle control on an MJCF model: the controls (MuJoCo's `ctrl`) that make an
//! [`MjcfSimulation`] follow a target motion with its muscles, as
//! [`crate::ComputedMuscleControl`] does for a [`crate::Simulation`], in MuJoCo's terms.
//!
//! At every step, with `q`, `q̇` the state and `q_t`, `q̇_t`, `q̈_t` the target's:
//!
//! 1. desired accelerations `q̈* = q̈_t + Kv (q̇_t − q̇) + Kp (q_t − q)` (held coordinates: 0);
//! 2. the generalized forces the muscles must supply, as the step will integrate them:
//!    `τ* = (M + A + h·B) q̈* + C + G − τ_joints`, `A`, `B` the joints' armature and damping
//!    gathered through the couplings (the step takes the damping implicitly, MuJoCo's
//!    `eulerdamp`), `τ_joints` their explicit damping and springs; the soft joint limits are
//!    left out (a target inside the ranges leaves them idle; taking the last step's limit forces
//!    as they acted, as [`crate::ComputedMuscleControl`] takes its limit springs, shook the arm
//!    resting on `shoulder_elv`'s limit and the held thumb drifted 0.5° more);
//! 3. static optimisation ([`sinew_control::StaticOptimization`]) of the activations the *next*
//!    step's forces use (a step's forces use the activation at its start, MuJoCo's
//!    `actearly="false"`): `min Σ aᵢ² + Σ (r_j/ρ)²` subject to
//!    `Σᵢ J_ij (g_i aᵢ + b_i) + r_j = τ*_j`, `J` = `ten_J`, `g_i`, `b_i` the muscle's gain and bias
//!    at its current length and speed (MuJoCo's force `g·act + b`, negative when pulling), and
//!    `aᵢ` within what one step of MuJoCo's activation dynamics can reach from the current
//!    activation with a control in the muscle's `ctrlrange`; residuals `r` measure what the
//!    muscles could not make and are **not applied**;
//! 4. the control whose activation step reaches each chosen activation exactly (bisection on
//!    MuJoCo's `act_dot`, monotonic in the control).
//!
//! A muscle's `forcerange` clamp is not modelled in step 3 (MyoArm's muscles have none).

use super::MjcfSimulation;
use crate::{CmcGains, ResidualSummary, TargetFrame};
use nalgebra::DMatrix;
use sinew_control::{SoProblem, SoSolution, StaticOptimization};
use sinew_dynamics::Workspace;
use sinew_mjcf::TendonState;

/// Computed muscle control of an [`MjcfSimulation`] (see the module documentation).
pub struct MjcfComputedMuscleControl {
    gains: CmcGains,
    optimizer: StaticOptimization,
    workspace: Workspace,
    tendons: TendonState,
    arms: DMatrix<f64>,
    target: Vec<f64>,
    lower: Vec<f64>,
    upper: Vec<f64>,
    weights: Vec<f64>,
    scale: Vec<f64>,
    desired: Vec<f64>,
    passive: Vec<f64>,
    armature: Vec<f64>,
    damping: Vec<f64>,
    solution: SoSolution,
    summary: ResidualSummary,
}

impl MjcfComputedMuscleControl {
    /// A controller for `sim`'s model with `gains` (their `residual_scale` is per coordinate, in
    /// N m: a hand's coordinates carry hundredths of what a shoulder's do).
    pub fn new(sim: &MjcfSimulation, gains: CmcGains) -> MjcfComputedMuscleControl {
        let arm = sim.arm();
        let (n, m) = (sim.coordinates().len(), arm.muscles.len());
        let workspace = arm.bodies.workspace(&arm.skeleton);
        let tendons = arm.tendons.evaluate(workspace.state());
        MjcfComputedMuscleControl {
            gains,
            optimizer: StaticOptimization::new(m, n),
            workspace,
            tendons,
            arms: DMatrix::zeros(n, m),
            target: vec![0.0; n],
            lower: vec![0.0; m],
            upper: vec![0.0; m],
            weights: vec![1.0; m],
            scale: vec![gains.residual_scale.max(1e-12); n],
            desired: vec![0.0; n],
            passive: vec![0.0; n],
            armature: vec![0.0; n],
            damping: vec![0.0; n],
            solution: SoSolution { activations: vec![0.0; m], residuals: vec![0.0; n] },
            summary: ResidualSummary::new(n),
        }
    }

    /// The residuals of the last step (N m per free coordinate): what the muscles could not make.
    pub fn residuals(&self) -> &[f64] {
        &self.solution.residuals
    }

    /// The residuals' statistics so far.
    pub fn residual_summary(&self) -> &ResidualSummary {
        &self.summary
    }

    /// The desired accelerations `q̈*` of the last call (rad/s² per free coordinate).
    pub fn desired_accelerations(&self) -> &[f64] {
        &self.desired
    }

    /// The activations the last optimisation chose (those the next step's forces use).
    pub fn planned_activations(&self) -> &[f64] {
        &self.solution.activations
    }

    /// The controls for the next step of `sim` towards `target` (free coordinates; a non-finite
    /// or missing entry of the pose is not tracked), written into `controls` (one per muscle).
    pub fn controls(&mut self, sim: &MjcfSimulation, target: &TargetFrame, controls: &mut [f64]) {
        let arm = &**sim.arm();
        let (q, v) = (sim.coordinates(), sim.speeds());
        let (n, h) = (q.len(), arm.timestep);
        for j in 0..n {
            let tracked = target.pose.get(j).copied().filter(|x| x.is_finite());
            self.desired[j] = match tracked {
                Some(pose) if !arm.locked[j] => {
                    let speed = target.velocity.get(j).copied().filter(|x| x.is_finite()).unwrap_or(0.0);
                    let acceleration = target.acceleration.get(j).copied().filter(|x| x.is_finite()).unwrap_or(0.0);
                    acceleration + self.gains.kv * (speed - v[j]) + self.gains.kp * (pose - q[j])
                }
                _ => 0.0,
            };
        }
        let eom = arm.bodies.equations_of_motion(&arm.skeleton, q, v, &mut self.workspace);
        let state = eom.state();
        arm.tendons.evaluate_into(state, &mut self.tendons);
        arm.joint_passive(state, &mut self.passive, &mut self.armature, &mut self.damping);
        let (mass, bias, gravity) = (eom.mass_matrix(), eom.bias_forces(), eom.gravity_torque());
        for j in 0..n {
            let mut tau = bias[j] + gravity[j] - self.passive[j] + (self.armature[j] + h * self.damping[j]) * self.desired[j];
            for k in 0..n {
                tau += mass[(j, k)] * self.desired[k];
            }
            self.target[j] = if arm.locked[j] { 0.0 } else { tau };
        }
        for (i, muscle) in arm.muscles.iter().enumerate() {
            let row = self.tendons.row(muscle.tendon);
            let length = self.tendons.lengths[muscle.tendon];
            let speed = row.iter().zip(v).map(|(r, v)| r * v).sum::<f64>();
            let gain = sinew_muscle::gain(&muscle.gain, length, speed);
            let passive = sinew_muscle::bias(&muscle.bias, length);
            for j in 0..n {
                if arm.locked[j] {
                    self.arms[(j, i)] = 0.0;
                } else {
                    self.arms[(j, i)] = row[j] * gain;
                    self.target[j] -= row[j] * passive;
                }
            }
            let activation = sim.activations()[i];
            let [low, high] = muscle.control_range.unwrap_or([0.0, 1.0]);
            let next = |control: f64| activation + h * sinew_muscle::activation_rate(&muscle.activation, control, activation);
            self.lower[i] = next(low).max(0.0);
            self.upper[i] = next(high).max(self.lower[i]);
        }
        let problem =
            SoProblem { arms: &self.arms, target: &self.target, lower: &self.lower, upper: &self.upper, weights: &self.weights, residual_scale: &self.scale };
        let now = sim.time();
        let chosen = match self.optimizer.solve(&problem, &mut self.solution) {
            Ok(_) => {
                self.summary.record(&self.solution.residuals, now, self.gains.residual_flag);
                &self.solution.activations
            }
            Err(error) => {
                // Hold the activations the muscles have (never a panic, never NaN).
                self.summary.record_failure(now, &error);
                sim.activations()
            }
        };
        for (i, muscle) in arm.muscles.iter().enumerate() {
            controls[i] = control_reaching(muscle, sim.activations()[i], chosen[i], h);
        }
    }
}

/// The control in the muscle's range whose activation step of `h` from `activation` ends
/// nearest `wanted` (bisection: MuJoCo's `act_dot` grows with the control).
fn control_reaching(muscle: &super::Muscle, activation: f64, wanted: f64, h: f64) -> f64 {
    let [mut low, mut high] = muscle.control_range.unwrap_or([0.0, 1.0]);
    let next = |control: f64| activation + h * sinew_muscle::activation_rate(&muscle.activation, control, activation);
    if next(low) >= wanted {
        return low;
    }
    if next(high) <= wanted {
        return high;
    }
    for _ in 0..50 {
        let middle = 0.5 * (low + high);
        if next(middle) < wanted {
            low = middle;
        } else {
            high = middle;
        }
    }
    0.5 * (low + high)
}
