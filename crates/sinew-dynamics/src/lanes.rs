//! The equations of motion `M q̈ = τ − C − ∂V/∂q` for `L` people of one model at once, lane
//! `l` being person `l`: [`RigidBodies::equations_of_motion`] on lanes.
//!
//! The kinematics come from [`Skeleton::update_with_motion_lanes`]; the sums over bodies visit,
//! per body, the free coordinates that can move it ([`KinematicLanes::moving_columns`], from
//! the model), so `M`'s structural zeros (pairs of coordinates no body shares) are never
//! written. Each lane does the single-person assembly's operations in its order, so every
//! lane's `M`, `C` and `∂V/∂q` equal [`RigidBodies::equations_of_motion`]'s (as `f64`s; the
//! single pass skips exactly-zero twists that the lane pass adds, which changes at most the
//! sign of a zero).

use crate::{RigidBodies, Workspace};
use nalgebra::{DMatrix, DVector};
use sinew_model::lanes::{Lanes, Sines, Vector3Lanes};
use sinew_model::{KinematicLanes, KinematicState, Skeleton};

/// Reused buffers and results of [`RigidBodies::equations_of_motion_lanes`] for `L` people:
/// the lane kinematics, `M` (column-major, `n × n` lanes), `C`, `∂V/∂q`, and scratch. Made by
/// [`RigidBodies::lane_workspace`]; evaluating and solving into it never allocate.
#[derive(Clone, Debug)]
pub struct WorkspaceLanes<const L: usize> {
    pub(crate) kinematics: KinematicLanes<L>,
    pub(crate) mass: Vec<Lanes<L>>,
    pub(crate) bias: Vec<Lanes<L>>,
    pub(crate) gravity: Vec<Lanes<L>>,
    /// The upper-triangle entries of `M` some body adds to (`i + j·n` with `i ≤ j`) and, for
    /// `i < j`, the lower entry `j + i·n` mirroring each: the model's sparsity pattern.
    pattern: Vec<(usize, Option<usize>)>,
    /// Per free coordinate moving the current body, its centre-of-mass velocity per unit rate.
    rates: Vec<Vector3Lanes<L>>,
    pub(crate) factor: crate::cholesky_lanes::FactorLanes<L>,
    /// `0..n`, every free coordinate.
    pub(crate) everyone: Vec<usize>,
    /// Right-hand side scratch, one per free coordinate.
    pub(crate) rhs: Vec<Lanes<L>>,
    /// Zero speeds, one per free coordinate (for [`RigidBodies::mass_matrix_at_lanes`]).
    at_rest: Vec<Lanes<L>>,
    free_count: usize,
}

impl<const L: usize> WorkspaceLanes<L> {
    /// The kinematics of the last evaluation (poses, twists, motions, all coordinates).
    pub fn kinematics(&self) -> &KinematicLanes<L> {
        &self.kinematics
    }

    /// Sets how the kinematics take sines and cosines (see [`KinematicLanes::set_sines`]).
    pub fn set_sines(&mut self, sines: Sines) {
        self.kinematics.set_sines(sines);
    }

    /// The number of free coordinates.
    pub fn free_count(&self) -> usize {
        self.free_count
    }

    /// Entry `(i, j)` of the mass matrix `M` (kg m² for rotations), every lane.
    pub fn mass_entry(&self, i: usize, j: usize) -> &Lanes<L> {
        &self.mass[i + j * self.free_count]
    }

    /// Whether `M[i][j]` can be non-zero: some body moves with both `i` and `j` (the model's
    /// structure, the same for every lane; the other entries are exact zeros).
    pub fn mass_entry_used(&self, i: usize, j: usize) -> bool {
        let (low, high) = (i.min(j), i.max(j));
        self.pattern.iter().any(|&(upper, _)| upper == low + high * self.free_count)
    }

    /// The velocity-product forces `C(q, q̇)` (N m), one lane set per free coordinate.
    pub fn bias_forces(&self) -> &[Lanes<L>] {
        &self.bias
    }

    /// The gravity holding torques `+∂V/∂q` (N m), one lane set per free coordinate.
    pub fn gravity_torque(&self) -> &[Lanes<L>] {
        &self.gravity
    }

    /// Lane `l` written into a single-person [`Workspace`] (of the same skeleton): its
    /// kinematics, body motions, `M`, `C` and `∂V/∂q`, what
    /// [`RigidBodies::equations_of_motion`] would have left there at lane `l`'s coordinates and
    /// speeds, without evaluating it. Does not allocate.
    pub fn copy_person_into(&self, l: usize, workspace: &mut Workspace) {
        self.kinematics.copy_person_into(l, &mut workspace.state, &mut workspace.motions);
        self.copy_equations_into(l, workspace);
    }

    /// [`WorkspaceLanes::copy_person_into`] with lane `l`'s kinematics written into `state`
    /// (a state of the same skeleton: a person's read-out) instead of the workspace's own,
    /// which is left as it was; the body motions, `M`, `C` and `∂V/∂q` go into `workspace`.
    /// For a caller that keeps the kinematics in one place. Does not allocate.
    pub fn copy_person_split_into(&self, l: usize, workspace: &mut Workspace, state: &mut KinematicState) {
        self.kinematics.copy_person_into(l, state, &mut workspace.motions);
        self.copy_equations_into(l, workspace);
    }

    /// Lane `l`'s `M`, `C` and `∂V/∂q` into `workspace`.
    fn copy_equations_into(&self, l: usize, workspace: &mut Workspace) {
        let n = self.free_count;
        let assembly = &mut workspace.assembly;
        for (entry, lanes) in assembly.mass.as_mut_slice().iter_mut().zip(&self.mass[..n * n]) {
            *entry = lanes.0[l];
        }
        for i in 0..n {
            (assembly.bias[i], assembly.gravity[i]) = (self.bias[i].0[l], self.gravity[i].0[l]);
        }
    }

    /// Lane `l`'s mass matrix (allocates: for read-outs and tests, not the step).
    pub fn mass_matrix_of(&self, l: usize) -> DMatrix<f64> {
        let n = self.free_count;
        DMatrix::from_fn(n, n, |i, j| self.mass_entry(i, j).0[l])
    }

    /// Lane `l`'s `C` (allocates).
    pub fn bias_forces_of(&self, l: usize) -> DVector<f64> {
        DVector::from_iterator(self.free_count, self.bias.iter().map(|c| c.0[l]))
    }

    /// Lane `l`'s `∂V/∂q` (allocates).
    pub fn gravity_torque_of(&self, l: usize) -> DVector<f64> {
        DVector::from_iterator(self.free_count, self.gravity.iter().map(|g| g.0[l]))
    }
}

impl RigidBodies {
    /// A [`WorkspaceLanes`] of `L` people for `skeleton` (the skeleton of the model these
    /// bodies came from).
    pub fn lane_workspace<const L: usize>(&self, skeleton: &Skeleton) -> WorkspaceLanes<L> {
        let kinematics = skeleton.new_lane_state::<L>();
        let n = kinematics.free_count();
        let mut used = vec![false; n * n];
        let mut widest = 0;
        for b in 0..kinematics.body_count() {
            let columns = kinematics.moving_columns(b);
            widest = widest.max(columns.len());
            for (k, &i) in columns.iter().enumerate() {
                for &j in &columns[k..] {
                    used[i + j * n] = true;
                }
            }
        }
        let pattern = (0..n)
            .flat_map(|j| (0..=j).map(move |i| (i, j)))
            .filter(|&(i, j)| used[i + j * n])
            .map(|(i, j)| (i + j * n, (i < j).then_some(j + i * n)))
            .collect();
        WorkspaceLanes {
            kinematics,
            mass: vec![Lanes::ZERO; n * n],
            bias: vec![Lanes::ZERO; n],
            gravity: vec![Lanes::ZERO; n],
            pattern,
            rates: vec![Vector3Lanes::ZERO; widest],
            factor: crate::cholesky_lanes::FactorLanes::new(n),
            everyone: (0..n).collect(),
            rhs: vec![Lanes::ZERO; n],
            at_rest: vec![Lanes::ZERO; n],
            free_count: n,
        }
    }

    /// [`RigidBodies::equations_of_motion`] for `L` people at once: kinematics, `M`, `C(q, q̇)`
    /// and `∂V/∂q` at free coordinates `q[j]` (coordinate `j` of every person) moving at
    /// `qdot[j]`, into `workspace`. Does not allocate.
    pub fn equations_of_motion_lanes<'w, const L: usize>(
        &self,
        skeleton: &Skeleton,
        q: &[Lanes<L>],
        qdot: &[Lanes<L>],
        workspace: &'w mut WorkspaceLanes<L>,
    ) -> &'w WorkspaceLanes<L> {
        skeleton.update_with_motion_lanes(q, qdot, &mut workspace.kinematics);
        self.assemble_lanes(workspace);
        workspace
    }

    /// [`RigidBodies::mass_matrix_at`] for `L` people: kinematics, `M` and `∂V/∂q` at `q`, with
    /// `C` zero (the equations of motion at rest: every body motion and so every term of `C` is
    /// an exact zero). Does not allocate.
    pub fn mass_matrix_at_lanes<'w, const L: usize>(&self, skeleton: &Skeleton, q: &[Lanes<L>], workspace: &'w mut WorkspaceLanes<L>) -> &'w WorkspaceLanes<L> {
        let at_rest = std::mem::take(&mut workspace.at_rest);
        self.equations_of_motion_lanes(skeleton, q, &at_rest, workspace);
        workspace.at_rest = at_rest;
        workspace
    }

    /// Sums `M`, `∂V/∂q` and `C` over the bodies, as [`RigidBodies::equations_of_motion`]'s
    /// assembly does for one person: per body `M_ij += m v_i·v_j + (I ω_i)·ω_j`,
    /// `∂V/∂q_i −= m g·v_i`, `C_j += m v_j·a + ω_j·(I α + ω × I ω)`, with `v`, `ω` the
    /// centre of mass's and the body's twists and `a`, `α` their bias accelerations.
    fn assemble_lanes<const L: usize>(&self, workspace: &mut WorkspaceLanes<L>) {
        sinew_model::lanes::in_registers(
            #[inline(always)]
            || self.assemble_body(workspace),
        );
    }

    /// The body of [`RigidBodies::assemble_lanes`] (inlined into each instruction-set version).
    #[inline(always)]
    fn assemble_body<const L: usize>(&self, workspace: &mut WorkspaceLanes<L>) {
        let WorkspaceLanes { kinematics, mass, bias, gravity, pattern, rates, free_count, .. } = workspace;
        let n = *free_count;
        for &(upper, _) in pattern.iter() {
            mass[upper] = Lanes::ZERO;
        }
        bias.fill(Lanes::ZERO);
        gravity.fill(Lanes::ZERO);
        for b in 0..kinematics.body_count() {
            let columns = kinematics.moving_columns(b);
            if columns.is_empty() {
                continue;
            }
            let twists = kinematics.moving_twists(b);
            let pose = kinematics.pose(b);
            let origin = pose.translation;
            let centre = pose.transform_point(&Vector3Lanes::splat(&self.centres[b]));
            for (rate, twist) in rates.iter_mut().zip(twists) {
                *rate = twist.point_rate(&centre, &origin);
            }
            let body_mass = self.masses[b];
            let rotation = pose.rotation.to_matrix();
            let inertia = rotation.times_constant(&self.inertias[b]).times_transpose(&rotation);
            for (k, &i) in columns.iter().enumerate() {
                let (spun, rate) = (inertia.times(&twists[k].angular), rates[k]);
                for m in k..columns.len() {
                    // Column-major: entry (i, j) of the upper triangle.
                    mass[i + columns[m] * n] += body_mass * rate.dot(&rates[m]) + spun.dot(&twists[m].angular);
                }
                gravity[i] -= body_mass * rate.dot_constant(&self.gravity);
            }
            let motion = kinematics.motion(b);
            let acceleration =
                if self.centres[b] == nalgebra::Vector3::zeros() { motion.acceleration } else { motion.shifted(&(centre - origin)).acceleration };
            let omega = motion.angular_velocity;
            let torque = inertia.times(&motion.angular_acceleration) + omega.cross(&inertia.times(&omega));
            for (k, &j) in columns.iter().enumerate() {
                bias[j] += body_mass * rates[k].dot(&acceleration) + twists[k].angular.dot(&torque);
            }
        }
        for &(upper, lower) in pattern.iter() {
            if let Some(lower) = lower {
                mass[lower] = mass[upper];
            }
        }
    }
}
