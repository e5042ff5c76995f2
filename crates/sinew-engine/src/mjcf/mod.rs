//! MuJoCo models in sinew's engine: an imported MJCF model ([`sinew_mjcf::MjcfModel`]) stepped
//! the way MuJoCo 4.0 steps it, so that the same file, the same excitations and the same start
//! give the same motion in both.
//!
//! As MuJoCo splits `mjModel` from `mjData`, [`MjcfArm`] is the immutable model (skeleton,
//! bodies, tendon paths, joint and muscle parameters) and [`MjcfSimulation`] the state of one
//! person on it. One [`MjcfSimulation::step`] is one `mj_step` with MuJoCo's default
//! semi-implicit Euler integrator, in MuJoCo's order:
//!
//! 1. position: kinematics, the tendons' lengths and Jacobians `ten_J`
//!    ([`sinew_mjcf::TendonPaths`]), the mass matrix with each joint's armature;
//! 2. velocity: Coriolis and centrifugal forces, tendon speeds `ten_J·q̇`, joint damping
//!    `−b·q̇` and springs `−k·(q − q_spring)`;
//! 3. actuation: each muscle's force `gain(l, l̇)·act + bias(l)` (MuJoCo's `mju_muscleGain` and
//!    `mju_muscleBias`, [`sinew_muscle::gain`]), clamped to `forcerange` where the actuator is
//!    force-limited, on its tendon, `τ = ten_Jᵀ·force`, and
//!    `act_dot` from the control clamped to `ctrlrange` (`mju_muscleDynamics`,
//!    [`sinew_muscle::activation_rate`]);
//! 4. acceleration: joint limits by MuJoCo's soft constraints (`limits.rs`), then the
//!    velocity update with the damping implicit (`(M + h·B)·q̈ = τ`, MuJoCo's `eulerdamp`);
//! 5. advance: `act += h·act_dot`, `q̇ += h·q̈`, `q += h·q̇` (the new speed), `t += h`.
//!
//! The forces of a step use the activation at its start (MuJoCo's `actearly="false"`).
//!
//! What differs from MuJoCo, by construction: MuJoCo keeps every joint a degree of freedom and
//! holds `<equality><joint>` couplings by a soft constraint (`solref`, `solimp`); sinew
//! integrates the free coordinates alone and the coupled joints follow their polynomials
//! exactly (their armature, damping and springs reach the free coordinate through the
//! coupling's slope, their inertia through sinew's coupled Jacobians). Contacts
//! (`<contact><pair>`, colliding geoms) are not simulated. The time step and the integrator
//! are the file's; integrators other than Euler are refused, as are what MuJoCo makes
//! constraints or passive forces of and sinew does not model (joint and tendon `frictionloss`,
//! tendon limits, tendon springs and dampers), each naming the joint or tendon.

mod limits;
mod state;
mod tracking;

pub use state::MjcfSimulation;
pub use tracking::MjcfComputedMuscleControl;

use crate::SimulationError;
use limits::JointLimits;
use nalgebra::DMatrix;
use sinew_dynamics::RigidBodies;
use sinew_mjcf::{Integrator, MjcfModel, TendonPaths};
use sinew_model::Skeleton;
use sinew_muscle::{ActivationDynamics, MuscleParameters};

/// The immutable part of a simulation of an MJCF model (MuJoCo's `mjModel`), shared by every
/// [`MjcfSimulation`] on it.
#[derive(Clone, Debug)]
pub struct MjcfArm {
    skeleton: Skeleton,
    bodies: RigidBodies,
    tendons: TendonPaths,
    /// Per coordinate (model order): armature, damping, stiffness and spring reference.
    joints: Vec<JointDynamics>,
    muscles: Vec<Muscle>,
    limits: JointLimits,
    timestep: f64,
    /// Per free coordinate: whether an equality holds it at one value (then it never moves).
    locked: Vec<bool>,
    free_names: Vec<String>,
    coordinate_names: Vec<String>,
    muscle_names: Vec<String>,
}

/// One joint's passive dynamics.
#[derive(Clone, Copy, Debug)]
struct JointDynamics {
    armature: f64,
    damping: f64,
    stiffness: f64,
    spring_reference: f64,
}

/// One muscle actuator, compiled.
#[derive(Clone, Debug)]
struct Muscle {
    tendon: usize,
    /// `gainprm` and `biasprm` (MuJoCo reads each for its own part of the force).
    gain: MuscleParameters,
    bias: MuscleParameters,
    activation: ActivationDynamics,
    control_range: Option<[f64; 2]>,
    force_range: Option<[f64; 2]>,
}

impl MjcfArm {
    /// `model` compiled for simulation; an error when it asks for what sinew's MJCF
    /// simulation does not do (an integrator other than Euler).
    pub fn new(model: &MjcfModel) -> Result<MjcfArm, SimulationError> {
        if model.integrator != Integrator::Euler {
            return Err(SimulationError::Model(format!(
                "<option integrator> is {:?}: sinew simulates MJCF models with MuJoCo's default Euler integrator only",
                model.integrator
            )));
        }
        let skeleton = Skeleton::new(&model.model).map_err(|e| SimulationError::Model(e.to_string()))?;
        let rest = MujocoRest::new(model)?;
        if let Some(j) = model.joints.iter().find(|j| j.friction_loss != 0.0) {
            return Err(SimulationError::Model(format!("joint `{}` has frictionloss, which sinew's MJCF simulation does not model", j.name)));
        }
        let tendon_refusal = |t: &sinew_mjcf::Tendon| match () {
            _ if t.limited => Some("a length limit (a constraint in MuJoCo)"),
            _ if t.friction_loss != 0.0 => Some("frictionloss"),
            _ if t.stiffness != 0.0 || t.damping != 0.0 => Some("stiffness or damping"),
            _ => None,
        };
        if let Some((t, what)) = model.tendons.iter().find_map(|t| tendon_refusal(t).map(|w| (t, w))) {
            return Err(SimulationError::Model(format!("tendon `{}` has {what}, which sinew's MJCF simulation does not model", t.name)));
        }
        let muscles = model
            .muscles
            .iter()
            .map(|m| {
                let acc0 = rest.acc0(m.tendon);
                if (m.gain.force < 0.0 || m.bias.force < 0.0) && (acc0.is_nan() || acc0 <= 0.0) {
                    return Err(SimulationError::Model(format!("muscle `{}`: its force comes from scale/acc0, and acc0 is {acc0}", m.name)));
                }
                let parameters = |p: &sinew_mjcf::MuscleParameters| MuscleParameters {
                    range: p.range,
                    force: p.force,
                    scale: p.scale,
                    lmin: p.lmin,
                    lmax: p.lmax,
                    vmax: p.vmax,
                    fpmax: p.fpmax,
                    fvmax: p.fvmax,
                    length_range: m.length_range,
                    acc0,
                };
                Ok(Muscle {
                    tendon: m.tendon,
                    gain: parameters(&m.gain),
                    bias: parameters(&m.bias),
                    activation: ActivationDynamics { tau_activation: m.dynamics[0], tau_deactivation: m.dynamics[1], smoothing_width: m.dynamics[2] },
                    control_range: m.control_range,
                    force_range: m.force_range,
                })
            })
            .collect::<Result<Vec<_>, _>>()?;
        let free = skeleton.free_coordinates();
        Ok(MjcfArm {
            bodies: RigidBodies::new(&model.model),
            tendons: TendonPaths::new(model),
            joints: model
                .joints
                .iter()
                .map(|j| JointDynamics { armature: j.armature, damping: j.damping, stiffness: j.stiffness, spring_reference: j.spring_reference })
                .collect(),
            muscles,
            limits: JointLimits::new(model, &rest.inverse_weights),
            timestep: model.timestep,
            locked: free.iter().map(|&c| model.model.coordinates[c].locked).collect(),
            free_names: free.iter().map(|&c| model.model.coordinates[c].name.clone()).collect(),
            coordinate_names: model.model.coordinates.iter().map(|c| c.name.clone()).collect(),
            muscle_names: model.muscles.iter().map(|m| m.name.clone()).collect(),
            skeleton,
        })
    }

    /// The same model stepped at `dt` instead of the file's time step (as setting MuJoCo's
    /// `m.opt.timestep`); an error unless `dt` is a positive number.
    pub fn with_timestep(mut self, dt: f64) -> Result<MjcfArm, SimulationError> {
        if !(dt > 0.0 && dt.is_finite()) {
            return Err(SimulationError::BadInput(format!("time step {dt} s is not a positive number")));
        }
        self.timestep = dt;
        Ok(self)
    }

    /// The skeleton (free and coupled coordinates).
    pub fn skeleton(&self) -> &Skeleton {
        &self.skeleton
    }

    /// The file's time step (s).
    pub fn timestep(&self) -> f64 {
        self.timestep
    }

    /// Names of the free coordinates, in state order.
    pub fn free_names(&self) -> &[String] {
        &self.free_names
    }

    /// Names of every coordinate (MuJoCo's joints), in model order.
    pub fn coordinate_names(&self) -> &[String] {
        &self.coordinate_names
    }

    /// Names of the muscles, in MuJoCo's actuator order.
    pub fn muscle_names(&self) -> &[String] {
        &self.muscle_names
    }
}

impl MjcfArm {
    /// The joints' passive terms at `state`, carried through the couplings onto the free
    /// coordinates, written into the three slices (one entry per free coordinate, zeroed
    /// first): `tau` the springs' and explicit dampers' forces less the armature's share of the
    /// bias acceleration, `armature` and `damping` the coefficients the step adds to `M` (and,
    /// times `h`, implicitly).
    fn joint_passive(&self, state: &sinew_model::KinematicState, tau: &mut [f64], armature: &mut [f64], damping: &mut [f64]) {
        tau.fill(0.0);
        armature.fill(0.0);
        damping.fill(0.0);
        for (c, joint) in self.joints.iter().enumerate() {
            let Some((j, slope)) = state.dependence[c] else { continue };
            let [rate, bias_acceleration] = state.coordinate_rate(c);
            let spring = -joint.stiffness * (state.q[c] - joint.spring_reference);
            tau[j] += slope * (spring - joint.damping * rate - joint.armature * bias_acceleration);
            armature[j] += slope * slope * joint.armature;
            damping[j] += slope * slope * joint.damping;
        }
    }
}

/// What MuJoCo's compiler derives at the reference pose `qpos0` with every joint a degree of
/// freedom (`mj_setConst`): the mass matrix `M₀` (armature included), from which each
/// actuator's `acc0 = |M₀⁻¹·ten_J|` and each degree of freedom's `dof_invweight0 = (M₀⁻¹)_jj`.
struct MujocoRest {
    inverse: DMatrix<f64>,
    tendon_jacobian: DMatrix<f64>,
    inverse_weights: Vec<f64>,
}

impl MujocoRest {
    fn new(model: &MjcfModel) -> Result<MujocoRest, SimulationError> {
        let mut all_free = model.model.clone();
        all_free.couplings.clear();
        let skeleton = Skeleton::new(&all_free).map_err(|e| SimulationError::Model(e.to_string()))?;
        let state = skeleton.new_state();
        let mut mass = RigidBodies::new(&all_free).mass_matrix(&state);
        for (j, joint) in model.joints.iter().enumerate() {
            mass[(j, j)] += joint.armature;
        }
        let inverse = mass.try_inverse().ok_or_else(|| SimulationError::Model("the mass matrix at the reference pose is singular".to_string()))?;
        let inverse_weights = (0..inverse.nrows()).map(|j| inverse[(j, j)]).collect();
        let tendon_jacobian = TendonPaths::new(model).evaluate(&state).jacobian();
        Ok(MujocoRest { inverse, tendon_jacobian, inverse_weights })
    }

    /// `|M₀⁻¹·ten_J|` of an actuator on tendon `tendon` with gear 1.
    fn acc0(&self, tendon: usize) -> f64 {
        (&self.inverse * self.tendon_jacobian.row(tendon).transpose()).norm()
    }
}
