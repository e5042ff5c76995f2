//! The text panels (status, sensors, the selected muscle, help) and the timeline bar.

use super::controls::{TIMELINE_HEIGHT, TIMELINE_MARGIN};
use super::{Clock, Push, Selection, Shown, ViewerSource};
use crate::source::Source;
use bevy::prelude::*;
use std::time::Instant;

/// Frames drawn, for the frame rate shown and measured.
#[derive(Resource, Debug)]
pub struct FrameRate {
    /// Frames since the viewer started.
    pub frames: u64,
    /// The rate over the last second (frames/s).
    pub recent: f64,
    window: (Instant, u64),
}

impl Default for FrameRate {
    fn default() -> Self {
        FrameRate { frames: 0, recent: 0.0, window: (Instant::now(), 0) }
    }
}

/// Which text a node shows.
#[derive(Component, Debug, Clone, Copy, PartialEq, Eq)]
pub enum PanelText {
    /// Scenario, time, playing, speed, frame rate.
    Status,
    /// Sensor values.
    Sensors,
    /// The selected muscle.
    Muscle,
}

/// The timeline's filled part.
#[derive(Component, Debug)]
pub struct TimelineFill;

const HELP: &str = "space play/pause  . step  +/- speed  <-/-> scrub  click a muscle  drag the hand to push  left-drag orbit  right-drag pan  wheel zoom";

/// Spawns the panels.
pub fn spawn(mut commands: Commands, source: Res<ViewerSource>) {
    let font = |size: f32| TextFont::from_font_size(size);
    let text = |size: f32| (font(size), TextColor(Color::srgb(0.92, 0.92, 0.92)));
    let at = |top: Option<f32>, left: Option<f32>, right: Option<f32>, bottom: Option<f32>| Node {
        position_type: PositionType::Absolute,
        padding: UiRect::all(Val::Px(4.0)),
        top: top.map_or(Val::Auto, Val::Px),
        left: left.map_or(Val::Auto, Val::Px),
        right: right.map_or(Val::Auto, Val::Px),
        bottom: bottom.map_or(Val::Auto, Val::Px),
        ..default()
    };
    let shade = BackgroundColor(Color::srgba(0.0, 0.0, 0.0, 0.55));
    commands.spawn((Text::new(""), text(16.0), at(Some(8.0), Some(10.0), None, None), shade, PanelText::Status));
    commands.spawn((Text::new(HELP), text(12.0), at(Some(36.0), Some(10.0), None, None), shade));
    commands.spawn((Text::new(""), text(13.0), at(Some(8.0), None, Some(10.0), None), shade, PanelText::Sensors));
    commands.spawn((
        Text::new("click a muscle"),
        text(14.0),
        at(None, Some(10.0), None, Some(TIMELINE_MARGIN + TIMELINE_HEIGHT + 8.0)),
        shade,
        PanelText::Muscle,
    ));
    if source.0.can_scrub() {
        let bar = Node {
            position_type: PositionType::Absolute,
            left: Val::Px(TIMELINE_MARGIN),
            right: Val::Px(TIMELINE_MARGIN),
            bottom: Val::Px(TIMELINE_MARGIN),
            height: Val::Px(TIMELINE_HEIGHT),
            ..default()
        };
        commands.spawn((bar, BackgroundColor(Color::srgba(1.0, 1.0, 1.0, 0.15)))).with_children(|bar| {
            bar.spawn((
                Node { width: Val::Percent(0.0), height: Val::Percent(100.0), ..default() },
                BackgroundColor(Color::srgba(0.4, 0.7, 1.0, 0.7)),
                TimelineFill,
            ));
        });
    }
}

/// Counts frames.
pub fn count_frames(mut rate: ResMut<FrameRate>) {
    rate.frames += 1;
    let elapsed = rate.window.0.elapsed().as_secs_f64();
    if elapsed >= 1.0 {
        rate.recent = (rate.frames - rate.window.1) as f64 / elapsed;
        rate.window = (Instant::now(), rate.frames);
    }
}

/// Writes the panels.
pub fn update(
    shown: Res<Shown>,
    clock: Res<Clock>,
    source: Res<ViewerSource>,
    (selection, push): (Res<Selection>, Res<Push>),
    rate: Res<FrameRate>,
    mut texts: Query<(&PanelText, &mut Text)>,
    mut fill: Query<&mut Node, With<TimelineFill>>,
) {
    let layout = source.0.layout();
    let Some(snapshot) = &shown.0 else { return };
    let mode = match &source.0 {
        Source::Live(live) => live.finished().map_or("live".to_string(), |f| format!("live, {f}")),
        Source::Replay(_) => "replay".to_string(),
        Source::Still(_) => "still".to_string(),
    };
    let state = if clock.playing { "playing" } else { "paused" };
    for (kind, mut text) in &mut texts {
        let value = match kind {
            PanelText::Status => {
                let pushing = if push.dragging { format!("  push {:.0} N", push.force.length()) } else { String::new() };
                format!(
                    "{} ({mode})  t = {:.2} / {:.1} s  {state} x{}  {:.0} fps{pushing}",
                    layout.name, snapshot.time, layout.duration, clock.speed, rate.recent
                )
            }
            PanelText::Sensors => layout.sensor_labels.iter().zip(&snapshot.sensors).map(|(l, v)| format!("{l} {v:>8.2}")).collect::<Vec<_>>().join("\n"),
            PanelText::Muscle => match selection.muscle.and_then(|m| snapshot.muscles.get(m).map(|s| (m, s))) {
                Some((m, s)) => format!(
                    "{}: activation {:.3} (excitation {:.3})  force {:.1} N of {:.0}  length {:.4} m",
                    layout.muscle_names.get(m).map_or("?", String::as_str),
                    s.activation,
                    s.excitation,
                    s.force,
                    layout.max_forces.get(m).copied().unwrap_or(f64::NAN),
                    s.length
                ),
                None => "click a muscle for its values".to_string(),
            },
        };
        if text.0 != value {
            text.0 = value;
        }
    }
    if layout.duration > 0.0 {
        for mut node in &mut fill {
            node.width = Val::Percent((100.0 * snapshot.time / layout.duration).clamp(0.0, 100.0) as f32);
        }
    }
}
