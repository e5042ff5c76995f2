//! `sinew`: import OpenSim models, inspect them, and (in later stages) simulate them.

mod commands;
mod plot;

use clap::{Parser, Subcommand};
use std::process::ExitCode;

/// sinew — a real-time upper-limb musculoskeletal simulator.
#[derive(Parser)]
#[command(name = "sinew", version, about)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Import an OpenSim .osim model into sinew's JSON model format.
    Import(commands::import::Args),
    /// Print the summary of a model (a sinew .json file, an .osim file, an MJCF .xml file or an
    /// embedded name).
    Summary(commands::summary::Args),
    /// Muscle lengths and moment arms (-dL/dq) at poses or over a sweep, with SVG plots.
    MomentArms(commands::moment_arms::Args),
    /// The largest isometric torque the muscles can produce about each free coordinate, in each
    /// direction (full activation, zero speed), at poses or over a sweep, with SVG strength curves.
    Strength(commands::strength::Args),
    /// Fit every muscle path with polynomials (the engine's fast path model) and write the fit.
    FitPaths(commands::fit_paths::Args),
    /// Mass matrix and gravity holding torques in the free coordinates at poses.
    Dynamics(commands::dynamics::Args),
    /// Run a living-lab scenario (the main job): recordings, plots and a report.
    Run(commands::run::Args),
    /// Follow a recorded motion (.mot) with the muscles; last line: JSON RMS error per coordinate.
    Track(commands::track::Args),
    /// The live mode: UDP input streams in, 1 kHz real-time simulation, muscle states out over UDP.
    Serve(commands::serve::Args),
    /// Open the living-lab viewer (the `sinew-viewer` binary): a live run or a recording.
    View(commands::view::Args),
    /// The article's experiments (`step-response`: the elbow tracking table and plots).
    Experiment(commands::experiment::Args),
    /// Compare surface EMG with a run's simulated activations: the article's Eq. 17 per muscle
    /// and action (its Table 3), plots; last line: JSON success rates.
    Emg(commands::emg::Args),
    /// Marker IK of a .trc or .c3d trial with the model's markers (OpenSim's weighted least squares),
    /// or a Leap hand recording (.jsonl) onto the forearm, wrist and (MyoArm) digits, written as
    /// OpenSim's .mot and per-frame errors; last line: JSON summary.
    Ik(commands::ik::Args),
    /// Steps per second of the muscle-driven simulation (one JSON line, like MuJoCo's baseline).
    Bench(commands::bench::Args),
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Import(args) => commands::import::run(args),
        Command::Summary(args) => commands::summary::run(args),
        Command::MomentArms(args) => commands::moment_arms::run(args),
        Command::Strength(args) => commands::strength::run(args),
        Command::Dynamics(args) => commands::dynamics::run(args),
        Command::FitPaths(args) => commands::fit_paths::run(args),
        Command::Bench(args) => commands::bench::run(args),
        Command::Ik(args) => commands::ik::run(args),
        Command::Emg(args) => commands::emg::run(args),
        Command::Run(args) => commands::run::run(args),
        Command::Experiment(args) => commands::experiment::run(args),
        Command::Track(args) => commands::track::run(args),
        Command::Serve(args) => commands::serve::run(args),
        Command::View(args) => commands::view::run(args),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(error) => {
            eprintln!("error: {error:#}");
            ExitCode::FAILURE
        }
    }
}
