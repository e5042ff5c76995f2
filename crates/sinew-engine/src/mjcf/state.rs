//! The state of one person on an [`MjcfArm`] (MuJoCo's `mjData`) and its step.

use super::limits::{JointLimits, LimitBuffers};
use super::MjcfArm;
use crate::SimulationError;
use nalgebra::DMatrix;
use sinew_dynamics::{cholesky, Workspace};
use sinew_mjcf::TendonState;
use std::sync::Arc;

/// One simulated person on an [`MjcfArm`]: free coordinates, speeds, muscle activations and
/// controls, stepped as MuJoCo's `mj_step` (see the [module documentation](super)).
#[derive(Clone, Debug)]
pub struct MjcfSimulation {
    arm: Arc<MjcfArm>,
    time: f64,
    q: Vec<f64>,
    v: Vec<f64>,
    activations: Vec<f64>,
    controls: Vec<f64>,
    /// Per muscle: the force of the last step (N, negative pulling, MuJoCo's
    /// `actuator_force`).
    forces: Vec<f64>,
    workspace: Workspace,
    tendons: TendonState,
    /// The free coordinates that move (not held by a one-joint equality).
    moving: Vec<usize>,
    tau: Vec<f64>,
    constraint: Vec<f64>,
    acceleration: Vec<f64>,
    activation_rates: Vec<f64>,
    /// Per free coordinate: armature and damping gathered through the couplings.
    armature: Vec<f64>,
    damping: Vec<f64>,
    mass: DMatrix<f64>,
    factor: Vec<f64>,
    limits: LimitBuffers,
}

impl MjcfSimulation {
    /// A person at the model's reference pose (MuJoCo's `qpos0`), at rest, activations and
    /// controls 0.
    pub fn new(arm: Arc<MjcfArm>) -> MjcfSimulation {
        let workspace = arm.bodies.workspace(&arm.skeleton);
        let n = workspace.state().free_count();
        let free: Vec<f64> = arm.skeleton.free_coordinates().iter().map(|&c| workspace.state().q[c]).collect();
        let muscles = arm.muscles.len();
        let tendons = arm.tendons.evaluate(workspace.state());
        MjcfSimulation {
            time: 0.0,
            q: free,
            v: vec![0.0; n],
            activations: vec![0.0; muscles],
            controls: vec![0.0; muscles],
            forces: vec![0.0; muscles],
            workspace,
            tendons,
            moving: (0..n).filter(|&j| !arm.locked[j]).collect(),
            tau: vec![0.0; n],
            constraint: vec![0.0; n],
            acceleration: vec![0.0; n],
            activation_rates: vec![0.0; muscles],
            armature: vec![0.0; n],
            damping: vec![0.0; n],
            mass: DMatrix::zeros(n, n),
            factor: Vec::new(),
            limits: LimitBuffers::default(),
            arm,
        }
    }

    /// The model.
    pub fn arm(&self) -> &Arc<MjcfArm> {
        &self.arm
    }

    /// Simulated time (s).
    pub fn time(&self) -> f64 {
        self.time
    }

    /// Free coordinates (rad or m), in the order of [`MjcfArm::free_names`].
    pub fn coordinates(&self) -> &[f64] {
        &self.q
    }

    /// Every coordinate (MuJoCo's `qpos`, model order), coupled ones on their polynomials.
    pub fn all_coordinates(&self) -> Vec<f64> {
        self.arm.skeleton.complete(&self.q)
    }

    /// Free-coordinate speeds (rad/s or m/s).
    pub fn speeds(&self) -> &[f64] {
        &self.v
    }

    /// Muscle activations (MuJoCo's `act`).
    pub fn activations(&self) -> &[f64] {
        &self.activations
    }

    /// Muscle forces of the last step (N, negative when pulling: MuJoCo's `actuator_force`).
    pub fn muscle_forces(&self) -> &[f64] {
        &self.forces
    }

    /// Sets the free coordinates and speeds (one each per free coordinate, finite).
    pub fn set_state(&mut self, q: &[f64], v: &[f64]) -> Result<(), SimulationError> {
        check("coordinates", q, self.q.len())?;
        check("speeds", v, self.v.len())?;
        self.q.copy_from_slice(q);
        self.v.copy_from_slice(v);
        for (v, &locked) in self.v.iter_mut().zip(&self.arm.locked) {
            if locked {
                *v = 0.0;
            }
        }
        Ok(())
    }

    /// Sets the activations (one per muscle, finite).
    pub fn set_activations(&mut self, activations: &[f64]) -> Result<(), SimulationError> {
        check("activations", activations, self.activations.len())?;
        self.activations.copy_from_slice(activations);
        Ok(())
    }

    /// Sets the controls (MuJoCo's `ctrl`, one per muscle, finite; clamped to each muscle's
    /// `ctrlrange` when the step reads them).
    pub fn set_controls(&mut self, controls: &[f64]) -> Result<(), SimulationError> {
        check("controls", controls, self.controls.len())?;
        self.controls.copy_from_slice(controls);
        Ok(())
    }

    /// One `mj_step` (see the [module documentation](super)). On divergence the state is left
    /// as it was and the error names the coordinate.
    pub fn step(&mut self) -> Result<(), SimulationError> {
        let arm = &*self.arm;
        let h = arm.timestep;
        let n = self.q.len();
        // Position and velocity: kinematics, M, C, gravity, tendons.
        let eom = arm.bodies.equations_of_motion(&arm.skeleton, &self.q, &self.v, &mut self.workspace);
        let state = eom.state();
        arm.tendons.evaluate_into(state, &mut self.tendons);
        // Joint armature, damping and springs, carried through the couplings.
        arm.joint_passive(state, &mut self.tau, &mut self.armature, &mut self.damping);
        // Actuation: muscle forces on their tendons, activation rates.
        for (m, muscle) in arm.muscles.iter().enumerate() {
            let row = self.tendons.row(muscle.tendon);
            let length = self.tendons.lengths[muscle.tendon];
            let speed = row.iter().zip(&self.v).map(|(r, v)| r * v).sum::<f64>();
            let force = sinew_muscle::gain(&muscle.gain, length, speed) * self.activations[m] + sinew_muscle::bias(&muscle.bias, length);
            let force = muscle.force_range.map_or(force, |[low, high]| force.clamp(low, high));
            self.forces[m] = force;
            for (tau, r) in self.tau.iter_mut().zip(row.iter()) {
                *tau += r * force;
            }
            let control = muscle.control_range.map_or(self.controls[m], |[low, high]| self.controls[m].clamp(low, high));
            self.activation_rates[m] = sinew_muscle::activation_rate(&muscle.activation, control, self.activations[m]);
        }
        let (bias, gravity) = (eom.bias_forces(), eom.gravity_torque());
        for j in 0..n {
            self.tau[j] -= bias[j] + gravity[j];
        }
        // Acceleration: limits with M (armature in), then the damping implicit.
        self.mass.copy_from(eom.mass_matrix());
        for j in 0..n {
            self.mass[(j, j)] += self.armature[j];
        }
        arm.limits.rows(state, &self.v, h, &mut self.limits.rows);
        self.constraint.copy_from_slice(&self.tau);
        if !JointLimits::solve(&self.mass, &self.tau, &self.moving, &mut self.limits, &mut self.constraint) {
            return Err(self.diverged("the limits' problem is singular".to_string()));
        }
        for j in 0..n {
            self.mass[(j, j)] += h * self.damping[j];
        }
        if !cholesky::solve_subset(&self.mass, &self.moving, &self.constraint, &mut self.acceleration, &mut self.factor) {
            return Err(self.diverged("the mass matrix is not positive definite".to_string()));
        }
        if let Some(j) = self.acceleration.iter().position(|a| !a.is_finite()) {
            return Err(self.diverged(format!("coordinate `{}` accelerates at {}", arm.free_names[j], self.acceleration[j])));
        }
        // Advance.
        for (a, rate) in self.activations.iter_mut().zip(&self.activation_rates) {
            *a += h * rate;
        }
        for j in 0..n {
            self.v[j] += h * self.acceleration[j];
            self.q[j] += h * self.v[j];
        }
        self.time += h;
        Ok(())
    }

    /// Runs `steps` steps, stopping at the first error.
    pub fn run(&mut self, steps: usize) -> Result<(), SimulationError> {
        for _ in 0..steps {
            self.step()?;
        }
        Ok(())
    }

    fn diverged(&self, culprit: String) -> SimulationError {
        SimulationError::Diverged { time: self.time, culprit }
    }
}

fn check(what: &str, values: &[f64], expected: usize) -> Result<(), SimulationError> {
    if values.len() != expected {
        return Err(SimulationError::BadInput(format!("{what}: {} values given, {expected} expected", values.len())));
    }
    if let Some(i) = values.iter().position(|v| !v.is_finite()) {
        return Err(SimulationError::BadInput(format!("{what}[{i}] is {}", values[i])));
    }
    Ok(())
}
