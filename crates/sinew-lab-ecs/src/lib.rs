//! The living lab in a bevy_ecs world: people and the room's objects are entities, the room's
//! rapier world is a resource, and [`LabPlugin`] runs the one tick in a schedule of the user's,
//! as bevy_rapier's plugin does.
//!
//! ```text
//! LabSet::SyncBackend → LabSet::StepSimulation → LabSet::Writeback
//! ```
//!
//! - **SyncBackend**: a [`Door`], [`Bed`], [`Barbell`], [`UrdfRobot`] or [`FloorMat`]
//!   component spawned builds its rapier bodies in the [`Room`]
//!   ([`sinew_lab::scene::Scene::add_object`]); despawned, they are removed and grasps on it
//!   break with a warning. A [`LabPerson`] spawned enters the room (a hand proxy, bone and
//!   muscle child entities) and takes its [`Grasp`] children.
//! - **StepSimulation**: each person's stages through [`sinew_lab::Pipeline::tick_in`] (the
//!   order of [`sinew_engine::Stage::ORDER`], defined once in sinew-lab), then the room's
//!   rapier step once ([`sinew_lab::step_room`]): with one person exactly
//!   [`sinew_lab::Pipeline::tick`].
//! - **Writeback**: [`PersonStatus`], [`Sensors`], [`sinew_ecs::BonePose`] (world frame),
//!   [`sinew_ecs::MuscleState`], [`DoorState`]; a [`Recorder`] on a person writes `sinew
//!   run`'s recordings.
//!
//! ```no_run
//! use bevy_app::{App, FixedUpdate};
//! use bevy_ecs::prelude::*;
//! let loaded = sinew_lab::load("assets/scenarios/door.ron").unwrap();
//! let model = sinew_model::embedded::default_model();
//! let mut app = App::new();
//! app.add_plugins(sinew_lab_ecs::LabPlugin::default());
//! let mut commands = app.world_mut().commands();
//! sinew_lab_ecs::spawn_scenario(&mut commands, &loaded, &model).unwrap();
//! app.world_mut().flush();
//! for _ in 0..1000 {
//!     app.world_mut().run_schedule(FixedUpdate); // one 1 ms tick
//! }
//! ```

#![warn(missing_docs)]

mod components;
mod plugin;
mod recorder;
mod spawn;
mod systems;

pub use components::{Barbell, Bed, Door, DoorState, FloorMat, Grasp, LabPerson, PersonStatus, PersonTargets, Room, Sensors, UrdfRobot};
pub use plugin::{add_to_schedule, LabPlugin, LabSet};
pub use recorder::Recorder;
pub use spawn::{spawn_object, spawn_scenario, spawn_scenario_on};
