//! The ECS pipeline gives the same bits as the headless simulation, its stages run in the
//! documented order, and the bevy plugin steps at the fixed rate.

use bevy_app::{App, FixedUpdate};
use bevy_ecs::prelude::*;
use bevy_time::{TimePlugin, TimeUpdateStrategy};
use sinew_ecs::{add_to_schedule, spawn_simulation, Bone, BonePose, Muscle, MuscleState, SimulationStatus, SinewPlugin, SinewSimulation, SinewStage};
use sinew_engine::{LengthCalibration, MuscleCalibration, Simulation, SimulationOptions};
use sinew_model::embedded;
use sinew_path::PathSet;

fn simulation() -> Simulation {
    let model = embedded::default_model();
    let paths = PathSet::new(&model).unwrap();
    // A coarse calibration keeps the test short; both runs share it.
    let calibration = MuscleCalibration::derive(&model, &paths, LengthCalibration::Motion { samples: 16 }).unwrap();
    Simulation::with_calibration(&model, paths, calibration, SimulationOptions::default()).unwrap()
}

fn excitation(tick: usize, muscle: usize) -> f64 {
    0.5 + 0.5 * (tick as f64 * 0.01 + muscle as f64).sin()
}

/// Control stage system of the test: the same excitation pattern as the headless loop.
#[derive(Resource, Default)]
struct Tick(usize);

fn drive(mut tick: ResMut<Tick>, mut muscles: Query<(&Muscle, &mut MuscleState)>) {
    for (muscle, mut state) in &mut muscles {
        state.excitation = excitation(tick.0, muscle.index);
    }
    tick.0 += 1;
}

#[test]
fn the_schedule_equals_the_headless_simulation_bit_for_bit() {
    let ticks = 150;
    let mut headless = simulation();
    let mut world = World::new();
    spawn_simulation(&mut world, headless.clone());
    world.init_resource::<Tick>();
    let mut schedule = Schedule::default();
    add_to_schedule(&mut schedule);
    schedule.add_systems(drive.in_set(SinewStage::Control));
    for tick in 0..ticks {
        let u: Vec<f64> = (0..50).map(|m| excitation(tick, m)).collect();
        headless.set_excitations(&u).unwrap();
        headless.step().unwrap();
        schedule.run(&mut world);
    }
    let status = world.resource::<SimulationStatus>().clone();
    assert_eq!(status, SimulationStatus { ticks: ticks as u64, error: None });
    let ecs = &world.resource::<SinewSimulation>().0;
    let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
    assert_eq!(bits(ecs.coordinates()), bits(headless.coordinates()));
    assert_eq!(bits(ecs.speeds()), bits(headless.speeds()));
    assert_eq!(bits(ecs.muscle_forces()), bits(headless.muscle_forces()));
    // Written back into the components.
    let mut muscles = world.query::<(&Muscle, &MuscleState)>();
    for (muscle, state) in muscles.iter(&world) {
        assert_eq!(state.force.to_bits(), headless.muscle_forces()[muscle.index].to_bits(), "{}", muscle.name);
        assert_eq!(state.activation.to_bits(), headless.activations()[muscle.index].to_bits());
    }
    let mut bones = world.query::<(&Bone, &BonePose)>();
    assert_eq!(bones.iter(&world).count(), 11);
    for (bone, pose) in bones.iter(&world) {
        assert_eq!(pose.0, headless.body_poses()[bone.index], "{}", bone.name);
    }
}

#[derive(Resource, Default)]
struct Trace(Vec<SinewStage>);

#[test]
fn stages_run_in_the_documented_order() {
    let mut world = World::new();
    spawn_simulation(&mut world, simulation());
    world.init_resource::<Trace>();
    let mut schedule = Schedule::default();
    add_to_schedule(&mut schedule);
    // Added in reverse: the order must come from the sets, not from insertion.
    for stage in SinewStage::ORDER.into_iter().rev() {
        schedule.add_systems((move |mut trace: ResMut<Trace>| trace.0.push(stage)).in_set(stage));
    }
    schedule.run(&mut world);
    assert_eq!(world.resource::<Trace>().0, SinewStage::ORDER.to_vec());
}

#[test]
fn the_plugin_steps_a_bevy_app_at_the_fixed_rate() {
    let mut app = App::new();
    app.add_plugins((TimePlugin, SinewPlugin::new(simulation()).with_time_step()));
    app.insert_resource(TimeUpdateStrategy::FixedTimesteps(5));
    for _ in 0..4 {
        app.update();
    }
    // bevy's first update has no elapsed time; each later one runs 5 fixed ticks of 1 ms.
    let status = app.world().resource::<SimulationStatus>().clone();
    assert_eq!(status, SimulationStatus { ticks: 15, error: None });
    let time = app.world().resource::<SinewSimulation>().0.time();
    assert!((time - 0.015).abs() < 1e-12, "simulated {time} s");
    // And the schedule is there to run by hand, too.
    app.world_mut().run_schedule(FixedUpdate);
    assert_eq!(app.world().resource::<SimulationStatus>().ticks, 16);
}

#[derive(Resource, Default)]
struct UserTicks(u64);

fn user_system(mut ticks: ResMut<UserTicks>) {
    ticks.0 += 1;
}

#[test]
fn the_plugin_leaves_the_apps_fixed_time_step_and_systems_as_they_were() {
    use bevy_time::{Fixed, Time};
    let mut app = App::new();
    app.add_plugins(TimePlugin);
    // The user's own game at 64 Hz, with their own FixedUpdate system.
    app.insert_resource(Time::<Fixed>::from_hz(64.0));
    app.init_resource::<UserTicks>();
    app.add_systems(FixedUpdate, user_system);
    app.add_plugins(SinewPlugin::new(simulation()));
    app.insert_resource(TimeUpdateStrategy::FixedTimesteps(3));
    for _ in 0..4 {
        app.update();
    }
    let step = app.world().resource::<Time<Fixed>>().timestep();
    assert_eq!(step, std::time::Duration::from_secs_f64(1.0 / 64.0), "the app's fixed time step was changed");
    // Their system and sinew's ran in the same fixed ticks: 3 per update after the first.
    assert_eq!(app.world().resource::<UserTicks>().0, 9);
    assert_eq!(app.world().resource::<SimulationStatus>().ticks, 9);
}
