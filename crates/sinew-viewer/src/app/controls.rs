//! Play, pause, step, speed and scrubbing: the keys and the timeline, and the clock that
//! drives the source.
//!
//! Space plays or pauses; `.` steps 10 ms; `+` / `-` double or halve the speed; `←` / `→`
//! scrub a recording by 0.5 s (Home: to the start); a click or drag on the timeline at the
//! bottom of the window scrubs to that time.

use super::{Clock, Push, Shown, ViewerSource};
use crate::source::Source;
use bevy::prelude::*;
use bevy::window::PrimaryWindow;

/// The timeline's band at the bottom of the window (px from the bottom edge, and its margin).
pub const TIMELINE_HEIGHT: f32 = 16.0;
/// The timeline's distance from the window's sides and bottom (px).
pub const TIMELINE_MARGIN: f32 = 10.0;
/// How far one step advances (s).
pub const STEP: f64 = 0.01;

/// The keyboard controls.
pub fn keys(keys: Res<ButtonInput<KeyCode>>, mut clock: ResMut<Clock>, source: Res<ViewerSource>) {
    if keys.just_pressed(KeyCode::Space) {
        clock.playing = !clock.playing;
    }
    if keys.just_pressed(KeyCode::Period) {
        clock.playing = false;
        clock.step = true;
    }
    if keys.just_pressed(KeyCode::Equal) || keys.just_pressed(KeyCode::NumpadAdd) {
        clock.speed = (clock.speed * 2.0).min(16.0);
    }
    if keys.just_pressed(KeyCode::Minus) || keys.just_pressed(KeyCode::NumpadSubtract) {
        clock.speed = (clock.speed / 2.0).max(1.0 / 64.0);
    }
    if source.0.can_scrub() {
        if keys.just_pressed(KeyCode::ArrowRight) {
            clock.time += 0.5;
        }
        if keys.just_pressed(KeyCode::ArrowLeft) {
            clock.time = (clock.time - 0.5).max(0.0);
        }
        if keys.just_pressed(KeyCode::Home) {
            clock.time = 0.0;
        }
    }
}

/// Scrubbing with the mouse on the timeline (recordings only).
pub fn timeline(
    buttons: Res<ButtonInput<MouseButton>>,
    windows: Query<&Window, With<PrimaryWindow>>,
    mut clock: ResMut<Clock>,
    source: Res<ViewerSource>,
    push: Res<Push>,
) {
    if !source.0.can_scrub() || push.dragging || !buttons.pressed(MouseButton::Left) {
        return;
    }
    let Ok(window) = windows.single() else { return };
    let Some(cursor) = window.cursor_position() else { return };
    let from_bottom = window.height() - cursor.y;
    if !(TIMELINE_MARGIN - 4.0..=TIMELINE_MARGIN + TIMELINE_HEIGHT + 4.0).contains(&from_bottom) {
        return;
    }
    let width = window.width() - 2.0 * TIMELINE_MARGIN;
    let fraction = ((cursor.x - TIMELINE_MARGIN) / width).clamp(0.0, 1.0) as f64;
    clock.time = fraction * source.0.layout().duration;
}

/// A live run's ticks for this frame, as the clock asks (an exclusive system: it runs the
/// lab's [`LiveTick`](crate::source::live::LiveTick) schedule in this world).
pub fn advance_live(world: &mut World) {
    let wall = world.resource::<Time>().delta_secs_f64();
    let push = world.resource::<Push>().force.to_array();
    let mut clock = *world.resource::<Clock>();
    let mut stepped = false;
    world.resource_scope(|world, mut source: Mut<ViewerSource>| {
        let Source::Live(live) = &mut source.bypass_change_detection().0 else { return };
        stepped = std::mem::take(&mut clock.step);
        live.advance(world, wall, clock.speed, clock.playing, stepped, push);
    });
    if stepped {
        world.resource_mut::<Clock>().step = false;
    }
}

/// Last: when the app is quitting (window closed, Ctrl-C, an unattended run done), a live
/// run's recordings and report are written.
pub fn end_live_on_exit(world: &mut World) {
    if world.get_resource::<Messages<AppExit>>().is_none_or(|m| m.is_empty()) {
        return;
    }
    world.resource_scope(|world, mut source: Mut<ViewerSource>| {
        if let Source::Live(live) = &mut source.0 {
            live.end(world, "the viewer was closed");
        }
    });
}

/// Advances the clock and takes the source's snapshot for it.
pub fn advance(time: Res<Time>, mut clock: ResMut<Clock>, mut source: ResMut<ViewerSource>, mut shown: ResMut<Shown>) {
    let source_changed = source.is_changed();
    let duration = source.0.layout().duration;
    match &mut source.bypass_change_detection().0 {
        Source::Replay(replay) => {
            if clock.playing {
                clock.time += time.delta_secs_f64() * clock.speed;
                if clock.time >= duration {
                    clock.time = duration;
                    clock.playing = false;
                }
            }
            if clock.step {
                clock.step = false;
                clock.time = (clock.time + STEP).min(duration);
            }
            clock.time = clock.time.clamp(0.0, duration);
            let stale = shown.0.as_ref().is_none_or(|s| s.time != clock.time);
            if stale {
                shown.0 = Some(replay.at(clock.time));
            }
        }
        Source::Live(live) => {
            // The ticks ran in `advance_live`; here the newest state is shown.
            if let Some(snapshot) = live.latest() {
                if shown.0.as_ref().is_none_or(|s| s.time != snapshot.time || s.push != snapshot.push) {
                    clock.time = snapshot.time;
                    shown.0 = Some(snapshot.clone());
                }
            }
        }
        Source::Still(still) => {
            if source_changed || shown.0.is_none() {
                clock.time = still.snapshot.time;
                shown.0 = Some(still.snapshot.clone());
            }
        }
    }
}
