//! Import errors: each names the file, the element and its line.

use thiserror::Error;

/// Why an MJCF file could not be imported.
#[derive(Debug, Clone, Error, PartialEq)]
#[error("{file}{}: {}{message}", line.map(|l| format!(":{l}")).unwrap_or_default(), if element.is_empty() { String::new() } else { format!("<{element}>: ") })]
pub struct MjcfError {
    /// The file (or `<string>` for text given directly).
    pub file: String,
    /// The element, with its name when it has one: `joint[elbow_flexion]`.
    pub element: String,
    /// The line (1-based), where known.
    pub line: Option<u32>,
    /// What is wrong.
    pub message: String,
}

impl MjcfError {
    /// An error about the whole file (unreadable, not UTF-8).
    pub fn file(file: &str, message: impl Into<String>) -> MjcfError {
        MjcfError { file: file.to_string(), element: String::new(), line: None, message: message.into() }
    }
}
