//! Surface EMG processing, as the article compares its simulation with EMG (its Section V and
//! Table 3), and as the field usually makes a linear envelope.
//!
//! The chain, each step a module:
//! 1. [`filter`]: a zero-phase Butterworth band-pass (by default 20-450 Hz: a 4th-order
//!    high-pass at 20 Hz and a 4th-order low-pass at 450 Hz, each run forward and backward),
//!    which removes motion artefact and drift below and noise above the EMG band.
//! 2. [`process`]: full-wave rectification, then smoothing, either the article's centred
//!    moving-window average (75 ms for clean recordings, 750 ms for noisy ones) or a linear
//!    envelope (by default a 2nd-order Butterworth low-pass at 6 Hz run forward and backward),
//!    then normalisation to the trial's maximum or to an MVC recording's peak.
//! 3. [`onoff`]: on/off detection, a threshold over the resting baseline held for a minimum time.
//! 4. [`agreement`]: the article's Eq. 17, the on/off agreement of EMG and simulation per action
//!    and muscle, and the per-muscle success rate of its Table 3.
//!
//!
//! [`analog`] reads the recordings: analog CSV exports (plain, Delsys, Vicon Nexus).
//!
//! Times are in seconds, rates in hertz; EMG amplitudes keep the recording's unit until they are
//! normalised.

#![warn(missing_docs)]

pub mod agreement;
pub mod analog;
pub mod filter;
pub mod onoff;
pub mod process;

pub use agreement::{on_off_agreement, success_rate, Action, SuccessRate};
pub use analog::{AnalogChannel, AnalogError, AnalogLayout, AnalogRecording};
pub use filter::{BandPass, Butterworth, FilterKind};
pub use onoff::{detect, Baseline, OnOff, OnOffRule};
pub use process::{envelope, moving_average, mvc_peak, normalise, rectify, Band, Normalisation, Processing, Smoothing};

use thiserror::Error;

/// Why a signal could not be processed.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum EmgError {
    /// A sampling rate that is not a positive finite number.
    #[error("sampling rate {0} Hz: expected a positive number")]
    Rate(f64),
    /// A filter that cannot be made at this sampling rate.
    #[error("{kind} filter at {cutoff} Hz cannot be made at {rate} Hz sampling (cutoffs must lie between 0 and the Nyquist frequency {nyquist} Hz)", nyquist = .rate / 2.0)]
    Cutoff {
        /// The filter's kind (low-pass, high-pass).
        kind: &'static str,
        /// The cutoff (Hz).
        cutoff: f64,
        /// The sampling rate (Hz).
        rate: f64,
    },
    /// A filter order outside 1..=8.
    #[error("filter order {0}: expected 1 to 8")]
    Order(usize),
    /// A sample that is not a finite number.
    #[error("sample {index} (t = {time} s) is {value}: EMG must be finite (fill or cut gaps first)")]
    NotFinite {
        /// The sample's index.
        index: usize,
        /// Its time from the signal's start (s).
        time: f64,
        /// The value.
        value: f64,
    },
    /// A signal too short for what is asked of it.
    #[error("{what}: the signal has {samples} samples ({seconds} s), too few")]
    TooShort {
        /// What needed more samples.
        what: String,
        /// The signal's length in samples.
        samples: usize,
        /// Its duration (s).
        seconds: f64,
    },
    /// A parameter out of its range.
    #[error("{0}")]
    Parameter(String),
}

/// Checks a rate and that every sample is finite.
pub(crate) fn check_signal(signal: &[f64], rate: f64) -> Result<(), EmgError> {
    if !(rate.is_finite() && rate > 0.0) {
        return Err(EmgError::Rate(rate));
    }
    match signal.iter().position(|v| !v.is_finite()) {
        Some(index) => Err(EmgError::NotFinite { index, time: index as f64 / rate, value: signal[index] }),
        None => Ok(()),
    }
}
