//! Turning the engine's state (model frame, f64) into a [`Snapshot`]'s person (world frame,
//! f32): bones, muscle paths, the hand.

use crate::arcs::WrapArcs;
use crate::snapshot::{MuscleState, Pose};
use nalgebra::{Isometry3, Point3, UnitQuaternion, Vector3};
use sinew_path::PathNode;

/// Where the person stands: the model's ground (thorax) in the world.
#[derive(Clone, Copy, Debug)]
pub struct Placement {
    /// The thorax's position (m, world).
    pub thorax: Vector3<f64>,
    /// Model axes to world axes.
    pub heading: UnitQuaternion<f64>,
}

impl Placement {
    /// A point of the model's ground frame in the world.
    pub fn point(&self, p: &Vector3<f64>) -> [f32; 3] {
        let w = self.thorax + self.heading * p;
        [w.x as f32, w.y as f32, w.z as f32]
    }

    /// A pose in the model's ground frame, in the world.
    pub fn pose(&self, pose: &Isometry3<f64>) -> Pose {
        let rotation = self.heading * pose.rotation;
        let q = rotation.quaternion();
        Pose { translation: self.point(&pose.translation.vector), rotation: [q.i as f32, q.j as f32, q.k as f32, q.w as f32] }
    }

    /// The model's ground frame itself.
    pub fn ground(&self) -> Pose {
        self.pose(&Isometry3::identity())
    }
}

/// The world poses of bodies at `poses` (model frame).
pub fn bodies(placement: &Placement, poses: &[Isometry3<f64>]) -> Vec<Pose> {
    poses.iter().map(|p| placement.pose(p)).collect()
}

/// A muscle's drawn path through its `nodes` (model frame): path points, wrap tangent points
/// and the arcs between them over the wrap surfaces, with the bodies at `poses`.
pub fn path(placement: &Placement, arcs: &WrapArcs, poses: &[Isometry3<f64>], nodes: &[PathNode]) -> Vec<[f32; 3]> {
    arcs.points(poses, nodes).iter().map(|p| placement.point(p)).collect()
}

/// One muscle's values (excitation, activation, force, length) for drawing.
#[derive(Clone, Copy, Debug, Default)]
pub struct MuscleValues {
    /// Excitation (0-1).
    pub excitation: f64,
    /// Activation (0-1).
    pub activation: f64,
    /// Tension (N).
    pub force: f64,
    /// Musculotendon length (m).
    pub length: f64,
}

/// One muscle's state for drawing.
pub fn muscle(placement: &Placement, arcs: &WrapArcs, poses: &[Isometry3<f64>], nodes: &[PathNode], values: MuscleValues) -> MuscleState {
    MuscleState {
        path: path(placement, arcs, poses, nodes),
        activation: values.activation,
        excitation: values.excitation,
        force: values.force,
        length: values.length,
    }
}

/// The drawn muscles of `sim`.
pub fn simulation_muscles(placement: &Placement, arcs: &WrapArcs, sim: &sinew_engine::Simulation) -> Vec<MuscleState> {
    (0..sim.muscle_names().len())
        .map(|m| {
            let values = MuscleValues {
                excitation: sim.excitations()[m],
                activation: sim.activations()[m],
                force: sim.muscle_forces()[m],
                length: sim.muscle_lengths()[m],
            };
            muscle(placement, arcs, sim.body_poses(), &sim.exact_muscle_path(m).nodes, values)
        })
        .collect()
}

/// A body-fixed point `local` of the body at `pose` (model frame), in the world.
pub fn body_point(placement: &Placement, pose: &Isometry3<f64>, local: &Vector3<f64>) -> [f32; 3] {
    placement.point(&(pose * Point3::from(*local)).coords)
}

/// A world-axes vector as f32.
pub fn vector(v: &Vector3<f64>) -> [f32; 3] {
    [v.x as f32, v.y as f32, v.z as f32]
}
