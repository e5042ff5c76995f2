//! Room objects entering and leaving the room one at a time, and the robots' joint targets.

use super::{BarbellBody, BedBody, DoorBody, PendingTarget, RobotBody, Scene};
use crate::scenario::{LoadedScenario, Object, RobotTarget, ScenarioError};
use crate::urdf;
use crate::LabError;
use rapier3d_f64::prelude::*;

impl Scene {
    /// Builds `object`'s rapier bodies, colliders and joints in the room; `loaded` is the
    /// scenario that names it (its files are resolved against it, its errors name it). A
    /// barbell is placed at the first hand. An object of a name already in the room is refused.
    pub fn add_object(&mut self, object: &Object, loaded: &LoadedScenario) -> Result<(), LabError> {
        if self.objects.iter().any(|o| o.name() == object.name()) {
            return Err(loaded.invalid(format!("objects ({})", object.name()), "an object of that name is already in the room").into());
        }
        match object {
            Object::Door(d) => {
                let axis = Vector::from(d.axis).normalize();
                let closed = Vector::from(d.position);
                let frame = self.world.insert_body(RigidBodyBuilder::fixed().translation(closed).build());
                // The panel: 2 m tall, the width along the opening direction, 4 cm thick.
                let panel = self.world.insert_body(RigidBodyBuilder::dynamic().translation(closed).build());
                let half = Vector::new(0.02, 1.0, 0.02) + axis.abs() * (d.width / 2.0 - 0.02);
                let panel_groups = InteractionGroups::new(Group::GROUP_2, Group::ALL ^ Group::GROUP_1, InteractionTestMode::And);
                let collider = ColliderBuilder::cuboid(half.x, half.y, half.z).mass(d.mass).friction(0.5).collision_groups(panel_groups);
                self.world.insert_collider(collider.build(), Some(panel));
                let joint = PrismaticJointBuilder::new(axis)
                    .limits([0.0, d.travel])
                    .motor_velocity(0.0, 0.0)
                    .motor_max_force(d.friction + d.latch)
                    .contacts_enabled(false);
                let joint = self.world.insert_impulse_joint(frame, panel, joint);
                let handle = d.handle.map(|h| Vector::from(h) - closed);
                self.doors.push(DoorBody {
                    name: d.name.clone(),
                    panel,
                    frame,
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
                let collider = self.world.insert_collider(ColliderBuilder::cuboid(half.x, half.y, half.z).translation(centre).friction(0.9).build(), None);
                self.beds.push(BedBody { name: b.name.clone(), collider, height: b.height });
            }
            Object::Robot(r) => {
                let path = loaded.resolve(&r.urdf);
                let field = format!("objects ({}).urdf", r.name);
                let description = urdf_rs::read_file(&path).map_err(|e| loaded.invalid(&field, format!("{}: {e}", path.display())))?;
                let placement = Pose::from_parts(Vector::from(r.position), Rotation::from_rotation_y(r.heading_deg.to_radians()));
                let robot = urdf::load(&mut self.world, &r.name, &description, placement).map_err(|e| loaded.invalid(&field, e))?;
                if let Some(link) = r.handle_link.as_ref().filter(|l| !robot.links.contains_key(*l)) {
                    for body in robot.links.values() {
                        self.world.remove_body(*body);
                    }
                    return Err(loaded.invalid(format!("objects ({}).handle_link", r.name), format!("the URDF has no link `{link}`")).into());
                }
                self.warnings.extend(robot.warnings.iter().cloned());
                self.robots.push(RobotBody { name: r.name.clone(), robot, handle_link: r.handle_link.clone() });
            }
            Object::Barbell(b) => {
                // A 1.2 m bar (the plates' mass spread along it), centred in the hand, along z.
                let hand = self.world.bodies.get(self.hand).map_or(Vector::ZERO, |h| h.translation());
                let body = self.world.insert_body(RigidBodyBuilder::dynamic().translation(hand).build());
                let along_z = Pose::from_rotation(Rotation::from_rotation_x(std::f64::consts::FRAC_PI_2));
                let collider = ColliderBuilder::cylinder(0.6, 0.014).position(along_z).mass(b.mass).collision_groups(InteractionGroups::none());
                self.world.insert_collider(collider.build(), Some(body));
                self.barbells.push(BarbellBody { name: b.name.clone(), body });
            }
            Object::FloorMat(_) => {} // a sensor of the person's weight: see crate::sensors
        }
        self.objects.push(object.clone());
        Ok(())
    }

    /// Takes object `name` out of the room with its rapier bodies, colliders and joints;
    /// `false` if the room has no such object. A grasp on it breaks at the holder's next tick
    /// (or at once: [`crate::Person::release_missing`]).
    pub fn remove_object(&mut self, name: &str) -> bool {
        let Some(index) = self.objects.iter().position(|o| o.name() == name) else { return false };
        self.objects.remove(index);
        let mut bodies = Vec::new();
        if let Some(i) = self.doors.iter().position(|d| d.name == name) {
            let door = self.doors.remove(i);
            bodies.extend([door.panel, door.frame]);
        }
        if let Some(i) = self.barbells.iter().position(|b| b.name == name) {
            bodies.push(self.barbells.remove(i).body);
        }
        if let Some(i) = self.robots.iter().position(|r| r.name == name) {
            bodies.extend(self.robots.remove(i).robot.links.into_values());
        }
        if let Some(i) = self.beds.iter().position(|b| b.name == name) {
            let bed = self.beds.remove(i);
            self.world.remove_collider(bed.collider);
        }
        for body in bodies {
            self.world.remove_body(body); // with its colliders and joints
        }
        self.targets.retain(|t| t.target.robot != name);
        true
    }

    /// Robot joint targets to apply when their time comes; `file` names the scenario that
    /// lists them (their index in `targets` names each in an error).
    pub fn add_robot_targets(&mut self, targets: &[RobotTarget], file: &str) {
        self.targets.extend(targets.iter().enumerate().map(|(i, t)| PendingTarget { target: t.clone(), origin: (file.to_string(), i), applied: false }));
    }

    /// Applies every robot target whose time has come by `now` (s), once each.
    pub fn apply_robot_targets(&mut self, now: f64) -> Result<(), LabError> {
        for pending in &mut self.targets {
            if pending.applied || now < pending.target.time {
                continue;
            }
            pending.applied = true;
            let t = &pending.target;
            if let Some(robot) = self.robots.iter_mut().find(|r| r.name == t.robot) {
                robot.robot.set_target(&mut self.world, &t.joint, t.target).map_err(|message| ScenarioError::Invalid {
                    file: pending.origin.0.clone(),
                    field: format!("robot_targets[{}].joint", pending.origin.1),
                    message,
                })?;
            }
        }
        Ok(())
    }
}
