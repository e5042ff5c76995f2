//! Unattended runs of the viewer: a screenshot after some seconds, a frame-rate measurement,
//! quitting after some seconds (README figures, CI smoke runs).

use super::FrameRate;
use bevy::prelude::*;
use bevy::render::view::screenshot::{save_to_disk, Screenshot};
use std::path::PathBuf;
use std::time::Instant;

/// What to do unattended (wall-clock seconds from the first frame).
#[derive(Resource, Debug, Clone, Default)]
pub struct Automation {
    /// Save a screenshot of the window to this file after this many seconds, then quit.
    pub screenshot: Option<(PathBuf, f64)>,
    /// Count frames for `.1` seconds after `.0` seconds of warm-up, print the rate as a JSON
    /// line, then quit.
    pub measure: Option<(f64, f64)>,
    /// Quit after this many seconds.
    pub quit_after: Option<f64>,
}

/// Progress of the unattended run.
#[derive(Default)]
pub struct Progress {
    started: Option<Instant>,
    shot_at: Option<u64>,
    measure_from: Option<(Instant, u64)>,
}

/// Carries out the [`Automation`].
pub fn run(automation: Res<Automation>, rate: Res<FrameRate>, mut progress: Local<Progress>, mut commands: Commands, mut exit: MessageWriter<AppExit>) {
    let started = *progress.started.get_or_insert_with(Instant::now);
    let elapsed = started.elapsed().as_secs_f64();
    if let Some((path, after)) = &automation.screenshot {
        match progress.shot_at {
            None if elapsed >= *after => {
                commands.spawn(Screenshot::primary_window()).observe(save_to_disk(path.clone()));
                progress.shot_at = Some(rate.frames);
            }
            Some(frame) if rate.frames > frame + 10 => {
                exit.write(AppExit::Success);
            }
            _ => {}
        }
    }
    if let Some((warm_up, seconds)) = automation.measure {
        match progress.measure_from {
            None if elapsed >= warm_up => progress.measure_from = Some((Instant::now(), rate.frames)),
            Some((from, frames)) if from.elapsed().as_secs_f64() >= seconds => {
                let wall = from.elapsed().as_secs_f64();
                let counted = rate.frames - frames;
                println!("{{\"fps\": {:.1}, \"frames\": {counted}, \"seconds\": {wall:.2}}}", counted as f64 / wall);
                exit.write(AppExit::Success);
            }
            _ => {}
        }
    }
    if automation.quit_after.is_some_and(|q| elapsed >= q) {
        exit.write(AppExit::Success);
    }
}
