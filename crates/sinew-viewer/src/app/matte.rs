//! A matte material: one colour, two fixed lights and ambient, in a few lines of WGSL
//! (`matte.wgsl`). bevy's `StandardMaterial` runs its whole PBR fragment shader even unlit,
//! about a microsecond a pixel on Mesa's lavapipe (2 cores), which held a 1280x720 frame of the
//! room to 1-2 fps; this one costs a small fraction of that.

use bevy::pbr::{Material, MaterialPlugin};
use bevy::prelude::*;
use bevy::render::render_resource::AsBindGroup;
use bevy::shader::ShaderRef;

/// A flat-coloured, lit surface.
#[derive(Asset, TypePath, AsBindGroup, Debug, Clone)]
pub struct Matte {
    /// The surface's colour (linear).
    #[uniform(0)]
    pub color: LinearRgba,
}

impl Matte {
    /// A matte surface of `color`.
    pub fn new(color: Color) -> Matte {
        Matte { color: color.to_linear() }
    }
}

impl Material for Matte {
    fn fragment_shader() -> ShaderRef {
        "embedded://sinew_viewer/app/matte.wgsl".into()
    }
}

/// Registers the material and embeds its shader.
pub struct MattePlugin;

impl Plugin for MattePlugin {
    fn build(&self, app: &mut App) {
        bevy::asset::embedded_asset!(app, "matte.wgsl");
        app.add_plugins(MaterialPlugin::<Matte>::default());
    }
}
