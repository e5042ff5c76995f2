//! Digital Butterworth filters and their zero-phase (forward-backward) application.
//!
//! A filter of order N is the bilinear transform of the analog Butterworth prototype, its cutoff
//! prewarped (`Ω = tan(π f_c / f_s)`), built as ⌊N/2⌋ second-order sections of quality factors
//! `Q_k = 1 / (2 sin(π (2k + 1) / (2N)))` and, for odd N, one first-order section. Its magnitude
//! is then exactly `|H(f)|² = 1 / (1 + (tan(π f / f_s) / Ω)^{±2N})` (+ for low-pass, − for
//! high-pass): −3 dB at the cutoff. Run forward and backward ([`Butterworth::zero_phase`]) the
//! phase cancels and the magnitude squares: −6 dB at the cutoff, twice the roll-off.

use crate::{check_signal, EmgError};
use std::f64::consts::PI;

/// Which band a filter keeps.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum FilterKind {
    /// Keeps frequencies below the cutoff.
    LowPass,
    /// Keeps frequencies above the cutoff.
    HighPass,
}

impl FilterKind {
    fn name(self) -> &'static str {
        match self {
            FilterKind::LowPass => "low-pass",
            FilterKind::HighPass => "high-pass",
        }
    }
}

/// One section `y = (b0 + b1 z⁻¹ + b2 z⁻²) / (1 + a1 z⁻¹ + a2 z⁻²) x` (b2 = a2 = 0 for a
/// first-order section), run in transposed direct form II.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Section {
    b: [f64; 3],
    a: [f64; 2],
}

impl Section {
    /// The state `[s1, s2]` in which a constant input `x` gives a constant output (no transient).
    fn settled(&self, x: f64) -> ([f64; 2], f64) {
        let gain = (self.b[0] + self.b[1] + self.b[2]) / (1.0 + self.a[0] + self.a[1]);
        let y = gain * x;
        let s2 = self.b[2] * x - self.a[1] * y;
        let s1 = self.b[1] * x - self.a[0] * y + s2;
        ([s1, s2], y)
    }

    fn run(&self, signal: &mut [f64]) {
        let Some(&first) = signal.first() else { return };
        let ([mut s1, mut s2], _) = self.settled(first);
        for x in signal.iter_mut() {
            let input = *x;
            let y = self.b[0] * input + s1;
            s1 = self.b[1] * input - self.a[0] * y + s2;
            s2 = self.b[2] * input - self.a[1] * y;
            *x = y;
        }
    }

    /// The complex response at `w` rad/sample, as (re, im).
    fn response(&self, w: f64) -> (f64, f64) {
        let z = |k: f64| ((-k * w).cos(), (-k * w).sin());
        let (c1, c2) = (z(1.0), z(2.0));
        let num = (self.b[0] + self.b[1] * c1.0 + self.b[2] * c2.0, self.b[1] * c1.1 + self.b[2] * c2.1);
        let den = (1.0 + self.a[0] * c1.0 + self.a[1] * c2.0, self.a[0] * c1.1 + self.a[1] * c2.1);
        let d = den.0 * den.0 + den.1 * den.1;
        ((num.0 * den.0 + num.1 * den.1) / d, (num.1 * den.0 - num.0 * den.1) / d)
    }
}

/// A digital Butterworth low- or high-pass filter.
#[derive(Clone, Debug, PartialEq)]
pub struct Butterworth {
    /// Low- or high-pass.
    pub kind: FilterKind,
    /// The order (1 to 8).
    pub order: usize,
    /// The −3 dB cutoff of one pass (Hz).
    pub cutoff: f64,
    /// The sampling rate (Hz).
    pub rate: f64,
    sections: Vec<Section>,
}

impl Butterworth {
    /// Designs the filter; the cutoff must lie strictly between 0 and `rate / 2`.
    pub fn new(kind: FilterKind, order: usize, cutoff: f64, rate: f64) -> Result<Butterworth, EmgError> {
        if !(rate.is_finite() && rate > 0.0) {
            return Err(EmgError::Rate(rate));
        }
        if !(1..=8).contains(&order) {
            return Err(EmgError::Order(order));
        }
        if !(cutoff.is_finite() && cutoff > 0.0 && cutoff < rate / 2.0) {
            return Err(EmgError::Cutoff { kind: kind.name(), cutoff, rate });
        }
        let w0 = 2.0 * PI * cutoff / rate;
        let (cos, sin) = (w0.cos(), w0.sin());
        let mut sections = Vec::new();
        for k in 0..order / 2 {
            let q = 1.0 / (2.0 * (PI * (2 * k + 1) as f64 / (2 * order) as f64).sin());
            let alpha = sin / (2.0 * q);
            let a0 = 1.0 + alpha;
            let b = match kind {
                FilterKind::LowPass => [(1.0 - cos) / 2.0, 1.0 - cos, (1.0 - cos) / 2.0],
                FilterKind::HighPass => [(1.0 + cos) / 2.0, -(1.0 + cos), (1.0 + cos) / 2.0],
            };
            sections.push(Section { b: b.map(|v| v / a0), a: [-2.0 * cos / a0, (1.0 - alpha) / a0] });
        }
        if order % 2 == 1 {
            let t = (w0 / 2.0).tan();
            let a1 = (t - 1.0) / (t + 1.0);
            let b = match kind {
                FilterKind::LowPass => [t / (1.0 + t), t / (1.0 + t), 0.0],
                FilterKind::HighPass => [1.0 / (1.0 + t), -1.0 / (1.0 + t), 0.0],
            };
            sections.push(Section { b, a: [a1, 0.0] });
        }
        Ok(Butterworth { kind, order, cutoff, rate, sections })
    }

    /// The magnitude of one pass's response at `frequency` (Hz), from the coefficients.
    pub fn magnitude(&self, frequency: f64) -> f64 {
        let w = 2.0 * PI * frequency / self.rate;
        self.sections
            .iter()
            .map(|s| {
                let (re, im) = s.response(w);
                (re * re + im * im).sqrt()
            })
            .product()
    }

    /// One forward pass, started in the state a constant input equal to the first sample settles
    /// in (so a constant signal passes with no start-up transient).
    pub fn forward(&self, signal: &[f64]) -> Vec<f64> {
        let mut out = signal.to_vec();
        for section in &self.sections {
            section.run(&mut out);
        }
        out
    }

    /// Forward then backward: zero phase, magnitude `|H|²`. The signal is first extended at each
    /// end by its odd reflection (`2 x₀ − x_k`) over `3 (order + 1)` samples plus one period of
    /// the cutoff (up to the signal's length − 1), so the ends carry no start-up transient; the
    /// extension is cut off afterwards. Every sample must be finite.
    pub fn zero_phase(&self, signal: &[f64]) -> Result<Vec<f64>, EmgError> {
        check_signal(signal, self.rate)?;
        let n = signal.len();
        if n < 2 {
            return Ok(signal.to_vec());
        }
        let pad = (3 * (self.order + 1)).saturating_add((self.rate / self.cutoff).ceil() as usize).min(n - 1);
        let (first, last) = (signal[0], signal[n - 1]);
        let mut extended = Vec::with_capacity(n + 2 * pad);
        extended.extend((1..=pad).rev().map(|k| 2.0 * first - signal[k]));
        extended.extend_from_slice(signal);
        extended.extend((1..=pad).map(|k| 2.0 * last - signal[n - 1 - k]));
        let mut pass = self.forward(&extended);
        pass.reverse();
        let mut pass = self.forward(&pass);
        pass.reverse();
        Ok(pass[pad..pad + n].to_vec())
    }
}

/// A zero-phase Butterworth band-pass: a high-pass at `low` then a low-pass at `high`, each of
/// `order`, each run forward and backward (−6 dB at both cutoffs).
#[derive(Clone, Debug, PartialEq)]
pub struct BandPass {
    /// The high-pass at the band's lower edge.
    pub high_pass: Butterworth,
    /// The low-pass at the band's upper edge.
    pub low_pass: Butterworth,
}

impl BandPass {
    /// Designs the band-pass `low..high` Hz; `low < high < rate / 2`.
    pub fn new(low: f64, high: f64, order: usize, rate: f64) -> Result<BandPass, EmgError> {
        // NaN edges pass here and are refused by `Butterworth::new`.
        if low >= high {
            return Err(EmgError::Parameter(format!("band-pass {low}-{high} Hz: the lower edge must be below the upper")));
        }
        Ok(BandPass {
            high_pass: Butterworth::new(FilterKind::HighPass, order, low, rate)?,
            low_pass: Butterworth::new(FilterKind::LowPass, order, high, rate)?,
        })
    }

    /// The filtered signal (zero phase).
    pub fn apply(&self, signal: &[f64]) -> Result<Vec<f64>, EmgError> {
        self.low_pass.zero_phase(&self.high_pass.zero_phase(signal)?)
    }

    /// The zero-phase magnitude at `frequency` (Hz): `|H_hp|² |H_lp|²`.
    pub fn magnitude(&self, frequency: f64) -> f64 {
        (self.high_pass.magnitude(frequency) * self.low_pass.magnitude(frequency)).powi(2)
    }
}
