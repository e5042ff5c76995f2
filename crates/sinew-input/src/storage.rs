//! OpenSim storage files (`.mot`, `.sto`): a header of `key=value` lines closed by `endheader`,
//! a line of tab- (or space-) separated column labels starting with `time`, then one row of
//! numbers per sample.
//!
//! [`Storage`] is the file as written (labels, times, values, `inDegrees`); [`CoordinateMotion`]
//! maps it onto a model's coordinates: columns matched by coordinate name (after renames),
//! rotational coordinates converted to radians when the file is in degrees, coordinates the file
//! lacks reported by name.

use sinew_model::{CoordinateKind, Model};
use std::fmt::Write as _;
use std::path::Path;
use thiserror::Error;

/// Why a storage file could not be read or mapped.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum StorageError {
    /// The file could not be read.
    #[error("{file}: {message}")]
    Io {
        /// The file.
        file: String,
        /// The system's message.
        message: String,
    },
    /// The file's content is malformed.
    #[error("{file}:{line}: {message}")]
    Format {
        /// The file.
        file: String,
        /// The line (1-based).
        line: usize,
        /// What is wrong.
        message: String,
    },
    /// The file does not fit the model.
    #[error("{file}: {message}")]
    Model {
        /// The file.
        file: String,
        /// What is wrong.
        message: String,
    },
}

/// A storage file's content.
#[derive(Clone, Debug, PartialEq)]
pub struct Storage {
    /// The file's name (for messages).
    pub file: String,
    /// The first header line (the storage's name), if any.
    pub name: String,
    /// Column labels after `time`.
    pub labels: Vec<String>,
    /// Sample times (s), strictly increasing.
    pub times: Vec<f64>,
    /// `values[row][column]`, as written.
    pub values: Vec<Vec<f64>>,
    /// The header's `inDegrees` (OpenSim's default when absent: no).
    pub in_degrees: bool,
}

impl Storage {
    /// Reads a storage file.
    pub fn read(path: impl AsRef<Path>) -> Result<Storage, StorageError> {
        let path = path.as_ref();
        let file = path.display().to_string();
        let text = std::fs::read_to_string(path).map_err(|e| StorageError::Io { file: file.clone(), message: e.to_string() })?;
        Storage::parse(&text, &file)
    }

    /// Parses a storage file's text; `file` names it in errors.
    pub fn parse(text: &str, file: &str) -> Result<Storage, StorageError> {
        let error = |line: usize, message: String| StorageError::Format { file: file.to_string(), line, message };
        let mut lines = text.lines().enumerate().map(|(i, l)| (i + 1, l.trim_end_matches('\r')));
        let mut name = String::new();
        let mut in_degrees = false;
        let mut declared_rows: Option<usize> = None;
        let mut header_closed = false;
        for (number, line) in lines.by_ref() {
            let trimmed = line.trim();
            if trimmed.eq_ignore_ascii_case("endheader") {
                header_closed = true;
                break;
            }
            if let Some((key, value)) = trimmed.split_once('=') {
                let (key, value) = (key.trim(), value.trim());
                match key {
                    "inDegrees" => {
                        in_degrees = match value.to_ascii_lowercase().as_str() {
                            "yes" | "true" => true,
                            "no" | "false" => false,
                            other => return Err(error(number, format!("inDegrees={other}: expected yes or no"))),
                        }
                    }
                    "nRows" | "datarows" => {
                        declared_rows = Some(value.parse().map_err(|_| error(number, format!("{key}={value} is not a count")))?)
                    }
                    _ => {}
                }
            } else if number == 1 {
                name = trimmed.to_string();
            }
        }
        if !header_closed {
            return Err(error(text.lines().count().max(1), "no `endheader` line: not an OpenSim storage file".into()));
        }
        let Some((label_line, labels_text)) = lines.by_ref().find(|(_, l)| !l.trim().is_empty()) else {
            return Err(error(text.lines().count(), "no column labels after `endheader`".into()));
        };
        let mut labels: Vec<String> = split(labels_text).map(str::to_string).collect();
        if labels.first().map(|l| l.eq_ignore_ascii_case("time")) != Some(true) {
            return Err(error(label_line, format!("the first column is `{}`, not `time`", labels.first().map_or("", String::as_str))));
        }
        labels.remove(0);
        let mut times = Vec::new();
        let mut values = Vec::new();
        for (number, line) in lines {
            if line.trim().is_empty() {
                continue;
            }
            let row: Vec<f64> = split(line)
                .enumerate()
                .map(|(k, token)| match token.parse::<f64>() {
                    Ok(v) if v.is_finite() => Ok(v),
                    _ => Err(error(
                        number,
                        format!("column {} (`{}`): \"{token}\" is not a finite number", k + 1, if k == 0 { "time" } else { &labels[k - 1] }),
                    )),
                })
                .collect::<Result<_, _>>()?;
            if row.len() != labels.len() + 1 {
                return Err(error(number, format!("{} values for {} columns", row.len(), labels.len() + 1)));
            }
            if let Some(&last) = times.last() {
                if row[0] <= last {
                    return Err(error(number, format!("time {} does not increase (previous {last})", row[0])));
                }
            }
            times.push(row[0]);
            values.push(row[1..].to_vec());
        }
        if times.is_empty() {
            return Err(error(text.lines().count(), "no data rows".into()));
        }
        if let Some(rows) = declared_rows {
            if rows != times.len() {
                return Err(error(1, format!("the header declares {rows} rows but the file has {}", times.len())));
            }
        }
        Ok(Storage { file: file.to_string(), name, labels, times, values, in_degrees })
    }

    /// The file's text, as OpenSim writes it (tab-separated, `inDegrees` as given).
    pub fn to_text(&self) -> String {
        let mut text = String::new();
        let _ = writeln!(text, "{}", if self.name.is_empty() { "sinew" } else { &self.name });
        let _ = writeln!(text, "version=1");
        let _ = writeln!(text, "nRows={}", self.times.len());
        let _ = writeln!(text, "nColumns={}", self.labels.len() + 1);
        let _ = writeln!(text, "inDegrees={}", if self.in_degrees { "yes" } else { "no" });
        let _ = writeln!(text, "endheader");
        let _ = writeln!(text, "time\t{}", self.labels.join("\t"));
        for (t, row) in self.times.iter().zip(&self.values) {
            let _ = write!(text, "{t:.8}");
            for v in row {
                let _ = write!(text, "\t{v:.10}");
            }
            text.push('\n');
        }
        text
    }

    /// Index of the column labelled `label`.
    pub fn column(&self, label: &str) -> Option<usize> {
        self.labels.iter().position(|l| l == label)
    }
}

fn split(line: &str) -> impl Iterator<Item = &str> {
    line.split(['\t', ' ', ',']).filter(|t| !t.is_empty())
}

/// A storage file mapped onto a model's coordinates, in SI (rad, m).
#[derive(Clone, Debug, PartialEq)]
pub struct CoordinateMotion {
    /// Sample times (s).
    pub times: Vec<f64>,
    /// For each model coordinate (model order), its samples, or `None` when the file lacks it.
    pub coordinates: Vec<Option<Vec<f64>>>,
    /// Column labels that match no coordinate (after renames), ignored.
    pub unused_columns: Vec<String>,
}

impl CoordinateMotion {
    /// Maps `storage` onto `model`. `renames` are `(from, to)` pairs applied to the file's
    /// labels first (`--rename r_elbow_flex=elbow_flexion`). A file in degrees is converted to
    /// radians for rotational coordinates only.
    pub fn from_storage(storage: &Storage, model: &Model, renames: &[(String, String)]) -> Result<CoordinateMotion, StorageError> {
        for (from, to) in renames {
            if model.coordinate_index(to).is_none() {
                return Err(StorageError::Model {
                    file: storage.file.clone(),
                    message: format!("--rename {from}={to}: model {} has no coordinate `{to}`", model.name),
                });
            }
            if storage.column(from).is_none() {
                return Err(StorageError::Model {
                    file: storage.file.clone(),
                    message: format!("--rename {from}=…: the file has no column `{from}` (its columns: {})", storage.labels.join(", ")),
                });
            }
        }
        let renamed: Vec<&str> = storage
            .labels
            .iter()
            .map(|label| renames.iter().find(|(from, _)| from == label).map_or(label.as_str(), |(_, to)| to.as_str()))
            .collect();
        let mut coordinates = vec![None; model.coordinates.len()];
        let mut unused_columns = Vec::new();
        for (column, label) in renamed.iter().enumerate() {
            match model.coordinate_index(label) {
                Some(i) if coordinates[i].is_some() => {
                    return Err(StorageError::Model { file: storage.file.clone(), message: format!("two columns give coordinate {label}") })
                }
                Some(i) => {
                    let factor = if storage.in_degrees && model.coordinates[i].kind == CoordinateKind::Rotational { 1f64.to_radians() } else { 1.0 };
                    coordinates[i] = Some(storage.values.iter().map(|row| row[column] * factor).collect());
                }
                None => unused_columns.push(storage.labels[column].clone()),
            }
        }
        if coordinates.iter().all(Option::is_none) {
            return Err(StorageError::Model {
                file: storage.file.clone(),
                message: format!(
                    "no column matches a coordinate of model {} (columns: {}; use renames to map them)",
                    model.name,
                    storage.labels.join(", ")
                ),
            });
        }
        Ok(CoordinateMotion { times: storage.times.clone(), coordinates, unused_columns })
    }

    /// Names of the model's coordinates the file lacks.
    pub fn missing<'m>(&self, model: &'m Model) -> Vec<&'m str> {
        model.coordinates.iter().zip(&self.coordinates).filter(|(_, c)| c.is_none()).map(|(c, _)| c.name.as_str()).collect()
    }

    /// The value of coordinate `index` at time `t`, linearly interpolated (held at the ends);
    /// `None` when the file lacks the coordinate.
    pub fn value_at(&self, index: usize, t: f64) -> Option<f64> {
        let samples = self.coordinates[index].as_ref()?;
        let k = self.times.partition_point(|&x| x <= t);
        Some(match k {
            0 => samples[0],
            k if k >= self.times.len() => samples[self.times.len() - 1],
            k => {
                let (t0, t1) = (self.times[k - 1], self.times[k]);
                samples[k - 1] + (samples[k] - samples[k - 1]) * (t - t0) / (t1 - t0)
            }
        })
    }
}
