//! Building a [`Layout`]: the bones from the model (its meshes, from the given folders or the
//! embedded MoBL-ARMS copies, where they can be found; capsules between joint centres
//! otherwise) and the room from the rapier scene's colliders.

use crate::snapshot::{BoneShape, Layout, ObjectKind, ObjectShape, Pose, RoomObject, TriangleMesh};
use crate::stl;
use nalgebra::{Isometry3, Point3, Vector3};
use rapier3d_f64::prelude::{ColliderHandle, RigidBodyHandle};
use sinew_lab::scene::Scene;
use sinew_model::Model;
use std::path::{Path, PathBuf};

/// The grid the bone meshes are simplified on (m): 1.5 mm keeps their shape at any distance
/// the viewer shows them from, and a fraction of their vertices.
pub const WELD_CELL: f32 = 0.0015;

/// The model's name for a mesh (`humerus.vtp`) as an STL file in one of `dirs`.
fn find_mesh(name: &str, dirs: &[PathBuf]) -> Option<PathBuf> {
    let stem = Path::new(name).file_stem()?;
    dirs.iter().map(|d| d.join(stem).with_extension("stl")).find(|p| p.is_file())
}

/// Reads meshes `names`: each from the first of `dirs` (the viewer's `--meshes`) holding it as
/// `.stl`, else from the copies embedded in the viewer ([`crate::meshes`]); `None` if any is
/// missing or unreadable (the reason is added to `warnings`).
fn read_meshes(names: &[String], dirs: &[PathBuf], warnings: &mut Vec<String>) -> Option<Vec<TriangleMesh>> {
    let mut meshes = Vec::new();
    for name in names {
        let read = match (find_mesh(name, dirs), crate::meshes::find(name)) {
            (Some(path), _) => stl::read(&path),
            (None, Some(bytes)) => stl::parse(bytes).map_err(|reason| stl::StlError::Malformed { file: format!("embedded {name}"), reason }),
            (None, None) => {
                let searched: Vec<String> = dirs.iter().map(|d| d.display().to_string()).collect();
                warnings.push(format!("mesh `{name}` neither embedded nor found as .stl in [{}]: capsules drawn instead", searched.join(", ")));
                return None;
            }
        };
        match read {
            Ok(mesh) => meshes.push(mesh),
            Err(e) => {
                warnings.push(format!("{e}: capsules drawn instead"));
                return None;
            }
        }
    }
    Some(meshes)
}

/// How each body of `model` is drawn, and the trunk (the thorax mesh, drawn in the model's
/// ground frame, when found).
pub fn bones(model: &Model, dirs: &[PathBuf], warnings: &mut Vec<String>) -> (Vec<BoneShape>, BoneShape) {
    let skeleton = sinew_model::Skeleton::new(model);
    let poses = match skeleton {
        Ok(s) => {
            let mut state = s.new_state();
            let defaults: Vec<f64> = state.q.clone();
            let free: Vec<f64> = s.free_coordinates().iter().map(|&i| defaults[i]).collect();
            s.update(&free, &mut state);
            state.poses
        }
        Err(e) => {
            warnings.push(format!("the skeleton cannot be built ({e}): bones hidden"));
            return (vec![BoneShape::Hidden; model.bodies.len()], BoneShape::Hidden);
        }
    };
    let index = |name: &str| model.bodies.iter().position(|b| b.name == name);
    let mut use_meshes = true;
    let mut shapes = Vec::with_capacity(model.bodies.len());
    for (i, body) in model.bodies.iter().enumerate() {
        if !body.meshes.is_empty() && use_meshes {
            if let Some(meshes) = read_meshes(&body.meshes, dirs, warnings) {
                shapes.push(BoneShape::Meshes(vec![crate::weld::weld(&crate::weld::join(&meshes), WELD_CELL)]));
                continue;
            }
            use_meshes = false; // one kind of drawing for the whole arm
        }
        shapes.push(capsule(model, i, &poses, &index));
    }
    if !use_meshes {
        // Meshes found for some bodies only: capsules for all, so the arm looks of a piece.
        shapes = (0..model.bodies.len()).map(|i| capsule(model, i, &poses, &index)).collect();
    }
    let trunk = if use_meshes {
        read_meshes(&["thorax.vtp".to_string()], dirs, &mut Vec::new())
            .map_or(BoneShape::Hidden, |m| BoneShape::Meshes(vec![crate::weld::weld(&crate::weld::join(&m), WELD_CELL)]))
    } else {
        BoneShape::Hidden
    };
    (shapes, trunk)
}

/// A capsule from body `i`'s origin to its farthest child's joint centre (the hand: twice its
/// centre of mass); hidden for phantom bodies and bodies with nothing beyond them.
fn capsule(model: &Model, i: usize, poses: &[Isometry3<f64>], index: &dyn Fn(&str) -> Option<usize>) -> BoneShape {
    let body = &model.bodies[i];
    if body.is_phantom() || body.mass < 1e-3 {
        return BoneShape::Hidden;
    }
    // Children, looking through phantom bodies that sit at the same place.
    let mut end: Option<Vector3<f64>> = None;
    let mut frontier = vec![body.name.clone()];
    while let Some(name) = frontier.pop() {
        for joint in model.joints.iter().filter(|j| j.parent == name) {
            let Some(child) = index(&joint.child) else { continue };
            let local = poses[i].inverse_transform_point(&Point3::from(poses[child].translation.vector)).coords;
            if local.norm() < 1e-3 {
                frontier.push(joint.child.clone());
            } else if end.is_none_or(|e| local.norm() > e.norm()) {
                end = Some(local);
            }
        }
    }
    let end = end.unwrap_or_else(|| Vector3::from(body.mass_center) * 2.0);
    if end.norm() < 1e-3 {
        return BoneShape::Hidden;
    }
    let radius = (0.012 + 0.01 * body.mass.sqrt()).min(0.035) as f32;
    BoneShape::Capsule { end: [end.x as f32, end.y as f32, end.z as f32], radius }
}

/// The room's drawable objects (every collider but the hand's), with the handles to read
/// their poses by.
pub fn room(scene: &Scene) -> (Vec<RoomObject>, Vec<ColliderHandle>) {
    let door_of = |body: RigidBodyHandle| scene.doors.iter().find(|d| d.panel == body).map(|d| d.name.clone());
    let bar_of = |body: RigidBodyHandle| scene.barbells.iter().find(|b| b.body == body).map(|b| b.name.clone());
    let robot_of = |body: RigidBodyHandle| scene.robots.iter().find(|r| r.robot.links.values().any(|&l| l == body)).map(|r| r.name.clone());
    let mut objects = Vec::new();
    let mut handles = Vec::new();
    let mut fixed = 0usize;
    for (handle, collider) in scene.world.colliders.iter() {
        if handle == scene.hand_collider {
            continue;
        }
        let shape = collider.shape();
        let shape = if let Some(c) = shape.as_cuboid() {
            ObjectShape::Cuboid([c.half_extents.x as f32, c.half_extents.y as f32, c.half_extents.z as f32])
        } else if let Some(b) = shape.as_ball() {
            ObjectShape::Ball(b.radius as f32)
        } else if let Some(c) = shape.as_cylinder() {
            ObjectShape::Cylinder { half_height: c.half_height as f32, radius: c.radius as f32 }
        } else if let Some(c) = shape.as_capsule() {
            ObjectShape::Capsule { half_height: c.half_height() as f32, radius: c.radius as f32 }
        } else {
            continue;
        };
        let (name, kind) = match collider.parent() {
            Some(body) => {
                if let Some(name) = door_of(body) {
                    (name, ObjectKind::Door)
                } else if let Some(name) = bar_of(body) {
                    (name, ObjectKind::Barbell)
                } else if let Some(name) = robot_of(body) {
                    (name, ObjectKind::Robot)
                } else {
                    ("frame".to_string(), ObjectKind::Floor)
                }
            }
            None => {
                fixed += 1;
                if fixed == 1 {
                    ("floor".to_string(), ObjectKind::Floor)
                } else {
                    ("bed".to_string(), ObjectKind::Bed)
                }
            }
        };
        objects.push(RoomObject { name, kind, shape });
        handles.push(handle);
    }
    (objects, handles)
}

/// The world poses of colliders `handles` in `scene`.
pub fn room_poses(scene: &Scene, handles: &[ColliderHandle]) -> Vec<Pose> {
    handles
        .iter()
        .map(|&h| match scene.world.colliders.get(h) {
            Some(c) => {
                let p = c.position();
                Pose {
                    translation: [p.translation.x as f32, p.translation.y as f32, p.translation.z as f32],
                    rotation: [p.rotation.x as f32, p.rotation.y as f32, p.rotation.z as f32, p.rotation.w as f32],
                }
            }
            None => Pose::default(),
        })
        .collect()
}

/// Everything of a layout but the room and sensors, for `model`.
pub fn person(name: &str, model: &Model, dirs: &[PathBuf], duration: f64) -> Layout {
    let mut warnings = Vec::new();
    let (bones, trunk) = bones(model, dirs, &mut warnings);
    Layout {
        name: name.to_string(),
        bones,
        trunk,
        body_names: model.bodies.iter().map(|b| b.name.clone()).collect(),
        muscle_names: model.muscles.iter().map(|m| m.name.clone()).collect(),
        max_forces: model.muscles.iter().map(|m| m.max_isometric_force).collect(),
        objects: Vec::new(),
        sensor_labels: Vec::new(),
        duration,
        warnings,
    }
}
