//! OpenSim storage files (`.mot`, `.sto`): a header of `key=value` lines closed by `endheader`,
//! a line of tab- (or space-) separated column labels starting with `time`, then one row of
//! numbers per sample.
//!
//! What is read follows OpenSim 4.6 (`tools/opensim_storage_cases.py` runs its `Storage` and
//! `TimeSeriesTable` readers on the cases of `tests/data/mot/`): the rows are what follows the
//! column labels, whatever the header's `nRows` and `nColumns` say (a disagreement is a
//! warning; OpenSim's `TimeSeriesTable` ignores both, its older `Storage` misreads); a blank line
//! is passed over (as `Storage` does; `TimeSeriesTable` stops there), with a warning. Refused, as
//! OpenSim's `TimeSeriesTable` refuses: no `endheader`, a first column that is not `time`, a row
//! with more or fewer values than labels, times that do not increase. Also refused although
//! OpenSim reads them (as NaN): values that are not finite numbers, since no motion can follow
//! them. A file with no rows is read (OpenSim reads it) but maps onto no motion.
//!
//! [`Storage`] is the file as written (labels, times, values, `inDegrees`); [`CoordinateMotion`]
//! maps it onto a model's coordinates: columns matched by coordinate name (after renames),
//! rotational coordinates converted to radians when the file is in degrees, coordinates the file
//! lacks reported by name.

use sinew_model::{CoordinateKind, Model, MotionType};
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
    /// A value no person has (beyond [`MAX_ANGLE`] or [`MAX_TRANSLATION`]).
    #[error("{file}: column `{column}`, row {row} (time {time} s): {message}")]
    Value {
        /// The file.
        file: String,
        /// The column's label.
        column: String,
        /// The data row (1-based, after the labels).
        row: usize,
        /// Its time (s).
        time: f64,
        /// What is wrong, with the value.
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
    /// Where the file disagrees with itself but OpenSim reads it (`nRows`, `nColumns` against
    /// the data, blank lines, no rows), each naming the file and line.
    pub warnings: Vec<String>,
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
        let mut declared_rows: Option<(usize, usize)> = None;
        let mut declared_columns: Option<(usize, usize)> = None;
        let mut warnings = Vec::new();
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
                    // OpenSim's TimeSeriesTable ignores both; they are checked against the data
                    // below, for warnings.
                    "nRows" | "datarows" | "nColumns" | "datacolumns" => match value.parse::<usize>() {
                        Ok(count) if key.ends_with("ows") => declared_rows = Some((number, count)),
                        Ok(count) => declared_columns = Some((number, count)),
                        Err(_) => warnings.push(format!("{file}:{number}: {key}={value} is not a count: ignored (the data gives the count)")),
                    },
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
        if let Some((line, columns)) = declared_columns.filter(|&(_, c)| c != labels.len() + 1) {
            warnings.push(format!(
                "{file}:{line}: the header declares nColumns={columns} but line {label_line} labels {} columns (time and {}): the labels are read",
                labels.len() + 1,
                labels.len()
            ));
        }
        let mut times = Vec::new();
        let mut values = Vec::new();
        let mut blank_lines = Vec::new();
        let mut last_row_line = 0;
        for (number, line) in lines {
            if line.trim().is_empty() {
                blank_lines.push(number);
                continue;
            }
            last_row_line = number;
            let row: Vec<f64> = split(line)
                .enumerate()
                .map(|(k, token)| match token.parse::<f64>() {
                    Ok(v) if v.is_finite() => Ok(v),
                    _ => Err(error(
                        number,
                        format!(
                            "column {} (`{}`): \"{token}\" is not a finite number",
                            k + 1,
                            if k == 0 { "time" } else { labels.get(k - 1).map_or("beyond the labelled columns", String::as_str) }
                        ),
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
        // Blank lines at the end are what editors leave; only those between rows are reported.
        blank_lines.retain(|&l| l < last_row_line);
        if let Some(&first) = blank_lines.first() {
            warnings.push(format!(
                "{file}:{first}: {} blank line(s) between rows, passed over (OpenSim's Storage reads on; its TimeSeriesTable stops at the first)",
                blank_lines.len()
            ));
        }
        if times.is_empty() {
            warnings.push(format!("{file}:{}: no data rows", text.lines().count()));
        }
        if let Some((line, rows)) = declared_rows.filter(|&(_, r)| r != times.len()) {
            warnings.push(format!("{file}:{line}: the header declares nRows={rows} but the file has {} rows: the {} rows are read", times.len(), times.len()));
        }
        Ok(Storage { file: file.to_string(), name, labels, times, values, in_degrees, warnings })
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
    /// A motion of all of `model`'s coordinates as OpenSim's tools write one (`inDegrees=yes`,
    /// columns in model order): `rows[k]` holds every coordinate at `times[k]` (rad, m), and
    /// the [`MotionType::Rotational`] ones are written in degrees, the others as they are
    /// (OpenSim's convention, which [`CoordinateMotion::from_storage`] reads back).
    pub fn of_coordinates(model: &Model, name: &str, times: Vec<f64>, rows: &[Vec<f64>]) -> Storage {
        let in_degrees: Vec<bool> = (0..model.coordinates.len()).map(|i| model.motion_type(i) == MotionType::Rotational).collect();
        let values = rows.iter().map(|row| row.iter().zip(&in_degrees).map(|(v, &d)| if d { v.to_degrees() } else { *v }).collect()).collect();
        Storage {
            file: String::new(),
            name: name.to_string(),
            labels: model.coordinates.iter().map(|c| c.name.clone()).collect(),
            times,
            values,
            in_degrees: true,
            warnings: Vec::new(),
        }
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
    /// The storage's warnings ([`Storage::warnings`]).
    pub warnings: Vec<String>,
}

/// The largest rotational coordinate value a motion may give (rad): 10 rad (573°), more than
/// any joint of a person turns (a full turn is 6.28 rad) yet above any unwrapped angle a motion
/// capture writes. A larger value is a broken file (1e300 degrees ran to an RMS of `inf`).
pub const MAX_ANGLE: f64 = 10.0;

/// The largest translational coordinate value a motion may give (m): 10 m, more than a lab.
pub const MAX_TRANSLATION: f64 = 10.0;

impl CoordinateMotion {
    /// Maps `storage` onto `model`. `renames` are `(from, to)` pairs applied to the file's
    /// labels first (`--rename r_elbow_flex=elbow_flexion`). A file in degrees is converted to
    /// radians for the coordinates OpenSim converts: those of [`MotionType::Rotational`]; a
    /// coupled one (MoBL-ARMS's `deviation`, `flexion`) is read as written, in radians, as
    /// OpenSim writes and reads it.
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
        let renamed: Vec<&str> =
            storage.labels.iter().map(|label| renames.iter().find(|(from, _)| from == label).map_or(label.as_str(), |(_, to)| to.as_str())).collect();
        if storage.times.is_empty() {
            return Err(StorageError::Model { file: storage.file.clone(), message: "no data rows: no motion to follow".into() });
        }
        let mut coordinates = vec![None; model.coordinates.len()];
        let mut unused_columns = Vec::new();
        for (column, label) in renamed.iter().enumerate() {
            match model.coordinate_index(label) {
                Some(i) if coordinates[i].is_some() => {
                    return Err(StorageError::Model { file: storage.file.clone(), message: format!("two columns give coordinate {label}") })
                }
                Some(i) => {
                    let rotational = model.coordinates[i].kind == CoordinateKind::Rotational;
                    let converted = storage.in_degrees && model.motion_type(i) == MotionType::Rotational;
                    let factor = if converted { 1f64.to_radians() } else { 1.0 };
                    let (bound, unit) = if rotational { (MAX_ANGLE, "rad") } else { (MAX_TRANSLATION, "m") };
                    let samples: Vec<f64> = storage.values.iter().map(|row| row[column] * factor).collect();
                    if let Some(row) = samples.iter().position(|v| v.is_nan() || v.abs() > bound) {
                        let written = storage.values[row][column];
                        return Err(StorageError::Value {
                            file: storage.file.clone(),
                            column: storage.labels[column].clone(),
                            row: row + 1,
                            time: storage.times[row],
                            message: format!(
                                "{}{} is beyond ±{bound} {unit}, more than a person's {label} can reach",
                                crate::show_number(written),
                                if converted { " deg" } else { "" }
                            ),
                        });
                    }
                    coordinates[i] = Some(samples);
                }
                None => unused_columns.push(storage.labels[column].clone()),
            }
        }
        if coordinates.iter().all(Option::is_none) {
            return Err(StorageError::Model {
                file: storage.file.clone(),
                message: format!("no column matches a coordinate of model {} (columns: {}; use renames to map them)", model.name, storage.labels.join(", ")),
            });
        }
        Ok(CoordinateMotion { times: storage.times.clone(), coordinates, unused_columns, warnings: storage.warnings.clone() })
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
