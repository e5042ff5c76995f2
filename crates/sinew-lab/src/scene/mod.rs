//! The room as a rapier world: floor, doors, beds, robots, barbells, and the hand's proxy body
//! that touches them.
//!
//! The skeleton itself is integrated by sinew's engine; rapier holds only the environment. The
//! hand enters the room as a kinematic ball moved to the skeleton's hand every tick, so rapier
//! objects collide with it; what rapier's contacts push on it, and what the grasps pull, go back
//! to the skeleton as external loads (see [`crate::runner`]).

mod objects;

use crate::scenario::{LoadedScenario, Object, RobotTarget};
use crate::urdf::LoadedRobot;
use crate::LabError;
use rapier3d_f64::prelude::*;

/// Radius of the hand's contact ball (m): a closed adult hand.
pub const HAND_RADIUS: f64 = 0.045;

/// A sliding door in the scene.
pub struct DoorBody {
    /// Name.
    pub name: String,
    /// The panel.
    pub panel: RigidBodyHandle,
    /// The fixed frame it slides in.
    pub frame: RigidBodyHandle,
    /// Its prismatic joint to the frame.
    pub joint: ImpulseJointHandle,
    /// Opening direction (world).
    pub axis: Vector,
    /// Panel centre when closed (world).
    pub closed: Vector,
    /// Travel (m).
    pub travel: f64,
    /// Sliding friction (N).
    pub friction: f64,
    /// Latch holding force (N), while latched.
    pub latch: f64,
    /// Whether the latch still holds.
    pub latched: bool,
    /// The handle in the panel's frame (`None`: placed at the first grasp).
    pub handle: Option<Vector>,
}

impl DoorBody {
    /// How far the door has opened (m).
    pub fn opening(&self, world: &PhysicsWorld) -> f64 {
        (world.bodies[self.panel].translation() - self.closed).dot(self.axis)
    }

    /// How fast the door opens (m/s; negative while it closes).
    pub fn speed(&self, world: &PhysicsWorld) -> f64 {
        world.bodies[self.panel].linvel().dot(self.axis)
    }

    /// The panel's centre (m, world) and its half extents along the world axes (m).
    pub fn panel_box(&self, world: &PhysicsWorld) -> (Vector, Vector) {
        let body = &world.bodies[self.panel];
        let half = body
            .colliders()
            .first()
            .and_then(|&c| world.colliders.get(c))
            .and_then(|c| c.shape().as_cuboid())
            .map_or(Vector::ZERO, |cuboid| cuboid.half_extents);
        (body.translation(), half)
    }
}

/// A barbell in the scene.
pub struct BarbellBody {
    /// Name.
    pub name: String,
    /// Its body.
    pub body: RigidBodyHandle,
}

/// A robot in the scene.
pub struct RobotBody {
    /// Name.
    pub name: String,
    /// Its links and joints.
    pub robot: LoadedRobot,
    /// The link the hand holds or touches.
    pub handle_link: Option<String>,
}

/// The room.
pub struct Scene {
    /// rapier's world.
    pub world: PhysicsWorld,
    /// The first hand's kinematic proxy (more people, more proxies: [`Scene::claim_hand`]).
    pub hand: RigidBodyHandle,
    /// Its ball collider.
    pub hand_collider: ColliderHandle,
    /// Whether a person holds the first hand's proxy.
    hand_claimed: bool,
    /// Doors.
    pub doors: Vec<DoorBody>,
    /// Barbells.
    pub barbells: Vec<BarbellBody>,
    /// Robots.
    pub robots: Vec<RobotBody>,
    /// Beds.
    pub beds: Vec<BedBody>,
    /// Every object in the room, in the order they were added.
    pub objects: Vec<Object>,
    /// Robot joint targets, each applied once its time comes.
    targets: Vec<PendingTarget>,
    /// Simulated time (s).
    time: f64,
    /// Warnings from loading (URDF meshes skipped and the like).
    pub warnings: Vec<String>,
}

/// A bed in the scene: one static box up to the sitting height.
pub struct BedBody {
    /// Name.
    pub name: String,
    /// Its collider (no body: static).
    pub collider: ColliderHandle,
    /// Height of the sitting surface (m).
    pub height: f64,
}

/// A robot joint target waiting for its time.
struct PendingTarget {
    target: RobotTarget,
    /// The scenario file and the target's index in it, to name it in an error.
    origin: (String, usize),
    applied: bool,
}

/// A hand's kinematic proxy in the room: a ball moved to the person's hand every tick, so
/// rapier's objects collide with it.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct HandProxy {
    /// The kinematic body.
    pub body: RigidBodyHandle,
    /// Its ball collider.
    pub collider: ColliderHandle,
}

/// The hand's collision groups: it touches robots, beds and the floor, not door panels (it
/// holds their handles, which stand off the panel) nor barbells (held).
fn hand_groups() -> InteractionGroups {
    InteractionGroups::new(Group::GROUP_1, Group::ALL ^ Group::GROUP_2, InteractionTestMode::And)
}

fn insert_hand(world: &mut PhysicsWorld, hand: Vector) -> HandProxy {
    let body = world.insert_body(RigidBodyBuilder::kinematic_position_based().translation(hand).build());
    let collider = world.insert_collider(ColliderBuilder::ball(HAND_RADIUS).friction(1.0).collision_groups(hand_groups()).build(), Some(body));
    HandProxy { body, collider }
}

/// A point on an object that the hand can hold: its body and the point in the body's frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Anchor {
    /// The body.
    pub body: RigidBodyHandle,
    /// The point, body frame (m).
    pub local: Vector,
}

impl Scene {
    /// Builds the room of `loaded`, with the hand proxy at `hand` (world): [`Scene::empty`],
    /// then [`Scene::add_object`] for each of the scenario's objects in order, and its robot
    /// targets.
    pub fn new(loaded: &LoadedScenario, hand: Vector, dt: f64) -> Result<Scene, LabError> {
        let mut scene = Scene::empty(hand, dt);
        for object in &loaded.scenario.objects {
            scene.add_object(object, loaded)?;
        }
        scene.add_robot_targets(&loaded.scenario.robot_targets, &loaded.file);
        Ok(scene)
    }

    /// A room with nothing but the floor (its top face at `y = 0`) and the first hand's proxy
    /// at `hand` (world), stepped every `dt` seconds.
    pub fn empty(hand: Vector, dt: f64) -> Scene {
        let mut world = PhysicsWorld::new();
        world.integration_parameters.dt = dt;
        world.gravity = Vector::new(0.0, -9.81, 0.0);
        world.insert_collider(ColliderBuilder::cuboid(20.0, 0.05, 20.0).translation(Vector::new(0.0, -0.05, 0.0)).friction(0.8).build(), None);
        let proxy = insert_hand(&mut world, hand);
        Scene {
            world,
            hand: proxy.body,
            hand_collider: proxy.collider,
            hand_claimed: false,
            doors: Vec::new(),
            barbells: Vec::new(),
            robots: Vec::new(),
            beds: Vec::new(),
            objects: Vec::new(),
            targets: Vec::new(),
            time: 0.0,
            warnings: Vec::new(),
        }
    }

    /// A hand proxy for a person entering the room with the hand at `hand` (world): the first
    /// hand's (left where it is) for the first person, a new one for each person after.
    pub fn claim_hand(&mut self, hand: Vector) -> HandProxy {
        if !self.hand_claimed {
            self.hand_claimed = true;
            return HandProxy { body: self.hand, collider: self.hand_collider };
        }
        insert_hand(&mut self.world, hand)
    }

    /// The first hand's proxy.
    pub fn first_hand(&self) -> HandProxy {
        HandProxy { body: self.hand, collider: self.hand_collider }
    }

    /// The simulated time of the room (s): its steps times `dt`.
    pub fn time(&self) -> f64 {
        self.time
    }

    /// Where the hand can hold object `name`, with the hand at `hand` (world): a door's handle
    /// (placed at the hand when the scenario leaves it open), a barbell's centre, a robot's
    /// handle link at the point the hand is at.
    pub fn anchor(&mut self, name: &str, hand: Vector) -> Option<Anchor> {
        if let Some(door) = self.doors.iter_mut().find(|d| d.name == name) {
            let body = &self.world.bodies[door.panel];
            let local = *door.handle.get_or_insert_with(|| body.position().inverse_transform_point(hand));
            return Some(Anchor { body: door.panel, local });
        }
        if let Some(bar) = self.barbells.iter().find(|b| b.name == name) {
            return Some(Anchor { body: bar.body, local: Vector::ZERO });
        }
        let robot = self.robots.iter().find(|r| r.name == name)?;
        let link = robot.handle_link.as_ref().and_then(|l| robot.robot.links.get(l)).copied()?;
        let point = self.closest_on_body(link, hand);
        let local = self.world.bodies[link].position().inverse_transform_point(point);
        Some(Anchor { body: link, local })
    }

    /// The point of `body`'s colliders closest to `point` (world); the body's origin if it has
    /// none.
    pub fn closest_on_body(&self, body: RigidBodyHandle, point: Vector) -> Vector {
        let Some(b) = self.world.bodies.get(body) else { return point };
        let mut best = (f64::INFINITY, b.translation());
        for &c in b.colliders() {
            let collider = &self.world.colliders[c];
            let projection = collider.shape().project_point(collider.position(), point, true);
            let distance = (projection.point - point).length();
            if distance < best.0 {
                best = (distance, projection.point);
            }
        }
        best.1
    }

    /// Where the hand would hold object `name` if it closed now at `hand` (world), without
    /// placing anything: a door's handle (if placed), a barbell's centre, the closest point of a
    /// robot's handle link.
    pub fn grasp_point(&self, name: &str, hand: Vector) -> Option<Vector> {
        if let Some(door) = self.doors.iter().find(|d| d.name == name) {
            return door.handle.map(|local| self.world.bodies[door.panel].position().transform_point(local));
        }
        if let Some(bar) = self.barbells.iter().find(|b| b.name == name) {
            return Some(self.world.bodies[bar.body].translation());
        }
        let robot = self.robots.iter().find(|r| r.name == name)?;
        let link = robot.handle_link.as_ref().and_then(|l| robot.robot.links.get(l)).copied()?;
        Some(self.closest_on_body(link, hand))
    }

    /// Where a hand holding `anchor` may take it: for a door's handle, the point of the handle's
    /// rail nearest `wanted` (world), within the door's travel; `None` for objects free to move
    /// with the hand or held still (barbells, robots), whose held point is where they are.
    pub fn along_rail(&self, anchor: &Anchor, wanted: Vector) -> Option<Vector> {
        let door = self.doors.iter().find(|d| d.panel == anchor.body)?;
        let (now, _) = self.anchor_state(anchor);
        let opening = door.opening(&self.world);
        let slide = (wanted - now).dot(door.axis).clamp(-opening, door.travel - opening);
        Some(now + door.axis * slide)
    }

    /// World position and velocity of an anchor.
    /// The apparent mass (kg, world axes) of `anchor`'s body felt at the anchor, for a
    /// controller to anticipate: a free body's `m·I` (its rotation left out). Nothing for a
    /// fixed or kinematic body (a robot's driven links, the bed) and nothing for a door: with
    /// its mass along the rail anticipated (`m·e·eᵀ`), computed muscle control lost the arm in
    /// the door scenarios (shoulder_rot 33° → 59° RMS), so a door's inertia is left to the
    /// feedback, its force taken from the last tick.
    pub fn apparent_mass(&self, anchor: &Anchor) -> nalgebra::Matrix3<f64> {
        let Some(body) = self.world.bodies.get(anchor.body) else { return nalgebra::Matrix3::zeros() };
        if !body.is_dynamic() || self.doors.iter().any(|d| d.panel == anchor.body) {
            return nalgebra::Matrix3::zeros();
        }
        nalgebra::Matrix3::identity() * body.mass()
    }

    /// Where `anchor` is and how fast it moves (m, m/s; world).
    /// An anchor whose body has left the room ([`Scene::remove_object`]) stays where it was
    /// last held, still: `(anchor.local, 0)` (a person breaks such grasps before the next tick).
    pub fn anchor_state(&self, anchor: &Anchor) -> (Vector, Vector) {
        let Some(body) = self.world.bodies.get(anchor.body) else { return (anchor.local, Vector::ZERO) };
        let point = body.position().transform_point(anchor.local);
        (point, body.velocity_at_point(point))
    }

    /// Clears the user forces of every body (rapier keeps them until cleared; both force and
    /// torque must go, DESIGN.md).
    pub fn clear_forces(&mut self) {
        for (_, body) in self.world.bodies.iter_mut() {
            body.reset_forces(false);
            body.reset_torques(false);
        }
    }

    /// Applies `force` (N, world) at `point` (world) to `body`.
    pub fn push(&mut self, body: RigidBodyHandle, force: Vector, point: Vector) {
        if let Some(b) = self.world.bodies.get_mut(body) {
            b.add_force_at_point(force, point, true);
        }
    }

    /// Lets `hand` touch objects (`true`) or not (while it holds one, the grasp spring alone
    /// carries the forces between them).
    pub fn set_hand_contacts(&mut self, hand: HandProxy, on: bool) {
        let groups = if on { hand_groups() } else { InteractionGroups::none() };
        if let Some(c) = self.world.colliders.get_mut(hand.collider) {
            c.set_collision_groups(groups);
        }
    }

    /// Puts `hand` at `position` at once (before the run starts).
    pub fn teleport_hand(&mut self, hand: HandProxy, position: Vector) {
        if let Some(b) = self.world.bodies.get_mut(hand.body) {
            b.set_translation(position, true);
        }
    }

    /// Moves `hand` to `position` by the next step.
    pub fn move_hand(&mut self, hand: HandProxy, position: Vector) {
        if let Some(b) = self.world.bodies.get_mut(hand.body) {
            b.set_next_kinematic_translation(position);
        }
    }

    /// One rapier step; doors' latches and friction are updated first.
    pub fn step(&mut self) {
        for door in &mut self.doors {
            if door.latched && door.opening(&self.world) > 0.005 {
                door.latched = false;
            }
            let hold = door.friction + if door.latched { door.latch } else { 0.0 };
            if let Some(joint) = self.world.impulse_joints.get_mut(door.joint, false) {
                joint.data.set_motor_max_force(JointAxis::LinX, hold);
            }
        }
        self.world.step();
        self.time += self.world.integration_parameters.dt;
    }

    /// The total contact force (N, world) that rapier's bodies push on `hand` with in the
    /// last step, and on which bodies (with the reaction each felt).
    pub fn hand_contacts(&self, hand: HandProxy) -> (Vector, Vec<(RigidBodyHandle, Vector, Vector)>) {
        let dt = self.world.integration_parameters.dt;
        let mut total = Vector::ZERO;
        let mut reactions = Vec::new();
        for pair in self.world.narrow_phase.contact_pairs_with(hand.collider) {
            if !pair.has_any_active_contact() {
                continue;
            }
            // The impulse acts on collider2 along the normal from collider1 to collider2.
            let on_second = pair.total_impulse() / dt;
            let (on_hand, other) = if pair.collider1 == hand.collider { (-on_second, pair.collider2) } else { (on_second, pair.collider1) };
            total += on_hand;
            if let Some(body) = self.world.colliders.get(other).and_then(|c| c.parent()) {
                // Where the ball meets the body: the push on the hand points away from it.
                let centre = self.world.bodies.get(hand.body).map_or(Vector::ZERO, |b| b.translation());
                let point = centre - on_hand.normalize_or_zero() * HAND_RADIUS;
                reactions.push((body, -on_hand, point));
            }
        }
        (total, reactions)
    }
}
