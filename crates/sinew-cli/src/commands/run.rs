//! `sinew run`: the main job — a living-lab scenario, headless, with recordings and a report.

use anyhow::Context;
use indicatif::{ProgressBar, ProgressStyle};
use sinew_lab::scenario::{LoadedScenario, Motion, Object};
use sinew_lab::RunOptions;
use std::path::PathBuf;

/// Arguments of `sinew run`.
#[derive(clap::Args)]
pub struct Args {
    /// The scenario file (RON), e.g. `assets/scenarios/door.ron`.
    scenario: PathBuf,
    /// Output folder (default: `runs/<scenario name>`).
    #[arg(long)]
    out: Option<PathBuf>,
    /// Pace the simulation to the wall clock instead of running as fast as it can.
    #[arg(long)]
    realtime: bool,
    /// No progress bar.
    #[arg(long)]
    quiet: bool,
    /// Write into `--out` even while another sinew process is writing there (its lock file).
    #[arg(long)]
    force: bool,
}

/// The files a scenario reads: itself, its model file, motion, hand, replay and URDF files.
pub fn scenario_inputs(loaded: &LoadedScenario, scenario_file: &std::path::Path) -> Vec<PathBuf> {
    let s = &loaded.scenario;
    let mut inputs = vec![scenario_file.to_path_buf()];
    inputs.extend(super::model_file(&s.model));
    if let Motion::Mot { file, .. } | Motion::Kinect { file, .. } = &s.motion {
        inputs.push(loaded.resolve(file));
    }
    if let Motion::Kinect { hand: Some(hand), .. } = &s.motion {
        inputs.push(loaded.resolve(&hand.file));
    }
    inputs.extend(s.replay.iter().map(|file| loaded.resolve(file)));
    inputs.extend(s.objects.iter().filter_map(|o| match o {
        Object::Robot(r) => Some(loaded.resolve(&r.urdf)),
        _ => None,
    }));
    inputs
}

/// Runs the command.
pub fn run(args: Args) -> anyhow::Result<()> {
    let loaded = sinew_lab::load(&args.scenario)?;
    let scenario = &loaded.scenario;
    let model = super::load_model(&scenario.model).with_context(|| format!("{}: model", loaded.file))?;
    let out = args.out.clone().unwrap_or_else(|| PathBuf::from("runs").join(&scenario.name));
    let inputs = scenario_inputs(&loaded, &args.scenario);
    super::output::refuse_overwriting_in(&out, &super::output::RUN_OUTPUTS, inputs.iter().map(PathBuf::as_path))?;
    let (_lock, lock_warnings) = super::output::OutputLock::acquire(&out, args.force)?;
    for warning in &lock_warnings {
        eprintln!("warning: {warning}");
    }
    let stop = super::stop_on_signals();
    let bar = if args.quiet { ProgressBar::hidden() } else { ProgressBar::new((scenario.duration * 1000.0).round() as u64) };
    bar.set_style(
        ProgressStyle::with_template("{spinner} {msg} [{bar:40}] {pos}/{len} ms simulated, {elapsed} elapsed, eta {eta}")
            .unwrap_or_else(|_| ProgressStyle::default_bar())
            .progress_chars("=> "),
    );
    bar.set_message(scenario.name.clone());
    let mut progress = |t: f64| bar.set_position((t * 1000.0).round() as u64);
    let outcome =
        sinew_lab::run(&loaded, &model, &out, RunOptions { realtime: args.realtime, progress: Some(&mut progress), stop: Some(&stop), observer: None })?;
    bar.finish_and_clear();
    for warning in &outcome.warnings {
        eprintln!("warning: {warning}");
    }
    if let Some(reason) = &outcome.stopped_because {
        eprintln!("stopped at t = {:.3} s: {reason}; recordings and the report (marked incomplete) are in {}", outcome.simulated, out.display());
    }
    println!(
        "{}: {:.2} s simulated in {:.2} s ({:.2}x real time); report {}",
        scenario.name,
        outcome.simulated,
        outcome.wall,
        outcome.simulated / outcome.wall.max(1e-9),
        out.join("report.md").display()
    );
    if outcome.complete {
        Ok(())
    } else {
        anyhow::bail!("the run did not finish")
    }
}
