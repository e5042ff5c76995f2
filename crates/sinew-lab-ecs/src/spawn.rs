//! A RON scenario as entities.

use crate::components::{Barbell, Bed, Door, FloorMat, Grasp, LabPerson, UrdfRobot};
use bevy_ecs::prelude::*;
use sinew_engine::ArmModel;
use sinew_lab::scenario::{LoadedScenario, Object};
use sinew_lab::LabError;
use std::collections::BTreeMap;
use std::sync::Arc;

/// Spawns `object` of `loaded` (a URDF path resolved against the scenario; a robot's joint
/// targets with it) and returns its entity.
pub fn spawn_object(commands: &mut Commands, loaded: &LoadedScenario, object: &Object) -> Entity {
    match object {
        Object::Door(d) => commands.spawn(Door(d.clone())).id(),
        Object::Bed(b) => commands.spawn(Bed(b.clone())).id(),
        Object::Barbell(b) => commands.spawn(Barbell(b.clone())).id(),
        Object::FloorMat(m) => commands.spawn(FloorMat(m.clone())).id(),
        Object::Robot(r) => {
            let mut spec = r.clone();
            spec.urdf = loaded.resolve(&r.urdf).display().to_string();
            let targets = loaded.scenario.robot_targets.iter().filter(|t| t.robot == r.name).cloned().collect();
            commands.spawn(UrdfRobot { spec, targets }).id()
        }
    }
}

/// Turns `loaded` into entities on `model`: each object (in the scenario's order), the person
/// ([`LabPerson::from_scenario`]) and each of the scenario's grasps as a [`Grasp`] child of
/// the person. Returns the person's entity. The room's `dt` must be the scenario's.
pub fn spawn_scenario(commands: &mut Commands, loaded: &LoadedScenario, model: &sinew_model::Model) -> Result<Entity, LabError> {
    let options = loaded.scenario.simulation_options();
    let arm = sinew_engine::ArmModel::new(model, options.path_model, options.muscle_law)?;
    spawn_scenario_on(commands, loaded, model, &Arc::new(arm))
}

/// As [`spawn_scenario`], the person on `arm`, an arm model of `model` shared with other people
/// (built for the scenario's path model and muscle law: `sinew_engine::ArmModel::new`), as
/// MuJoCo's people share one `mjModel`: many people in a room cost one model's memory and
/// build time.
pub fn spawn_scenario_on(commands: &mut Commands, loaded: &LoadedScenario, model: &sinew_model::Model, arm: &Arc<ArmModel>) -> Result<Entity, LabError> {
    let person = LabPerson::from_scenario_on(loaded, model, arm)?;
    let mut objects = BTreeMap::new();
    for object in &loaded.scenario.objects {
        objects.insert(object.name().to_string(), spawn_object(commands, loaded, object));
    }
    let entity = commands.spawn(person).id();
    for g in &loaded.scenario.grasps {
        if let Some(&target) = objects.get(&g.object) {
            commands.spawn((Grasp { target, spec: g.clone() }, ChildOf(entity)));
        }
    }
    Ok(entity)
}
