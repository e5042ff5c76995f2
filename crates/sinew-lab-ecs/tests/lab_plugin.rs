//! The lab in a bevy_ecs world: the same numbers as `sinew_lab::run_ticks` on the same
//! scenario and, through a `Recorder`, the same recording files byte for byte, a second person in the same room, a door despawned while held, and a bevy app's
//! own fixed time step and systems left as they were.

use bevy_app::{App, FixedUpdate};
use bevy_ecs::prelude::*;
use bevy_time::{TimePlugin, TimeUpdateStrategy};
use sinew_lab::scenario::LoadedScenario;
use sinew_lab_ecs::{add_to_schedule, spawn_scenario, spawn_scenario_on, DoorState, LabPerson, LabPlugin, PersonStatus, Recorder, Room, Sensors};

fn door(duration: f64) -> LoadedScenario {
    let mut loaded = sinew_lab::load(concat!(env!("CARGO_MANIFEST_DIR"), "/../../assets/scenarios/door.ron")).unwrap();
    loaded.scenario.duration = duration;
    loaded
}

/// A bare world and schedule with the lab in it, and `loaded` spawned; the person's entity.
fn world_with(loaded: &LoadedScenario, model: &sinew_model::Model) -> (World, Schedule, Entity) {
    let mut world = World::new();
    world.insert_resource(Room::new(loaded.scenario.dt));
    let mut schedule = Schedule::default();
    add_to_schedule(&mut schedule);
    let person = spawn_scenario(&mut world.commands(), loaded, model).unwrap();
    world.flush();
    (world, schedule, person)
}

fn bits(v: &[f64]) -> Vec<u64> {
    v.iter().map(|x| x.to_bits()).collect()
}

/// `scenario` (a file of `assets/scenarios/`) for `duration` seconds through `run_ticks` and
/// through the schedule: every sensor row and every recorded coordinate row bit-identical.
/// Returns the schedule's world (for a scenario's own checks) and the row counts.
fn schedule_matches_run_ticks(scenario: &str, duration: f64) -> (World, usize, usize) {
    let mut loaded = sinew_lab::load(format!("{}/../../assets/scenarios/{scenario}", env!("CARGO_MANIFEST_DIR"))).unwrap();
    loaded.scenario.duration = duration;
    let model = sinew_model::embedded::default_model();
    let out = std::env::temp_dir().join(format!("sinew-lab-ecs-bits-{scenario}-{}", std::process::id()));
    let outcome = sinew_lab::run_ticks(&loaded, &model, &out, sinew_lab::RunOptions::default()).unwrap();
    assert!(outcome.complete, "{scenario}: {:?}", outcome.stopped_because);
    let sensors = &outcome.recordings.sensors;
    let coordinates = &outcome.recordings.coordinates;
    // The runner's sampling: sensors once a sensor frame, coordinates every 10 ms.
    let dt = loaded.scenario.dt;
    let sensor_every = ((1.0 / loaded.scenario.sensors.rate / dt).round() as usize).max(1);
    let record_every = ((0.01 / dt).round() as usize).max(1);

    let (mut world, mut schedule, person) = world_with(&loaded, &model);
    let recorded = std::env::temp_dir().join(format!("sinew-lab-ecs-recorder-{scenario}-{}", std::process::id()));
    world.entity_mut(person).insert(Recorder::new(&recorded));
    let ticks = (duration / dt).round() as usize;
    let (mut sensor_rows, mut coordinate_rows) = (Vec::new(), Vec::new());
    for tick in 0..ticks {
        schedule.run(&mut world);
        if tick % sensor_every == 0 {
            sensor_rows.push(world.get::<Sensors>(person).unwrap().clone());
        }
        if tick % record_every == 0 {
            let q = world
                .get::<LabPerson>(person)
                .unwrap()
                .with_pipeline(|p| p.lab().simulation().coordinates().iter().map(|x| x.to_degrees()).collect::<Vec<_>>());
            coordinate_rows.push(q);
        }
    }
    let status = world.get::<PersonStatus>(person).unwrap();
    assert_eq!((status.ticks, status.error.clone()), (ticks as u64, None), "{scenario}");
    // The same channels in the same order, the same values at the same times.
    assert_eq!(sensor_rows[0].labels, sensors.labels(), "{scenario}");
    assert_eq!(sensor_rows.len(), sensors.times().len(), "{scenario}");
    for (k, label) in sensors.labels().iter().enumerate() {
        let column = sensors.column(label).unwrap();
        let ecs: Vec<f64> = sensor_rows.iter().map(|r| r.values[k]).collect();
        assert_eq!(bits(&ecs), bits(&column), "{scenario}: sensor {label}");
    }
    assert_eq!(bits(&sensor_rows.iter().map(|r| r.time).collect::<Vec<_>>()), bits(sensors.times()), "{scenario}");
    let names = &outcome.coordinate_names;
    assert_eq!(coordinate_rows.len(), coordinates.times().len(), "{scenario}");
    for (j, name) in names.iter().enumerate() {
        let column = coordinates.column(name).unwrap();
        let ecs: Vec<f64> = coordinate_rows.iter().map(|q| q[j]).collect();
        assert_eq!(bits(&ecs), bits(&column), "{scenario}: coordinate {name}");
    }
    // The Recorder's files: byte for byte those of `sinew run`'s recorder.
    let ecs_outcome = world.resource_scope(|world, room: Mut<Room>| {
        let mut entity = world.entity_mut(person);
        let status = entity.get::<PersonStatus>().unwrap().clone();
        let mut recorder = entity.take::<Recorder>().unwrap();
        recorder.finish(entity.get::<LabPerson>().unwrap(), &status, &room).unwrap()
    });
    assert!(ecs_outcome.complete, "{scenario}: {:?}", ecs_outcome.stopped_because);
    assert_eq!(ecs_outcome.warnings, outcome.warnings, "{scenario}: the same warnings");
    let mut files: Vec<_> = std::fs::read_dir(&out).unwrap().map(|e| e.unwrap().file_name()).collect();
    files.sort();
    let ecs_files: Vec<_> = {
        let mut f: Vec<_> = std::fs::read_dir(&recorded).unwrap().map(|e| e.unwrap().file_name()).collect();
        f.sort();
        f
    };
    assert_eq!(files, ecs_files, "{scenario}: the same files");
    for file in &files {
        let (a, b) = (std::fs::read(out.join(file)).unwrap(), std::fs::read(recorded.join(file)).unwrap());
        assert!(a == b, "{scenario}: {} differs ({} against {} bytes)", file.to_string_lossy(), a.len(), b.len());
    }
    println!("{scenario}: {} recording files byte-identical ({})", files.len(), files.iter().map(|f| f.to_string_lossy()).collect::<Vec<_>>().join(", "));
    std::fs::remove_dir_all(&out).ok();
    std::fs::remove_dir_all(&recorded).ok();
    (world, sensor_rows.len(), coordinate_rows.len())
}

#[test]
fn the_schedule_gives_run_ticks_numbers_bit_for_bit() {
    // door.ron for 6 s: the walk, the reach, the grasp at 4 s and the door led open from 4.5 s.
    let (world, sensor_rows, coordinate_rows) = schedule_matches_run_ticks("door.ron", 6.0);
    let opening = world.resource::<Room>().door_opening("door").unwrap();
    println!("6 s of door.ron: {sensor_rows} sensor rows and {coordinate_rows} coordinate rows bit-identical; door open {opening:.3} m");
    assert!(opening > 0.1, "the door opened by 6 s: {opening} m");
}

#[test]
fn the_validation_moves_and_the_bed_rise_are_bit_identical_too() {
    // The 5 kg barbell's hammer curl and front raise (the barbell held from the start), and
    // standing up from the 40 cm bed with the RT-1 walker's handle (its URDF joints driven).
    for (scenario, duration) in [("validation.ron", 6.0), ("rt1_bed_40cm.ron", 5.0)] {
        let (_, sensor_rows, coordinate_rows) = schedule_matches_run_ticks(scenario, duration);
        println!("{duration} s of {scenario}: {sensor_rows} sensor rows and {coordinate_rows} coordinate rows bit-identical");
        assert!(sensor_rows > 0 && coordinate_rows > 0);
    }
}

#[test]
fn a_second_person_steps_in_the_same_room() {
    let loaded = door(1.0);
    let model = sinew_model::embedded::default_model();
    let (mut world, mut schedule, first) = world_with(&loaded, &model);
    // A second person 1.5 m to the side, walking the same way.
    let mut other = loaded.clone();
    for w in &mut other.scenario.person.thorax {
        w.position[2] += 1.5;
    }
    // On the first person's arm model: one model, two states.
    let arm = world.get::<LabPerson>(first).unwrap().with_pipeline(|p| p.lab().simulation().arm_model().clone());
    let second = world.spawn(LabPerson::from_scenario_on(&other, &model, &arm).unwrap()).id();
    let arm_of = |w: &World, p: Entity| w.get::<LabPerson>(p).unwrap().with_pipeline(|pl| pl.lab().simulation().arm_model().clone());
    assert!(std::sync::Arc::ptr_eq(&arm_of(&world, first), &arm_of(&world, second)));
    // The first person alone, for comparison.
    let (mut alone, mut alone_schedule, alone_person) = world_with(&loaded, &model);
    for _ in 0..300 {
        schedule.run(&mut world);
        alone_schedule.run(&mut alone);
    }
    for person in [first, second] {
        let status = world.get::<PersonStatus>(person).unwrap();
        assert_eq!((status.ticks, status.error.clone()), (300, None), "{person:?}");
        assert!((status.time - 0.3).abs() < 1e-12);
    }
    let hand = |w: &World, p: Entity| w.get::<PersonStatus>(p).unwrap().hand;
    let (h1, h2) = (hand(&world, first), hand(&world, second));
    assert!((h2[2] - h1[2] - 1.5).abs() < 0.05, "the second hand 1.5 m to the side: {h1:?} {h2:?}");
    // Each hand has its own proxy in the room, where the hand is.
    let proxies: Vec<_> = [first, second].iter().map(|&p| world.get::<LabPerson>(p).unwrap().with_pipeline(|pl| pl.lab().person().proxy().unwrap())).collect();
    assert_ne!(proxies[0], proxies[1]);
    let room = world.resource::<Room>();
    let at = room.scene.world.bodies[proxies[1].body].translation();
    let previous = world.get::<PersonStatus>(second).unwrap().hand;
    assert!((at.z - previous[2]).abs() < 0.01, "the second proxy follows the second hand: {at:?} vs {previous:?}");
    // The second person's kinematic ball touches nothing the first does: their numbers are
    // those of the first person alone.
    let q = |w: &World, p: Entity| w.get::<LabPerson>(p).unwrap().with_pipeline(|pl| bits(pl.lab().simulation().coordinates()));
    assert_eq!(q(&world, first), q(&alone, alone_person));
    // Both read the door and their own mat.
    assert_eq!(world.get::<Sensors>(second).unwrap().labels, world.get::<Sensors>(first).unwrap().labels);
}

#[test]
fn scenarios_spawned_on_one_arm_model_step_as_with_their_own() {
    // Two rooms whose people share one arm model (`spawn_scenario_on`), against a room whose
    // person built their own (`spawn_scenario`): the same coordinates to the bit.
    let loaded = door(0.5);
    let model = sinew_model::embedded::default_model();
    let options = loaded.scenario.simulation_options();
    let arm = std::sync::Arc::new(sinew_engine::ArmModel::new(&model, options.path_model, options.muscle_law).unwrap());
    let (mut own, mut own_schedule, own_person) = world_with(&loaded, &model);
    let mut shared = Vec::new();
    for _ in 0..2 {
        let mut world = World::new();
        world.insert_resource(Room::new(loaded.scenario.dt));
        let mut schedule = Schedule::default();
        add_to_schedule(&mut schedule);
        let person = spawn_scenario_on(&mut world.commands(), &loaded, &model, &arm).unwrap();
        world.flush();
        shared.push((world, schedule, person));
    }
    for _ in 0..500 {
        own_schedule.run(&mut own);
        for (world, schedule, _) in &mut shared {
            schedule.run(world);
        }
    }
    let q = |w: &World, p: Entity| w.get::<LabPerson>(p).unwrap().with_pipeline(|pl| bits(pl.lab().simulation().coordinates()));
    let arm_of = |w: &World, p: Entity| w.get::<LabPerson>(p).unwrap().with_pipeline(|pl| pl.lab().simulation().arm_model().clone());
    for (world, _, person) in &shared {
        assert!(std::sync::Arc::ptr_eq(&arm_of(world, *person), &arm));
        assert_eq!(world.get::<PersonStatus>(*person).unwrap().ticks, 500);
        assert_eq!(q(world, *person), q(&own, own_person), "a shared model steps as one's own");
    }
}

#[test]
fn despawning_the_held_door_removes_its_body_and_breaks_the_grasp() {
    let loaded = door(6.0);
    let model = sinew_model::embedded::default_model();
    let (mut world, mut schedule, person) = world_with(&loaded, &model);
    for _ in 0..5500 {
        schedule.run(&mut world);
    }
    let holds = |w: &World| w.get::<LabPerson>(person).unwrap().with_pipeline(|p| p.lab().person().held_anchor("door"));
    let anchor = holds(&world).expect("the hand holds the handle at 5.5 s");
    let mut doors = world.query_filtered::<Entity, With<DoorState>>();
    let door = doors.single(&world).unwrap();
    let opening = world.get::<DoorState>(door).unwrap().opening;
    world.despawn(door);
    for _ in 0..500 {
        schedule.run(&mut world);
    }
    let room = world.resource::<Room>();
    assert!(room.scene.world.bodies.get(anchor.body).is_none(), "the panel's body left rapier's world");
    assert!(room.scene.doors.is_empty() && room.door_opening("door").is_none());
    assert_eq!(room.scene.world.impulse_joints.len(), 0, "the door's rail joint went with it");
    assert!(holds(&world).is_none());
    let status = world.get::<PersonStatus>(person).unwrap().clone();
    assert_eq!((status.ticks, status.error.clone()), (6000, None), "the person goes on");
    let warning = status.warnings.iter().find(|w| w.contains("left the room")).expect("a warning");
    println!("door open {opening:.3} m when despawned; {warning}");
    // The door's sensor channels left with it; the rest go on.
    let sensors = world.get::<Sensors>(person).unwrap();
    assert!(sensors.get("door.position").is_none());
    assert!(sensors.get("mat.F_M1").unwrap().is_finite());
    assert!(opening > 0.01, "the door was moving when it was despawned: {opening} m");
}

#[derive(Resource, Default)]
struct UserTicks(u64);

fn user_system(mut ticks: ResMut<UserTicks>) {
    ticks.0 += 1;
}

#[test]
fn the_plugins_leave_the_apps_fixed_time_step_and_systems_as_they_were() {
    use bevy_time::{Fixed, Time};
    let model = sinew_model::embedded::default_model();
    let mut app = App::new();
    app.add_plugins(TimePlugin);
    // The user's own game at 64 Hz, with their own FixedUpdate system.
    app.insert_resource(Time::<Fixed>::from_hz(64.0));
    app.init_resource::<UserTicks>();
    app.add_systems(FixedUpdate, user_system);
    let sim = sinew_engine::Simulation::new(&model, sinew_engine::SimulationOptions::default()).unwrap();
    app.add_plugins((sinew_ecs::SinewPlugin::new(sim), LabPlugin::default()));
    let loaded = LoadedScenario::bare("standing", "mobl_arms", 1.0);
    let person = app.world_mut().spawn(LabPerson::from_scenario(&loaded, &model).unwrap()).id();
    app.insert_resource(TimeUpdateStrategy::FixedTimesteps(3));
    for _ in 0..4 {
        app.update();
    }
    let step = app.world().resource::<Time<Fixed>>().timestep();
    assert_eq!(step, std::time::Duration::from_secs_f64(1.0 / 64.0), "the app's fixed time step was changed");
    // Their system, sinew's and the lab's ran in the same fixed ticks: 3 per update after the first.
    assert_eq!(app.world().resource::<UserTicks>().0, 9);
    assert_eq!(app.world().resource::<sinew_ecs::SimulationStatus>().ticks, 9);
    assert_eq!(app.world().get::<PersonStatus>(person).unwrap().ticks, 9);
}

/// Bones carry bevy `Transform`s in world coordinates (f32), equal to their `BonePose`s within
/// f32's rounding (2.4e-7 m at 2 m from the origin; 1e-6 allowed), under a person entity whose
/// own `Transform` is the room's frame; bevy's `TransformPlugin` propagates them unchanged.
#[test]
fn bones_carry_world_transforms_that_bevy_propagates() {
    use bevy_transform::components::{GlobalTransform, Transform};
    let loaded = door(0.2);
    let model = sinew_model::embedded::default_model();
    let mut app = App::new();
    app.add_plugins((TimePlugin, bevy_transform::TransformPlugin, LabPlugin::default()));
    app.insert_resource(Room::new(loaded.scenario.dt));
    let person = spawn_scenario(&mut app.world_mut().commands(), &loaded, &model).unwrap();
    app.insert_resource(TimeUpdateStrategy::FixedTimesteps(20));
    for _ in 0..3 {
        app.update();
    }
    // The person enters and is placed in the first fixed ticks, then steps in each.
    let ticks = app.world().get::<PersonStatus>(person).unwrap().ticks;
    assert!(ticks >= 20, "{ticks} ticks");
    assert_eq!(app.world().get::<Transform>(person), Some(&Transform::IDENTITY));
    let children: Vec<Entity> = app.world().get::<Children>(person).unwrap().iter().collect();
    let mut bones = 0;
    for child in children {
        let (Some(pose), Some(transform), Some(global)) =
            (app.world().get::<sinew_ecs::BonePose>(child), app.world().get::<Transform>(child), app.world().get::<GlobalTransform>(child))
        else {
            continue;
        };
        bones += 1;
        let t = pose.0.translation.vector;
        let q = pose.0.rotation.quaternion();
        let close = |a: f32, b: f64| (a as f64 - b).abs() < 1e-6;
        assert!(close(transform.translation.x, t.x) && close(transform.translation.y, t.y) && close(transform.translation.z, t.z), "{transform:?} vs {t:?}");
        let r = transform.rotation;
        // q and -q are one rotation.
        let sign = if (r.w as f64) * q.w + (r.x as f64) * q.i + (r.y as f64) * q.j + (r.z as f64) * q.k < 0.0 { -1.0 } else { 1.0 };
        assert!(close(r.w * sign, q.w) && close(r.x * sign, q.i) && close(r.y * sign, q.j) && close(r.z * sign, q.k), "{r:?} vs {q:?}");
        assert!((global.translation() - transform.translation).length() < 1e-6, "propagated {global:?} vs {transform:?}");
    }
    assert_eq!(bones, 11, "MoBL-ARMS's bodies as bone entities");
}
