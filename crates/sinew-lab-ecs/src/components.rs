//! Components and resources of the living lab: room objects, grasps, people, and what the
//! Writeback set reads out of them.

use bevy_ecs::prelude::*;
use sinew_lab::scenario::{self, LoadedScenario, Object, RobotTarget};
use sinew_lab::scene::Scene;
use sinew_lab::{LabError, Pipeline, TargetSource};
use std::collections::BTreeMap;
use std::sync::Mutex;

/// A sliding door in the room (its rapier bodies are built when the entity is spawned and
/// removed when it is despawned).
#[derive(Component, Clone, Debug)]
#[require(DoorState)]
pub struct Door(pub scenario::Door);

/// A bed.
#[derive(Component, Clone, Debug)]
pub struct Bed(pub scenario::Bed);

/// A barbell, placed at the first person's hand.
#[derive(Component, Clone, Debug)]
pub struct Barbell(pub scenario::Barbell);

/// A robot from a URDF file (its path absolute or relative to the working directory), with
/// joint targets applied when their time comes.
#[derive(Component, Clone, Debug)]
pub struct UrdfRobot {
    /// The robot.
    pub spec: scenario::Robot,
    /// Its joint targets.
    pub targets: Vec<RobotTarget>,
}

/// A floor pressure mat (no body: a sensor of the weight on the feet).
#[derive(Component, Clone, Debug)]
pub struct FloorMat(pub scenario::FloorMat);

/// A grasp a person makes: put it on an entity that is a child (`ChildOf`) of the person.
/// `spec.object` is filled in with `target`'s name; the rest says when the hand closes, lets
/// go, how stiff the hold is and what breaks it.
#[derive(Component, Clone, Debug)]
pub struct Grasp {
    /// The object held (a [`Door`], [`Barbell`] or [`UrdfRobot`] entity).
    pub target: Entity,
    /// Time, release, stiffness, damping, reach, break force.
    pub spec: scenario::Grasp,
}

/// Where a person's targets come from.
pub enum PersonTargets {
    /// The scenario's motion ([`sinew_lab::targets::ScenarioTargets`]): a reaching motion
    /// starts with the hand where it reaches for.
    Scenario(Box<sinew_lab::targets::ScenarioTargets>),
    /// Any other source (a stream, a policy).
    Source(Box<dyn TargetSource + Send>),
}

impl TargetSource for PersonTargets {
    fn targets(
        &mut self,
        lab: &sinew_lab::Lab,
        lengths: Option<&mut sinew_lab::motion::TargetLengths>,
        frame: &mut sinew_engine::TargetFrame,
    ) -> Result<(), LabError> {
        match self {
            PersonTargets::Scenario(s) => s.targets(lab, lengths, frame),
            PersonTargets::Source(s) => s.targets(lab, lengths, frame),
        }
    }
}

/// A person: their [`Pipeline`] (engine, controller, grasps, loads; the one tick) and their
/// targets. Spawned, they enter the room: a hand proxy there, bone and muscle child entities
/// ([`sinew_ecs::Bone`], [`sinew_ecs::Muscle`]).
#[derive(Component)]
#[require(PersonStatus, Sensors)]
pub struct LabPerson {
    pub(crate) pipeline: Mutex<Pipeline>,
    pub(crate) targets: Mutex<PersonTargets>,
    pub(crate) entered: bool,
    pub(crate) placed: bool,
    pub(crate) sensors: Option<(u64, sinew_lab::sensors::SensorSet)>,
    pub(crate) build_warnings: Vec<String>,
}

impl LabPerson {
    /// A person driven by `targets` through `pipeline` (built on a room of its own that the
    /// shared room replaces: [`LabPerson::from_scenario`] does it all).
    pub fn new(pipeline: Pipeline, targets: PersonTargets) -> LabPerson {
        LabPerson { pipeline: Mutex::new(pipeline), targets: Mutex::new(targets), entered: false, placed: false, sensors: None, build_warnings: Vec::new() }
    }

    /// `loaded`'s person (placement, motion, controller, relaxed muscles) on `model`; the
    /// scenario's room is not built (spawn its objects as entities: [`crate::spawn_scenario`]).
    pub fn from_scenario(loaded: &LoadedScenario, model: &sinew_model::Model) -> Result<LabPerson, LabError> {
        let options = loaded.scenario.simulation_options();
        let arm = sinew_engine::ArmModel::new(model, options.path_model, options.muscle_law)?;
        LabPerson::from_scenario_on(loaded, model, &std::sync::Arc::new(arm))
    }

    /// As [`LabPerson::from_scenario`], the person's simulation on `arm`, an arm model of
    /// `model` shared with other people (built for the scenario's path model and muscle law).
    pub fn from_scenario_on(loaded: &LoadedScenario, model: &sinew_model::Model, arm: &std::sync::Arc<sinew_engine::ArmModel>) -> Result<LabPerson, LabError> {
        let run = sinew_lab::ScenarioRun::without_room(loaded, model, arm)?;
        let mut person = LabPerson::new(run.pipeline, PersonTargets::Scenario(Box::new(run.source)));
        person.build_warnings = run.warnings;
        Ok(person)
    }

    /// What building the person from a scenario found (a motion's missing columns, frames the
    /// IK could not fit), as `sinew run` reports them.
    pub fn build_warnings(&self) -> &[String] {
        &self.build_warnings
    }

    /// Reads the person's pipeline (its lab's room is a placeholder: the shared room is the
    /// [`Room`] resource).
    pub fn with_pipeline<R>(&self, f: impl FnOnce(&Pipeline) -> R) -> R {
        let guard = self.pipeline.lock().unwrap_or_else(|e| e.into_inner());
        f(&guard)
    }

    /// The person's pipeline, to change between ticks (a push, locks).
    pub fn pipeline_mut(&mut self) -> &mut Pipeline {
        self.pipeline.get_mut().unwrap_or_else(|e| e.into_inner())
    }
}

/// How a person is doing: ticks run, simulated time, what acts on the hand, and the error
/// that stopped them (a stopped person is not stepped again).
#[derive(Component, Clone, Debug, Default, PartialEq)]
pub struct PersonStatus {
    /// Ticks completed.
    pub ticks: u64,
    /// Simulated time (s).
    pub time: f64,
    /// The hand's grasp point (m, world).
    pub hand: [f64; 3],
    /// Everything acting on the hand over the last tick (N, world).
    pub hand_load: [f64; 3],
    /// Warnings so far (grasps that could not form or broke), in order.
    pub warnings: Vec<String>,
    /// Why stepping stopped.
    pub error: Option<String>,
}

/// The person's virtual sensors after the last tick (see [`sinew_lab::sensors`]): every
/// object's channels in the room, read as this person's hand and feet load them.
#[derive(Component, Clone, Debug, Default, PartialEq)]
pub struct Sensors {
    /// Simulated time of the reading (s).
    pub time: f64,
    /// Channel names (`door.D_c`, `mat.F_M3`, `hand.contact`, ...).
    pub labels: Vec<String>,
    /// Values, in the order of `labels`.
    pub values: Vec<f64>,
}

impl Sensors {
    /// The value of channel `label`.
    pub fn get(&self, label: &str) -> Option<f64> {
        self.labels.iter().position(|l| l == label).map(|i| self.values[i])
    }
}

/// A door's state after the last tick, on the door's entity.
#[derive(Component, Clone, Copy, Debug, Default, PartialEq)]
pub struct DoorState {
    /// How far it has opened (m).
    pub opening: f64,
    /// How fast it opens (m/s).
    pub speed: f64,
    /// The force the hands apply to its handle (N, world), every person's together.
    pub handle_force: [f64; 3],
}

/// The room: rapier's world with every object and every person's hand proxy
/// ([`sinew_lab::scene::Scene`]), stepped once per tick after every person's skeleton.
#[derive(Resource)]
pub struct Room {
    /// The room.
    pub scene: Scene,
    /// The object each entity built, by name.
    pub(crate) names: BTreeMap<Entity, String>,
    /// Counts the objects' arrivals and departures (a person's sensors follow it).
    pub(crate) version: u64,
    /// Why objects could not be built, and other warnings of the room.
    pub warnings: Vec<String>,
    /// Names the room in errors; resolves nothing (give URDF paths whole).
    pub(crate) origin: LoadedScenario,
}

impl Room {
    /// An empty room (the floor) stepped every `dt` seconds.
    pub fn new(dt: f64) -> Room {
        // The first hand's proxy waits below the floor for the first person.
        let scene = Scene::empty(rapier3d_f64::prelude::Vector::new(0.0, -10.0, 0.0), dt);
        Room { scene, names: BTreeMap::new(), version: 0, warnings: Vec::new(), origin: LoadedScenario::bare("room", "mobl_arms", 1.0) }
    }

    /// The object `entity` built in the room, if it is there.
    pub fn object(&self, entity: Entity) -> Option<&Object> {
        let name = self.names.get(&entity)?;
        self.scene.objects.iter().find(|o| o.name() == name)
    }

    /// How far door `name` has opened (m).
    pub fn door_opening(&self, name: &str) -> Option<f64> {
        self.scene.doors.iter().find(|d| d.name == name).map(|d| d.opening(&self.scene.world))
    }
}
