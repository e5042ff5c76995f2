//! Errors of model loading and validation.

use thiserror::Error;

/// Why a model could not be loaded or is inconsistent.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum ModelError {
    /// The file could not be read.
    #[error("{path}: {message}")]
    Io {
        /// File path.
        path: String,
        /// The system's message.
        message: String,
    },
    /// The JSON is malformed or does not match the format.
    #[error("{}line {line}, column {column}: {message}", file.as_deref().map(|f| format!("{f}: ")).unwrap_or_default())]
    Json {
        /// Line (1-based).
        line: usize,
        /// Column (1-based).
        column: usize,
        /// What is wrong.
        message: String,
        /// File, when known.
        #[doc(hidden)]
        file: Option<String>,
    },
    /// The file's format version is not one this build reads.
    #[error("model format version {0} is not supported (this build reads version {supported})", supported = crate::FORMAT_VERSION)]
    UnsupportedVersion(u32),
    /// A part of the model is inconsistent.
    #[error("{}{what}: {reason}", file.as_deref().map(|f| format!("{f}: ")).unwrap_or_default())]
    Invalid {
        /// The part, e.g. `muscle DELT1, path point DELT1-P1`.
        what: String,
        /// What is wrong with it.
        reason: String,
        /// File, when known.
        #[doc(hidden)]
        file: Option<String>,
    },
}

impl ModelError {
    /// An inconsistency in `what`.
    pub fn invalid(what: impl Into<String>, reason: impl Into<String>) -> Self {
        ModelError::Invalid { what: what.into(), reason: reason.into(), file: None }
    }

    /// The same error, saying which file it was found in.
    pub fn in_file(self, path: &std::path::Path) -> Self {
        let name = Some(path.display().to_string());
        match self {
            ModelError::Json { line, column, message, .. } => ModelError::Json { line, column, message, file: name },
            ModelError::Invalid { what, reason, .. } => ModelError::Invalid { what, reason, file: name },
            other => other,
        }
    }
}
