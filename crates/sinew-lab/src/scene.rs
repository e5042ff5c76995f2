//! The room as a rapier world: floor, doors, beds, robots, barbells, and the hand's proxy body
//! that touches them.
//!
//! The skeleton itself is integrated by sinew's engine; rapier holds only the environment. The
//! hand enters the room as a kinematic ball moved to the skeleton's hand every tick, so rapier
//! objects collide with it; what rapier's contacts push on it, and what the grasps pull, go back
//! to the skeleton as external loads (see [`crate::runner`]).

use crate::scenario::{LoadedScenario, Object};
use crate::urdf::{self, LoadedRobot};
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
        let half = body.colliders().first().and_then(|&c| world.colliders.get(c)).and_then(|c| c.shape().as_cuboid()).map_or(Vector::ZERO, |cuboid| cuboid.half_extents);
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
    /// The hand's kinematic proxy.
    pub hand: RigidBodyHandle,
    /// Its ball collider.
    pub hand_collider: ColliderHandle,
    /// Doors.
    pub doors: Vec<DoorBody>,
    /// Barbells.
    pub barbells: Vec<BarbellBody>,
    /// Robots.
    pub robots: Vec<RobotBody>,
    /// Warnings from loading (URDF meshes skipped and the like).
    pub warnings: Vec<String>,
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
    /// Builds the room of `loaded`, with the hand proxy at `hand` (world).
    pub fn new(loaded: &LoadedScenario, hand: Vector, dt: f64) -> Result<Scene, LabError> {
        let mut world = PhysicsWorld::new();
        world.integration_parameters.dt = dt;
        world.gravity = Vector::new(0.0, -9.81, 0.0);
        // The floor: its top face at y = 0.
        world.insert_collider(ColliderBuilder::cuboid(20.0, 0.05, 20.0).translation(Vector::new(0.0, -0.05, 0.0)).friction(0.8).build(), None);
        let hand_body = world.insert_body(RigidBodyBuilder::kinematic_position_based().translation(hand).build());
        // The hand touches robots, beds and the floor, not door panels (it holds their handles,
        // which stand off the panel) nor barbells (held).
        let hand_groups = InteractionGroups::new(Group::GROUP_1, Group::ALL ^ Group::GROUP_2, InteractionTestMode::And);
        let hand_collider = world.insert_collider(ColliderBuilder::ball(HAND_RADIUS).friction(1.0).collision_groups(hand_groups).build(), Some(hand_body));
        let mut scene = Scene { world, hand: hand_body, hand_collider, doors: Vec::new(), barbells: Vec::new(), robots: Vec::new(), warnings: Vec::new() };
        for object in &loaded.scenario.objects {
            match object {
                Object::Door(d) => {
                    let axis = Vector::from(d.axis).normalize();
                    let closed = Vector::from(d.position);
                    let frame = scene.world.insert_body(RigidBodyBuilder::fixed().translation(closed).build());
                    // The panel: 2 m tall, the width along the opening direction, 4 cm thick.
                    let panel = scene.world.insert_body(RigidBodyBuilder::dynamic().translation(closed).build());
                    let half = Vector::new(0.02, 1.0, 0.02) + axis.abs() * (d.width / 2.0 - 0.02);
                    let panel_groups = InteractionGroups::new(Group::GROUP_2, Group::ALL ^ Group::GROUP_1, InteractionTestMode::And);
                    let collider = ColliderBuilder::cuboid(half.x, half.y, half.z).mass(d.mass).friction(0.5).collision_groups(panel_groups);
                    scene.world.insert_collider(collider.build(), Some(panel));
                    let joint = PrismaticJointBuilder::new(axis)
                        .limits([0.0, d.travel])
                        .motor_velocity(0.0, 0.0)
                        .motor_max_force(d.friction + d.latch)
                        .contacts_enabled(false);
                    let joint = scene.world.insert_impulse_joint(frame, panel, joint);
                    let handle = d.handle.map(|h| Vector::from(h) - closed);
                    scene.doors.push(DoorBody {
                        name: d.name.clone(),
                        panel,
                        joint,
                        axis,
                        closed,
                        travel: d.travel,
                        friction: d.friction,
                        latch: d.latch,
                        latched: d.latch > 0.0,
                        handle,
                    });
                }
                Object::Bed(b) => {
                    // Frame and mattress as one box up to the sitting height (a static body).
                    let half = Vector::new(b.size[0] / 2.0, (b.height / 2.0).max(0.005), b.size[1] / 2.0);
                    let centre = Vector::new(b.position[0], half.y, b.position[2]);
                    scene.world.insert_collider(ColliderBuilder::cuboid(half.x, half.y, half.z).translation(centre).friction(0.9).build(), None);
                }
                Object::Robot(r) => {
                    let path = loaded.resolve(&r.urdf);
                    let description = urdf_rs::read_file(&path).map_err(|e| loaded.invalid(format!("objects ({}).urdf", r.name), format!("{}: {e}", path.display())))?;
                    let placement = Pose::from_parts(Vector::from(r.position), Rotation::from_rotation_y(r.heading_deg.to_radians()));
                    let robot = urdf::load(&mut scene.world, &r.name, &description, placement).map_err(|e| loaded.invalid(format!("objects ({}).urdf", r.name), e))?;
                    if let Some(link) = &r.handle_link {
                        if !robot.links.contains_key(link) {
                            return Err(loaded.invalid(format!("objects ({}).handle_link", r.name), format!("the URDF has no link `{link}`")).into());
                        }
                    }
                    scene.warnings.extend(robot.warnings.iter().cloned());
                    scene.robots.push(RobotBody { name: r.name.clone(), robot, handle_link: r.handle_link.clone() });
                }
                Object::Barbell(b) => {
                    // A 1.2 m bar (the plates' mass spread along it), centred in the hand, along z.
                    let body = scene.world.insert_body(RigidBodyBuilder::dynamic().translation(hand).build());
                    let along_z = Pose::from_rotation(Rotation::from_rotation_x(std::f64::consts::FRAC_PI_2));
                    let collider = ColliderBuilder::cylinder(0.6, 0.014).position(along_z).mass(b.mass).collision_groups(InteractionGroups::none());
                    scene.world.insert_collider(collider.build(), Some(body));
                    scene.barbells.push(BarbellBody { name: b.name.clone(), body });
                }
                Object::FloorMat(_) => {} // a sensor of the person's weight: see crate::sensors
            }
        }
        Ok(scene)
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
        let body = &self.world.bodies[anchor.body];
        if !body.is_dynamic() || self.doors.iter().any(|d| d.panel == anchor.body) {
            return nalgebra::Matrix3::zeros();
        }
        nalgebra::Matrix3::identity() * body.mass()
    }

    /// Where `anchor` is and how fast it moves (m, m/s; world).
    pub fn anchor_state(&self, anchor: &Anchor) -> (Vector, Vector) {
        let body = &self.world.bodies[anchor.body];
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

    /// Lets the hand touch objects (`true`) or not (while it holds one, the grasp spring alone
    /// carries the forces between them).
    pub fn set_hand_contacts(&mut self, on: bool) {
        let groups = if on { InteractionGroups::new(Group::GROUP_1, Group::ALL ^ Group::GROUP_2, InteractionTestMode::And) } else { InteractionGroups::none() };
        if let Some(c) = self.world.colliders.get_mut(self.hand_collider) {
            c.set_collision_groups(groups);
        }
    }

    /// Puts the hand proxy at `position` at once (before the run starts).
    pub fn teleport_hand(&mut self, position: Vector) {
        if let Some(b) = self.world.bodies.get_mut(self.hand) {
            b.set_translation(position, true);
        }
    }

    /// Moves the hand proxy to `position` by the next step.
    pub fn move_hand(&mut self, position: Vector) {
        if let Some(b) = self.world.bodies.get_mut(self.hand) {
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
    }

    /// The total contact force (N, world) that rapier's bodies push on the hand with in the
    /// last step, and on which bodies (with the reaction each felt).
    pub fn hand_contacts(&self) -> (Vector, Vec<(RigidBodyHandle, Vector, Vector)>) {
        let dt = self.world.integration_parameters.dt;
        let mut total = Vector::ZERO;
        let mut reactions = Vec::new();
        for pair in self.world.narrow_phase.contact_pairs_with(self.hand_collider) {
            if !pair.has_any_active_contact() {
                continue;
            }
            // The impulse acts on collider2 along the normal from collider1 to collider2.
            let on_second = pair.total_impulse() / dt;
            let (on_hand, other) = if pair.collider1 == self.hand_collider { (-on_second, pair.collider2) } else { (on_second, pair.collider1) };
            total += on_hand;
            if let Some(body) = self.world.colliders.get(other).and_then(|c| c.parent()) {
                // Where the ball meets the body: the push on the hand points away from it.
                let centre = self.world.bodies[self.hand].translation();
                let point = centre - on_hand.normalize_or_zero() * HAND_RADIUS;
                reactions.push((body, -on_hand, point));
            }
        }
        (total, reactions)
    }
}
