//! sinew's living-lab viewer (bevy): the bones (the model's meshes where found, capsules
//! otherwise), every muscle's path through its path and wrap points coloured by activation,
//! the room (doors, beds, robots, barbells), live sensor values and a plot of selected
//! muscles' activations; play, pause, step, speed and scrubbing; an orbit camera; clicking a
//! muscle for its name, length, force and activation; dragging the hand to push it.
//!
//! It shows a live run ([`source::Live`]: [`sinew_lab::run`] on a thread, observed tick by
//! tick), a recording of `sinew run` ([`source::Replay`]) or a still scene
//! ([`source::Still`]). What is drawn is plain data ([`snapshot`]); [`app::ViewerPlugin`]
//! draws it. The engine's crates do not depend on this one, so they build and test without
//! bevy's renderer.

#![warn(missing_docs)]

pub mod app;
pub mod arcs;
pub mod capture;
pub mod colour;
pub mod error;
pub mod layout;
pub mod meshes;
pub mod probe;
pub mod snapshot;
pub mod source;
pub mod stl;
pub mod weld;

pub use error::ViewerError;
