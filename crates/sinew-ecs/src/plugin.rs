//! Putting sinew into a world and a schedule, or into a bevy `App`.

use crate::components::{Bone, BonePose, Muscle, MuscleState, PidControl, SimulationStatus, SinewSimulation};
use crate::stages::SinewStage;
use crate::systems;
use bevy_app::{App, FixedUpdate, Plugin};
use bevy_ecs::prelude::*;
use bevy_ecs::schedule::SingleThreadedExecutor;
use bevy_time::{Fixed, Time};
use sinew_engine::Simulation;

/// Adds the stages, in order, and sinew's systems to `schedule`. The schedule is made
/// single-threaded, so a run is the same bits every time.
pub fn add_to_schedule(schedule: &mut Schedule) {
    schedule.set_executor(SingleThreadedExecutor::new());
    let [sense, ik, targets, control, activation, muscle_force, external_force, step, writeback] = SinewStage::ORDER;
    schedule.configure_sets((sense, ik, targets, control, activation, muscle_force, external_force, step, writeback).chain());
    schedule.add_systems(systems::pid_control.in_set(SinewStage::Control).run_if(resource_exists::<PidControl>));
    schedule.add_systems(systems::activation.in_set(SinewStage::Activation).run_if(systems::running));
    schedule.add_systems(systems::muscle_force.in_set(SinewStage::MuscleForce).run_if(systems::running));
    schedule.add_systems(systems::external_force.in_set(SinewStage::ExternalForce).run_if(systems::running));
    schedule.add_systems(systems::step.in_set(SinewStage::Step).run_if(systems::running));
    schedule.add_systems(systems::writeback.in_set(SinewStage::Writeback));
}

/// Puts `simulation` into `world` as its [`SinewSimulation`] resource (with a fresh
/// [`SimulationStatus`]) and spawns one entity per bone and per muscle.
pub fn spawn_simulation(world: &mut World, simulation: Simulation) {
    let bones: Vec<(Bone, BonePose)> = simulation
        .skeleton()
        .body_names()
        .iter()
        .enumerate()
        .map(|(index, name)| (Bone { index, name: name.clone() }, BonePose(simulation.body_poses()[index])))
        .collect();
    let muscles: Vec<(Muscle, MuscleState)> = simulation
        .muscle_names()
        .iter()
        .enumerate()
        .map(|(index, name)| {
            let state = MuscleState {
                excitation: simulation.excitations()[index],
                activation: simulation.activations()[index],
                length: simulation.muscle_lengths()[index],
                speed: simulation.muscle_speeds()[index],
                force: simulation.muscle_forces()[index],
            };
            (Muscle { index, name: name.clone() }, state)
        })
        .collect();
    world.spawn_batch(bones);
    world.spawn_batch(muscles);
    world.insert_resource(SinewSimulation(simulation));
    world.insert_resource(SimulationStatus::default());
}

/// sinew as a bevy plugin: spawns the simulation's entities and runs the stages in
/// `FixedUpdate` at the simulation's tick rate (1 kHz by default).
pub struct SinewPlugin {
    simulation: Simulation,
}

impl SinewPlugin {
    /// A plugin that adds `simulation` to the app.
    pub fn new(simulation: Simulation) -> SinewPlugin {
        SinewPlugin { simulation }
    }
}

impl Plugin for SinewPlugin {
    fn build(&self, app: &mut App) {
        app.insert_resource(Time::<Fixed>::from_seconds(self.simulation.options().dt));
        spawn_simulation(app.world_mut(), self.simulation.clone());
        app.edit_schedule(FixedUpdate, add_to_schedule);
    }
}
