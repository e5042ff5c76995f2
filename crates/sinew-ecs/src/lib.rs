//! sinew in a bevy_ecs world: bones and muscles as entities with components, the simulation in
//! one resource, and the article's pipeline as nine [`SinewStage`] system sets run in a fixed
//! order every 1 ms tick.
//!
//! ```text
//! Sense → Ik → Targets → Control → Activation → MuscleForce → ExternalForce → Step → Writeback
//! ```
//!
//! sinew fills Control (the length PID, when a [`PidControl`] resource is present),
//! Activation, MuscleForce, ExternalForce, Step and Writeback; Sense, Ik and Targets are where
//! input streams, inverse kinematics and target lengths plug in (the living lab and the input
//! crates add systems there). User systems write [`MuscleState::excitation`] in Control, add
//! [`AppliedLoad`] entities for external forces, and read the written-back components.
//!
//! [`SinewPlugin`] adds everything to a bevy 0.19 `App` (in `FixedUpdate` at 1 kHz);
//! [`add_to_schedule`] and [`spawn_simulation`] do the same for a bare [`bevy_ecs`] world and
//! schedule, and a headless [`sinew_engine::Simulation`] needs no ECS at all.

#![warn(missing_docs)]

mod components;
mod plugin;
mod stages;
mod systems;

pub use components::{AppliedLoad, Bone, BonePose, Muscle, MuscleState, PidControl, SimulationStatus, SinewSimulation};
pub use plugin::{add_to_schedule, spawn_simulation, SinewPlugin};
pub use stages::SinewStage;
