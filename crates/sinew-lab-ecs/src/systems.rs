//! The systems of the lab's sets: objects and people entering and leaving the room
//! (SyncBackend), the tick (StepSimulation), and the state read back into components
//! (Writeback).

use crate::components::{Barbell, Bed, Door, DoorState, FloorMat, Grasp, LabPerson, PersonStatus, Room, Sensors, UrdfRobot};
use bevy_ecs::prelude::*;
use bevy_transform::components::Transform;
use nalgebra::{Isometry3, Translation3, Vector3};
use rapier3d_f64::prelude::Vector;
use sinew_ecs::{Bone, BonePose, Muscle, MuscleState};
use sinew_lab::scenario::Object;
use sinew_lab::{step_room, LabError, Person, Pipeline};

/// Any room object's component.
pub(crate) type AnyObject<'a> = (Option<&'a Door>, Option<&'a Bed>, Option<&'a Barbell>, Option<&'a UrdfRobot>, Option<&'a FloorMat>);

/// An entity whose room object component was just added.
type NewObject = Or<(Added<Door>, Added<Bed>, Added<Barbell>, Added<UrdfRobot>, Added<FloorMat>)>;

/// A grasp just added or changed.
type NewGrasp = Or<(Added<Grasp>, Changed<Grasp>)>;

/// The scenario object an entity's component describes.
fn object_of((door, bed, barbell, robot, mat): AnyObject) -> Option<Object> {
    door.map(|d| Object::Door(d.0.clone()))
        .or_else(|| bed.map(|b| Object::Bed(b.0.clone())))
        .or_else(|| barbell.map(|b| Object::Barbell(b.0.clone())))
        .or_else(|| robot.map(|r| Object::Robot(r.spec.clone())))
        .or_else(|| mat.map(|m| Object::FloorMat(m.0.clone())))
}

fn pipeline(person: &mut LabPerson) -> &mut Pipeline {
    person.pipeline.get_mut().unwrap_or_else(|e| e.into_inner())
}

/// SyncBackend: despawned objects leave the room (bodies, colliders, joints); a grasp on one
/// breaks at once, with a warning in the holder's status.
#[allow(clippy::too_many_arguments)]
pub(crate) fn remove_objects(
    mut room: ResMut<Room>,
    mut doors: RemovedComponents<Door>,
    mut beds: RemovedComponents<Bed>,
    mut barbells: RemovedComponents<Barbell>,
    mut robots: RemovedComponents<UrdfRobot>,
    mut mats: RemovedComponents<FloorMat>,
    mut people: Query<&mut LabPerson>,
) {
    let gone: Vec<Entity> = doors.read().chain(beds.read()).chain(barbells.read()).chain(robots.read()).chain(mats.read()).collect();
    for entity in gone {
        let Some(name) = room.names.remove(&entity) else { continue };
        room.scene.remove_object(&name);
        room.version += 1;
        for mut person in &mut people {
            pipeline(&mut person).lab_mut().person_mut().release_missing(&room.scene);
        }
    }
}

/// SyncBackend: new people enter the room (a hand proxy at their hand) and get bone and muscle
/// child entities.
pub(crate) fn enter_people(mut commands: Commands, mut room: ResMut<Room>, mut people: Query<(Entity, &mut LabPerson, &mut PersonStatus)>) {
    let mut entering: Vec<_> = people.iter_mut().filter(|(_, p, _)| !p.entered).collect();
    entering.sort_by_key(|(e, _, _)| e.index_u32());
    for (entity, mut person, mut status) in entering {
        person.entered = true;
        let room_dt = room.scene.world.integration_parameters.dt;
        let lab = pipeline(&mut person).lab_mut();
        let sim = lab.simulation();
        if sim.options().dt != room_dt {
            status.error = Some(format!("the person's tick is {} s, the room's {room_dt} s", sim.options().dt));
            continue;
        }
        let bones: Vec<_> = sim
            .skeleton()
            .body_names()
            .iter()
            .enumerate()
            .map(|(index, name)| {
                let pose = sim.body_poses()[index];
                (Bone { index, name: name.clone() }, BonePose(pose), transform_of(&pose), ChildOf(entity))
            })
            .collect();
        // The person's own frame is the room's (bones' Transforms are world coordinates,
        // and bevy's propagation composes a child's with its parent's).
        commands.entity(entity).insert_if_new(Transform::IDENTITY);
        let muscles: Vec<_> = sim
            .muscle_names()
            .iter()
            .enumerate()
            .map(|(index, name)| (Muscle { index, name: name.clone() }, MuscleState::default(), ChildOf(entity)))
            .collect();
        commands.spawn_batch(bones);
        commands.spawn_batch(muscles);
        let person = lab.person_mut();
        person.enter(&mut room.scene);
        // At the hand now (a barbell spawned with the person is placed there).
        if let Some(proxy) = person.proxy() {
            let (hand, _) = person.hand_world(person.simulation().time());
            room.scene.teleport_hand(proxy, Vector::from(hand));
        }
    }
}

/// SyncBackend: new objects' rapier bodies, in the order they were spawned.
pub(crate) fn build_objects(mut room: ResMut<Room>, added: Query<(Entity, AnyObject), NewObject>) {
    let mut new: Vec<(Entity, Object, Vec<sinew_lab::scenario::RobotTarget>)> =
        added.iter().filter_map(|(e, any)| object_of(any).map(|o| (e, o, any.3.map(|r| r.targets.clone()).unwrap_or_default()))).collect();
    new.sort_by_key(|(e, _, _)| e.index_u32()); // spawn order
    let room = &mut *room;
    for (entity, object, targets) in new {
        match room.scene.add_object(&object, &room.origin) {
            Ok(()) => {
                room.scene.add_robot_targets(&targets, &format!("robot `{}`", object.name()));
                room.names.insert(entity, object.name().to_string());
                room.version += 1;
            }
            Err(error) => room.warnings.push(format!("`{}` was not built: {error}", object.name())),
        }
    }
}

/// SyncBackend: each person's grasps from their [`Grasp`] child entities (in spawn order),
/// when one is added or changed.
pub(crate) fn sync_grasps(
    changed: Query<&ChildOf, NewGrasp>,
    grasps: Query<(Entity, &Grasp, &ChildOf)>,
    objects: Query<AnyObject>,
    mut people: Query<&mut LabPerson>,
) {
    let mut persons: Vec<Entity> = changed.iter().map(|c| c.0).collect();
    persons.sort_by_key(|e| e.index_u32());
    persons.dedup();
    for owner in persons {
        let Ok(mut person) = people.get_mut(owner) else { continue };
        let mut mine: Vec<(Entity, &Grasp)> = grasps.iter().filter(|(_, _, c)| c.0 == owner).map(|(e, g, _)| (e, g)).collect();
        mine.sort_by_key(|(e, _)| e.index_u32());
        let specs = mine
            .into_iter()
            .map(|(_, g)| {
                let mut spec = g.spec.clone();
                if let Some(object) = objects.get(g.target).ok().and_then(object_of) {
                    spec.object = object.name().to_string();
                }
                spec
            })
            .collect();
        pipeline(&mut person).lab_mut().person_mut().set_grasps(specs);
    }
}

/// SyncBackend: people not placed yet start at their motion's first pose (a reaching motion's
/// hand where it reaches for), at rest, once the room's objects are in.
pub(crate) fn place_people(mut room: ResMut<Room>, mut people: Query<(&mut LabPerson, &mut PersonStatus)>) {
    for (mut person, mut status) in &mut people {
        if person.placed || !person.entered || status.error.is_some() {
            continue;
        }
        person.placed = true;
        let person = &mut *person;
        let targets = person.targets.get_mut().unwrap_or_else(|e| e.into_inner());
        let pipeline = person.pipeline.get_mut().unwrap_or_else(|e| e.into_inner());
        if let crate::components::PersonTargets::Scenario(source) = targets {
            let placed = pipeline.with_room(&mut room.scene, |lab| {
                let first = source.first_pose(lab);
                lab.place(&first)
            });
            if let Err(error) = placed {
                status.error = Some(format!("cannot be placed: {error}"));
            }
        }
    }
}

/// StepSimulation: each person's part of the tick ([`Pipeline::tick_in`]: Sense → … → the
/// skeleton's Step, [`sinew_engine::Stage::ORDER`]), then the room's step once
/// ([`step_room`]).
pub(crate) fn tick(mut room: ResMut<Room>, mut people: Query<(Entity, &mut LabPerson, &mut PersonStatus)>) {
    let mut stepping: Vec<_> = people.iter_mut().filter(|(_, p, s)| p.placed && s.error.is_none()).collect();
    stepping.sort_by_key(|(e, _, _)| e.index_u32());
    let mut acted = Vec::with_capacity(stepping.len());
    for (_, person, status) in stepping.iter_mut() {
        let person = &mut **person;
        let targets = person.targets.get_mut().unwrap_or_else(|e| e.into_inner());
        let pipeline = person.pipeline.get_mut().unwrap_or_else(|e| e.into_inner());
        match pipeline.tick_in(&mut room.scene, targets) {
            Ok(()) => {
                status.ticks += 1;
                acted.push(pipeline);
            }
            Err(error) => status.error = Some(error.to_string()),
        }
    }
    if acted.is_empty() {
        return;
    }
    let mut persons: Vec<&mut Person> = acted.into_iter().map(|p| p.lab_mut().person_mut()).collect();
    if let Err(error) = step_room(&mut room.scene, &mut persons) {
        room.warnings.push(match error {
            LabError::Scenario(e) => e.to_string(),
            other => other.to_string(),
        });
    }
}

/// Writeback: each person's status, sensors, bones (world coordinates) and muscles, and the
/// doors' states.
#[allow(clippy::type_complexity)]
pub(crate) fn writeback(
    room: Res<Room>,
    mut people: Query<(&mut LabPerson, &mut PersonStatus, &mut Sensors, Option<&Children>)>,
    mut bones: Query<(&Bone, &mut BonePose, &mut Transform)>,
    mut muscles: Query<(&Muscle, &mut MuscleState)>,
    mut doors: Query<(Entity, &mut DoorState)>,
) {
    let mut handle_forces: Vec<(String, Vector3<f64>)> = Vec::new();
    for (mut person, mut status, mut sensors, children) in &mut people {
        if !person.placed {
            continue;
        }
        let person = &mut *person;
        let pipeline = person.pipeline.get_mut().unwrap_or_else(|e| e.into_inner());
        let p = pipeline.lab().person();
        let sim = p.simulation();
        let now = sim.time();
        status.time = now;
        status.hand = p.hand_world(now).0.into();
        status.hand_load = p.hand_load().force.into();
        if status.warnings.len() != p.warnings().len() {
            status.warnings = p.warnings().to_vec();
        }
        for door in &room.scene.doors {
            let force = p.force_on(&door.name);
            match handle_forces.iter_mut().find(|(n, _)| *n == door.name) {
                Some((_, total)) => *total += force,
                None => handle_forces.push((door.name.clone(), force)),
            }
        }
        let set = match &person.sensors {
            Some((version, set)) if *version == room.version => set,
            _ => {
                let start = p.scenario().scenario.person.thorax[0].position;
                let set = sinew_lab::sensors::SensorSet::of(&room.scene.objects, [start[0], start[2]]);
                sensors.labels = set.labels();
                &person.sensors.insert((room.version, set)).1
            }
        };
        sensors.time = now;
        sensors.values = set.read(&p.sensor_frame(&room.scene));
        let (origin, heading) = p.trunk(now);
        let placement = Isometry3::from_parts(Translation3::from(origin), heading);
        for &child in children.into_iter().flatten() {
            if let Ok((bone, mut pose, mut transform)) = bones.get_mut(child) {
                pose.0 = placement * sim.body_poses()[bone.index];
                *transform = transform_of(&pose.0);
            } else if let Ok((muscle, mut state)) = muscles.get_mut(child) {
                let m = muscle.index;
                *state = MuscleState {
                    excitation: sim.excitations()[m],
                    activation: sim.activations()[m],
                    length: sim.muscle_lengths()[m],
                    speed: sim.muscle_speeds()[m],
                    force: sim.muscle_forces()[m],
                };
            }
        }
    }
    for (entity, mut state) in &mut doors {
        let Some(name) = room.names.get(&entity) else { continue };
        let Some(door) = room.scene.doors.iter().find(|d| &d.name == name) else { continue };
        let force = handle_forces.iter().find(|(n, _)| n == name).map_or(Vector3::zeros(), |(_, f)| *f);
        *state = DoorState { opening: door.opening(&room.scene.world), speed: door.speed(&room.scene.world), handle_force: force.into() };
    }
}

/// A pose (m, world axes: y up, as bevy's) as bevy's `Transform` (f32).
pub(crate) fn transform_of(pose: &Isometry3<f64>) -> Transform {
    let (t, r) = (pose.translation.vector, pose.rotation.quaternion());
    Transform {
        translation: bevy_math::Vec3::new(t.x as f32, t.y as f32, t.z as f32),
        rotation: bevy_math::Quat::from_xyzw(r.i as f32, r.j as f32, r.k as f32, r.w as f32).normalize(),
        scale: bevy_math::Vec3::ONE,
    }
}
