//! C3D motion-capture files (c3d.org's format, as Vicon, Qualisys, BTS, NDI Optotrak, Kistler
//! and other systems write them): the 3D points (markers) with their labels, rate, units and
//! residuals, and the analog channels (EMG, force plates) with their labels, rate and units,
//! scaled as the file says.
//!
//! A file is 512-byte blocks: a header (block 1), the parameter section
//! ([`parameters`]) and the data. Numbers are in the writing processor's format ([`Processor`]:
//! Intel, DEC or MIPS) and the data are 16-bit integers or reals, as the header's scale factor
//! says (negative: reals). Each frame holds every point's X, Y, Z and a fourth word, then the
//! analog samples of that frame's sub-frames (`ANALOG:RATE / POINT:RATE`), sub-frame by
//! sub-frame:
//! - a point's X, Y, Z are in `POINT:UNITS` (`mm`, `cm` or `m`; read into metres), integers times
//!   `POINT:SCALE`; its fourth word is negative where the point is invalid (a gap: `None`,
//!   counted) and otherwise holds the residual in its low byte (times `|POINT:SCALE|`) and the
//!   cameras that saw it in its high byte (for reals, the word is the real's integer part);
//! - an analog sample is `(raw − ANALOG:OFFSET) × ANALOG:SCALE × ANALOG:GEN_SCALE` in the
//!   channel's `ANALOG:UNITS` (kept as written); raw integers are unsigned where `ANALOG:FORMAT`
//!   is `UNSIGNED`. Labels, scales and offsets past 255 continue in `LABELS2`, `SCALE2`, ...
//!
//! The frame count is `POINT:FRAMES` (the header's first and last frame where there is none, or
//! `TRIAL:ACTUAL_START_FIELD`/`ACTUAL_END_FIELD` past 65535 frames). Frame `k` (0-based) is at
//! time `(first_frame − 1 + k) / rate`, as in the `.trc` files lab software exports.
//!
//! Refused, each naming the file and the byte offset, the parameter or the frame: a file shorter
//! than its header or its parameter records, a processor byte or element type that is not one
//! of C3D's, point or analog counts on which header and parameters disagree, units other than
//! mm, cm and m, scales missing for the channels, a data section that ends inside a frame (a
//! truncated file), NaN or infinite analog samples. Where a file disagrees with itself but can be
//! read (a frame count, a rate, missing `POINT:UNITS` read as mm, a valid point with NaN
//! coordinates read as a gap), a warning says so.

mod data;
mod number;
pub mod parameters;

pub use number::Processor;
pub use parameters::{Parameter, Parameters, Value};

use crate::trc::TrcFile;
use std::path::Path;
use thiserror::Error;

/// Why a C3D file could not be read.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum C3dError {
    /// The file could not be read.
    #[error("{file}: {message}")]
    Io {
        /// The file.
        file: String,
        /// The system's message.
        message: String,
    },
    /// The bytes are malformed at an offset.
    #[error("{file}: byte {offset}: {message}")]
    Format {
        /// The file.
        file: String,
        /// Byte offset from the file's start.
        offset: usize,
        /// What is wrong.
        message: String,
    },
    /// A parameter is missing or holds what cannot be read.
    #[error("{file}: parameter {parameter}: {message}")]
    Parameter {
        /// The file.
        file: String,
        /// `GROUP:NAME`.
        parameter: String,
        /// What is wrong.
        message: String,
    },
    /// A frame of the data is malformed.
    #[error("{file}: frame {frame} (byte {offset}): {message}")]
    Data {
        /// The file.
        file: String,
        /// The frame's number as the file counts them (from its first frame).
        frame: usize,
        /// Byte offset of the fault.
        offset: usize,
        /// What is wrong.
        message: String,
    },
}

/// One analog channel, scaled.
#[derive(Clone, Debug, PartialEq)]
pub struct C3dAnalog {
    /// `ANALOG:LABELS` entry, trimmed.
    pub label: String,
    /// `ANALOG:DESCRIPTIONS` entry, trimmed (empty when none).
    pub description: String,
    /// `ANALOG:UNITS` entry as written (empty when none).
    pub unit: String,
    /// `ANALOG:SCALE` entry.
    pub scale: f64,
    /// `ANALOG:GEN_SCALE` (one for all channels).
    pub general_scale: f64,
    /// `ANALOG:OFFSET` (raw units).
    pub offset: f64,
    /// The samples at the analog rate, in `unit`.
    pub samples: Vec<f64>,
}

/// A C3D file's points and analog channels.
#[derive(Clone, Debug, PartialEq)]
pub struct C3dFile {
    /// The file's name (for messages).
    pub file: String,
    /// The processor that wrote it.
    pub processor: Processor,
    /// Whether the data are reals (else scaled 16-bit integers).
    pub reals: bool,
    /// `POINT:SCALE` (the integers' scale; for reals, the residuals').
    pub point_scale: f64,
    /// Frames per second of the points (`POINT:RATE`).
    pub point_rate: f64,
    /// `POINT:UNITS` as written (`mm`, `cm`, `m`); positions are in metres.
    pub point_units: String,
    /// The header's first frame number (1-based).
    pub first_frame: usize,
    /// Point labels, in the file's order.
    pub markers: Vec<String>,
    /// `positions[frame][point]` in metres, `None` where the point is invalid.
    pub positions: Vec<Vec<Option<[f64; 3]>>>,
    /// `residuals[frame][point]` in metres (`None` where invalid).
    pub residuals: Vec<Vec<Option<f64>>>,
    /// For each point, the frames in which it is invalid.
    pub gaps: Vec<usize>,
    /// Analog samples per second (`ANALOG:RATE`).
    pub analog_rate: f64,
    /// Analog samples of each channel per point frame.
    pub analog_per_frame: usize,
    /// The analog channels, in the file's order.
    pub analog: Vec<C3dAnalog>,
    /// The parameter section.
    pub parameters: Parameters,
    /// Where the file disagrees with itself but is read, each naming the file.
    pub warnings: Vec<String>,
}

impl C3dFile {
    /// Reads a file.
    pub fn read(path: impl AsRef<Path>) -> Result<C3dFile, C3dError> {
        let path = path.as_ref();
        let file = path.display().to_string();
        let bytes = std::fs::read(path).map_err(|e| C3dError::Io { file: file.clone(), message: e.to_string() })?;
        C3dFile::parse(&bytes, &file)
    }

    /// Parses a file's bytes; `file` names it in errors.
    pub fn parse(bytes: &[u8], file: &str) -> Result<C3dFile, C3dError> {
        data::parse(bytes, file)
    }

    /// Index of the point labelled `name`.
    pub fn marker(&self, name: &str) -> Option<usize> {
        self.markers.iter().position(|m| m == name)
    }

    /// The analog channel labelled `label`.
    pub fn channel(&self, label: &str) -> Option<&C3dAnalog> {
        self.analog.iter().find(|c| c.label == label)
    }

    /// The time of point frame `index` (0-based), s.
    pub fn time(&self, index: usize) -> f64 {
        (self.first_frame as f64 - 1.0 + index as f64) / self.point_rate
    }

    /// The points as a `.trc` file's trajectories (metres; frame numbers from the first frame).
    pub fn to_trc(&self) -> TrcFile {
        TrcFile {
            file: self.file.clone(),
            data_rate: self.point_rate,
            camera_rate: self.point_rate,
            units: self.point_units.clone(),
            markers: self.markers.clone(),
            frame_numbers: (0..self.positions.len()).map(|k| (self.first_frame + k) as i64).collect(),
            times: (0..self.positions.len()).map(|k| self.time(k)).collect(),
            positions: self.positions.clone(),
            gaps: self.gaps.clone(),
            warnings: self.warnings.clone(),
        }
    }
}
