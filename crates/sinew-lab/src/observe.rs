//! Watching a run tick by tick: what an observer (a viewer, a logger) sees after each tick,
//! and the push it may give the hand back.
//!
//! [`crate::RunOptions::observer`] is called after every tick of [`crate::run`], once the room
//! has stepped, with a [`TickView`]. It may block (a viewer's pause) and returns a [`HandPush`]
//! that the next tick applies to the hand with the room's other loads (a viewer's drag).

use crate::scene::Scene;
use nalgebra::{UnitQuaternion, Vector3};
use sinew_engine::Simulation;

/// The state of a run after one tick, borrowed for the observer's call.
pub struct TickView<'a> {
    /// The person: state, muscles and paths (model frame: the thorax's).
    pub sim: &'a Simulation,
    /// The room (world frame).
    pub scene: &'a Scene,
    /// Where the thorax (the model's ground) is in the world (m).
    pub thorax: Vector3<f64>,
    /// The person's heading: model frame to world axes.
    pub heading: UnitQuaternion<f64>,
    /// The sensors' labels, in the order of [`TickView::sensors`].
    pub sensor_labels: &'a [String],
    /// The sensors' newest reading (empty before the first sample).
    pub sensors: &'a [f64],
    /// Everything the room applied to the hand this tick (N, world), the push included.
    pub hand_load: Vector3<f64>,
}

/// What an observer asks of the next tick.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct HandPush {
    /// A force on the hand's centre of mass (N, world), added to the room's loads.
    pub force: Vector3<f64>,
    /// Stop the run here (the recordings and report are still written).
    pub stop: bool,
}
