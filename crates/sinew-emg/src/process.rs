//! From raw EMG to a normalised envelope: band-pass, full-wave rectification, smoothing,
//! normalisation.

use crate::filter::{BandPass, Butterworth, FilterKind};
use crate::{check_signal, EmgError};

/// The band-pass applied to the raw EMG before rectification.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Band {
    /// Lower edge (Hz).
    pub low: f64,
    /// Upper edge (Hz).
    pub high: f64,
    /// Order of each of the two Butterworth filters (each run forward and backward).
    pub order: usize,
}

impl Band {
    /// 20-450 Hz, 4th-order high- and low-pass, zero phase: the surface-EMG band as SENIAM and
    /// Delsys recommend it (motion artefact lies below 20 Hz; surface EMG carries little above
    /// 450 Hz).
    pub const SURFACE_EMG: Band = Band { low: 20.0, high: 450.0, order: 4 };
}

/// How the rectified EMG is smoothed into an envelope.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Smoothing {
    /// The article's moving-window average: the mean of the rectified EMG over a window of
    /// `window` seconds centred on each sample (`round(window · rate)` samples, made odd; at the
    /// ends, the mean over the part of the window inside the signal). Centred, so it adds no
    /// delay; a burst's edge is spread over one window.
    MovingAverage {
        /// The window (s): the article uses 0.075 for clean recordings and 0.75 for noisy ones.
        window: f64,
    },
    /// A linear envelope: a Butterworth low-pass of the rectified EMG, run forward and backward.
    LinearEnvelope {
        /// The cutoff of one pass (Hz); 6 Hz is usual for upper-limb movements.
        cutoff: f64,
        /// The order of one pass.
        order: usize,
    },
}

/// Raw EMG to envelope: an optional band-pass, full-wave rectification, smoothing.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Processing {
    /// The band-pass, or `None` for a signal already filtered (or already an envelope).
    pub band: Option<Band>,
    /// The smoothing after rectification.
    pub smoothing: Smoothing,
}

impl Processing {
    /// The article's processing: the 20-450 Hz band-pass ([`Band::SURFACE_EMG`]), rectification,
    /// and a moving-window average of `window` seconds.
    pub fn moving_average(window: f64) -> Processing {
        Processing { band: Some(Band::SURFACE_EMG), smoothing: Smoothing::MovingAverage { window } }
    }

    /// The field's usual linear envelope: the 20-450 Hz band-pass, rectification, and a
    /// 2nd-order Butterworth low-pass at 6 Hz run forward and backward.
    pub fn linear_envelope() -> Processing {
        Processing { band: Some(Band::SURFACE_EMG), smoothing: Smoothing::LinearEnvelope { cutoff: 6.0, order: 2 } }
    }
}

/// What an envelope is divided by.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Normalisation {
    /// By the envelope's own maximum (the trial's maximum becomes 1).
    TrialMax,
    /// By a given peak, in the envelope's unit: the peak of an MVC recording's envelope
    /// ([`mvc_peak`]), processed the same way.
    Peak(f64),
}

/// Full-wave rectification: `|x|`.
pub fn rectify(signal: &[f64]) -> Vec<f64> {
    signal.iter().map(|v| v.abs()).collect()
}

/// The centred moving-window average of `signal` over `window` seconds (see
/// [`Smoothing::MovingAverage`]).
pub fn moving_average(signal: &[f64], rate: f64, window: f64) -> Result<Vec<f64>, EmgError> {
    check_signal(signal, rate)?;
    if !(window.is_finite() && window > 0.0) {
        return Err(EmgError::Parameter(format!("moving-average window {window} s: expected a positive duration")));
    }
    let half = ((window * rate).round() as usize) / 2;
    let n = signal.len();
    if 2 * half + 1 > n {
        return Err(EmgError::TooShort { what: format!("a {window} s moving average"), samples: n, seconds: n as f64 / rate });
    }
    // Prefix sums: the mean over [i − half, i + half] ∩ [0, n) in O(1) per sample.
    let mut prefix = Vec::with_capacity(n + 1);
    prefix.push(0.0);
    let mut sum = 0.0;
    for &v in signal {
        sum += v;
        prefix.push(sum);
    }
    Ok((0..n)
        .map(|i| {
            let (a, b) = (i.saturating_sub(half), (i + half + 1).min(n));
            (prefix[b] - prefix[a]) / (b - a) as f64
        })
        .collect())
}

/// The envelope of raw EMG sampled at `rate` Hz, in the recording's unit (not normalised).
pub fn envelope(signal: &[f64], rate: f64, processing: &Processing) -> Result<Vec<f64>, EmgError> {
    check_signal(signal, rate)?;
    let filtered = match processing.band {
        Some(band) => BandPass::new(band.low, band.high, band.order, rate)?.apply(signal)?,
        None => signal.to_vec(),
    };
    let rectified = rectify(&filtered);
    match processing.smoothing {
        Smoothing::MovingAverage { window } => moving_average(&rectified, rate, window),
        Smoothing::LinearEnvelope { cutoff, order } => Butterworth::new(FilterKind::LowPass, order, cutoff, rate)?.zero_phase(&rectified),
    }
}

/// The peak of an MVC recording's envelope, processed as `processing` says: the divisor of
/// [`Normalisation::Peak`].
pub fn mvc_peak(mvc: &[f64], rate: f64, processing: &Processing) -> Result<f64, EmgError> {
    let env = envelope(mvc, rate, processing)?;
    Ok(env.iter().copied().fold(f64::MIN, f64::max))
}

/// The envelope divided as `normalisation` says. A divisor that is not positive (a silent
/// channel, an MVC of zero) is refused.
pub fn normalise(envelope: &[f64], normalisation: Normalisation) -> Result<Vec<f64>, EmgError> {
    let divisor = match normalisation {
        Normalisation::TrialMax => envelope.iter().copied().fold(f64::MIN, f64::max),
        Normalisation::Peak(peak) => peak,
    };
    if !(divisor.is_finite() && divisor > 0.0) {
        return Err(EmgError::Parameter(format!("normalising by {divisor}: the divisor must be positive (a silent channel?)")));
    }
    Ok(envelope.iter().map(|v| v / divisor).collect())
}
