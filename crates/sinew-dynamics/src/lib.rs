//! Rigid-body dynamics of a sinew skeleton in the space of its free coordinates, couplings
//! included (every coupled coordinate follows its free one, so the kinetic and potential
//! energies are functions of the free coordinates alone).
//!
//! With body `b`'s centre-of-mass velocity `J_v,b q̇` and angular velocity `J_ω,b q̇` (from
//! [`sinew_model::KinematicState`]), the kinetic energy is `½ q̇ᵀ M q̇` with
//! `M = Σ_b m_b J_v,bᵀ J_v,b + J_ω,bᵀ I_b J_ω,b` (`I_b` the central inertia in ground axes), and
//! the gravity holding torque is `∂V/∂q = −Σ_b m_b J_v,bᵀ g`: what an actuator must apply at
//! each free coordinate to hold the pose still. Every body is included as the model gives it:
//! MoBL-ARMS's phantom bodies weigh 0.0001 kg but carry 1 kg m² of inertia, which dominates the
//! shoulder entries of `M`.

#![warn(missing_docs)]

pub mod cholesky;
mod cholesky_lanes;
mod lanes;
mod workspace;

pub use cholesky_lanes::{solve_subset_lanes, FactorLanes};
pub use lanes::WorkspaceLanes;
use workspace::Assembly;
pub use workspace::Workspace;

use nalgebra::{DMatrix, DVector, Matrix3, Point3, Vector3};
use serde::Serialize;
use sinew_model::{FrameJet, KinematicState, Model};

/// The inertial properties of a model's bodies, compiled.
#[derive(Clone, Debug)]
pub struct RigidBodies {
    masses: Vec<f64>,
    centres: Vec<Vector3<f64>>,
    inertias: Vec<Matrix3<f64>>,
    gravity: Vector3<f64>,
}

impl RigidBodies {
    /// The bodies of `model`, in model order (the order of [`KinematicState::poses`]).
    pub fn new(model: &Model) -> RigidBodies {
        RigidBodies {
            masses: model.bodies.iter().map(|b| b.mass).collect(),
            centres: model.bodies.iter().map(|b| Vector3::from(b.mass_center)).collect(),
            inertias: model
                .bodies
                .iter()
                .map(|b| {
                    let [xx, yy, zz, xy, xz, yz] = b.inertia;
                    Matrix3::new(xx, xy, xz, xy, yy, yz, xz, yz, zz)
                })
                .collect(),
            gravity: Vector3::from(model.gravity),
        }
    }

    /// The mass matrix in the free coordinates at `state` (kg m² for rotations).
    pub fn mass_matrix(&self, state: &KinematicState) -> DMatrix<f64> {
        let mut assembly = Assembly::new(state.free_count());
        self.assemble(state, None, &mut assembly);
        assembly.mass
    }

    /// The gravity holding torques `+∂V/∂q` in the free coordinates at `state` (N m).
    pub fn gravity_torque(&self, state: &KinematicState) -> DVector<f64> {
        let mut assembly = Assembly::new(state.free_count());
        self.assemble(state, None, &mut assembly);
        assembly.gravity
    }
}

impl RigidBodies {
    /// The velocity-product (Coriolis and centrifugal) generalized forces `C(q, q̇)` (N m) at
    /// `state` for free-coordinate speeds `speeds`, from the bodies' second-order motion
    /// `jets` ([`sinew_model::Skeleton::frame_jets`] at the same state):
    /// `C = Σ_b m_b J_v,bᵀ a_b + J_ω,bᵀ (I_b α_b + ω_b × I_b ω_b)`, with `a_b`, `α_b` the centre-of-mass
    /// and angular accelerations at `q̈ = 0`.
    pub fn bias_forces(&self, state: &KinematicState, jets: &[FrameJet]) -> DVector<f64> {
        let n = state.free_count();
        let mut c = DVector::zeros(n);
        for (b, pose) in state.poses.iter().enumerate() {
            let jet = &jets[b];
            let local = self.centres[b];
            let centre = (pose * Point3::from(local)).coords;
            let acceleration = (jet.r[2] * local + jet.p[2]) * 2.0;
            let rotation = jet.r[0];
            let inertia = rotation * self.inertias[b] * rotation.transpose();
            let omega = jet.angular_velocity();
            let torque = inertia * jet.angular_bias_acceleration() + omega.cross(&(inertia * omega));
            for (j, twist) in state.twists(b).iter().enumerate() {
                let linear = twist.point_rate(&centre, &pose.translation.vector);
                c[j] += self.masses[b] * linear.dot(&acceleration) + twist.angular.dot(&torque);
            }
        }
        c
    }

    /// Kinetic energy `½ q̇ᵀ M q̇` (J).
    pub fn kinetic_energy(&self, state: &KinematicState, speeds: &[f64]) -> f64 {
        let qdot = DVector::from_column_slice(speeds);
        0.5 * qdot.dot(&(self.mass_matrix(state) * &qdot))
    }

    /// Gravitational potential energy `V = −Σ m_b g·c_b` (J), zero at the ground origin.
    pub fn potential_energy(&self, state: &KinematicState) -> f64 {
        state.poses.iter().enumerate().map(|(b, pose)| -self.masses[b] * self.gravity.dot(&(pose * Point3::from(self.centres[b])).coords)).sum()
    }

    /// Generalized accelerations `q̈ = M⁻¹ (τ − C − ∂V/∂q)` for applied generalized forces `tau`.
    /// `None` when the mass matrix is not positive definite.
    pub fn accelerations(&self, state: &KinematicState, jets: &[FrameJet], tau: &DVector<f64>) -> Option<DVector<f64>> {
        let rhs = tau - self.bias_forces(state, jets) - self.gravity_torque(state);
        let cholesky = self.mass_matrix(state).cholesky()?;
        Some(cholesky.solve(&rhs))
    }
}

/// The dynamics at one pose, as `sinew dynamics` writes it.
#[derive(Clone, Debug, Serialize)]
pub struct PoseDynamics {
    /// The pose's name.
    pub pose: String,
    /// Mass matrix in the free coordinates (row by row).
    pub mass_matrix: Vec<Vec<f64>>,
    /// Gravity holding torques `+∂V/∂q` (N m).
    pub gravity_torque: Vec<f64>,
}

impl RigidBodies {
    /// Mass matrix and gravity torques at `state`, named `pose`.
    pub fn at_pose(&self, pose: &str, state: &KinematicState) -> PoseDynamics {
        let m = self.mass_matrix(state);
        PoseDynamics {
            pose: pose.to_string(),
            mass_matrix: (0..m.nrows()).map(|i| m.row(i).iter().copied().collect()).collect(),
            gravity_torque: self.gravity_torque(state).iter().copied().collect(),
        }
    }
}
