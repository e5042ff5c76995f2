//! One evaluation of the equations of motion `M q̈ = τ − C − ∂V/∂q` without allocation:
//! forward kinematics, Jacobians and the bodies' bias motion in one pass down the tree
//! ([`Skeleton::update_with_motion`]), then `M`, `C` and `∂V/∂q` in one pass over the bodies,
//! each body visiting only the free coordinates that move it.

use crate::{cholesky, RigidBodies};
use nalgebra::{DMatrix, DVector, Point3, Vector3};
use sinew_model::kinematics::BodyMotion;
use sinew_model::{KinematicState, Skeleton};

/// Reused buffers and results of [`RigidBodies::equations_of_motion`]: the kinematic state,
/// the body motions, `M`, `C`, `∂V/∂q`, and scratch. One per skeleton (from
/// [`RigidBodies::workspace`]); evaluating into it never allocates.
#[derive(Clone, Debug)]
pub struct Workspace {
    pub(crate) state: KinematicState,
    pub(crate) motions: Vec<BodyMotion>,
    pub(crate) assembly: Assembly,
    factor: Vec<f64>,
    /// `0..n`, every free coordinate.
    everyone: Vec<usize>,
    /// Right-hand side scratch, one per free coordinate.
    rhs: Vec<f64>,
}

/// The sums over bodies and the per-body scratch they use.
#[derive(Clone, Debug)]
pub(crate) struct Assembly {
    pub(crate) mass: DMatrix<f64>,
    pub(crate) bias: DVector<f64>,
    pub(crate) gravity: DVector<f64>,
    /// The free coordinates that move the current body.
    columns: Vec<usize>,
    /// Per free coordinate, the current body's centre-of-mass velocity per unit rate.
    rates: Vec<Vector3<f64>>,
}

impl Assembly {
    pub(crate) fn new(n: usize) -> Assembly {
        Assembly {
            mass: DMatrix::zeros(n, n),
            bias: DVector::zeros(n),
            gravity: DVector::zeros(n),
            columns: Vec::with_capacity(n),
            rates: vec![Vector3::zeros(); n],
        }
    }
}

impl Workspace {
    /// The kinematic state of the last evaluation (poses, Jacobians, all coordinates).
    pub fn state(&self) -> &KinematicState {
        &self.state
    }

    /// The kinematic state, to be written back by a caller that kept it elsewhere (its
    /// [`WorkspaceLanes::copy_person_split_into`]): it must be the state `M`, `C` and `∂V/∂q`
    /// were evaluated with.
    ///
    /// [`WorkspaceLanes::copy_person_split_into`]: crate::WorkspaceLanes::copy_person_split_into
    pub fn state_mut(&mut self) -> &mut KinematicState {
        &mut self.state
    }

    /// Each body frame's motion at the last [`RigidBodies::equations_of_motion`].
    pub fn motions(&self) -> &[BodyMotion] {
        &self.motions
    }

    /// The mass matrix `M` (kg m² for rotations).
    pub fn mass_matrix(&self) -> &DMatrix<f64> {
        &self.assembly.mass
    }

    /// The velocity-product forces `C(q, q̇)` (N m) of the last
    /// [`RigidBodies::equations_of_motion`] (zero after [`RigidBodies::mass_matrix_at`]).
    pub fn bias_forces(&self) -> &DVector<f64> {
        &self.assembly.bias
    }

    /// The gravity holding torques `+∂V/∂q` (N m).
    pub fn gravity_torque(&self) -> &DVector<f64> {
        &self.assembly.gravity
    }

    /// Solves `M[moving, moving] x = rhs[moving]` into `out` (zero outside `moving`) by an
    /// in-place Cholesky factorization; `false` when that block of `M` is not positive definite.
    pub fn solve(&mut self, moving: &[usize], rhs: &[f64], out: &mut [f64]) -> bool {
        cholesky::solve_subset(&self.assembly.mass, moving, rhs, out, &mut self.factor)
    }
}

impl RigidBodies {
    /// A [`Workspace`] for `skeleton` (the skeleton of the model these bodies came from).
    pub fn workspace(&self, skeleton: &Skeleton) -> Workspace {
        let state = skeleton.new_state();
        Workspace {
            motions: vec![BodyMotion::default(); state.poses.len()],
            assembly: Assembly::new(state.free_count()),
            factor: Vec::new(),
            everyone: (0..state.free_count()).collect(),
            rhs: vec![0.0; state.free_count()],
            state,
        }
    }

    /// Kinematics, `M`, `C(q, q̇)` and `∂V/∂q` at free coordinates `q` moving at `qdot`, into
    /// `workspace`: the same quantities as [`RigidBodies::mass_matrix`],
    /// [`RigidBodies::bias_forces`] and [`RigidBodies::gravity_torque`].
    pub fn equations_of_motion<'w>(&self, skeleton: &Skeleton, q: &[f64], qdot: &[f64], workspace: &'w mut Workspace) -> &'w Workspace {
        skeleton.update_with_motion(q, qdot, &mut workspace.state, &mut workspace.motions);
        self.assemble(&workspace.state, Some(&workspace.motions), &mut workspace.assembly);
        workspace
    }

    /// Kinematics, `M` and `∂V/∂q` at `q` alone (`C` set to zero), into `workspace`.
    pub fn mass_matrix_at<'w>(&self, skeleton: &Skeleton, q: &[f64], workspace: &'w mut Workspace) -> &'w Workspace {
        skeleton.update(q, &mut workspace.state);
        self.assemble(&workspace.state, None, &mut workspace.assembly);
        workspace
    }

    /// `q̈ = M⁻¹ (τ − C − ∂V/∂q)` into `out`, as [`RigidBodies::accelerations`] without allocating;
    /// `false` when `M` is not positive definite.
    pub fn accelerations_into(&self, skeleton: &Skeleton, q: &[f64], qdot: &[f64], tau: &[f64], workspace: &mut Workspace, out: &mut [f64]) -> bool {
        self.equations_of_motion(skeleton, q, qdot, workspace);
        let Assembly { bias, gravity, .. } = &workspace.assembly;
        for (i, r) in workspace.rhs.iter_mut().enumerate() {
            *r = tau[i] - bias[i] - gravity[i];
        }
        cholesky::solve_subset(&workspace.assembly.mass, &workspace.everyone, &workspace.rhs, out, &mut workspace.factor)
    }

    /// Sums `M`, `∂V/∂q` and (with `motions`) `C` over the bodies at `state`. Per body, only the
    /// free coordinates whose twist is non-zero contribute (the others add exact zeros).
    pub(crate) fn assemble(&self, state: &KinematicState, motions: Option<&[BodyMotion]>, out: &mut Assembly) {
        let n = state.free_count();
        out.mass.fill(0.0);
        out.bias.fill(0.0);
        out.gravity.fill(0.0);
        for (b, pose) in state.poses.iter().enumerate() {
            let origin = pose.translation.vector;
            let centre = (pose * Point3::from(self.centres[b])).coords;
            let twists = state.twists(b);
            out.columns.clear();
            for (j, twist) in twists.iter().enumerate() {
                if twist.angular != Vector3::zeros() || twist.linear != Vector3::zeros() {
                    out.columns.push(j);
                    out.rates[j] = twist.point_rate(&centre, &origin);
                }
            }
            if out.columns.is_empty() {
                continue;
            }
            let mass = self.masses[b];
            let rotation = pose.rotation.to_rotation_matrix();
            let inertia = rotation.matrix() * self.inertias[b] * rotation.matrix().transpose();
            let entries = out.mass.as_mut_slice();
            for (k, &i) in out.columns.iter().enumerate() {
                let (spun, rate) = (inertia * twists[i].angular, out.rates[i]);
                for &j in &out.columns[k..] {
                    // Column-major: entry (i, j) of the upper triangle.
                    entries[i + j * n] += mass * rate.dot(&out.rates[j]) + spun.dot(&twists[j].angular);
                }
                out.gravity[i] -= mass * self.gravity.dot(&rate);
            }
            if let Some(motions) = motions {
                let motion = &motions[b];
                let acceleration = motion.shifted(&(centre - origin)).acceleration;
                let omega = motion.angular_velocity;
                let torque = inertia * motion.angular_acceleration + omega.cross(&(inertia * omega));
                for &j in &out.columns {
                    out.bias[j] += mass * out.rates[j].dot(&acceleration) + twists[j].angular.dot(&torque);
                }
            }
        }
        let entries = out.mass.as_mut_slice();
        for j in 0..n {
            for i in j + 1..n {
                entries[i + j * n] = entries[j + i * n];
            }
        }
    }
}
