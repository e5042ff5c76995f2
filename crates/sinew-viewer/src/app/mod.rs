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
pub use camera::Orbit;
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

/// How much the renderer is asked for: on a software renderer (Mesa's lavapipe) bevy's GPU
/// preprocessing (compute passes building instance buffers) and 4x MSAA cost more than the
/// whole rest of a frame, so both are turned off there.
#[derive(Resource, Clone, Copy, Debug, PartialEq, Eq)]
pub struct Quality {
    /// Build instance buffers on the GPU (bevy's default).
    pub gpu_preprocessing: bool,
    /// 4x multisample antialiasing.
    pub msaa: bool,
}

impl Default for Quality {
    fn default() -> Self {
        Quality { gpu_preprocessing: true, msaa: true }
    }
}

/// bevy's default plugins as the viewer needs them: `window` as the primary window (`None`:
/// no window, no winit, for off-screen rendering), and the renderer set up for `quality`.
pub fn plugins(window: Option<Window>, quality: Quality) -> bevy::app::PluginGroupBuilder {
    let mut plugins = DefaultPlugins.build();
    plugins = match window {
        Some(window) => plugins.set(WindowPlugin { primary_window: Some(window), ..default() }),
        None => plugins
            .set(WindowPlugin { primary_window: None, exit_condition: bevy::window::ExitCondition::DontExit, close_when_requested: false, ..default() })
            .disable::<bevy::winit::WinitPlugin>(),
    };
    if !quality.gpu_preprocessing {
        use bevy::render::settings::{RenderCreation, WgpuFeatures, WgpuSettings};
        let x = std::env::var("X_DISABLE").unwrap_or_default();
        let mut disabled = WgpuFeatures::empty();
        if x.contains("bindless") { disabled |= WgpuFeatures::TEXTURE_BINDING_ARRAY | WgpuFeatures::BUFFER_BINDING_ARRAY; }
        if x.contains("indirect") { disabled |= WgpuFeatures::INDIRECT_FIRST_INSTANCE; }
        if x.contains("immediates") { disabled |= WgpuFeatures::IMMEDIATES; }
        let settings = WgpuSettings { disabled_features: Some(disabled), ..default() };
        plugins = plugins.set(bevy::render::RenderPlugin { render_creation: RenderCreation::Automatic(Box::new(settings)), ..default() });
    }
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
    fn finish(&self, app: &mut App) {
        let quality = app.world().get_resource::<Quality>().copied().unwrap_or_default();
        if !quality.gpu_preprocessing {
            use bevy::render::batching::gpu_preprocessing::{GpuPreprocessingMode, GpuPreprocessingSupport};
            if let Some(render) = app.get_sub_app_mut(bevy::render::RenderApp) {
                render.insert_resource(GpuPreprocessingSupport { max_supported_mode: GpuPreprocessingMode::None });
            }
        }
    }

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
            .add_systems(Update, controls::advance.in_set(ViewerSet::Advance))
            .add_systems(Update, (scene::place, camera::follow, draw::muscles, draw::arrows, panel::update, panel::count_frames, plot::update, automation::run).in_set(ViewerSet::Draw));
    }
}
