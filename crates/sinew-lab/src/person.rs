//! One person in a room they share: their engine, their hand's proxy in the room, their grasps
//! and the loads on their hand.
//!
//! A tick is split where the room is shared: [`Person::act`] runs the person's stages after
//! Control (Activation, MuscleForce, ExternalForce, the skeleton's Step) against the room as the
//! last step left it; once every person has acted, [`step_room`] clears the room's forces,
//! takes each person's reactions and hand ([`Person::drive_room`]), steps rapier once, and each
//! person reads the contacts on their hand ([`Person::feel_room`]). [`crate::Lab`] is one person
//! with a room of their own, stepped the same way.

use crate::motion::thorax_at;
use crate::replay::ForceReplay;
use crate::scenario::{Grasp, LoadedScenario, Object};
use crate::scene::{Anchor, HandProxy, Scene};
use crate::sensors::SensorFrame;
use crate::{support, LabError};
use nalgebra::{Point3, UnitQuaternion, Vector3};
use rapier3d_f64::prelude::Vector;
use sinew_engine::{ExternalLoad, LoadFrame, Simulation};
use sinew_model::Model;

/// A grasp in progress.
struct ActiveGrasp {
    /// Index in the person's grasps.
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

/// A person of a scenario (`person`, motion's grasps, replay, support, relaxed muscles) with
/// their engine, in a room passed to each stage.
pub struct Person {
    pub(crate) loaded: LoadedScenario,
    pub(crate) sim: Simulation,
    proxy: Option<HandProxy>,
    hand: usize,
    hand_local: Vector3<f64>,
    heading: UnitQuaternion<f64>,
    relaxed: Vec<usize>,
    replay: Option<ForceReplay>,
    weight: f64,
    bed_height: Option<f64>,
    specs: Vec<Grasp>,
    grasps: Vec<ActiveGrasp>,
    grasp_done: Vec<bool>,
    contact_on_hand: Vector3<f64>,
    push: Vector3<f64>,
    support_force: Vector3<f64>,
    load: HandLoad,
    pub(crate) warnings: Vec<String>,
}

impl Person {
    /// `loaded`'s person on `sim` (a simulation of `model` at the scenario's `dt`), the arm at
    /// rest at free coordinates `pose`, not yet in a room ([`Person::enter`]).
    pub fn new(loaded: &LoadedScenario, model: &Model, mut sim: Simulation, pose: &[f64]) -> Result<Person, LabError> {
        let s = &loaded.scenario;
        if sim.options().dt != s.dt {
            return Err(LabError::Model(format!("the simulation's tick is {} s, the scenario's {} s", sim.options().dt, s.dt)));
        }
        let hand = sim.body_index("hand").map_err(|_| LabError::Model(format!("model `{}` has no body named `hand`", s.model)))?;
        let hand_local =
            model.bodies.get(hand).map(|b| Vector3::from(b.mass_center)).ok_or_else(|| LabError::Model("the hand is not among the model's bodies".into()))?;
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
        Ok(Person {
            loaded: loaded.clone(),
            sim,
            proxy: None,
            hand,
            hand_local,
            heading,
            relaxed,
            replay,
            weight: s.person.body_mass * 9.81,
            bed_height,
            specs: s.grasps.clone(),
            grasps: Vec::new(),
            grasp_done: vec![false; s.grasps.len()],
            contact_on_hand: Vector3::zeros(),
            push: Vector3::zeros(),
            support_force: Vector3::zeros(),
            load: HandLoad::default(),
            warnings: Vec::new(),
        })
    }

    /// Enters `scene`: takes a hand proxy there ([`Scene::claim_hand`]) at the hand.
    pub fn enter(&mut self, scene: &mut Scene) {
        let (hand, _) = self.hand_world(self.sim.time());
        self.proxy = Some(scene.claim_hand(Vector::from(hand)));
    }

    /// The hand's proxy in the room (`None` before [`Person::enter`]).
    pub fn proxy(&self) -> Option<HandProxy> {
        self.proxy
    }

    /// Puts the arm at rest at `pose` and the hand proxy there, before the first tick.
    pub fn place(&mut self, scene: &mut Scene, pose: &[f64]) -> Result<(), LabError> {
        self.sim.set_state(pose, &vec![0.0; pose.len()])?;
        let (hand, _) = self.hand_world(self.sim.time());
        if let Some(proxy) = self.proxy {
            scene.teleport_hand(proxy, Vector::from(hand));
        }
        Ok(())
    }

    /// Starts over at time 0, the arm at rest at `pose`, no grasp formed, no warnings, out of
    /// any room.
    pub fn reset(&mut self, pose: &[f64]) -> Result<(), LabError> {
        self.sim.reset(pose)?;
        self.proxy = None;
        self.warnings.clear();
        self.grasps.clear();
        self.grasp_done.fill(false);
        self.contact_on_hand = Vector3::zeros();
        self.push = Vector3::zeros();
        self.support_force = Vector3::zeros();
        self.load = HandLoad::default();
        Ok(())
    }

    /// The grasps this person makes (each at its time, on the object it names), replacing the
    /// scenario's; the grasps held now end.
    pub fn set_grasps(&mut self, grasps: Vec<Grasp>) {
        self.grasp_done = vec![false; grasps.len()];
        self.specs = grasps;
        self.grasps.clear();
    }

    /// The grasps this person makes.
    pub fn grasps(&self) -> &[Grasp] {
        &self.specs
    }

    /// Breaks, with a warning each, the grasps of objects that have left `scene`.
    pub fn release_missing(&mut self, scene: &Scene) {
        let t = self.sim.time();
        let specs = &self.specs;
        let warnings = &mut self.warnings;
        self.grasps.retain(|a| {
            let present = scene.world.bodies.get(a.anchor.body).is_some();
            if !present {
                warnings.push(format!("t = {t:.3} s: the grasp of `{}` broke: the object left the room", specs[a.index].object));
            }
            present
        });
    }

    /// The person's stages after Control, in [`sinew_engine::Stage::ORDER`], with
    /// `excitations` (one per muscle; relaxed muscles get 0): Activation and MuscleForce (the
    /// engine's), ExternalForce (grasps form, release and break; the loads on the hand), and
    /// the skeleton's Step. The room's step follows once every person has acted
    /// ([`step_room`]).
    pub fn act(&mut self, scene: &mut Scene, excitations: &[f64]) -> Result<(), LabError> {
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
        self.release_missing(scene);
        // Grasps form and release.
        let (hand_position, hand_velocity) = self.hand_world(t);
        for (i, g) in self.specs.iter().enumerate() {
            if !self.grasp_done[i] && t >= g.time && !self.grasps.iter().any(|a| a.index == i) {
                self.grasp_done[i] = true;
                let Some(anchor) = scene.anchor(&g.object, Vector::from(hand_position)) else {
                    self.warnings.push(format!("t = {t:.3} s: `{}` cannot be held (no handle)", g.object));
                    continue;
                };
                let (point, _) = scene.anchor_state(&anchor);
                let gap = (Vector3::from(point) - hand_position).norm();
                if gap > g.reach {
                    self.warnings.push(format!("t = {t:.3} s: the hand is {gap:.3} m from `{}`'s handle, beyond reach {} m: no grasp", g.object, g.reach));
                    continue;
                }
                self.grasps.push(ActiveGrasp { index: i, anchor, force_on_hand: Vector3::zeros() });
            }
        }
        let specs = &self.specs;
        self.grasps.retain(|a| specs[a.index].release.is_none_or(|r| t < r));
        if let Some(proxy) = self.proxy {
            scene.set_hand_contacts(proxy, self.grasps.is_empty());
        }

        // External forces on the hand.
        let mut on_hand = self.contact_on_hand + self.push;
        for grasp in &mut self.grasps {
            let g = &self.specs[grasp.index];
            let (point, velocity) = scene.anchor_state(&grasp.anchor);
            let force = (Vector3::from(point) - hand_position) * g.stiffness + (Vector3::from(velocity) - hand_velocity) * g.damping;
            grasp.force_on_hand = force;
            on_hand += force;
        }
        let broken: Vec<usize> = self.grasps.iter().filter(|a| a.force_on_hand.norm() > self.specs[a.index].break_force).map(|a| a.index).collect();
        for index in broken {
            let force = self.grasps.iter().find(|a| a.index == index).map_or(0.0, |a| a.force_on_hand.norm());
            self.warnings
                .push(format!("t = {t:.3} s: the grasp of `{}` broke: {force:.0} N, above {} N", self.specs[index].object, self.specs[index].break_force));
            self.grasps.retain(|a| a.index != index);
        }
        let mut torque = Vector3::zeros();
        if let Some(replay) = &self.replay {
            let v = replay.at(t);
            on_hand += Vector3::new(v[0], v[1], v[2]);
            torque += Vector3::new(v[3], v[4], v[5]);
        }
        self.support_force = Vector3::zeros();
        let s = &self.loaded.scenario;
        if let (Some(sp), Some(height)) = (&s.support, self.bed_height) {
            if let Some(grasp) = self.grasps.iter().find(|a| self.specs[a.index].object == sp.object) {
                let shoulder = {
                    let (thorax, _) = thorax_at(&s.person.thorax, t);
                    let humerus = self.sim.body_index("humerus").map(|b| self.sim.body_poses()[b].translation.vector).unwrap_or_default();
                    Vector3::from(thorax) + self.heading * humerus
                };
                let (point, _) = scene.anchor_state(&grasp.anchor);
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
        let (k, c) = self.grasps.iter().fold((0.0, 0.0), |(k, c), a| (k + self.specs[a.index].stiffness, c + self.specs[a.index].damping));
        let spring = (!self.grasps.is_empty()).then_some((k, c));
        let (hand, point) = (self.hand, self.hand_local);
        // What the held objects weigh at the hand, for a controller to anticipate (model axes).
        let rotation = inverse.to_rotation_matrix();
        let payload: nalgebra::Matrix3<f64> =
            self.grasps.iter().map(|a| rotation.matrix() * scene.apparent_mass(&a.anchor) * rotation.matrix().transpose()).sum();
        let grasp_load = ExternalLoad { body: hand, point, force: inverse * held, torque: Vector3::zeros(), frame: LoadFrame::World, spring, payload };
        let other = ExternalLoad {
            body: hand,
            point,
            force: inverse * (on_hand - held),
            torque: inverse * torque,
            frame: LoadFrame::World,
            spring: None,
            payload: nalgebra::Matrix3::zeros(),
        };
        self.sim.set_loads(vec![grasp_load, other])?;

        // Step: the skeleton (the room's follows, [`step_room`]).
        self.sim.integrate()?;
        Ok(())
    }

    /// The person's part of the room's step, after [`Scene::clear_forces`]: the reactions of
    /// the held objects and the hand proxy moved to where the skeleton's hand now is.
    pub fn drive_room(&self, scene: &mut Scene) {
        for grasp in &self.grasps {
            let (point, _) = scene.anchor_state(&grasp.anchor);
            let reaction = -self.held_by(grasp);
            scene.push(grasp.anchor.body, Vector::from(reaction), point);
        }
        if let Some(proxy) = self.proxy {
            let (hand_next, _) = self.hand_world(self.sim.time());
            scene.move_hand(proxy, Vector::from(hand_next));
        }
    }

    /// After the room's step: the contact force on the hand, for the next tick.
    pub fn feel_room(&mut self, scene: &Scene) {
        if let Some(proxy) = self.proxy {
            let (contact, _) = scene.hand_contacts(proxy);
            self.contact_on_hand = Vector3::from(contact);
        }
    }

    /// What a grasp's object applies to the hand: its spring, plus the support it gives.
    fn held_by(&self, grasp: &ActiveGrasp) -> Vector3<f64> {
        let s = &self.loaded.scenario;
        let supports = s.support.as_ref().is_some_and(|sp| sp.object == self.specs[grasp.index].object);
        grasp.force_on_hand + if supports { self.support_force } else { Vector3::zeros() }
    }

    /// The hand's grasp point (its centre of mass) and its velocity in the room at time `t`
    /// (m, m/s; world), the trunk placed by `person.thorax`.
    pub fn hand_world(&self, t: f64) -> (Vector3<f64>, Vector3<f64>) {
        let (thorax, thorax_velocity) = thorax_at(&self.loaded.scenario.person.thorax, t);
        let state = self.sim.kinematic_state();
        let pose = state.poses[self.hand];
        let point = (pose * Point3::from(self.hand_local)).coords;
        let mut velocity = Vector3::zeros();
        for (j, twist) in state.twists(self.hand).iter().enumerate() {
            velocity += twist.point_rate(&point, &pose.translation.vector) * self.sim.speeds()[j];
        }
        (Vector3::from(thorax) + self.heading * point, Vector3::from(thorax_velocity) + self.heading * velocity)
    }

    /// The sensors' inputs now, in `scene` (see [`crate::sensors`]).
    pub fn sensor_frame<'a>(&'a self, scene: &'a Scene) -> SensorFrame<'a> {
        let s = &self.loaded.scenario;
        let now = self.sim.time();
        SensorFrame {
            scene,
            grasps: self.grasps.iter().map(|a| (self.specs[a.index].object.as_str(), self.held_by(a))).collect(),
            contact: self.contact_on_hand,
            thorax: Vector3::from(thorax_at(&s.person.thorax, now).0),
            weight: self.weight,
            support_progress: s.support.as_ref().map(|sp| support::progress(now, sp.start, sp.end)),
            hand_load: self.load.force,
        }
    }

    /// The anchor on `object` while the hand holds it.
    pub fn held_anchor(&self, object: &str) -> Option<Anchor> {
        self.grasps.iter().find(|a| self.specs[a.index].object == object).map(|a| a.anchor)
    }

    /// The force the hand applies to `object` through its grasp (N, world; zero when not held):
    /// what a load cell in the handle reads.
    pub fn force_on(&self, object: &str) -> Vector3<f64> {
        -self.grasps.iter().filter(|a| self.specs[a.index].object == object).map(|a| self.held_by(a)).sum::<Vector3<f64>>()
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

    /// Warnings so far (grasps that could not form or broke), in order.
    pub fn warnings(&self) -> &[String] {
        &self.warnings
    }

    /// The engine.
    pub fn simulation(&self) -> &Simulation {
        &self.sim
    }

    /// The engine, to change between ticks (locks, options).
    pub fn simulation_mut(&mut self) -> &mut Simulation {
        &mut self.sim
    }

    /// The scenario the person comes from.
    pub fn scenario(&self) -> &LoadedScenario {
        &self.loaded
    }

    /// The muscles the scenario holds at zero excitation (`relaxed_muscles`), by index.
    pub fn relaxed_muscles(&self) -> &[usize] {
        &self.relaxed
    }

    /// The hand's body index and its grasp point in the body's frame (m).
    pub fn hand(&self) -> (usize, Vector3<f64>) {
        (self.hand, self.hand_local)
    }
}

/// The room's part of Step, once per tick after every person's [`Person::act`]: the room's
/// forces cleared, each person's reactions and hand proxy, the robots' targets whose time has
/// come, rapier's step, and each person's contacts read.
pub fn step_room(scene: &mut Scene, people: &mut [&mut Person]) -> Result<(), LabError> {
    scene.clear_forces();
    for person in people.iter() {
        person.drive_room(scene);
    }
    let now = scene.time() + scene.world.integration_parameters.dt;
    scene.apply_robot_targets(now)?;
    scene.step();
    for person in people.iter_mut() {
        person.feel_room(scene);
    }
    Ok(())
}
