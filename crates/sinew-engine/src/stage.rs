//! The stages of one tick, named once for every driver.

/// One stage of the tick. Every driver (`sinew run`, the live mode, the experiments, Python, the
/// ECS schedule, the viewer) runs them in [`Stage::ORDER`]:
///
/// ```text
/// Sense → Ik → Targets → Control → Activation → MuscleForce → ExternalForce → Step → Writeback
/// ```
///
/// Sense takes the newest input frame (a motion's sample, a stream's datagram), Ik turns
/// keypoints into a target pose, Targets gives the target state the controller reads
/// ([`crate::TargetFrame`]), Control sets excitations ([`crate::MuscleController`]), Activation,
/// MuscleForce and Step are [`crate::Simulation`]'s, ExternalForce sets the loads on the hand
/// (a room's contacts and grasps, replayed or streamed sensor forces) before the skeleton's
/// Step, which is followed by the room's own rapier step; Writeback reads the results
/// (sensors, recordings, outputs).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Stage {
    /// Take the newest frame of each input stream.
    Sense,
    /// Keypoints to model coordinates.
    Ik,
    /// The target state the controller reads.
    Targets,
    /// Excitations from the controller.
    Control,
    /// Activation dynamics.
    Activation,
    /// Path lengths, speeds, tensions and their generalized forces.
    MuscleForce,
    /// External forces and torques on the bones.
    ExternalForce,
    /// The skeleton over the tick, then the room.
    Step,
    /// Results out: sensors, recordings, outputs.
    Writeback,
}

impl Stage {
    /// Every stage, in the order they run.
    pub const ORDER: [Stage; 9] =
        [Stage::Sense, Stage::Ik, Stage::Targets, Stage::Control, Stage::Activation, Stage::MuscleForce, Stage::ExternalForce, Stage::Step, Stage::Writeback];
}
