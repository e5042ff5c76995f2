//! What can go wrong while building or stepping a simulation.

use thiserror::Error;

/// An error from building or stepping a [`crate::Simulation`].
#[derive(Debug, Error)]
pub enum SimulationError {
    /// The model cannot be simulated.
    #[error("model: {0}")]
    Model(String),
    /// A name that the model does not have.
    #[error("no {kind} named `{name}` in the model")]
    UnknownName {
        /// What was looked for (coordinate, muscle, body).
        kind: &'static str,
        /// The name given.
        name: String,
    },
    /// An input of the wrong size or a non-finite value.
    #[error("bad input: {0}")]
    BadInput(String),
    /// The simulation left the physically meaningful: the state was restored to the last good
    /// tick, and `culprit` says what went first.
    #[error("simulation diverged at t = {time:.4} s: {culprit}")]
    Diverged {
        /// Simulated time of the tick that failed (s).
        time: f64,
        /// The coordinate, body or muscle that went first, and how.
        culprit: String,
    },
}
