//! A scenario's person in a room of their own, stepped one tick at a time with the excitations
//! the caller chooses (a [`Person`] and a [`Scene`]; people who share a room: [`crate::person`]).
//!
//! [`Lab::step`] is the part of the runner's tick that follows Control: the grasps form, release
//! and break, the external forces act on the hand, the engine ticks, and the room answers
//! (reactions on the held objects, the hand proxy, robot targets, rapier's step). The runner
//! ([`crate::run`]) puts its Targets and Control stages (motion → target lengths → PID) in
//! front of it; a learning environment puts a policy's excitations there instead.
//!
//! ```no_run
//! # fn main() -> Result<(), sinew_lab::LabError> {
//! use sinew_engine::{Simulation, SimulationOptions};
//! let loaded = sinew_lab::load("assets/scenarios/door.ron")?;
//! let model = sinew_model::embedded::default_model();
//! let sim = Simulation::new(&model, loaded.scenario.simulation_options())?;
//! let pose = sim.coordinates().to_vec();
//! let mut lab = sinew_lab::Lab::new(&loaded, &model, sim, &pose)?;
//! for _ in 0..100 {
//!     lab.step(&[0.1; 50])?;
//! }
//! println!("door opened {:?} m", lab.door_opening("door"));
//! # Ok(())
//! # }
//! ```

use crate::person::{step_room, HandLoad, Person};
use crate::scenario::{LoadedScenario, Object};
use crate::scene::{Anchor, Scene};
use crate::sensors::SensorFrame;
use crate::LabError;
use nalgebra::{UnitQuaternion, Vector3};
use rapier3d_f64::prelude::Vector;
use sinew_engine::Simulation;
use sinew_model::Model;

/// The simulation, the room and the grasps of one scenario, stepped together.
pub struct Lab {
    pub(crate) person: Person,
    pub(crate) scene: Scene,
}

impl Lab {
    /// The room of `loaded` around `sim` (a simulation of `model` at the scenario's `dt`), the
    /// arm at rest at free coordinates `pose`.
    pub fn new(loaded: &LoadedScenario, model: &Model, sim: Simulation, pose: &[f64]) -> Result<Lab, LabError> {
        let mut person = Person::new(loaded, model, sim, pose)?;
        let (hand_start, _) = person.hand_world(0.0);
        let mut scene = Scene::new(loaded, Vector::from(hand_start), loaded.scenario.dt)?;
        person.enter(&mut scene);
        person.warnings = scene.warnings.clone();
        Ok(Lab { person, scene })
    }

    /// `person` in `scene` (entered: [`Person::enter`]; else their hand has no proxy there).
    pub fn from_parts(person: Person, scene: Scene) -> Lab {
        Lab { person, scene }
    }

    /// Puts the arm at rest at `pose` and the hand proxy there, before the first tick.
    pub fn place(&mut self, pose: &[f64]) -> Result<(), LabError> {
        self.person.place(&mut self.scene, pose)
    }

    /// Starts over: time 0, the arm at rest at `pose` with its muscles relaxed, the room as the
    /// scenario builds it, no grasp formed yet, no warnings. Whatever ran before, the ticks after
    /// a reset give the same numbers (those of a new `Lab` only to about 1e-4: the new simulation's
    /// `set_state` keeps path-refresh bookkeeping that `Simulation::reset` clears).
    pub fn reset(&mut self, pose: &[f64]) -> Result<(), LabError> {
        self.person.reset(pose)?;
        let (hand, _) = self.person.hand_world(0.0);
        let loaded = &self.person.loaded;
        self.scene = Scene::new(loaded, Vector::from(hand), loaded.scenario.dt)?;
        self.person.enter(&mut self.scene);
        self.person.warnings = self.scene.warnings.clone();
        Ok(())
    }

    /// One tick's stages after Control, in [`sinew_engine::Stage::ORDER`], with `excitations`
    /// (one per muscle; the scenario's relaxed muscles get 0): [`Person::act`] (Activation,
    /// MuscleForce, ExternalForce, the skeleton's Step), then the room's answer
    /// ([`step_room`]: reactions on the held objects, the hand proxy, robot targets, rapier's
    /// step). A diverged engine gives `LabError::Simulation(SimulationError::Diverged { .. })`
    /// with the arm at its last good state and the room not stepped.
    pub fn step(&mut self, excitations: &[f64]) -> Result<(), LabError> {
        self.person.act(&mut self.scene, excitations)?;
        step_room(&mut self.scene, &mut [&mut self.person])
    }

    /// Adds `object` to the room ([`Scene::add_object`]; `loaded`'s files and name).
    pub fn add_object(&mut self, object: &Object, loaded: &LoadedScenario) -> Result<(), LabError> {
        self.scene.add_object(object, loaded)
    }

    /// Takes object `name` out of the room ([`Scene::remove_object`]); a grasp on it breaks
    /// now, with a warning. `false` if the room has no such object.
    pub fn remove_object(&mut self, name: &str) -> bool {
        let removed = self.scene.remove_object(name);
        self.person.release_missing(&self.scene);
        removed
    }

    /// The hand's grasp point (its centre of mass) and its velocity in the room at time `t`
    /// (m, m/s; world), the trunk placed by `person.thorax`.
    pub fn hand_world(&self, t: f64) -> (Vector3<f64>, Vector3<f64>) {
        self.person.hand_world(t)
    }

    /// The sensors' inputs now (see [`crate::sensors`]).
    pub fn sensor_frame(&self) -> SensorFrame<'_> {
        self.person.sensor_frame(&self.scene)
    }

    /// The anchor on `object` while the hand holds it.
    pub fn held_anchor(&self, object: &str) -> Option<Anchor> {
        self.person.held_anchor(object)
    }

    /// Whether the hand holds `object` now.
    pub fn holds(&self, object: &str) -> bool {
        self.held_anchor(object).is_some()
    }

    /// The force the hand applies to `object` through its grasp (N, world; zero when not held):
    /// what a load cell in the handle reads.
    pub fn force_on(&self, object: &str) -> Vector3<f64> {
        self.person.force_on(object)
    }

    /// How far door `name` has opened (m); `None` if the room has no such door.
    pub fn door_opening(&self, name: &str) -> Option<f64> {
        self.scene.doors.iter().find(|d| d.name == name).map(|d| d.opening(&self.scene.world))
    }

    /// Push the hand with `force` (N, world, on its centre of mass) on every tick from the next
    /// one until changed, with the room's other loads; zero ends it.
    pub fn set_hand_push(&mut self, force: Vector3<f64>) {
        self.person.set_hand_push(force);
    }

    /// What acted on the hand over the last tick.
    pub fn hand_load(&self) -> HandLoad {
        self.person.hand_load()
    }

    /// The trunk's placement at time `t`: the thorax frame's origin (m, world) and its turn
    /// about `y`. A point `p` of the model frame is at `origin + rotation * p` in the room.
    pub fn trunk(&self, t: f64) -> (Vector3<f64>, UnitQuaternion<f64>) {
        self.person.trunk(t)
    }

    /// Warnings so far (the scene's loading, grasps that could not form or broke), in order.
    pub fn warnings(&self) -> &[String] {
        self.person.warnings()
    }

    /// The engine.
    pub fn simulation(&self) -> &Simulation {
        self.person.simulation()
    }

    /// The room.
    pub fn scene(&self) -> &Scene {
        &self.scene
    }

    /// The person.
    pub fn person(&self) -> &Person {
        &self.person
    }

    /// The person and the room, apart: a tick's two halves, [`Person::act`] and
    /// [`step_room`], timed or driven one at a time.
    pub fn parts_mut(&mut self) -> (&mut Person, &mut Scene) {
        (&mut self.person, &mut self.scene)
    }

    /// The person, to change between ticks (grasps, a push).
    pub fn person_mut(&mut self) -> &mut Person {
        &mut self.person
    }

    /// The scenario.
    pub fn scenario(&self) -> &LoadedScenario {
        self.person.scenario()
    }

    /// The muscles the scenario holds at zero excitation (`relaxed_muscles`), by index.
    pub fn relaxed_muscles(&self) -> &[usize] {
        self.person.relaxed_muscles()
    }

    /// The engine, to change between ticks (locks, options); the room does not follow a
    /// state set here (use [`Lab::place`] for that).
    pub fn simulation_mut(&mut self) -> &mut Simulation {
        self.person.simulation_mut()
    }

    /// The hand's body index and its grasp point in the body's frame (m).
    pub fn hand(&self) -> (usize, Vector3<f64>) {
        self.person.hand()
    }
}
