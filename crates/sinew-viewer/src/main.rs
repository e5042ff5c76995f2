//! `sinew-viewer`: the living-lab viewer.
//!
//! ```sh
//! sinew-viewer assets/scenarios/door.ron                     # live: simulate and show
//! sinew-viewer assets/scenarios/door.ron --replay runs/door  # replay a `sinew run` recording
//! ```

use anyhow::Context;
use bevy::prelude::*;
use bevy::window::{PresentMode, WindowResolution};
use clap::Parser;
use sinew_viewer::app::{Automation, Clock, Orbit, Quality, Selection, StartView, ViewerPlugin, ViewerSource};
use sinew_viewer::source::{Live, Replay, Source};
use std::path::PathBuf;
use std::process::ExitCode;

/// The living-lab viewer: bones, muscles coloured by activation, the room, sensors.
#[derive(Parser, Debug)]
#[command(name = "sinew-viewer", version)]
struct Args {
    /// The scenario (RON), as for `sinew run`.
    scenario: PathBuf,
    /// Replay the recording in this folder (written by `sinew run`) instead of simulating.
    #[arg(long)]
    replay: Option<PathBuf>,
    /// Where a live run records (default `runs/<scenario name>-live/`).
    #[arg(long)]
    out: Option<PathBuf>,
    /// Folders searched first for the bone meshes as .stl (default: none; the MoBL-ARMS meshes
    /// are embedded from assets/meshes/mobl_arms).
    #[arg(long)]
    meshes: Vec<PathBuf>,
    /// Start a replay at this time (s).
    #[arg(long, default_value_t = 0.0)]
    start: f64,
    /// Start paused.
    #[arg(long)]
    paused: bool,
    /// Playback speed (simulated seconds per second).
    #[arg(long, default_value_t = 1.0)]
    speed: f64,
    /// Muscles to select and plot from the start (repeat).
    #[arg(long)]
    select: Vec<String>,
    /// Camera: `YAW:PITCH:DISTANCE` (degrees, degrees, m) about the person's shoulder.
    #[arg(long)]
    view: Option<String>,
    /// Window size, `WIDTHxHEIGHT`.
    #[arg(long, default_value = "1280x720")]
    size: String,
    /// Save a screenshot of the window to this PNG file and quit.
    #[arg(long)]
    screenshot: Option<PathBuf>,
    /// Seconds (wall clock) before the screenshot.
    #[arg(long, default_value_t = 3.0)]
    screenshot_after: f64,
    /// Measure the frame rate over this many seconds (after 3 s of warm-up), print it as JSON and quit.
    #[arg(long)]
    measure: Option<f64>,
    /// Quit after this many seconds.
    #[arg(long)]
    quit_after: Option<f64>,
    /// Antialias with 4x MSAA even on a software renderer (where it is off: it costs 2-3x the frame time there).
    #[arg(long)]
    msaa: bool,
}

fn size(text: &str) -> anyhow::Result<(u32, u32)> {
    let (w, h) = text.split_once('x').with_context(|| format!("--size `{text}`: expected WIDTHxHEIGHT, e.g. 1280x720"))?;
    let w: u32 = w.parse().with_context(|| format!("--size `{text}`: width is not a whole number"))?;
    let h: u32 = h.parse().with_context(|| format!("--size `{text}`: height is not a whole number"))?;
    anyhow::ensure!((64..=8192).contains(&w) && (64..=8192).contains(&h), "--size `{text}`: each side must be 64-8192 px");
    Ok((w, h))
}

fn view(text: &str) -> anyhow::Result<Orbit> {
    let parts: Vec<f32> =
        text.split(':').map(str::parse).collect::<Result<_, _>>().with_context(|| format!("--view `{text}`: expected YAW:PITCH:DISTANCE, e.g. 100:20:2"))?;
    let [yaw, pitch, distance] = parts[..] else { anyhow::bail!("--view `{text}`: expected three numbers YAW:PITCH:DISTANCE") };
    anyhow::ensure!(distance > 0.0 && distance.is_finite() && pitch.abs() < 89.0, "--view `{text}`: pitch within ±89°, distance positive");
    Ok(Orbit { yaw: yaw.to_radians(), pitch: pitch.to_radians(), distance, ..Orbit::default() })
}

fn main() -> ExitCode {
    match run(Args::parse()) {
        Ok(()) => ExitCode::SUCCESS,
        Err(error) => {
            eprintln!("error: {error:#}");
            ExitCode::FAILURE
        }
    }
}

fn run(args: Args) -> anyhow::Result<()> {
    let orbit = args.view.as_deref().map(view).transpose()?;
    let (width, height) = size(&args.size)?;
    anyhow::ensure!(args.speed.is_finite() && args.speed > 0.0, "--speed must be a positive number, got {}", args.speed);
    let loaded = sinew_lab::load(&args.scenario)?;
    let spec = loaded.scenario.model.clone();
    let model = if sinew_model::embedded::NAMES.contains(&spec.as_str()) {
        sinew_model::embedded::model(&spec)?
    } else {
        sinew_model::Model::load(loaded.resolve(&spec)).with_context(|| format!("{}: model `{spec}`", loaded.file))?
    };
    let mesh_dirs = args.meshes.clone();
    let window = Window {
        title: format!("sinew: {}", loaded.scenario.name),
        resolution: WindowResolution::new(width, height),
        present_mode: PresentMode::AutoNoVsync,
        ..default()
    };
    let mut app = App::new();
    app.add_plugins(sinew_viewer::app::plugins(Some(window)));
    let source = match &args.replay {
        Some(dir) => Source::Replay(Box::new(Replay::open(loaded, &model, dir, &mesh_dirs)?)),
        None => {
            let out = args.out.clone().unwrap_or_else(|| PathBuf::from("runs").join(format!("{}-live", loaded.scenario.name)));
            Source::Live(Box::new(Live::start(&mut app, loaded, &model, out, &mesh_dirs)?))
        }
    };
    for warning in &source.layout().warnings {
        eprintln!("warning: {warning}");
    }
    let mut selection = Selection::default();
    for name in &args.select {
        let m = source.layout().muscle_names.iter().position(|n| n == name).with_context(|| format!("--select: no muscle named `{name}`"))?;
        selection.muscle = Some(m);
        selection.plotted.push(m);
    }
    let software = sinew_viewer::probe::software_only();
    let quality = Quality { msaa: args.msaa || !software };
    if software && !args.msaa {
        eprintln!("software renderer (no GPU): MSAA off (--msaa turns it on)");
    }
    let automation = Automation {
        screenshot: args.screenshot.clone().map(|p| (p, args.screenshot_after)),
        measure: args.measure.map(|s| (3.0, s)),
        quit_after: args.quit_after,
    };
    let exit = app
        .insert_resource(quality)
        .insert_resource(ViewerSource(source))
        .insert_resource(Clock { time: args.start, playing: !args.paused, speed: args.speed, step: false })
        .insert_resource(selection)
        .insert_resource(automation)
        .insert_resource(StartView(orbit.unwrap_or_default()))
        .add_plugins(ViewerPlugin)
        .run();
    match exit {
        AppExit::Success => Ok(()),
        AppExit::Error(code) => anyhow::bail!("the viewer stopped with error code {code}"),
    }
}
