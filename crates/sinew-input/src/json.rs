//! Reading pieces of JSON that came from a file or a socket: numbers that must be finite,
//! points, and JSON-lines files. Every failure names where in the object it happened.

use nalgebra::Vector3;
use serde_json::Value;
use std::path::Path;
use thiserror::Error;

/// What is wrong with one field of a JSON object, and where (`pose_world_landmarks[12]`, ...).
#[derive(Debug, Error, Clone, PartialEq)]
#[error("{place}: {message}")]
pub struct FieldError {
    /// Where in the object: a dotted path with list indices.
    pub place: String,
    /// What is wrong.
    pub message: String,
}

impl FieldError {
    /// An error at `place`.
    pub fn new(place: impl Into<String>, message: impl Into<String>) -> FieldError {
        FieldError { place: place.into(), message: message.into() }
    }
}

/// Why a JSON-lines file (MediaPipe, Leap Motion) could not be read.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum LinesError {
    /// The file could not be read.
    #[error("{file}: {message}")]
    Io {
        /// The file.
        file: String,
        /// The system's message.
        message: String,
    },
    /// A line is not JSON.
    #[error("{file}:{line}:{column}: malformed JSON: {message}")]
    Json {
        /// The file.
        file: String,
        /// Line (1-based).
        line: usize,
        /// Column (1-based).
        column: usize,
        /// What is wrong.
        message: String,
    },
    /// A line is JSON but not a frame of the expected format.
    #[error("{file}:{line}: {place}: {message}")]
    Format {
        /// The file.
        file: String,
        /// Line (1-based).
        line: usize,
        /// Where in the line's object.
        place: String,
        /// What is wrong.
        message: String,
    },
}

/// Reads a whole file as text, naming it on failure.
pub(crate) fn read_text(path: &Path) -> Result<String, LinesError> {
    std::fs::read_to_string(path).map_err(|e| LinesError::Io { file: path.display().to_string(), message: e.to_string() })
}

/// Parses every non-blank line of `text` with `frame` (given the line's object and its 1-based
/// line number); `file` names the text in errors.
pub(crate) fn parse_lines<T>(text: &str, file: &str, mut frame: impl FnMut(&Value, usize) -> Result<T, FieldError>) -> Result<Vec<T>, LinesError> {
    let mut out = Vec::new();
    for (k, line) in text.lines().enumerate() {
        if line.trim().is_empty() {
            continue;
        }
        let value: Value = serde_json::from_str(line).map_err(|e| LinesError::Json {
            file: file.to_string(),
            line: k + 1,
            column: e.column(),
            message: json_message(line, &e),
        })?;
        let parsed = frame(&value, k + 1).map_err(|e| LinesError::Format { file: file.to_string(), line: k + 1, place: e.place, message: e.message })?;
        out.push(parsed);
    }
    Ok(out)
}

/// serde_json's message, with a hint when the text holds `NaN` or `Infinity` (which many
/// encoders write but JSON does not allow).
pub(crate) fn json_message(text: &str, error: &serde_json::Error) -> String {
    let near = text.get(error.column().saturating_sub(1)..).unwrap_or("");
    let non_finite = ["NaN", "Infinity", "-Infinity", "nan", "inf"].iter().any(|t| near.starts_with(t));
    if non_finite {
        format!("{error} (a non-finite number such as NaN or Infinity: JSON has none, send null or leave the value out)")
    } else {
        error.to_string()
    }
}

/// The finite number at `object[name]`.
pub(crate) fn finite(object: &Value, name: &str) -> Result<f64, FieldError> {
    match object.get(name) {
        None | Some(Value::Null) => Err(FieldError::new(name, "missing")),
        Some(v) => v.as_f64().filter(|x| x.is_finite()).ok_or_else(|| FieldError::new(name, format!("not a finite number: {v}"))),
    }
}

/// The integer at `object[name]`, `None` when absent.
pub(crate) fn optional_int(object: &Value, name: &str) -> Result<Option<i64>, FieldError> {
    match object.get(name) {
        None | Some(Value::Null) => Ok(None),
        Some(v) => v.as_i64().map(Some).ok_or_else(|| FieldError::new(name, format!("not an integer: {v}"))),
    }
}

/// The list at `object[name]`, `None` when absent or null.
pub(crate) fn optional_list<'a>(object: &'a Value, name: &str) -> Result<Option<&'a [Value]>, FieldError> {
    match object.get(name) {
        None | Some(Value::Null) => Ok(None),
        Some(Value::Array(a)) => Ok(Some(a)),
        Some(v) => Err(FieldError::new(name, format!("not a list: {}", kind(v)))),
    }
}

/// `[x, y, z, rest...]` as a point and the numbers after it; `None` when any of the first
/// `want` entries is null or not finite (a joint the tracker did not see). A list shorter than
/// `want` or holding something other than numbers and nulls is an error.
pub(crate) fn numbers(value: &Value, want: usize, place: &str) -> Result<Option<Vec<f64>>, FieldError> {
    let list = value.as_array().ok_or_else(|| FieldError::new(place, format!("not a list of numbers: {}", kind(value))))?;
    if list.len() < want {
        return Err(FieldError::new(place, format!("{} numbers, expected {want}", list.len())));
    }
    let mut out = Vec::with_capacity(want);
    for (i, v) in list.iter().take(want).enumerate() {
        match v {
            Value::Null => return Ok(None),
            Value::Number(n) => match n.as_f64().filter(|x| x.is_finite()) {
                Some(x) => out.push(x),
                None => return Ok(None),
            },
            other => return Err(FieldError::new(format!("{place}[{i}]"), format!("not a number: {}", kind(other)))),
        }
    }
    Ok(Some(out))
}

/// `[x, y, z]` as a point (see [`numbers`]); `null` (a point the tracker lost) is `None`.
pub(crate) fn point(value: &Value, place: &str) -> Result<Option<Vector3<f64>>, FieldError> {
    if value.is_null() {
        return Ok(None);
    }
    Ok(numbers(value, 3, place)?.map(|v| Vector3::new(v[0], v[1], v[2])))
}

/// A short description of a JSON value's kind, for messages.
pub(crate) fn kind(value: &Value) -> &'static str {
    match value {
        Value::Null => "null",
        Value::Bool(_) => "a boolean",
        Value::Number(_) => "a number",
        Value::String(_) => "a string",
        Value::Array(_) => "a list",
        Value::Object(_) => "an object",
    }
}
