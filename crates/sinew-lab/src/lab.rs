//! A scenario's person in its room, stepped one tick at a time with the excitations the caller
//! chooses.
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
//! let sim = Simulation::new(&model, SimulationOptions { dt: loaded.scenario.dt, ..SimulationOptions::default() })?;
//! let pose = sim.coordinates().to_vec();
//! let mut lab = sinew_lab::Lab::new(&loaded, &model, sim, &pose)?;
//! for _ in 0..100 {
//!     lab.step(&[0.1; 50])?;
//! }
//! println!("door opened {:?} m", lab.door_opening("door"));
//! # Ok(())
//! # }
//! ```

use crate::motion::thorax_at;
use crate::replay::ForceReplay;
use crate::scenario::{LoadedScenario, Object};
use crate::scene::{Anchor, Scene};
use crate::sensors::SensorFrame;
use crate::{support, LabError};
use nalgebra::{Point3, UnitQuaternion, Vector3};
use rapier3d_f64::prelude::Vector;
use sinew_engine::{ExternalLoad, LoadFrame, Simulation};
use sinew_model::Model;

/// A grasp in progress.
struct ActiveGrasp {
    /// Index in the scenario's grasps.
    index: usize,
    anchor: Anchor,
    /// The last force the object applied to the hand (N, world).
    force_on_hand: Vector3<f64>,
}

/// What acted on the hand over the last tick (N, N m; world axes).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct HandLoad {
    /// Every force: grasp springs, contacts, replayed force, sit-to-stand support, a push.
    pub force: Vector3<f64>,
    /// The replayed torque.
    pub torque: Vector3<f64>,
}

/// The simulation, the room and the grasps of one scenario, stepped together.
pub struct Lab {
    loaded: LoadedScenario,
    sim: Simulation,
    scene: Scene,
    hand: usize,
    hand_local: Vector3<f64>,
    heading: UnitQuaternion<f64>,
    relaxed: Vec<usize>,
    replay: Option<ForceReplay>,
    weight: f64,
    bed_height: Option<f64>,
    grasps: Vec<ActiveGrasp>,
    grasp_done: Vec<bool>,
    applied_targets: Vec<bool>,
    contact_on_hand: Vector3<f64>,
    /// A push on the hand from outside (a viewer's drag), applied each tick until changed.
    push: Vector3<f64>,
    support_force: Vector3<f64>,
    load: HandLoad,
    warnings: Vec<String>,
}

impl Lab {
    /// The room of `loaded` around `sim` (a simulation of `model` at the scenario's `dt`), the
    /// arm at rest at free coordinates `pose`.
    pub fn new(loaded: &LoadedScenario, model: &Model, mut sim: Simulation, pose: &[f64]) -> Result<Lab, LabError> {
        let s = &loaded.scenario;
        if sim.options().dt != s.dt {
            return Err(LabError::Model(format!("the simulation's tick is {} s, the scenario's {} s", sim.options().dt, s.dt)));
        }
        let hand = sim.body_index("hand").map_err(|_| LabError::Model(format!("model `{}` has no body named `hand`", s.model)))?;
        let hand_local = model.bodies.get(hand).map(|b| Vector3::from(b.mass_center)).ok_or_else(|| LabError::Model("the hand is not among the model's bodies".into()))?;
        let relaxed = s
            .relaxed_muscles
            .iter()
            .map(|name| sim.muscle_index(name).map_err(|_| loaded.invalid("relaxed_muscles", format!("no muscle named `{name}`"))))
            .collect::<Result<_, _>>()?;
        let replay = match &s.replay {
            Some(file) => Some(ForceReplay::read(&loaded.resolve(file))?),
            None => None,
        };
        let bed_height = s.support.as_ref().and_then(|sp| {
            s.objects.iter().find_map(|o| match o {
                Object::Bed(b) if b.name == sp.bed => Some(b.height),
                _ => None,
            })
        });
        sim.set_state(pose, &vec![0.0; pose.len()])?;
        let heading = UnitQuaternion::from_axis_angle(&Vector3::y_axis(), s.person.heading_deg.to_radians());
        let hand_start = hand_in_room(&sim, loaded, hand, &hand_local, &heading, 0.0).0;
        let scene = Scene::new(loaded, Vector::from(hand_start), s.dt)?;
        let warnings = scene.warnings.clone();
        Ok(Lab {
            loaded: loaded.clone(),
            sim,
            scene,
            hand,
            hand_local,
            heading,
            relaxed,
            replay,
            weight: s.person.body_mass * 9.81,
            bed_height,
            grasps: Vec::new(),
            grasp_done: vec![false; s.grasps.len()],
            applied_targets: vec![false; s.robot_targets.len()],
            contact_on_hand: Vector3::zeros(),
            push: Vector3::zeros(),
            support_force: Vector3::zeros(),
            load: HandLoad::default(),
            warnings,
        })
    }

    /// Puts the arm at rest at `pose` and the hand proxy there, before the first tick.
    pub fn place(&mut self, pose: &[f64]) -> Result<(), LabError> {
        self.sim.set_state(pose, &vec![0.0; pose.len()])?;
        let (hand, _) = self.hand_world(self.sim.time());
        self.scene.teleport_hand(Vector::from(hand));
        Ok(())
    }

    /// Starts over: time 0, the arm at rest at `pose` with its muscles relaxed, the room as the
    /// scenario builds it, no grasp formed yet, no warnings. Whatever ran before, the ticks after
    /// a reset give the same numbers (those of a new `Lab` only to about 1e-4: the new simulation's
    /// `set_state` keeps path-refresh bookkeeping that `Simulation::reset` clears).
    pub fn reset(&mut self, pose: &[f64]) -> Result<(), LabError> {
        self.sim.reset(pose)?;
        let (hand, _) = self.hand_world(0.0);
        self.scene = Scene::new(&self.loaded, Vector::from(hand), self.loaded.scenario.dt)?;
        self.warnings = self.scene.warnings.clone();
        self.grasps.clear();
        self.grasp_done.fill(false);
        self.applied_targets.fill(false);
        self.contact_on_hand = Vector3::zeros();
        self.push = Vector3::zeros();
        self.support_force = Vector3::zeros();
        self.load = HandLoad::default();
        Ok(())
    }

    /// One tick's stages after Control, in [`sinew_engine::Stage::ORDER`], with `excitations`
    /// (one per muscle; the scenario's relaxed muscles get 0): Activation and MuscleForce (the
    /// engine's), ExternalForce (the grasps form, release and break, the loads on the hand),
    /// Step (the skeleton's, then the room's answer). A diverged engine
    /// gives `LabError::Simulation(SimulationError::Diverged { .. })` with the arm at its last
    /// good state and the room not stepped.
    pub fn step(&mut self, excitations: &[f64]) -> Result<(), LabError> {
        let s = &self.loaded.scenario;
        let t = self.sim.time();
        if self.relaxed.is_empty() {
            self.sim.set_excitations(excitations)?;
        } else {
            let mut held = excitations.to_vec();
            for &m in &self.relaxed {
                if let Some(u) = held.get_mut(m) {
                    *u = 0.0;
                }
            }
            self.sim.set_excitations(&held)?;
        }
        // Activation and MuscleForce: the engine's first two stages.
        self.sim.advance_activations();
        self.sim.compute_muscle_forces()?;

        // ExternalForce: the room's loads on the hand.

        // Grasps form and release.
        let (hand_position, hand_velocity) = self.hand_world(t);
        for (i, g) in s.grasps.iter().enumerate() {
            if !self.grasp_done[i] && t >= g.time && !self.grasps.iter().any(|a| a.index == i) {
                self.grasp_done[i] = true;
                let Some(anchor) = self.scene.anchor(&g.object, Vector::from(hand_position)) else {
                    self.warnings.push(format!("t = {t:.3} s: `{}` cannot be held (no handle)", g.object));
                    continue;
                };
                let (point, _) = self.scene.anchor_state(&anchor);
                let gap = (Vector3::from(point) - hand_position).norm();
                if gap > g.reach {
                    self.warnings.push(format!("t = {t:.3} s: the hand is {gap:.3} m from `{}`'s handle, beyond reach {} m: no grasp", g.object, g.reach));
                    continue;
                }
                self.grasps.push(ActiveGrasp { index: i, anchor, force_on_hand: Vector3::zeros() });
            }
        }
        self.grasps.retain(|a| s.grasps[a.index].release.is_none_or(|r| t < r));
        self.scene.set_hand_contacts(self.grasps.is_empty());

        // External forces on the hand.
        let mut on_hand = self.contact_on_hand + self.push;
        for grasp in &mut self.grasps {
            let g = &s.grasps[grasp.index];
            let (point, velocity) = self.scene.anchor_state(&grasp.anchor);
            let force = (Vector3::from(point) - hand_position) * g.stiffness + (Vector3::from(velocity) - hand_velocity) * g.damping;
            grasp.force_on_hand = force;
            on_hand += force;
        }
        let broken: Vec<usize> = self.grasps.iter().filter(|a| a.force_on_hand.norm() > s.grasps[a.index].break_force).map(|a| a.index).collect();
        for index in broken {
            let force = self.grasps.iter().find(|a| a.index == index).map_or(0.0, |a| a.force_on_hand.norm());
            self.warnings.push(format!("t = {t:.3} s: the grasp of `{}` broke: {force:.0} N, above {} N", s.grasps[index].object, s.grasps[index].break_force));
            self.grasps.retain(|a| a.index != index);
        }
        let mut torque = Vector3::zeros();
        if let Some(replay) = &self.replay {
            let v = replay.at(t);
            on_hand += Vector3::new(v[0], v[1], v[2]);
            torque += Vector3::new(v[3], v[4], v[5]);
        }
        self.support_force = Vector3::zeros();
        if let (Some(sp), Some(height)) = (&s.support, self.bed_height) {
            if let Some(grasp) = self.grasps.iter().find(|a| s.grasps[a.index].object == sp.object) {
                let shoulder = {
                    let (thorax, _) = thorax_at(&s.person.thorax, t);
                    let humerus = self.sim.body_index("humerus").map(|b| self.sim.body_poses()[b].translation.vector).unwrap_or_default();
                    Vector3::from(thorax) + self.heading * humerus
                };
                let (point, _) = self.scene.anchor_state(&grasp.anchor);
                let direction = (Vector3::from(point) - shoulder).try_normalize(1e-9).unwrap_or_else(Vector3::zeros);
                self.support_force = direction * support::magnitude(t, sp.start, sp.end, height, self.weight);
                on_hand += self.support_force;
            }
        }
        self.load = HandLoad { force: on_hand, torque };
        let inverse = self.heading.inverse();
        // The grasps' springs as one load whose stiffness the engine treats implicitly; the
        // rest (contacts, replay, support) as another.
        let held: Vector3<f64> = self.grasps.iter().map(|a| a.force_on_hand).sum();
        let (k, c) = self.grasps.iter().fold((0.0, 0.0), |(k, c), a| (k + s.grasps[a.index].stiffness, c + s.grasps[a.index].damping));
        let spring = (!self.grasps.is_empty()).then_some((k, c));
        let (hand, point) = (self.hand, self.hand_local);
        // What the held objects weigh at the hand, for a controller to anticipate (model axes).
        let rotation = inverse.to_rotation_matrix();
        let payload: nalgebra::Matrix3<f64> = self.grasps.iter().map(|a| rotation.matrix() * self.scene.apparent_mass(&a.anchor) * rotation.matrix().transpose()).sum();
        let grasp_load = ExternalLoad { body: hand, point, force: inverse * held, torque: Vector3::zeros(), frame: LoadFrame::World, spring, payload };
        let other = ExternalLoad { body: hand, point, force: inverse * (on_hand - held), torque: inverse * torque, frame: LoadFrame::World, spring: None, payload: nalgebra::Matrix3::zeros() };
        self.sim.set_loads(vec![grasp_load, other])?;

        // Step: the skeleton, then the room.
        self.sim.integrate()?;

        // The room: reactions, the hand proxy, robots, rapier's step.
        self.scene.clear_forces();
        for grasp in &self.grasps {
            let (point, _) = self.scene.anchor_state(&grasp.anchor);
            let reaction = -self.held_by(grasp);
            self.scene.push(grasp.anchor.body, Vector::from(reaction), point);
        }
        let (hand_next, _) = self.hand_world(self.sim.time());
        self.scene.move_hand(Vector::from(hand_next));
        for (i, target) in s.robot_targets.iter().enumerate() {
            if !self.applied_targets[i] && self.sim.time() >= target.time {
                self.applied_targets[i] = true;
                if let Some(robot) = self.scene.robots.iter_mut().find(|r| r.name == target.robot) {
                    robot.robot.set_target(&mut self.scene.world, &target.joint, target.target).map_err(|e| self.loaded.invalid(format!("robot_targets[{i}].joint"), e))?;
                }
            }
        }
        self.scene.step();
        let (contact, _) = self.scene.hand_contacts();
        self.contact_on_hand = Vector3::from(contact);
        Ok(())
    }

    /// What a grasp's object applies to the hand: its spring, plus the support it gives.
    fn held_by(&self, grasp: &ActiveGrasp) -> Vector3<f64> {
        let s = &self.loaded.scenario;
        let supports = s.support.as_ref().is_some_and(|sp| sp.object == s.grasps[grasp.index].object);
        grasp.force_on_hand + if supports { self.support_force } else { Vector3::zeros() }
    }

    /// The hand's grasp point (its centre of mass) and its velocity in the room at time `t`
    /// (m, m/s; world), the trunk placed by `person.thorax`.
    pub fn hand_world(&self, t: f64) -> (Vector3<f64>, Vector3<f64>) {
        hand_in_room(&self.sim, &self.loaded, self.hand, &self.hand_local, &self.heading, t)
    }

    /// The sensors' inputs now (see [`crate::sensors`]).
    pub fn sensor_frame(&self) -> SensorFrame<'_> {
        let s = &self.loaded.scenario;
        let now = self.sim.time();
        SensorFrame {
            scene: &self.scene,
            grasps: self.grasps.iter().map(|a| (s.grasps[a.index].object.as_str(), self.held_by(a))).collect(),
            contact: self.contact_on_hand,
            thorax: Vector3::from(thorax_at(&s.person.thorax, now).0),
            weight: self.weight,
            support_progress: s.support.as_ref().map(|sp| support::progress(now, sp.start, sp.end)),
            hand_load: self.load.force,
        }
    }

    /// The anchor on `object` while the hand holds it.
    pub fn held_anchor(&self, object: &str) -> Option<Anchor> {
        let s = &self.loaded.scenario;
        self.grasps.iter().find(|a| s.grasps[a.index].object == object).map(|a| a.anchor)
    }

    /// Whether the hand holds `object` now.
    pub fn holds(&self, object: &str) -> bool {
        self.held_anchor(object).is_some()
    }

    /// The force the hand applies to `object` through its grasp (N, world; zero when not held):
    /// what a load cell in the handle reads.
    pub fn force_on(&self, object: &str) -> Vector3<f64> {
        let s = &self.loaded.scenario;
        -self.grasps.iter().filter(|a| s.grasps[a.index].object == object).map(|a| self.held_by(a)).sum::<Vector3<f64>>()
    }

    /// How far door `name` has opened (m); `None` if the room has no such door.
    pub fn door_opening(&self, name: &str) -> Option<f64> {
        self.scene.doors.iter().find(|d| d.name == name).map(|d| d.opening(&self.scene.world))
    }

    /// Push the hand with `force` (N, world, on its centre of mass) on every tick from the next
    /// one until changed, with the room's other loads; zero ends it.
    pub fn set_hand_push(&mut self, force: Vector3<f64>) {
        self.push = force;
    }

    /// What acted on the hand over the last tick.
    pub fn hand_load(&self) -> HandLoad {
        self.load
    }

    /// The trunk's placement at time `t`: the thorax frame's origin (m, world) and its turn
    /// about `y`. A point `p` of the model frame is at `origin + rotation * p` in the room.
    pub fn trunk(&self, t: f64) -> (Vector3<f64>, UnitQuaternion<f64>) {
        (Vector3::from(thorax_at(&self.loaded.scenario.person.thorax, t).0), self.heading)
    }

    /// Warnings so far (the scene's loading, grasps that could not form or broke), in order.
    pub fn warnings(&self) -> &[String] {
        &self.warnings
    }

    /// The engine.
    pub fn simulation(&self) -> &Simulation {
        &self.sim
    }

    /// The room.
    pub fn scene(&self) -> &Scene {
        &self.scene
    }

    /// The scenario.
    pub fn scenario(&self) -> &LoadedScenario {
        &self.loaded
    }

    /// The muscles the scenario holds at zero excitation (`relaxed_muscles`), by index.
    pub fn relaxed_muscles(&self) -> &[usize] {
        &self.relaxed
    }

    /// The engine, to change between ticks (locks, options); the room does not follow a
    /// state set here (use [`Lab::place`] for that).
    pub fn simulation_mut(&mut self) -> &mut Simulation {
        &mut self.sim
    }

    /// The hand's body index and its grasp point in the body's frame (m).
    pub fn hand(&self) -> (usize, Vector3<f64>) {
        (self.hand, self.hand_local)
    }
}

/// Where `sim`'s hand point is, and how fast it moves, in the room at time `t`.
fn hand_in_room(sim: &Simulation, loaded: &LoadedScenario, hand: usize, hand_local: &Vector3<f64>, heading: &UnitQuaternion<f64>, t: f64) -> (Vector3<f64>, Vector3<f64>) {
    let (thorax, thorax_velocity) = thorax_at(&loaded.scenario.person.thorax, t);
    let state = sim.kinematic_state();
    let pose = state.poses[hand];
    let point = (pose * Point3::from(*hand_local)).coords;
    let mut velocity = Vector3::zeros();
    for (j, twist) in state.twists(hand).iter().enumerate() {
        velocity += twist.point_rate(&point, &pose.translation.vector) * sim.speeds()[j];
    }
    (Vector3::from(thorax) + heading * point, Vector3::from(thorax_velocity) + heading * velocity)
}
