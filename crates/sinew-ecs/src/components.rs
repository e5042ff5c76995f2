//! Components and resources.

use bevy_ecs::prelude::*;
use nalgebra::Isometry3;
use sinew_control::LengthPid;
use sinew_engine::{ExternalLoad, Simulation};

/// The simulation of the person: skeleton, muscles, loads (the single owner of engine state).
#[derive(Resource)]
pub struct SinewSimulation(pub Simulation);

/// How the simulation is doing: ticks run, and the error that stopped it, if any (a stopped
/// simulation is not stepped again until `error` is cleared).
#[derive(Resource, Debug, Default, Clone, PartialEq)]
pub struct SimulationStatus {
    /// Ticks completed.
    pub ticks: u64,
    /// Why stepping stopped.
    pub error: Option<String>,
}

/// A bone of the model.
#[derive(Component, Debug, Clone, PartialEq, Eq)]
pub struct Bone {
    /// Body index in the model.
    pub index: usize,
    /// Body name.
    pub name: String,
}

/// A bone's pose in ground, written back every tick.
#[derive(Component, Debug, Clone, Copy, PartialEq)]
pub struct BonePose(pub Isometry3<f64>);

/// A muscle of the model.
#[derive(Component, Debug, Clone, PartialEq, Eq)]
pub struct Muscle {
    /// Muscle index in the model.
    pub index: usize,
    /// Muscle name.
    pub name: String,
}

/// A muscle's state. `excitation` is the input (written in the Control stage); the rest is
/// written back after every tick.
#[derive(Component, Debug, Clone, Copy, Default, PartialEq)]
pub struct MuscleState {
    /// Excitation `u` in [0, 1].
    pub excitation: f64,
    /// Activation `a` in [0, 1].
    pub activation: f64,
    /// Musculotendon length (m).
    pub length: f64,
    /// Lengthening speed (m/s).
    pub speed: f64,
    /// Tension (N).
    pub force: f64,
}

/// An external force and torque on a bone, applied every tick while the entity exists.
#[derive(Component, Debug, Clone, Copy, PartialEq)]
pub struct AppliedLoad(pub ExternalLoad);

/// The article's controller in the Control stage: drives every muscle's excitation from its
/// length error against `targets` (m, one per muscle, set by a Targets-stage system).
#[derive(Resource, Debug, Clone)]
pub struct PidControl {
    /// The controller.
    pub pid: LengthPid,
    /// Target musculotendon lengths (m), model order.
    pub targets: Vec<f64>,
}
