//! Why the viewer cannot show a scenario or a recording.

use thiserror::Error;

/// Why the viewer cannot start or go on.
#[derive(Debug, Error)]
pub enum ViewerError {
    /// The scenario, its model or its room is wrong (names the field).
    #[error(transparent)]
    Lab(#[from] sinew_lab::LabError),
    /// The scenario file is wrong.
    #[error(transparent)]
    Scenario(#[from] sinew_lab::ScenarioError),
    /// The simulation refused something.
    #[error(transparent)]
    Simulation(#[from] sinew_engine::SimulationError),
    /// A recording to replay is missing or malformed.
    #[error("recording {file}: {reason}")]
    Recording {
        /// The file.
        file: String,
        /// What is wrong.
        reason: String,
    },
    /// The model cannot be used.
    #[error("model: {0}")]
    Model(String),
    /// The live run stopped before its first tick.
    #[error("the live run did not start: {0}")]
    LiveStart(String),
}
