//! The orbit camera: left-drag turns it about its focus, right-drag moves the focus, the wheel
//! zooms; the focus follows the person's shoulder until moved.

use super::{Push, Quality, RenderToImage, Shown};
use bevy::camera::RenderTarget;
use bevy::core_pipeline::tonemapping::Tonemapping;
use bevy::input::mouse::{AccumulatedMouseMotion, AccumulatedMouseScroll, MouseScrollUnit};
use bevy::prelude::*;

/// An orbit about `focus`.
#[derive(Component, Debug, Clone, Copy)]
pub struct Orbit {
    /// The point looked at (world, m).
    pub focus: Vec3,
    /// Turn about the vertical (rad).
    pub yaw: f32,
    /// Elevation (rad).
    pub pitch: f32,
    /// Distance from the focus (m).
    pub distance: f32,
    /// The focus follows the person (until the user moves it).
    pub follow: bool,
    /// Offset of the focus from the person's thorax when following (m, world).
    pub offset: Vec3,
}

impl Default for Orbit {
    fn default() -> Self {
        Orbit { focus: Vec3::new(0.0, 1.1, 0.0), yaw: 1.75, pitch: 0.35, distance: 2.0, follow: true, offset: Vec3::new(0.25, -0.2, 0.1) }
    }
}

impl Orbit {
    /// The camera's transform.
    pub fn transform(&self) -> Transform {
        let direction = Vec3::new(self.pitch.cos() * self.yaw.cos(), self.pitch.sin(), self.pitch.cos() * self.yaw.sin());
        Transform::from_translation(self.focus + direction * self.distance).looking_at(self.focus, Vec3::Y)
    }
}

/// The camera's first orbit.
#[derive(Resource, Debug, Clone, Copy, Default)]
pub struct StartView(pub Orbit);

/// Spawns the camera (into the [`RenderToImage`] target when there is one).
pub fn spawn(mut commands: Commands, target: Option<Res<RenderToImage>>, quality: Res<Quality>, start: Option<Res<StartView>>) {
    let orbit = start.map_or_else(Orbit::default, |s| s.0);
    let mut camera = commands.spawn((
        Camera3d::default(),
        Tonemapping::None,
        orbit.transform(),
        orbit,
        Camera { clear_color: ClearColorConfig::Custom(Color::srgb(0.12, 0.13, 0.16)), ..default() },
    ));
    if !quality.msaa {
        camera.insert(Msaa::Off);
    }
    if let Some(target) = target {
        camera.insert(RenderTarget::Image(target.0.clone().into()));
    }
}

/// Turns, pans and zooms with the mouse (not while the hand is dragged).
pub fn orbit(
    buttons: Res<ButtonInput<MouseButton>>,
    motion: Res<AccumulatedMouseMotion>,
    scroll: Res<AccumulatedMouseScroll>,
    push: Res<Push>,
    mut cameras: Query<(&mut Orbit, &mut Transform)>,
) {
    let Ok((mut orbit, mut transform)) = cameras.single_mut() else { return };
    let delta = motion.delta;
    if buttons.pressed(MouseButton::Left) && !push.dragging && delta != Vec2::ZERO {
        orbit.yaw += delta.x * 0.008;
        orbit.pitch = (orbit.pitch + delta.y * 0.008).clamp(-1.4, 1.4);
    }
    if buttons.pressed(MouseButton::Right) && delta != Vec2::ZERO {
        let right = transform.right();
        let up = transform.up();
        let scale = orbit.distance * 0.0015;
        orbit.focus += (-right * delta.x + up * delta.y) * scale;
        orbit.follow = false;
    }
    let lines = match scroll.unit {
        MouseScrollUnit::Line => scroll.delta.y,
        MouseScrollUnit::Pixel => scroll.delta.y / 40.0,
    };
    if lines != 0.0 {
        orbit.distance = (orbit.distance * (1.0 - 0.1 * lines)).clamp(0.3, 20.0);
    }
    *transform = orbit.transform();
}

/// Keeps the focus on the person while following.
pub fn follow(shown: Res<Shown>, mut cameras: Query<(&mut Orbit, &mut Transform)>) {
    let Some(snapshot) = &shown.0 else { return };
    for (mut orbit, mut transform) in &mut cameras {
        if orbit.follow {
            orbit.focus = Vec3::from_array(snapshot.ground.translation) + orbit.offset;
            *transform = orbit.transform();
        }
    }
}
