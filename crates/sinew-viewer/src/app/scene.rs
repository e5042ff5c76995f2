//! The solid things: bones, trunk and room objects spawned from the layout, placed every
//! frame from the snapshot.

use super::{Matte, Shown, ViewerSource};
use crate::snapshot::{BoneShape, ObjectKind, ObjectShape, Pose, TriangleMesh};
use bevy::asset::RenderAssetUsages;
use bevy::mesh::{Indices, PrimitiveTopology};
use bevy::prelude::*;

/// A bone: body `0` of the model.
#[derive(Component, Debug, Clone, Copy)]
pub struct Bone(pub usize);

/// The trunk (the model's ground frame).
#[derive(Component, Debug, Clone, Copy)]
pub struct Trunk;

/// Room object `0` of the layout.
#[derive(Component, Debug, Clone, Copy)]
pub struct RoomPiece(pub usize);

/// Half the width of the floor drawn (m).
pub const FLOOR_HALF_WIDTH: f32 = 6.0;

/// A pose as a bevy transform.
pub fn transform(pose: &Pose) -> Transform {
    Transform { translation: Vec3::from_array(pose.translation), rotation: Quat::from_array(pose.rotation).normalize(), scale: Vec3::ONE }
}

fn triangle_mesh(mesh: &TriangleMesh) -> Mesh {
    let indices = if mesh.indices.is_empty() { (0..mesh.positions.len() as u32).collect() } else { mesh.indices.clone() };
    Mesh::new(PrimitiveTopology::TriangleList, RenderAssetUsages::RENDER_WORLD)
        .with_inserted_attribute(Mesh::ATTRIBUTE_POSITION, mesh.positions.clone())
        .with_inserted_attribute(Mesh::ATTRIBUTE_NORMAL, mesh.normals.clone())
        .with_inserted_indices(Indices::U32(indices))
}

/// The colour of a room object.
fn object_colour(kind: ObjectKind) -> Color {
    match kind {
        ObjectKind::Floor => Color::srgb(0.55, 0.56, 0.58),
        ObjectKind::Door => Color::srgb(0.62, 0.45, 0.3),
        ObjectKind::Bed => Color::srgb(0.45, 0.55, 0.7),
        ObjectKind::Robot => Color::srgb(0.85, 0.6, 0.2),
        ObjectKind::Barbell => Color::srgb(0.25, 0.25, 0.28),
    }
}

fn object_mesh(shape: &ObjectShape) -> Mesh {
    match *shape {
        ObjectShape::Cuboid([x, y, z]) => Cuboid::new(2.0 * x, 2.0 * y, 2.0 * z).into(),
        ObjectShape::Ball(r) => Sphere::new(r).mesh().ico(3).unwrap_or_else(|_| Sphere::new(r).into()),
        ObjectShape::Cylinder { half_height, radius } => Cylinder::new(radius, 2.0 * half_height).into(),
        ObjectShape::Capsule { half_height, radius } => Capsule3d::new(radius, 2.0 * half_height).into(),
    }
}

/// Spawns the bones, the trunk and the room (lit by the matte material itself).
pub fn spawn(mut commands: Commands, source: Res<ViewerSource>, mut meshes: ResMut<Assets<Mesh>>, mut materials: ResMut<Assets<Matte>>) {
    let layout = source.0.layout();
    let bone = materials.add(Matte::new(Color::srgb(0.9, 0.87, 0.8)));
    let spawn_shape = |commands: &mut Commands, meshes: &mut Assets<Mesh>, shape: &BoneShape, parent: Entity| match shape {
        BoneShape::Meshes(list) => {
            for mesh in list {
                let child = commands.spawn((Mesh3d(meshes.add(triangle_mesh(mesh))), MeshMaterial3d(bone.clone()), Transform::IDENTITY)).id();
                commands.entity(parent).add_child(child);
            }
        }
        BoneShape::Capsule { end, radius } => {
            let end = Vec3::from_array(*end);
            let length = end.length();
            let rotation = Quat::from_rotation_arc(Vec3::Y, end / length);
            let mesh = meshes.add(Capsule3d::new(*radius, (length - 2.0 * radius).max(0.0)));
            let child = commands.spawn((Mesh3d(mesh), MeshMaterial3d(bone.clone()), Transform { translation: end / 2.0, rotation, scale: Vec3::ONE })).id();
            commands.entity(parent).add_child(child);
        }
        BoneShape::Hidden => {}
    };
    for (i, shape) in layout.bones.iter().enumerate() {
        let parent = commands.spawn((Bone(i), Transform::IDENTITY, Visibility::Visible)).id();
        spawn_shape(&mut commands, &mut meshes, shape, parent);
    }
    let trunk = commands.spawn((Trunk, Transform::IDENTITY, Visibility::Visible)).id();
    spawn_shape(&mut commands, &mut meshes, &layout.trunk, trunk);
    for (i, object) in layout.objects.iter().enumerate() {
        let material = materials.add(Matte::new(object_colour(object.kind)));
        let mut shape = object.shape;
        if let (ObjectKind::Floor, ObjectShape::Cuboid(half)) = (object.kind, &mut shape) {
            // rapier's floor is 40 m square; 12 m of it is the room.
            half[0] = half[0].min(FLOOR_HALF_WIDTH);
            half[2] = half[2].min(FLOOR_HALF_WIDTH);
        }
        commands.spawn((RoomPiece(i), Mesh3d(meshes.add(object_mesh(&shape))), MeshMaterial3d(material), Transform::IDENTITY));
    }
}

/// The bones' transforms (neither the trunk's nor the room's).
type BoneTransforms<'w, 's> = Query<'w, 's, (&'static Bone, &'static mut Transform), (Without<Trunk>, Without<RoomPiece>)>;
/// The trunk's transform.
type TrunkTransform<'w, 's> = Query<'w, 's, &'static mut Transform, (With<Trunk>, Without<Bone>, Without<RoomPiece>)>;
/// The room pieces' transforms.
type RoomTransforms<'w, 's> = Query<'w, 's, (&'static RoomPiece, &'static mut Transform), (Without<Bone>, Without<Trunk>)>;

/// Puts bones, trunk and room objects where the snapshot has them.
pub fn place(shown: Res<Shown>, mut bones: BoneTransforms, mut trunk: TrunkTransform, mut pieces: RoomTransforms) {
    if !shown.is_changed() {
        return;
    }
    let Some(snapshot) = &shown.0 else { return };
    for (bone, mut t) in &mut bones {
        if let Some(pose) = snapshot.bodies.get(bone.0) {
            *t = transform(pose);
        }
    }
    for mut t in &mut trunk {
        *t = transform(&snapshot.ground);
    }
    for (piece, mut t) in &mut pieces {
        if let Some(pose) = snapshot.objects.get(piece.0) {
            *t = transform(pose);
        }
    }
}
