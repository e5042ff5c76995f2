//! sinew: a real-time upper-limb musculoskeletal simulator.
//!
//! This crate gathers sinew's parts under one name:
//! - [`model`]: the model description (bodies, joints, coordinates, muscles, wrap surfaces) and
//!   forward kinematics;
//! - [`osim`]: the OpenSim `.osim` importer;
//! - [`mjcf`]: the MuJoCo MJCF importer (MyoArm and the other MuJoCo arms);
//! - [`path`]: muscle paths, wrapping, lengths and moment arms;
//! - [`muscle`]: the article's Hill-type muscle (MuJoCo's curves) and activation dynamics;
//! - [`dynamics`]: rigid-body dynamics in the free coordinates (mass matrix, gravity);
//! - [`input`]: motion and body-tracking input (OpenSim `.mot`/`.sto`, Azure Kinect);
//! - [`ik`]: inverse kinematics from tracked joints to the model's coordinates;
//! - [`control`]: muscle controllers (the article's length PID);
//! - [`engine`]: the simulation of one person (model, state, the tick's stages);
//! - [`ecs`]: one simulation in a bevy_ecs world ([`ecs::SinewPlugin`]);
//! - [`lab`]: the living lab (the room on rapier, sensors, scenarios, the one tick's
//!   `Pipeline`, `sinew run`'s job);
//! - [`lab_ecs`]: the living lab in a bevy_ecs world: people and room objects as entities
//!   ([`lab_ecs::LabPlugin`], `examples/living_lab_app.rs`);
//! - [`emg`]: surface EMG processing and the article's Eq. 17 on/off agreement.

pub use sinew_control as control;
pub use sinew_dynamics as dynamics;
pub use sinew_ecs as ecs;
pub use sinew_emg as emg;
pub use sinew_engine as engine;
pub use sinew_ik as ik;
pub use sinew_input as input;
pub use sinew_lab as lab;
pub use sinew_lab_ecs as lab_ecs;
pub use sinew_mjcf as mjcf;
pub use sinew_model as model;
pub use sinew_muscle as muscle;
pub use sinew_osim as osim;
pub use sinew_path as path;
