//! Putting sinew into a world and a schedule, or into a bevy `App`.

use crate::components::{Bone, BonePose, Muscle, MuscleState, PidControl, SimulationStatus, SinewSimulation};
use crate::stages::SinewStage;
use crate::systems;
use bevy_app::{App, FixedUpdate, Plugin};
use bevy_ecs::prelude::*;
use bevy_ecs::schedule::{InternedScheduleLabel, ScheduleLabel};
use bevy_time::{Fixed, Time};
use sinew_engine::Simulation;

/// Adds the stages, in order, and sinew's systems to `schedule`. The schedule's executor is
/// left as it is: sinew's systems are chained (one set after the other, in
/// [`SinewStage::ORDER`]), so a run gives the same bits on any executor.
pub fn add_to_schedule(schedule: &mut Schedule) {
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

/// sinew as a bevy plugin: spawns the simulation's entities and runs the stages in a schedule
/// of the app's (`FixedUpdate` unless [`SinewPlugin::in_schedule`] names another), as
/// bevy_rapier's plugin does. It changes neither the app's fixed time step nor any schedule's
/// executor unless asked ([`SinewPlugin::with_time_step`]): each run of the schedule is one
/// tick of the simulation's `dt`, so a `FixedUpdate` at another rate runs the simulation at
/// that rate, slower or faster than the wall clock.
pub struct SinewPlugin {
    simulation: Simulation,
    schedule: InternedScheduleLabel,
    set_time_step: bool,
}

impl SinewPlugin {
    /// A plugin that adds `simulation` to the app, ticking in `FixedUpdate`.
    pub fn new(simulation: Simulation) -> SinewPlugin {
        SinewPlugin { simulation, schedule: FixedUpdate.intern(), set_time_step: false }
    }

    /// Ticks in `schedule` instead of `FixedUpdate`.
    pub fn in_schedule(mut self, schedule: impl ScheduleLabel) -> SinewPlugin {
        self.schedule = schedule.intern();
        self
    }

    /// Also sets the app's fixed time step (`Time<Fixed>`) to the simulation's `dt`, so that
    /// `FixedUpdate` runs sinew in real time (1 kHz by default).
    pub fn with_time_step(mut self) -> SinewPlugin {
        self.set_time_step = true;
        self
    }
}

impl Plugin for SinewPlugin {
    fn build(&self, app: &mut App) {
        if self.set_time_step {
            app.insert_resource(Time::<Fixed>::from_seconds(self.simulation.options().dt));
        }
        spawn_simulation(app.world_mut(), self.simulation.clone());
        app.edit_schedule(self.schedule, add_to_schedule);
    }
}
