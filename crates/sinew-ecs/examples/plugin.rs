//! sinew inside a bevy app: `SinewPlugin` runs the nine stages in `FixedUpdate` at 1 kHz; a
//! user system in the Control stage excites the deltoids, another reads the written-back
//! components. Headless (no renderer): bevy_app and bevy_time only.
//!
//! `cargo run --release -p sinew-ecs --example plugin`

use bevy_app::{App, FixedUpdate};
use bevy_ecs::prelude::*;
use bevy_time::{TimePlugin, TimeUpdateStrategy};
use sinew_ecs::{Bone, BonePose, Muscle, MuscleState, SimulationStatus, SinewPlugin, SinewStage};
use sinew_engine::{Simulation, SimulationOptions};
use sinew_model::embedded;

/// Control: the three deltoid heads at half excitation.
fn excite_deltoids(mut muscles: Query<(&Muscle, &mut MuscleState)>) {
    for (muscle, mut state) in &mut muscles {
        state.excitation = if muscle.name.starts_with("DELT") { 0.5 } else { 0.0 };
    }
}

fn main() {
    let model = embedded::default_model();
    let simulation = Simulation::new(&model, SimulationOptions::default()).expect("the default model simulates");
    let mut app = App::new();
    app.add_plugins((TimePlugin, SinewPlugin::new(simulation).with_time_step()));
    // Five fixed ticks per app update, whatever the wall clock says (reproducible).
    app.insert_resource(TimeUpdateStrategy::FixedTimesteps(5));
    app.add_systems(FixedUpdate, excite_deltoids.in_set(SinewStage::Control));
    for _ in 0..101 {
        app.update();
    }
    let world = app.world_mut();
    println!("{:?}", world.resource::<SimulationStatus>());
    let mut muscles = world.query::<(&Muscle, &MuscleState)>();
    for (muscle, state) in muscles.iter(world).filter(|(m, _)| m.name.starts_with("DELT")) {
        println!("{:6} activation {:.3}, force {:.1} N", muscle.name, state.activation, state.force);
    }
    let mut bones = world.query::<(&Bone, &BonePose)>();
    for (_, pose) in bones.iter(world).filter(|(b, _)| b.name == "hand") {
        println!("hand at {:.3?} m", pose.0.translation.vector);
    }
}
