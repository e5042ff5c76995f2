//! The bevy side: [`ViewerPlugin`] spawns what a [`Layout`](crate::snapshot::Layout)
//! describes and, every frame, takes the newest [`Snapshot`] from the [`ViewerSource`] and
//! draws it; the controls steer the source.
//!
//! Systems run in [`Update`] in this order ([`ViewerSet`]): `Input` (keys, mouse, camera,
//! picking, the hand's drag) → `Advance` (the clock, the source, the snapshot shown) →
//! `Draw` (transforms, muscle paths, arrows, the panels and plot).

mod automation;
mod camera;
mod controls;
mod draw;
mod matte;
mod panel;
mod pick;
mod plot;
mod scene;

pub use automation::Automation;
pub use camera::{Orbit, StartView};
pub use matte::{Matte, MattePlugin};
pub use panel::FrameRate;

use crate::snapshot::Snapshot;
use crate::source::Source;
use bevy::prelude::*;

/// The source being shown.
#[derive(Resource)]
pub struct ViewerSource(pub Source);

/// The snapshot on screen.
#[derive(Resource, Default)]
pub struct Shown(pub Option<Snapshot>);

/// The viewer's clock: what a replay shows, what a live run is asked for.
#[derive(Resource, Clone, Copy, Debug)]
pub struct Clock {
    /// The time shown (s).
    pub time: f64,
    /// Playing (else paused).
    pub playing: bool,
    /// Simulated seconds per second.
    pub speed: f64,
    /// A step asked for (advances 10 ms while paused).
    pub step: bool,
}

impl Default for Clock {
    fn default() -> Self {
        Clock { time: 0.0, playing: true, speed: 1.0, step: false }
    }
}

/// The muscle clicked, and the muscles plotted.
#[derive(Resource, Default, Debug)]
pub struct Selection {
    /// The muscle whose values are shown.
    pub muscle: Option<usize>,
    /// The muscles in the activation plot (at most four, newest last).
    pub plotted: Vec<usize>,
}

/// The viewer's push on the hand while it is dragged.
#[derive(Resource, Default, Debug)]
pub struct Push {
    /// Whether the hand is being dragged.
    pub dragging: bool,
    /// The force (N, world).
    pub force: Vec3,
}

/// How much the renderer is asked for. On a software renderer (Mesa's lavapipe on 2 cores)
/// 4x MSAA costs about as much as the rest of the frame, so it is off there.
#[derive(Resource, Clone, Copy, Debug, PartialEq, Eq)]
pub struct Quality {
    /// 4x multisample antialiasing.
    pub msaa: bool,
}

impl Default for Quality {
    fn default() -> Self {
        Quality { msaa: true }
    }
}

/// bevy's default plugins as the viewer needs them: `window` as the primary window (`None`:
/// no window, no winit, for off-screen rendering).
pub fn plugins(window: Option<Window>) -> bevy::app::PluginGroupBuilder {
    let mut plugins = DefaultPlugins.build();
    plugins = match window {
        Some(window) => plugins.set(WindowPlugin { primary_window: Some(window), ..default() }),
        None => plugins
            .set(WindowPlugin { primary_window: None, exit_condition: bevy::window::ExitCondition::DontExit, close_when_requested: false, ..default() })
            .disable::<bevy::winit::WinitPlugin>(),
    };
    plugins
}

/// Render into this image instead of a window (off-screen tests).
#[derive(Resource, Clone)]
pub struct RenderToImage(pub Handle<Image>);

/// The viewer's system order.
#[derive(SystemSet, Debug, Clone, PartialEq, Eq, Hash)]
pub enum ViewerSet {
    /// Keys, mouse, camera, picking, dragging.
    Input,
    /// The clock and the source.
    Advance,
    /// Transforms, gizmos, panels.
    Draw,
}

/// Draws a [`ViewerSource`] (insert it before adding the plugin).
pub struct ViewerPlugin;

impl Plugin for ViewerPlugin {
    fn build(&self, app: &mut App) {
        app.add_plugins(MattePlugin);
        app.init_resource::<Shown>()
            .init_resource::<Clock>()
            .init_resource::<Selection>()
            .init_resource::<Push>()
            .init_resource::<FrameRate>()
            .init_resource::<Automation>()
            .init_resource::<Quality>()
            .configure_sets(Update, (ViewerSet::Input, ViewerSet::Advance, ViewerSet::Draw).chain())
            .add_systems(Startup, (scene::spawn, camera::spawn, panel::spawn, plot::spawn, draw::configure))
            .add_systems(Update, (controls::keys, controls::timeline, pick::click, pick::drag, camera::orbit).chain().in_set(ViewerSet::Input))
            .add_systems(Update, (controls::advance_live, controls::advance).chain().in_set(ViewerSet::Advance))
            .add_systems(Last, controls::end_live_on_exit)
            .add_systems(
                Update,
                (scene::place, camera::follow, draw::muscles, draw::arrows, panel::update, panel::count_frames, plot::update, automation::run)
                    .in_set(ViewerSet::Draw),
            );
    }
}
