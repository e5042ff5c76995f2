//! OpenSim's marker trajectories (`.trc`, "PathFileType 4"), as OpenSim's `TRCFileAdapter` and
//! motion-capture software write them: tab-separated,
//!
//! ```text
//! PathFileType  4  (X/Y/Z)  trial.trc
//! DataRate  CameraRate  NumFrames  NumMarkers  Units  OrigDataRate  OrigDataStartFrame  OrigNumFrames
//! 100  100  2  2  mm  100  1  2
//! Frame#  Time  R.Shoulder  <tab>  <tab>  R.Elbow
//!               X1  Y1  Z1  X2  Y2  Z2
//! <blank line, often>
//! 1  0.00  1.0  2.0  3.0  4.0  5.0  6.0
//! ```
//!
//! The header's values are matched to its keys in order, empty cells passed over (writers pad
//! them with double tabs). Positions come out in metres (the header's `Units`: `mm`, `cm` or
//! `m`). A marker whose cells
//! in a frame are empty or NaN (how writers leave a gap in its trajectory) is `None` in that
//! frame, and its gaps are counted; a frame is never dropped. Refused, each naming the file,
//! the line and, where one cell is at fault, the column (1-based): a header without its rate,
//! counts or units, units other than those three, a row with more cells than the markers take
//! or a truncated one (fewer cells than `Frame#`, `Time` and one whole marker's), a cell that
//! is not a number, a marker with some of X, Y, Z given and others not, times that do not
//! increase. Where the file disagrees with itself but can be read (`NumFrames`, `NumMarkers`
//! against the data, a missing last marker's cells), a warning names the line.

use std::path::Path;
use thiserror::Error;

/// Why a `.trc` file could not be read.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum TrcError {
    /// The file could not be read.
    #[error("{file}: {message}")]
    Io {
        /// The file.
        file: String,
        /// The system's message.
        message: String,
    },
    /// The text is malformed at a line (and a column, when one cell is at fault).
    #[error("{file}:{line}:{}: {message}", column.map_or_else(|| "-".to_string(), |c| c.to_string()))]
    Format {
        /// The file.
        file: String,
        /// The line (1-based).
        line: usize,
        /// The column (1-based), if one cell is at fault.
        column: Option<usize>,
        /// What is wrong.
        message: String,
    },
}

/// A `.trc` file's marker trajectories.
#[derive(Clone, Debug, PartialEq)]
pub struct TrcFile {
    /// The file's name (for messages).
    pub file: String,
    /// `DataRate` (Hz).
    pub data_rate: f64,
    /// `CameraRate` (Hz).
    pub camera_rate: f64,
    /// `Units` as written (`mm`, `cm`, `m`); positions are converted to metres.
    pub units: String,
    /// Marker names, in the file's order.
    pub markers: Vec<String>,
    /// `Frame#` of each frame.
    pub frame_numbers: Vec<i64>,
    /// Each frame's time (s), strictly increasing.
    pub times: Vec<f64>,
    /// `positions[frame][marker]` in metres, `None` where the marker is missing.
    pub positions: Vec<Vec<Option<[f64; 3]>>>,
    /// For each marker, the frames in which it is missing.
    pub gaps: Vec<usize>,
    /// Where the file disagrees with itself but is read, each naming the file and line.
    pub warnings: Vec<String>,
}

impl TrcFile {
    /// Reads a file.
    pub fn read(path: impl AsRef<Path>) -> Result<TrcFile, TrcError> {
        let path = path.as_ref();
        let file = path.display().to_string();
        let bytes = std::fs::read(path).map_err(|e| TrcError::Io { file: file.clone(), message: e.to_string() })?;
        TrcFile::parse(&String::from_utf8_lossy(&bytes), &file)
    }

    /// Index of the marker named `name`.
    pub fn marker(&self, name: &str) -> Option<usize> {
        self.markers.iter().position(|m| m == name)
    }

    /// Parses a file's text; `file` names it in errors.
    pub fn parse(text: &str, file: &str) -> Result<TrcFile, TrcError> {
        let error = |line: usize, column: Option<usize>, message: String| TrcError::Format { file: file.to_string(), line, column, message };
        let lines: Vec<&str> = text.lines().map(|l| l.trim_end_matches('\r').trim_start_matches('\u{feff}')).collect();
        // Tab-separated; a file without a single tab is split on runs of spaces (it can then
        // hold no empty cell).
        let tabbed = text.contains('\t');
        let cells = |line: &str| -> Vec<String> {
            if tabbed {
                line.split('\t').map(|c| c.trim().to_string()).collect()
            } else {
                line.split_whitespace().map(str::to_string).collect()
            }
        };
        let line = |n: usize| {
            lines.get(n - 1).copied().ok_or_else(|| error(lines.len().max(1), None, format!("the file ends at line {} inside its header", lines.len())))
        };
        let first = line(1)?.trim_start();
        if !first.get(..12).is_some_and(|c| c.eq_ignore_ascii_case("PathFileType")) {
            return Err(error(1, Some(1), format!("`{}`: a .trc file starts with `PathFileType`", first.chars().take(40).collect::<String>())));
        }
        // The header's keys and values, each with its column (1-based): empty cells are passed
        // over, as OpenSim's reader passes them (common writers pad the values with double tabs).
        let non_empty =
            |text: &str| -> Vec<(usize, String)> { cells(text).into_iter().enumerate().filter(|(_, c)| !c.is_empty()).map(|(k, c)| (k + 1, c)).collect() };
        let keys = non_empty(line(2)?);
        let values = non_empty(line(3)?);
        let field = |name: &str| -> Result<(usize, String), TrcError> {
            let k =
                keys.iter().position(|(_, key)| key.eq_ignore_ascii_case(name)).ok_or_else(|| error(2, None, format!("no `{name}` in the header's keys")))?;
            let (column, value) =
                values.get(k).ok_or_else(|| error(3, None, format!("no value for `{name}` (the {}th key; line 3 has {} values)", k + 1, values.len())))?;
            Ok((*column, value.clone()))
        };
        let positive = |name: &str| -> Result<f64, TrcError> {
            let (column, value) = field(name)?;
            match value.parse::<f64>() {
                Ok(v) if v.is_finite() && v > 0.0 => Ok(v),
                _ => Err(error(3, Some(column), format!("`{name}` = \"{value}\": expected a positive number"))),
            }
        };
        let count = |name: &str| -> Result<(usize, usize), TrcError> {
            let (column, value) = field(name)?;
            value.parse::<usize>().map(|v| (column, v)).map_err(|_| error(3, Some(column), format!("`{name}` = \"{value}\": expected a count")))
        };
        let data_rate = positive("DataRate")?;
        let camera_rate = positive("CameraRate")?;
        let (_, declared_frames) = count("NumFrames")?;
        let (_, declared_markers) = count("NumMarkers")?;
        let (units_column, units) = field("Units")?;
        // Divided, not multiplied by 1e-3: a correctly rounded quotient, so 200.5 mm is the
        // double nearest 0.2005 m.
        let per_metre = match units.as_str() {
            "mm" => 1000.0,
            "cm" => 100.0,
            "m" => 1.0,
            other => return Err(error(3, Some(units_column), format!("units `{other}`: expected mm, cm or m"))),
        };
        let labels = cells(line(4)?);
        if labels.len() < 2 || !labels[0].eq_ignore_ascii_case("Frame#") || !labels[1].eq_ignore_ascii_case("Time") {
            return Err(error(4, Some(1), "expected the labels `Frame#`, `Time` and the markers".into()));
        }
        // Marker names at columns 3, 6, 9, ... (1-based); the two cells after each are empty.
        let mut markers = Vec::new();
        for (k, label) in labels.iter().enumerate().skip(2) {
            if label.is_empty() {
                continue;
            }
            if tabbed && (k - 2) % 3 != 0 {
                return Err(error(4, Some(k + 1), format!("marker `{label}` at column {}: marker names stand at columns 3, 6, 9, ...", k + 1)));
            }
            markers.push(label.clone());
        }
        if markers.is_empty() {
            return Err(error(4, None, "no marker names".into()));
        }
        let mut warnings = Vec::new();
        if declared_markers != markers.len() {
            warnings.push(format!("{file}:3: NumMarkers={declared_markers} but line 4 names {} markers: the names are read", markers.len()));
        }
        let width = 2 + 3 * markers.len();
        let mut frame_numbers = Vec::new();
        let mut times = Vec::new();
        let mut positions = Vec::new();
        let mut gaps = vec![0; markers.len()];
        let mut short_rows = Vec::new();
        // Line 5 holds the X1 Y1 Z1 labels; the rows follow, blank lines passed over.
        for (index, row_text) in lines.iter().enumerate().skip(5) {
            let number = index + 1;
            if row_text.trim().is_empty() {
                continue;
            }
            let row = cells(row_text);
            let row_width = row.iter().rposition(|c| !c.is_empty()).map_or(0, |k| k + 1);
            if row_width > width {
                return Err(error(number, Some(width + 1), format!("{row_width} cells for {} markers ({width} columns)", markers.len())));
            }
            if row.len() < 5 {
                return Err(error(
                    number,
                    Some(row.len() + 1),
                    format!("{} cells: a row holds `Frame#`, `Time` and at least one marker's X, Y, Z (a truncated row?)", row.len()),
                ));
            }
            if row.len() < width {
                short_rows.push(number);
            }
            let cell = |k: usize| row.get(k).map_or("", |s| s.as_str());
            let frame = cell(0)
                .parse::<f64>()
                .ok()
                .filter(|f| f.fract() == 0.0)
                .ok_or_else(|| error(number, Some(1), format!("`Frame#` \"{}\" is not a whole number", cell(0))))?;
            let time = cell(1)
                .parse::<f64>()
                .ok()
                .filter(|t| t.is_finite())
                .ok_or_else(|| error(number, Some(2), format!("`Time` \"{}\" is not a finite number", cell(1))))?;
            if let Some(&last) = times.last() {
                if time <= last {
                    return Err(error(number, Some(2), format!("time {time} does not increase (previous {last})")));
                }
            }
            let mut frame_positions = Vec::with_capacity(markers.len());
            for (m, name) in markers.iter().enumerate() {
                let mut xyz = [0.0; 3];
                let mut given = 0;
                for (axis, value) in xyz.iter_mut().enumerate() {
                    let k = 2 + 3 * m + axis;
                    let text = cell(k);
                    if text.is_empty() {
                        continue;
                    }
                    match text.parse::<f64>() {
                        Ok(v) if v.is_nan() => {}
                        Ok(v) if v.is_finite() => {
                            *value = v / per_metre;
                            given += 1;
                        }
                        _ => return Err(error(number, Some(k + 1), format!("`{name}` {}: \"{text}\" is not a number", ["X", "Y", "Z"][axis]))),
                    }
                }
                match given {
                    3 => frame_positions.push(Some(xyz)),
                    0 => {
                        gaps[m] += 1;
                        frame_positions.push(None);
                    }
                    _ => return Err(error(number, Some(2 + 3 * m + 1), format!("`{name}` has {given} of its X, Y, Z: all three or none"))),
                }
            }
            frame_numbers.push(frame as i64);
            times.push(time);
            positions.push(frame_positions);
        }
        if times.is_empty() {
            return Err(error(lines.len().max(5), None, "no frames".into()));
        }
        if let Some(&first_short) = short_rows.first() {
            warnings.push(format!("{file}:{first_short}: {} row(s) end before the last markers' cells: those markers are missing there", short_rows.len()));
        }
        if declared_frames != times.len() {
            warnings.push(format!("{file}:3: NumFrames={declared_frames} but the file has {} frames: the frames are read", times.len()));
        }
        Ok(TrcFile { file: file.to_string(), data_rate, camera_rate, units, markers, frame_numbers, times, positions, gaps, warnings })
    }
}
