//! The header, the counts and scales the parameters give, and the frames' decoding.

use super::{C3dAnalog, C3dError, C3dFile, Parameters, Processor};
use crate::show_number;

/// A C3D block (bytes).
const BLOCK: usize = 512;

/// The header's fields that the data's layout depends on.
struct Header {
    points: usize,
    analog_values: usize,
    first_frame: usize,
    last_frame: usize,
    scale: f64,
    data_start: usize,
    rate: f64,
}

fn header(bytes: &[u8], processor: Processor) -> Header {
    let word = |k: usize| processor.u16([bytes[2 * k - 2], bytes[2 * k - 1]]);
    let real = |k: usize| f64::from(processor.f32([bytes[2 * k - 2], bytes[2 * k - 1], bytes[2 * k], bytes[2 * k + 1]]));
    Header {
        points: usize::from(word(2)),
        analog_values: usize::from(word(3)),
        first_frame: usize::from(word(4)),
        last_frame: usize::from(word(5)),
        scale: real(7),
        data_start: usize::from(word(9)),
        rate: real(11),
    }
}

/// Labels of `count` items from `GROUP:LABELS` (continued), blank or missing ones named
/// `<group>_<k>` (1-based) with a warning.
fn labels(parameters: &Parameters, group: &str, count: usize, file: &str, warnings: &mut Vec<String>) -> Vec<String> {
    let given = parameters.strings_continued(group, "LABELS");
    let mut out = Vec::with_capacity(count);
    let mut unnamed = Vec::new();
    for k in 0..count {
        match given.get(k).filter(|l| !l.is_empty()) {
            Some(label) => out.push(label.clone()),
            None => {
                unnamed.push(k + 1);
                out.push(format!("{}_{}", group.to_ascii_lowercase(), k + 1));
            }
        }
    }
    if let (Some(first), Some(last)) = (unnamed.first(), unnamed.last()) {
        warnings.push(format!(
            "{file}: {group}:LABELS has no label for {} of its {count} items ({first}..{last}); they are named {}_<item>",
            unnamed.len(),
            group.to_ascii_lowercase()
        ));
    }
    let mut seen = std::collections::HashSet::new();
    if let Some(twice) = out.iter().find(|label| !seen.insert(label.as_str())) {
        warnings.push(format!("{file}: {group}:LABELS names `{twice}` more than once; look-ups by name find the first"));
    }
    out
}

/// Metres per unit of `POINT:UNITS`.
fn unit_scale(parameters: &Parameters, file: &str, warnings: &mut Vec<String>) -> Result<(String, f64), C3dError> {
    let units = parameters.strings_continued("POINT", "UNITS");
    let given: Vec<&String> = units.iter().filter(|u| !u.is_empty()).collect();
    let Some(first) = given.first() else {
        warnings.push(format!("{file}: no POINT:UNITS; the points are read in mm (C3D's default)"));
        return Ok(("mm".into(), 1000.0));
    };
    let error = |message: String| C3dError::Parameter { file: file.to_string(), parameter: "POINT:UNITS".into(), message };
    if let Some(other) = given.iter().find(|u| !u.eq_ignore_ascii_case(first)) {
        return Err(error(format!("units `{first}` and `{other}`: one unit for all points expected")));
    }
    let per_metre = match first.to_ascii_lowercase().as_str() {
        "mm" => 1000.0,
        "cm" => 100.0,
        "m" => 1.0,
        other => return Err(error(format!("`{other}`: expected mm, cm or m"))),
    };
    Ok((first.to_string(), per_metre))
}

/// The first value of `GROUP:NAME` as a number (unsigned for integers), if given.
fn number(parameters: &Parameters, group: &str, name: &str) -> Option<f64> {
    parameters.get(group, name).and_then(|p| p.unsigned().first().copied())
}

/// The frame count: `POINT:FRAMES`, else `TRIAL`'s 32-bit fields, else the header's.
fn frame_count(parameters: &Parameters, header: &Header, file: &str, warnings: &mut Vec<String>) -> usize {
    let from_header = if header.last_frame >= header.first_frame { header.last_frame - header.first_frame + 1 } else { 0 };
    let trial = || -> Option<usize> {
        let start = parameters.get("TRIAL", "ACTUAL_START_FIELD")?.unsigned();
        let end = parameters.get("TRIAL", "ACTUAL_END_FIELD")?.unsigned();
        let field = |v: &[f64]| -> Option<usize> { Some(*v.first()? as usize + ((*v.get(1).unwrap_or(&0.0) as usize) << 16)) };
        let (start, end) = (field(&start)?, field(&end)?);
        (end >= start).then(|| end - start + 1)
    };
    let frames = match (number(parameters, "POINT", "FRAMES").map(|f| f as usize), trial()) {
        (_, Some(t)) if t > 65535 => t,
        (Some(f), _) => f,
        (None, Some(t)) => t,
        (None, None) => from_header,
    };
    if frames != from_header && frames <= 65535 {
        warnings.push(format!(
            "{file}: the header's frames {}..{} make {from_header} frames, POINT:FRAMES {frames}: {frames} are read",
            header.first_frame, header.last_frame
        ));
    }
    frames
}

/// Reads the whole file.
pub fn parse(bytes: &[u8], file: &str) -> Result<C3dFile, C3dError> {
    let error = |offset: usize, message: String| C3dError::Format { file: file.to_string(), offset, message };
    if bytes.len() < BLOCK {
        return Err(error(bytes.len(), format!("{} bytes: shorter than a C3D header ({BLOCK} bytes)", bytes.len())));
    }
    if bytes[1] != 0x50 {
        return Err(error(1, format!("0x{:02x}: a C3D file's second byte is 0x50", bytes[1])));
    }
    if bytes[0] == 0 {
        return Err(error(0, "the parameter section's block is 0 (blocks count from 1)".into()));
    }
    let mut warnings = Vec::new();
    let parameters = Parameters::parse(bytes, (usize::from(bytes[0]) - 1) * BLOCK, file, &mut warnings)?;
    let processor = parameters.processor;
    let header = header(bytes, processor);
    let parameter_error = |parameter: &str, message: String| C3dError::Parameter { file: file.to_string(), parameter: parameter.into(), message };

    // Points: the header gives the layout; POINT:USED must agree.
    let points = header.points;
    if let Some(used) = number(&parameters, "POINT", "USED") {
        if used as usize != points {
            return Err(parameter_error("POINT:USED", format!("{used} points, the header {points}")));
        }
    }
    let reals = header.scale < 0.0;
    let point_scale = number(&parameters, "POINT", "SCALE").filter(|s| s.is_finite() && *s != 0.0).unwrap_or(header.scale);
    if (point_scale < 0.0) != reals {
        warnings.push(format!(
            "{file}: POINT:SCALE {} and the header's scale {} differ in sign: the data are read as {} (the header's)",
            show_number(point_scale),
            show_number(header.scale),
            if reals { "reals" } else { "integers" }
        ));
    }
    if !reals && points > 0 && !(point_scale.is_finite() && point_scale != 0.0) {
        return Err(parameter_error("POINT:SCALE", format!("{}: integer points need a finite, non-zero scale", show_number(point_scale))));
    }
    let (point_units, per_metre) = if points > 0 { unit_scale(&parameters, file, &mut warnings)? } else { (String::new(), 1.0) };

    // Analog channels: ANALOG:USED channels of header word 3 / USED sub-frames each.
    let channels = number(&parameters, "ANALOG", "USED").map_or(0, |u| u as usize);
    let analog_per_frame = match (channels, header.analog_values) {
        (0, 0) => 0,
        (0, values) => return Err(parameter_error("ANALOG:USED", format!("no channels, but the header has {values} analog values a frame"))),
        (c, values) if values % c != 0 => {
            return Err(parameter_error("ANALOG:USED", format!("{c} channels do not divide the header's {values} analog values a frame")))
        }
        (c, values) => values / c,
    };
    let analog_param_rate = number(&parameters, "ANALOG", "RATE").filter(|r| r.is_finite() && *r > 0.0);
    let point_rate = [number(&parameters, "POINT", "RATE"), Some(header.rate), analog_param_rate.map(|r| r / analog_per_frame.max(1) as f64)]
        .into_iter()
        .flatten()
        .find(|r| r.is_finite() && *r > 0.0)
        .ok_or_else(|| parameter_error("POINT:RATE", "no positive frame rate in POINT:RATE, the header or ANALOG:RATE".into()))?;
    let analog_rate = analog_param_rate.unwrap_or(point_rate * analog_per_frame as f64);
    if channels > 0 && (analog_rate - point_rate * analog_per_frame as f64).abs() > 1e-6 * analog_rate {
        warnings.push(format!(
            "{file}: ANALOG:RATE {} is not POINT:RATE {} x {analog_per_frame} sub-frames; the samples are timed at ANALOG:RATE",
            show_number(analog_rate),
            show_number(point_rate)
        ));
    }
    let analog = analog_channels(&parameters, channels, file, &mut warnings)?;
    let unsigned = parameters.get("ANALOG", "FORMAT").and_then(|p| p.strings().first()).is_some_and(|f| f.eq_ignore_ascii_case("UNSIGNED"));

    // Where the data start and how many frames they hold.
    let data_start = match (header.data_start, number(&parameters, "POINT", "DATA_START").map(|d| d as usize)) {
        (h, Some(p)) if h > 0 && p > 0 && h != p => {
            warnings.push(format!("{file}: the header's data start (block {h}) and POINT:DATA_START ({p}) differ; the header's is read"));
            h
        }
        (0, Some(p)) if p > 0 => p,
        (h, _) => h,
    };
    if data_start < 2 {
        return Err(error(16, format!("data start block {data_start}: the data follow the header (block 1) and parameters")));
    }
    let frames = frame_count(&parameters, &header, file, &mut warnings);
    let word = if reals { 4 } else { 2 };
    let frame_size = (4 * points + channels * analog_per_frame) * word;
    // Frames without data are still frames (times), but not millions of them.
    if frame_size == 0 && frames > 1 << 20 {
        return Err(parameter_error("POINT:FRAMES", format!("{frames} frames of no data")));
    }
    let data_offset = (data_start - 1) * BLOCK;
    let first_frame = header.first_frame.max(1);
    if let Some(room) = bytes.len().saturating_sub(data_offset).checked_div(frame_size) {
        if room < frames {
            return Err(C3dError::Data {
                file: file.to_string(),
                frame: first_frame + room,
                offset: data_offset + room * frame_size,
                message: format!("the file ({} bytes) ends inside frame {} of {frames} ({frame_size} bytes a frame): truncated", bytes.len(), room + 1),
            });
        }
    }
    let layout = Layout { processor, reals, point_scale, per_metre, points, channels, analog_per_frame, unsigned, data_offset, frame_size, first_frame };
    let (positions, residuals, gaps) = layout.points(bytes, frames, file, &mut warnings);
    let mut c3d = C3dFile {
        file: file.to_string(),
        processor,
        reals,
        point_scale,
        point_rate,
        point_units,
        first_frame,
        markers: labels(&parameters, "POINT", points, file, &mut warnings),
        positions,
        residuals,
        gaps,
        analog_rate,
        analog_per_frame,
        analog,
        parameters,
        warnings: Vec::new(),
    };
    layout.analog(bytes, frames, &mut c3d.analog, file)?;
    c3d.warnings = warnings;
    Ok(c3d)
}

/// Each channel's label, description, unit, scale and offset; samples are filled later.
fn analog_channels(parameters: &Parameters, channels: usize, file: &str, warnings: &mut Vec<String>) -> Result<Vec<C3dAnalog>, C3dError> {
    if channels == 0 {
        return Ok(Vec::new());
    }
    let parameter_error = |parameter: &str, message: String| C3dError::Parameter { file: file.to_string(), parameter: parameter.into(), message };
    let unsigned = parameters.get("ANALOG", "FORMAT").and_then(|p| p.strings().first()).is_some_and(|f| f.eq_ignore_ascii_case("UNSIGNED"));
    let scales = parameters.numbers_continued("ANALOG", "SCALE", false);
    let offsets = parameters.numbers_continued("ANALOG", "OFFSET", unsigned);
    for (name, values) in [("ANALOG:SCALE", &scales), ("ANALOG:OFFSET", &offsets)] {
        if values.len() < channels {
            return Err(parameter_error(name, format!("{} values for {channels} channels (ANALOG:USED)", values.len())));
        }
        if let Some(k) = values[..channels].iter().position(|v| !v.is_finite()) {
            return Err(parameter_error(name, format!("channel {}: {} is not a finite number", k + 1, values[k])));
        }
    }
    let general = match number(parameters, "ANALOG", "GEN_SCALE") {
        Some(g) if g.is_finite() => g,
        Some(g) => return Err(parameter_error("ANALOG:GEN_SCALE", format!("{g} is not a finite number"))),
        None => {
            warnings.push(format!("{file}: no ANALOG:GEN_SCALE; 1 is used"));
            1.0
        }
    };
    let labels = labels(parameters, "ANALOG", channels, file, warnings);
    let units = parameters.strings_continued("ANALOG", "UNITS");
    let descriptions = parameters.strings_continued("ANALOG", "DESCRIPTIONS");
    Ok(labels
        .into_iter()
        .enumerate()
        .map(|(k, label)| C3dAnalog {
            label,
            description: descriptions.get(k).cloned().unwrap_or_default(),
            unit: units.get(k).cloned().unwrap_or_default(),
            scale: scales[k],
            general_scale: general,
            offset: offsets[k],
            samples: Vec::new(),
        })
        .collect())
}

/// How the frames are laid out.
struct Layout {
    processor: Processor,
    reals: bool,
    point_scale: f64,
    per_metre: f64,
    points: usize,
    channels: usize,
    analog_per_frame: usize,
    unsigned: bool,
    data_offset: usize,
    frame_size: usize,
    first_frame: usize,
}

/// Positions, residuals and gap counts, as [`C3dFile`] holds them.
type Points = (Vec<Vec<Option<[f64; 3]>>>, Vec<Vec<Option<f64>>>, Vec<usize>);

impl Layout {
    /// The value at byte `at` (bounds checked by the caller's frame count).
    fn value(&self, bytes: &[u8], at: usize) -> f64 {
        if self.reals {
            f64::from(self.processor.f32([bytes[at], bytes[at + 1], bytes[at + 2], bytes[at + 3]]))
        } else {
            f64::from(self.processor.i16([bytes[at], bytes[at + 1]]))
        }
    }

    fn points(&self, bytes: &[u8], frames: usize, file: &str, warnings: &mut Vec<String>) -> Points {
        let word = if self.reals { 4 } else { 2 };
        let mut positions = Vec::with_capacity(frames);
        let mut residuals = Vec::with_capacity(frames);
        let mut gaps = vec![0; self.points];
        let mut non_finite: Option<(usize, usize)> = None;
        let scale = self.point_scale.abs();
        for frame in 0..frames {
            let start = self.data_offset + frame * self.frame_size;
            let mut row = Vec::with_capacity(self.points);
            let mut row_residuals = Vec::with_capacity(self.points);
            for point in 0..self.points {
                let at = start + point * 4 * word;
                let fourth_at = at + 3 * word;
                // Negative fourth word: invalid (for reals, the sign bit, as -0.0 and -1.0 are written).
                let (invalid, fourth) = if self.reals {
                    let real = self.processor.f32([bytes[fourth_at], bytes[fourth_at + 1], bytes[fourth_at + 2], bytes[fourth_at + 3]]);
                    (real.is_sign_negative(), if real.is_finite() { real as i64 } else { 0 })
                } else {
                    let w = self.processor.i16([bytes[fourth_at], bytes[fourth_at + 1]]);
                    (w < 0, i64::from(w))
                };
                let xyz = [0, 1, 2].map(|axis| self.value(bytes, at + axis * word));
                if invalid || !xyz.iter().all(|v| v.is_finite()) {
                    if !invalid {
                        non_finite.get_or_insert((frame, point));
                    }
                    gaps[point] += 1;
                    row.push(None);
                    row_residuals.push(None);
                    continue;
                }
                let factor = if self.reals { 1.0 } else { self.point_scale };
                row.push(Some(xyz.map(|v| v * factor / self.per_metre)));
                row_residuals.push(Some((fourth & 0xff) as f64 * scale / self.per_metre));
            }
            positions.push(row);
            residuals.push(row_residuals);
        }
        if let Some((frame, point)) = non_finite {
            warnings.push(format!(
                "{file}: frame {} point {}: valid by its residual but not finite (NaN or infinite): read as a gap, as are any later",
                self.first_frame + frame,
                point + 1
            ));
        }
        (positions, residuals, gaps)
    }

    fn analog(&self, bytes: &[u8], frames: usize, channels: &mut [C3dAnalog], file: &str) -> Result<(), C3dError> {
        let word = if self.reals { 4 } else { 2 };
        for channel in channels.iter_mut() {
            channel.samples.reserve(frames * self.analog_per_frame);
        }
        for frame in 0..frames {
            let start = self.data_offset + frame * self.frame_size + self.points * 4 * word;
            for sub in 0..self.analog_per_frame {
                for (c, channel) in channels.iter_mut().enumerate() {
                    let at = start + (sub * self.channels + c) * word;
                    let raw = if !self.reals && self.unsigned { f64::from(self.processor.u16([bytes[at], bytes[at + 1]])) } else { self.value(bytes, at) };
                    let value = (raw - channel.offset) * channel.scale * channel.general_scale;
                    if !value.is_finite() {
                        return Err(C3dError::Data {
                            file: file.to_string(),
                            frame: self.first_frame + frame,
                            offset: at,
                            message: format!("analog channel {} ({}), sub-frame {}: {raw} is not a finite sample", c + 1, channel.label, sub + 1),
                        });
                    }
                    channel.samples.push(value);
                }
            }
        }
        Ok(())
    }
}
