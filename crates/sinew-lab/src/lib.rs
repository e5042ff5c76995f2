//! The living lab: a room of rapier bodies (sliding door, bed, the RT-1 walker or any URDF
//! robot, barbell, floor mat), virtual sensors with the article's signals, scenario files, and
//! the main job that runs them ([`run`]): motion → target lengths → PID → muscles → skeleton,
//! with the room pushing back on the hand.

#![warn(missing_docs)]

pub mod experiment;
pub mod lab;
pub mod live;
pub mod motion;
pub mod observe;
pub mod person;
pub mod pipeline;
pub mod reach;
pub mod record;
pub mod replay;
pub mod report;
pub mod run_recorder;
pub mod runner;
pub mod scenario;
pub mod scene;
pub mod sensors;
pub mod support;
pub mod targets;
pub mod urdf;

pub use lab::Lab;
pub use person::{step_room, HandLoad, Person};
pub use pipeline::{Pipeline, TargetSource};
pub use run_recorder::RunRecorder;
pub use runner::{run_ticks, RunOptions, RunOutcome, RunRecordings, ScenarioRun};
pub use scenario::{load, parse, LoadedScenario, Scenario, ScenarioError};

use thiserror::Error;

/// Runs a scenario ([`run_ticks`]) and writes its report ([`report::write`]) into `out`:
/// `sinew run`'s job.
pub fn run(loaded: &LoadedScenario, model: &sinew_model::Model, out: &std::path::Path, options: RunOptions) -> Result<RunOutcome, LabError> {
    let outcome = run_ticks(loaded, model, out, options)?;
    report::write(loaded, &outcome)?;
    Ok(outcome)
}

/// Why a run cannot go on.
#[derive(Debug, Error)]
pub enum LabError {
    /// The scenario is wrong (names the field).
    #[error(transparent)]
    Scenario(#[from] ScenarioError),
    /// The model cannot be used.
    #[error("model: {0}")]
    Model(String),
    /// An input file (motion, replay) is wrong.
    #[error("input: {0}")]
    Input(String),
    /// A configuration value that cannot be used (names the field).
    #[error("configuration: {0}")]
    Config(String),
    /// An output cannot be written.
    #[error("output: {0}")]
    Output(String),
    /// The simulation refused an input or diverged.
    #[error(transparent)]
    Simulation(#[from] sinew_engine::SimulationError),
}
