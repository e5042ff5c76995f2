//! The pipeline's stages as system sets.

use bevy_ecs::prelude::*;

/// One stage of a tick; the sets run in declaration order ([`SinewStage::ORDER`]).
#[derive(SystemSet, Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum SinewStage {
    /// Take the newest frame of each input stream.
    Sense,
    /// Keypoints to model coordinates.
    Ik,
    /// Target musculotendon lengths at the IK pose.
    Targets,
    /// Excitations from the controller.
    Control,
    /// Activation dynamics.
    Activation,
    /// Path lengths, speeds, tensions and their generalized forces.
    MuscleForce,
    /// External forces and torques on the bones.
    ExternalForce,
    /// Integrate the skeleton over the tick.
    Step,
    /// Copy the new state into components.
    Writeback,
}

impl SinewStage {
    /// Every stage, in the order they run.
    pub const ORDER: [SinewStage; 9] = [
        SinewStage::Sense,
        SinewStage::Ik,
        SinewStage::Targets,
        SinewStage::Control,
        SinewStage::Activation,
        SinewStage::MuscleForce,
        SinewStage::ExternalForce,
        SinewStage::Step,
        SinewStage::Writeback,
    ];
}
