//! `sinew run`: the main job — a living-lab scenario, headless, with recordings and a report.

use anyhow::Context;
use indicatif::{ProgressBar, ProgressStyle};
use sinew_lab::RunOptions;
use std::path::PathBuf;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;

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
}

/// Runs the command.
pub fn run(args: Args) -> anyhow::Result<()> {
    let loaded = sinew_lab::load(&args.scenario)?;
    let scenario = &loaded.scenario;
    let model = super::load_model(&scenario.model).with_context(|| format!("{}: model", loaded.file))?;
    let out = args.out.clone().unwrap_or_else(|| PathBuf::from("runs").join(&scenario.name));
    let stop = Arc::new(AtomicBool::new(false));
    {
        let stop = stop.clone();
        // A second Ctrl-C while the first is being handled ends the process the usual way.
        let _ = ctrlc::set_handler(move || stop.store(true, Ordering::Relaxed));
    }
    let bar = if args.quiet { ProgressBar::hidden() } else { ProgressBar::new((scenario.duration * 1000.0).round() as u64) };
    bar.set_style(ProgressStyle::with_template("{spinner} {msg} [{bar:40}] {pos}/{len} ms simulated, {elapsed} elapsed, eta {eta}").unwrap_or_else(|_| ProgressStyle::default_bar()).progress_chars("=> "));
    bar.set_message(scenario.name.clone());
    let mut progress = |t: f64| bar.set_position((t * 1000.0).round() as u64);
    let outcome = sinew_lab::run(&loaded, &model, &out, RunOptions { realtime: args.realtime, progress: Some(&mut progress), stop: Some(&stop), observer: None })?;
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
