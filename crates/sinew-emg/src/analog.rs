//! Analog recordings (EMG) in the CSV text that lab software exports, read into uniformly
//! sampled channels.
//!
//! Three layouts are recognised, each by its first line:
//! - **Plain**: a line of labels whose first is a time label (`time`, `t`, `time (s)`,
//!   `time[s]`, `X[s]`), then one row of numbers per sample up to the first blank line; tab-,
//!   comma- or semicolon-separated (semicolons with decimal commas, `0,25`, as locales with a
//!   decimal comma export). Lines before the labels (a header) are passed over.
//! - **Delsys** (EMGworks and Trigno Discover exports): header rows (application, date, sensor
//!   names) before a label line in which every channel follows its own time column (`X[s]`,
//!   `X [s]`); channels sampled slower than others end early, their cells left empty.
//! - **Vicon Nexus** (its CSV export's `Devices` section): `Devices`, the analog rate, a row of
//!   device names (each over its first column), the labels `Frame`, `Sub Frame` and the
//!   channels, a row of units, then rows until a blank line (the next section, e.g.
//!   `Trajectories`, is not read). The sample's time is `(frame − 1) / frame rate + sub frame /
//!   analog rate`, with `frame rate = analog rate / sub frames per frame`.
//!
//! A channel's label may carry its unit in parentheses (`EMG 1 (mV)`); Nexus gives units in their
//! own row. Units are kept as written (normalisation makes EMG unit-free): a unit that is not a
//! voltage (`V`, `mV`, `uV`, `µV`) is a warning, not an error.
//!
//! Refused, each naming the file, the line and the column (1-based): a cell that is not a
//! finite number (NaN gaps must be filled or cut first), a row with more cells than labels, a
//! value after a channel's column has ended (a gap), times that do not increase or that leave a
//! uniform grid (a dropped or doubled sample), Nexus frames out of sequence, and a file without
//! labels or samples.

use std::path::Path;
use thiserror::Error;

/// Why an analog recording could not be read.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum AnalogError {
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

/// Which software's layout a file has.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum AnalogLayout {
    /// One time column, then the channels.
    Plain,
    /// Each channel after its own time column (Delsys EMGworks, Trigno Discover).
    Delsys,
    /// Vicon Nexus's `Devices` section: frame and sub frame, then the channels.
    ViconNexus,
    /// A C3D file's analog channels (read by `sinew_input::C3dFile`, not from text).
    C3d,
}

/// One uniformly sampled channel.
#[derive(Clone, Debug, PartialEq)]
pub struct AnalogChannel {
    /// The label as written, its unit in parentheses removed (`EMG 1 (mV)` gives `EMG 1`).
    pub label: String,
    /// The device it came from (the device row of a Vicon Nexus export).
    pub device: Option<String>,
    /// The unit, if the file gives one.
    pub unit: Option<String>,
    /// Samples per second (Hz).
    pub rate: f64,
    /// The first sample's time (s).
    pub start: f64,
    /// The samples, in the file's unit.
    pub samples: Vec<f64>,
}

impl AnalogChannel {
    /// The time of sample `index` (s).
    pub fn time(&self, index: usize) -> f64 {
        self.start + index as f64 / self.rate
    }

    /// All sample times (s).
    pub fn times(&self) -> Vec<f64> {
        (0..self.samples.len()).map(|i| self.time(i)).collect()
    }
}

/// An analog recording's channels.
#[derive(Clone, Debug, PartialEq)]
pub struct AnalogRecording {
    /// The file's name (for messages).
    pub file: String,
    /// Its layout.
    pub layout: AnalogLayout,
    /// The channels, in the file's order.
    pub channels: Vec<AnalogChannel>,
    /// What the file does oddly but is read anyway (units that are not voltages), each naming
    /// the file and line.
    pub warnings: Vec<String>,
}

impl AnalogRecording {
    /// Reads a file.
    pub fn read(path: impl AsRef<Path>) -> Result<AnalogRecording, AnalogError> {
        let path = path.as_ref();
        let file = path.display().to_string();
        let bytes = std::fs::read(path).map_err(|e| AnalogError::Io { file: file.clone(), message: e.to_string() })?;
        // Lab exports are often Latin-1 (`µV`): invalid UTF-8 is replaced, not refused.
        AnalogRecording::parse(&String::from_utf8_lossy(&bytes), &file)
    }

    /// Parses a file's text; `file` names it in errors.
    pub fn parse(text: &str, file: &str) -> Result<AnalogRecording, AnalogError> {
        let lines: Vec<(usize, &str)> = text.lines().enumerate().map(|(i, l)| (i + 1, l.trim_end_matches('\r').trim_start_matches('\u{feff}'))).collect();
        let parser = Parser { file, lines: &lines };
        let first = lines.iter().find(|(_, l)| !l.trim().is_empty() && !l.trim_start().starts_with('#'));
        let Some(&(first_line, first_text)) = first else {
            return Err(parser.error(lines.len().max(1), None, "no labels: the file is empty".into()));
        };
        let delimiter = delimiter_of(first_text);
        if cells(first_text, delimiter).first().is_some_and(|c| c.eq_ignore_ascii_case("devices")) {
            return parser.nexus(first_line);
        }
        // The label line: the first whose first cell is a time label.
        let Some(&(label_line, label_text)) = lines.iter().find(|(_, l)| {
            let d = delimiter_of(l);
            cells(l, d).first().is_some_and(|c| is_time_label(c))
        }) else {
            return Err(parser.error(
                first_line,
                Some(1),
                format!(
                    "no line of labels starting with a time column (`time`, `X[s]`) and no Vicon `Devices` line; the first line starts `{}`",
                    cells(first_text, delimiter).first().map_or("", |s| s.as_str())
                ),
            ));
        };
        parser.columns(label_line, label_text)
    }

    /// The channel labelled `label` (exactly, or ignoring case if no label matches exactly),
    /// or, written `device/label`, that device's channel.
    pub fn channel(&self, label: &str) -> Option<&AnalogChannel> {
        let matches = |exact: bool| {
            self.channels.iter().find(|c| {
                let same = |a: &str, b: &str| if exact { a == b } else { a.eq_ignore_ascii_case(b) };
                same(&c.label, label) || c.device.as_deref().is_some_and(|d| same(&format!("{d}/{}", c.label), label))
            })
        };
        matches(true).or_else(|| matches(false))
    }
}

/// Whether a label names a time column.
fn is_time_label(cell: &str) -> bool {
    let squeezed: String = cell.chars().filter(|c| !c.is_whitespace()).collect::<String>().to_ascii_lowercase();
    matches!(squeezed.as_str(), "time" | "t" | "time(s)" | "time[s]" | "x[s]" | "x(s)" | "time_s" | "seconds")
}

/// The delimiter of a line: tab if it has one, else semicolon if it has one (the export of a
/// locale writing decimal commas, as Delsys software does in Dutch or German), else comma.
fn delimiter_of(line: &str) -> char {
    if line.contains('\t') {
        '\t'
    } else if line.contains(';') {
        ';'
    } else {
        ','
    }
}

/// A line's cells, trimmed, surrounding double quotes removed (a quoted cell may hold the
/// delimiter; `""` inside it is one quote).
fn cells(line: &str, delimiter: char) -> Vec<String> {
    let mut out = Vec::new();
    let mut cell = String::new();
    let mut quoted = false;
    let mut chars = line.chars().peekable();
    while let Some(c) = chars.next() {
        match c {
            '"' if quoted && chars.peek() == Some(&'"') => {
                cell.push('"');
                chars.next();
            }
            '"' => quoted = !quoted,
            c if c == delimiter && !quoted => out.push(std::mem::take(&mut cell).trim().to_string()),
            c => cell.push(c),
        }
    }
    out.push(cell.trim().to_string());
    out
}

/// A label's unit in trailing parentheses or brackets: `EMG 1 (mV)` is (`EMG 1`, `mV`).
fn split_unit(label: &str) -> (String, Option<String>) {
    for (open, close) in [('(', ')'), ('[', ']')] {
        if let Some(stripped) = label.strip_suffix(close) {
            if let Some(k) = stripped.rfind(open) {
                let unit = stripped[k + open.len_utf8()..].trim();
                if !unit.is_empty() {
                    return (stripped[..k].trim().to_string(), Some(unit.to_string()));
                }
            }
        }
    }
    (label.to_string(), None)
}

/// Whether a unit is a voltage.
fn is_voltage(unit: &str) -> bool {
    matches!(unit, "V" | "mV" | "uV" | "µV" | "μV" | "microvolts" | "millivolts" | "volts")
}

struct Parser<'a> {
    file: &'a str,
    lines: &'a [(usize, &'a str)],
}

/// A cell's number, or why not. A decimal comma (`0,25`: one comma, no point) is read as a
/// decimal point.
fn number(cell: &str) -> Result<f64, String> {
    let parsed =
        cell.parse::<f64>().or_else(|e| if cell.matches(',').count() == 1 && !cell.contains('.') { cell.replace(',', ".").parse::<f64>() } else { Err(e) });
    match parsed {
        Ok(v) if v.is_finite() => Ok(v),
        Ok(v) => Err(format!("{v} is not a finite number (fill or cut the gap first)")),
        Err(_) => Err(format!("\"{cell}\" is not a number")),
    }
}

/// Checks that `times` lie on a uniform grid and gives its (rate, start): every step within a
/// quarter of the median step (a dropped or doubled sample makes one step twice or zero times
/// as long, and is named where it is; the rounding of exported times, 1e-6 s of a 5e-4 s period
/// for Delsys, is far inside), and every time within a quarter period of the grid of the mean
/// period (no slow drift). `Err((index, message))`.
fn uniform_rate(times: &[f64]) -> Result<(f64, f64), (usize, String)> {
    if times.len() < 2 {
        return Err((0, format!("{} sample(s): a rate needs at least two", times.len())));
    }
    for k in 1..times.len() {
        if times[k] <= times[k - 1] {
            return Err((k, format!("time {} does not increase (previous {})", times[k], times[k - 1])));
        }
    }
    let mut steps: Vec<f64> = times.windows(2).map(|w| w[1] - w[0]).collect();
    steps.sort_by(f64::total_cmp);
    let median = steps[steps.len() / 2];
    for k in 1..times.len() {
        let step = times[k] - times[k - 1];
        if (step - median).abs() > 0.25 * median {
            return Err((k, format!("a step of {step:.6} s after {} where the file steps by {median:.6} s: a dropped or doubled sample?", times[k - 1])));
        }
    }
    let period = (times[times.len() - 1] - times[0]) / (times.len() - 1) as f64;
    for (k, &t) in times.iter().enumerate() {
        let expected = times[0] + k as f64 * period;
        if (t - expected).abs() > 0.25 * period {
            return Err((k, format!("time {t} drifts off the uniform grid of {period:.6} s ({} Hz) by {:.6} s", 1.0 / period, t - expected)));
        }
    }
    Ok((1.0 / period, times[0]))
}

impl Parser<'_> {
    fn error(&self, line: usize, column: Option<usize>, message: String) -> AnalogError {
        AnalogError::Format { file: self.file.to_string(), line, column, message }
    }

    /// The lines after line `after_line` that hold data: up to the first blank line.
    fn data_lines(&self, after_line: usize) -> impl Iterator<Item = (usize, &str)> + '_ {
        self.lines.iter().skip_while(move |(n, _)| *n <= after_line).take_while(|(_, l)| !l.trim().is_empty()).map(|&(n, l)| (n, l))
    }

    /// Plain and Delsys layouts: time columns and the channels after each.
    fn columns(&self, label_line: usize, label_text: &str) -> Result<AnalogRecording, AnalogError> {
        let delimiter = delimiter_of(label_text);
        let labels = cells(label_text, delimiter);
        // Trailing empty labels (a trailing delimiter) are dropped.
        let width = labels.iter().rposition(|l| !l.is_empty()).map_or(0, |k| k + 1);
        let labels = &labels[..width];
        let time_columns: Vec<usize> = (0..width).filter(|&k| is_time_label(&labels[k])).collect();
        let layout = if time_columns.len() > 1 { AnalogLayout::Delsys } else { AnalogLayout::Plain };
        let mut channel_columns = Vec::new();
        for k in 0..width {
            if time_columns.contains(&k) {
                continue;
            }
            if labels[k].is_empty() {
                return Err(self.error(label_line, Some(k + 1), "an empty label".into()));
            }
            channel_columns.push(k);
        }
        if channel_columns.is_empty() {
            return Err(self.error(label_line, None, "no channel columns after the time column".into()));
        }
        // Columns' values, each until its first empty cell.
        let mut values: Vec<Vec<f64>> = vec![Vec::new(); width];
        let mut ended: Vec<Option<usize>> = vec![None; width];
        let mut row_lines = Vec::new();
        for (number_line, line) in self.data_lines(label_line) {
            row_lines.push(number_line);
            let row = cells(line, delimiter);
            let row_width = row.iter().rposition(|c| !c.is_empty()).map_or(0, |k| k + 1);
            if row_width > width {
                return Err(self.error(number_line, Some(width + 1), format!("{row_width} cells for {width} labelled columns")));
            }
            // One time column: every row is whole (a short row is a truncated file). Delsys
            // channels sampled slower end early, their cells empty.
            if layout == AnalogLayout::Plain && row_width < width {
                return Err(self.error(number_line, Some(row_width + 1), format!("{row_width} cells for {width} labelled columns (a truncated row?)")));
            }
            for (k, cell) in row.iter().enumerate().take(width) {
                if cell.is_empty() {
                    ended[k].get_or_insert(number_line);
                    continue;
                }
                if let Some(end) = ended[k] {
                    return Err(self.error(
                        number_line,
                        Some(k + 1),
                        format!("`{}` has a value after its empty cell on line {end}: a gap (fill or cut it first)", labels[k]),
                    ));
                }
                values[k].push(number(cell).map_err(|m| self.error(number_line, Some(k + 1), format!("`{}`: {m}", labels[k])))?);
            }
            for k in row.len()..width {
                ended[k].get_or_insert(number_line);
            }
        }
        if values.iter().all(Vec::is_empty) {
            return Err(self.error(label_line, None, "no samples after the labels".into()));
        }
        let line_of = |row: usize| row_lines.get(row).copied().unwrap_or(label_line);
        let mut channels = Vec::new();
        let mut warnings = Vec::new();
        for &k in &channel_columns {
            // Its time column: the nearest one to its left (Plain: the one time column, wherever).
            let time_column = time_columns.iter().rev().find(|&&t| t < k).or(time_columns.first()).copied().unwrap_or(0);
            let times = &values[time_column];
            let n = values[k].len();
            if n > times.len() {
                return Err(self.error(
                    line_of(times.len()),
                    Some(time_column + 1),
                    format!("`{}` has {n} samples but its time column only {}", labels[k], times.len()),
                ));
            }
            let (rate, start) = uniform_rate(&times[..n])
                .map_err(|(i, m)| self.error(line_of(i), Some(time_column + 1), format!("`{}` (for `{}`): {m}", labels[time_column], labels[k])))?;
            let (label, unit) = split_unit(&labels[k]);
            if let Some(unit) = unit.as_deref().filter(|u| !is_voltage(u)) {
                warnings.push(format!("{}:{label_line}:{}: `{label}` is in `{unit}`, not a voltage: read as written", self.file, k + 1));
            }
            channels.push(AnalogChannel { label, device: None, unit, rate, start, samples: std::mem::take(&mut values[k]) });
        }
        Ok(AnalogRecording { file: self.file.to_string(), layout, channels, warnings })
    }

    /// Vicon Nexus's `Devices` section, whose `Devices` line is `devices_line`.
    fn nexus(&self, devices_line: usize) -> Result<AnalogRecording, AnalogError> {
        let mut header = self.lines.iter().skip_while(|(n, _)| *n <= devices_line);
        let mut next =
            |what: &str| header.next().copied().ok_or_else(|| self.error(devices_line, None, format!("the `Devices` section ends before its {what}")));
        let (rate_line, rate_text) = next("rate line")?;
        let delimiter = delimiter_of(rate_text);
        let rate_cell = cells(rate_text, delimiter).into_iter().next().unwrap_or_default();
        let rate = number(&rate_cell).map_err(|m| self.error(rate_line, Some(1), format!("the analog rate: {m}")))?;
        if rate <= 0.0 {
            return Err(self.error(rate_line, Some(1), format!("the analog rate {rate} Hz: expected a positive number")));
        }
        let (_, device_text) = next("device row")?;
        let devices = cells(device_text, delimiter);
        let (label_line, label_text) = next("labels")?;
        let labels = cells(label_text, delimiter);
        let (units_line, units_text) = next("units row")?;
        let units = cells(units_text, delimiter);
        let squeeze = |s: &str| s.chars().filter(|c| !c.is_whitespace()).collect::<String>().to_ascii_lowercase();
        if labels.len() < 3 || squeeze(&labels[0]) != "frame" || squeeze(&labels[1]) != "subframe" {
            return Err(self.error(label_line, Some(1), "expected the labels `Frame`, `Sub Frame` and the channels".into()));
        }
        let width = labels.iter().rposition(|l| !l.is_empty()).map_or(0, |k| k + 1);
        if width < 3 {
            return Err(self.error(label_line, None, "no channel columns after `Frame` and `Sub Frame`".into()));
        }
        for k in 2..width {
            if labels[k].is_empty() {
                return Err(self.error(label_line, Some(k + 1), "an empty label".into()));
            }
        }
        let mut frames: Vec<(i64, i64)> = Vec::new();
        let mut values: Vec<Vec<f64>> = vec![Vec::new(); width];
        let mut row_lines = Vec::new();
        for (line_number, line) in self.data_lines(units_line) {
            row_lines.push(line_number);
            let row = cells(line, delimiter);
            let row_width = row.iter().rposition(|c| !c.is_empty()).map_or(0, |k| k + 1);
            if row_width != width {
                let column = if row_width > width { width + 1 } else { row_width + 1 };
                return Err(self.error(line_number, Some(column), format!("{row_width} cells for {width} labelled columns")));
            }
            let index = |k: usize| -> Result<i64, AnalogError> {
                let v = number(&row[k]).map_err(|m| self.error(line_number, Some(k + 1), format!("`{}`: {m}", labels[k])))?;
                // Up to 2^50: whole numbers an f64 holds exactly, far past any recording.
                if v.fract() != 0.0 || !(0.0..=1.0e15).contains(&v) {
                    return Err(self.error(line_number, Some(k + 1), format!("`{}` {v}: expected a whole number from 0 to 10^15", labels[k])));
                }
                Ok(v as i64)
            };
            frames.push((index(0)?, index(1)?));
            for k in 2..width {
                values[k].push(number(&row[k]).map_err(|m| self.error(line_number, Some(k + 1), format!("`{}`: {m}", labels[k])))?);
            }
        }
        let Some(&(first_frame, first_sub)) = frames.first() else {
            return Err(self.error(units_line, None, "no samples in the `Devices` section".into()));
        };
        // Sub frames per frame: one more than the largest seen (a file of one frame may not show
        // them all; then its frame rate is not needed: the rows are consecutive sub frames).
        let per_frame = frames.iter().map(|&(_, s)| s).max().unwrap_or(0) + 1;
        for (i, pair) in frames.windows(2).enumerate() {
            let ((f0, s0), (f1, s1)) = (pair[0], pair[1]);
            let expected = if s0 + 1 < per_frame { (f0, s0 + 1) } else { (f0 + 1, 0) };
            if (f1, s1) != expected {
                return Err(self.error(
                    row_lines[i + 1],
                    Some(1),
                    format!(
                        "frame {f1}, sub frame {s1} after frame {f0}, sub frame {s0}: expected frame {}, sub frame {} (a dropped or repeated sample)",
                        expected.0, expected.1
                    ),
                ));
            }
        }
        let start = (first_frame - 1).max(0) as f64 * per_frame as f64 / rate + first_sub as f64 / rate;
        let mut warnings = Vec::new();
        let mut channels = Vec::new();
        for k in 2..width {
            let unit = units.get(k).filter(|u| !u.is_empty()).cloned();
            if let Some(unit) = unit.as_deref().filter(|u| !is_voltage(u)) {
                warnings.push(format!("{}:{units_line}:{}: `{}` is in `{unit}`, not a voltage: read as written", self.file, k + 1, labels[k]));
            }
            let device = (0..=k).rev().find_map(|c| devices.get(c).filter(|s| !s.is_empty()).cloned());
            channels.push(AnalogChannel { label: labels[k].clone(), device, unit, rate, start, samples: std::mem::take(&mut values[k]) });
        }
        Ok(AnalogRecording { file: self.file.to_string(), layout: AnalogLayout::ViconNexus, channels, warnings })
    }
}
