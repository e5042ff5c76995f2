//! Robots and furniture from URDF (urdf-rs) as rapier bodies and joints, with a small control
//! interface: each movable joint takes a position or a velocity target.
//!
//! Each link becomes a dynamic body with the link's inertial properties (a link without mass
//! gets 1 g, so rapier can move it) and a collider per `<collision>` (box, cylinder, sphere,
//! capsule; meshes are skipped with a warning); links attached by joints do not collide with
//! each other. The root link is a fixed body at the robot's placement (a mobile base is a
//! driven joint from it, as the RT-1's `drive`). Joints: `fixed`
//! → fixed joint; `revolute`/`continuous` → revolute joint (limits for revolute); `prismatic`
//! → prismatic joint with limits. Every movable joint carries a motor driven by its target:
//! a position target is a stiff spring-damper towards it, a velocity target a damper towards
//! the speed, both capped by the URDF `effort` (or 1000 N / N m when 0). URDF rotations are
//! fixed-axis roll-pitch-yaw, `R = Rz(yaw)·Ry(pitch)·Rx(roll)`.

use crate::scenario::JointTarget;
use rapier3d_f64::prelude::*;
use std::collections::BTreeMap;

/// A robot in the scene.
pub struct LoadedRobot {
    /// Name in the scenario.
    pub name: String,
    /// Each link's body.
    pub links: BTreeMap<String, RigidBodyHandle>,
    /// Each movable joint: its rapier joint, the axis kind, and its effort limit.
    pub joints: BTreeMap<String, RobotJoint>,
    /// Things skipped while loading (meshes).
    pub warnings: Vec<String>,
}

/// A movable joint of a robot.
pub struct RobotJoint {
    /// The rapier joint.
    pub handle: ImpulseJointHandle,
    /// The driven axis.
    pub axis: JointAxis,
    /// Motor force or torque limit (N or N m).
    pub effort: f64,
    /// The last target given.
    pub target: Option<JointTarget>,
}

fn pose_of(origin: &urdf_rs::Pose) -> Pose {
    let [r, p, y] = origin.rpy.0;
    let rotation = Rotation::from_rotation_z(y) * Rotation::from_rotation_y(p) * Rotation::from_rotation_x(r);
    Pose::from_parts(Vector::new(origin.xyz[0], origin.xyz[1], origin.xyz[2]), rotation)
}

fn collider_of(geometry: &urdf_rs::Geometry) -> Option<ColliderBuilder> {
    // URDF cylinders and capsules run along local z; rapier's along y.
    let along_z = Pose::from_rotation(Rotation::from_rotation_x(std::f64::consts::FRAC_PI_2));
    match geometry {
        urdf_rs::Geometry::Box { size } => Some(ColliderBuilder::cuboid(size[0] / 2.0, size[1] / 2.0, size[2] / 2.0)),
        urdf_rs::Geometry::Sphere { radius } => Some(ColliderBuilder::ball(*radius)),
        urdf_rs::Geometry::Cylinder { radius, length } => Some(ColliderBuilder::cylinder(length / 2.0, *radius).position(along_z)),
        urdf_rs::Geometry::Capsule { radius, length } => Some(ColliderBuilder::capsule_y(length / 2.0, *radius).position(along_z)),
        urdf_rs::Geometry::Mesh { .. } => None,
    }
}

/// Loads `robot` into `world` with its root link at `placement`.
pub fn load(world: &mut PhysicsWorld, name: &str, robot: &urdf_rs::Robot, placement: Pose) -> Result<LoadedRobot, String> {
    let children: std::collections::BTreeSet<&str> = robot.joints.iter().map(|j| j.child.link.as_str()).collect();
    let roots: Vec<&urdf_rs::Link> = robot.links.iter().filter(|l| !children.contains(l.name.as_str())).collect();
    let [root] = roots[..] else {
        return Err(format!("robot `{name}` must have exactly one root link, has {}", roots.len()));
    };
    // Link poses at zero joint values, from the root down.
    let mut poses: BTreeMap<String, Pose> = BTreeMap::from([(root.name.clone(), placement)]);
    let mut pending: Vec<&urdf_rs::Joint> = robot.joints.iter().collect();
    while !pending.is_empty() {
        let before = pending.len();
        pending.retain(|j| match poses.get(&j.parent.link).copied() {
            Some(parent) => {
                poses.insert(j.child.link.clone(), parent * pose_of(&j.origin));
                false
            }
            None => true,
        });
        if pending.len() == before {
            return Err(format!("robot `{name}`: joint `{}` hangs from a link that is not connected to the root", pending[0].name));
        }
    }
    let mut loaded = LoadedRobot { name: name.to_string(), links: BTreeMap::new(), joints: BTreeMap::new(), warnings: Vec::new() };
    for link in &robot.links {
        let pose = poses[&link.name];
        let inertial = &link.inertial;
        let mass = if inertial.mass.value > 0.0 { inertial.mass.value } else { 1e-3 };
        let i = &inertial.inertia;
        let tensor = Matrix::from_cols(Vector::new(i.ixx, i.ixy, i.ixz), Vector::new(i.ixy, i.iyy, i.iyz), Vector::new(i.ixz, i.iyz, i.izz));
        let frame = pose_of(&inertial.origin);
        let rotation = Matrix::from_quat(frame.rotation);
        let mut tensor = rotation * tensor * rotation.transpose();
        if tensor.determinant() <= 0.0 {
            tensor = Matrix::from_diagonal(Vector::splat(mass * 1e-4)); // no inertia given: a small sphere's
        }
        let properties = MassProperties::with_inertia_matrix(frame.translation, mass, tensor);
        // The root is the robot's fixed frame in the room (a fixed body: welding a light link to
        // the world by a joint leaves the impulse solver a mass ratio it cannot hold).
        let builder = if link.name == root.name { RigidBodyBuilder::fixed() } else { RigidBodyBuilder::dynamic() };
        let body = builder.pose(pose).additional_mass_properties(properties).build();
        let handle = world.insert_body(body);
        for collision in &link.collision {
            match collider_of(&collision.geometry) {
                Some(builder) => {
                    let local = pose_of(&collision.origin);
                    let offset = builder.position;
                    world.insert_collider(builder.position(local * offset).density(0.0).friction(0.8).build(), Some(handle));
                }
                None => loaded.warnings.push(format!("robot `{name}` link `{}`: mesh collision skipped", link.name)),
            }
        }
        loaded.links.insert(link.name.clone(), handle);
    }
    for joint in &robot.joints {
        let (parent, child) = (loaded.links[&joint.parent.link], loaded.links[&joint.child.link]);
        let frame1 = pose_of(&joint.origin);
        let axis = Vector::new(joint.axis.xyz[0], joint.axis.xyz[1], joint.axis.xyz[2]).normalize_or(Vector::X);
        let effort = if joint.limit.effort > 0.0 { joint.limit.effort } else { 1000.0 };
        let (data, driven): (GenericJoint, Option<JointAxis>) = match joint.joint_type {
            urdf_rs::JointType::Fixed => (FixedJointBuilder::new().local_frame1(frame1).contacts_enabled(false).build().into(), None),
            urdf_rs::JointType::Revolute | urdf_rs::JointType::Continuous => {
                let mut builder = RevoluteJointBuilder::new(axis).contacts_enabled(false);
                if joint.joint_type == urdf_rs::JointType::Revolute {
                    builder = builder.limits([joint.limit.lower, joint.limit.upper]);
                }
                let mut data: GenericJoint = builder.build().into();
                data.local_frame1 = frame1 * data.local_frame1;
                (data, Some(JointAxis::AngX))
            }
            urdf_rs::JointType::Prismatic => {
                let builder = PrismaticJointBuilder::new(axis).limits([joint.limit.lower, joint.limit.upper]).contacts_enabled(false);
                let mut data: GenericJoint = builder.build().into();
                data.local_frame1 = frame1 * data.local_frame1;
                (data, Some(JointAxis::LinX))
            }
            ref other => return Err(format!("robot `{name}` joint `{}`: type {other:?} is not supported", joint.name)),
        };
        let handle = world.insert_impulse_joint(parent, child, data);
        if let Some(axis) = driven {
            loaded.joints.insert(joint.name.clone(), RobotJoint { handle, axis, effort, target: None });
        }
    }
    Ok(loaded)
}

impl LoadedRobot {
    /// Sets a joint's target (`Err` names an unknown joint).
    pub fn set_target(&mut self, world: &mut PhysicsWorld, joint: &str, target: JointTarget) -> Result<(), String> {
        let Some(j) = self.joints.get_mut(joint) else {
            return Err(format!(
                "robot `{}` has no movable joint `{joint}` (it has: {})",
                self.name,
                self.joints.keys().cloned().collect::<Vec<_>>().join(", ")
            ));
        };
        j.target = Some(target);
        let Some(data) = world.impulse_joints.get_mut(j.handle, true) else {
            return Err(format!("robot `{}` joint `{joint}` is gone from the world", self.name));
        };
        let data = &mut data.data;
        match target {
            JointTarget::Position(value) => data.set_motor(j.axis, value, 0.0, 2.0e4, 2.0e3),
            JointTarget::Velocity(speed) => data.set_motor_velocity(j.axis, speed, 1.0e4),
        };
        data.set_motor_max_force(j.axis, j.effort);
        Ok(())
    }
}
