//! The Butterworth filters against their closed-form magnitude, zero phase, and the moving
//! average against values worked by hand.

use sinew_emg::{moving_average, BandPass, Butterworth, EmgError, FilterKind};
use std::f64::consts::PI;

/// The rounding bound of a filter's response near DC: a second-order section in direct form
/// holds `a1 ≈ −2 cos ω₀` and `a2 ≈ 1` to half an ulp each, and its denominator at z = 1 is
/// `1 + a1 + a2 = 2 (1 − cos ω₀) / a0`, so the response there is only known to about
/// `ε / (1 − cos ω₀)` relative per section (ω₀ = 2π f_c / f_s): 1.2e-12 for 6 Hz at 2000 Hz,
/// 1e-13 for 20 Hz. Twice that per section (the numerator's rounding too), and 1e-12 at least.
fn rounding_bound(order: usize, cutoff: f64, rate: f64) -> f64 {
    let one_minus_cos = 2.0 * (PI * cutoff / rate).sin().powi(2);
    let sections = order.div_ceil(2) as f64;
    (2.0 * sections * f64::EPSILON / one_minus_cos).max(1e-12)
}

/// A bilinear-transformed Butterworth filter has exactly `|H|² = 1 / (1 + (tan(πf/fs) /
/// tan(πfc/fs))^{±2N})`; the coefficients give it to their rounding ([`rounding_bound`]).
#[test]
fn magnitude_is_the_closed_form() {
    let rate = 2000.0;
    let mut worst: f64 = 0.0;
    for order in 1..=8 {
        for (kind, cutoff) in [(FilterKind::LowPass, 450.0), (FilterKind::HighPass, 20.0), (FilterKind::LowPass, 6.0)] {
            let filter = Butterworth::new(kind, order, cutoff, rate).unwrap();
            let tolerance = rounding_bound(order, cutoff, rate);
            for f in [0.5, 3.0, 6.0, 12.0, 20.0, 55.0, 200.0, 450.0, 700.0, 990.0] {
                let ratio = (PI * f / rate).tan() / (PI * cutoff / rate).tan();
                let exponent = if kind == FilterKind::LowPass { 2.0 * order as f64 } else { -2.0 * order as f64 };
                let expected = 1.0 / (1.0 + ratio.powf(exponent)).sqrt();
                let got = filter.magnitude(f);
                worst = worst.max((got - expected).abs());
                assert!((got - expected).abs() < tolerance, "{kind:?} order {order} at {cutoff} Hz, f = {f}: {got} vs {expected} (bound {tolerance:e})");
            }
            assert!((filter.magnitude(cutoff) - 0.5f64.sqrt()).abs() < tolerance);
        }
    }
    println!("worst magnitude error {worst:e}");
}

/// A 100 Hz sine through the 20-450 Hz band-pass run forward and backward comes out in phase,
/// scaled by |H(100 Hz)|² (away from the ends, where no transient reaches: 1e-9 of the amplitude).
#[test]
fn zero_phase_band_pass_keeps_a_sine_in_phase() {
    let rate = 2000.0;
    let band = BandPass::new(20.0, 450.0, 4, rate).unwrap();
    let gain = band.magnitude(100.0);
    assert!((gain - 1.0).abs() < 1e-3, "100 Hz is in the pass band: {gain}");
    for f in [30.0, 100.0, 300.0] {
        let gain = band.magnitude(f);
        let signal: Vec<f64> = (0..4000).map(|i| (2.0 * PI * f * i as f64 / rate + 0.3).sin()).collect();
        let out = band.apply(&signal).unwrap();
        for i in 1000..3000 {
            assert!((out[i] - gain * signal[i]).abs() < 1e-9, "{f} Hz, sample {i}: {} vs {}", out[i], gain * signal[i]);
        }
    }
}

/// Amplitude and phase of `signal` at `frequency` (Hz), by projection onto a sine and a cosine
/// over `range`, which must hold a whole number of periods (then the projection of a pure
/// sinusoid is exact).
fn amplitude_and_phase(signal: &[f64], rate: f64, frequency: f64, range: std::ops::Range<usize>) -> (f64, f64) {
    let n = range.len() as f64;
    let (mut s, mut c) = (0.0, 0.0);
    for i in range {
        let w = 2.0 * PI * frequency * i as f64 / rate;
        s += signal[i] * w.sin();
        c += signal[i] * w.cos();
    }
    let (s, c) = (2.0 * s / n, 2.0 * c / n);
    ((s * s + c * c).sqrt(), c.atan2(s))
}

/// Measured, not computed from the coefficients: a unit sine at the cutoff comes out of one
/// forward pass at 1/√2 (−3 dB) and out of the zero-phase filter at 1/2 (−6 dB) with no phase
/// shift, for the low- and the high-pass. 50 Hz at 1000 Hz is 20 samples a period; the
/// projection runs over samples 1000..3000 (100 periods), where the start-up transient has
/// decayed below 1e-12 (the slowest pole of a 4th-order filter at 50 Hz decays as
/// e^(−2π·50·sin(π/8)·t), 1e-52 after 1 s); 1e-9 allows for rounding over 4000 samples.
#[test]
fn minus_three_decibels_at_the_cutoff_and_zero_phase_measured() {
    let (rate, cutoff) = (1000.0, 50.0);
    let sine: Vec<f64> = (0..4000).map(|i| (2.0 * PI * cutoff * i as f64 / rate).sin()).collect();
    for kind in [FilterKind::LowPass, FilterKind::HighPass] {
        for order in [2, 3, 4] {
            let filter = Butterworth::new(kind, order, cutoff, rate).unwrap();
            let (one_pass, _) = amplitude_and_phase(&filter.forward(&sine), rate, cutoff, 1000..3000);
            assert!((one_pass - 0.5f64.sqrt()).abs() < 1e-9, "{kind:?} order {order}: one pass {one_pass}");
            let (both, phase) = amplitude_and_phase(&filter.zero_phase(&sine).unwrap(), rate, cutoff, 1000..3000);
            assert!((both - 0.5).abs() < 1e-9, "{kind:?} order {order}: forward-backward {both}");
            assert!(phase.abs() < 1e-9, "{kind:?} order {order}: phase {phase} rad");
            // One pass alone does shift the phase (by −N·45° at the cutoff for a low-pass).
            let (_, lag) = amplitude_and_phase(&filter.forward(&sine), rate, cutoff, 1000..3000);
            let expected = if kind == FilterKind::LowPass { -(order as f64) * PI / 4.0 } else { order as f64 * PI / 4.0 };
            let wrapped = (lag - expected + PI).rem_euclid(2.0 * PI) - PI;
            assert!(wrapped.abs() < 1e-9, "{kind:?} order {order}: one pass shifts by {lag} rad, expected {expected}");
        }
    }
}

/// The forward pass starts settled: a constant through the low-pass stays that constant, and
/// through the high-pass becomes zero, from the first sample. The low-pass's DC gain is 1 to its
/// rounding ([`rounding_bound`]), met twice (forward and backward), times the constant 2.5; the
/// high-pass's numerator sums to zero exactly (its coefficients are `c, −2c, c`).
#[test]
fn a_constant_passes_without_transient() {
    let low = Butterworth::new(FilterKind::LowPass, 4, 6.0, 1000.0).unwrap();
    let high = Butterworth::new(FilterKind::HighPass, 3, 20.0, 1000.0).unwrap();
    let constant = vec![2.5; 500];
    let tolerance = 2.0 * 2.5 * rounding_bound(4, 6.0, 1000.0);
    let worst = low.zero_phase(&constant).unwrap().iter().map(|v| (v - 2.5).abs()).fold(0.0, f64::max);
    assert!(worst < tolerance, "{worst:e} against {tolerance:e}");
    assert!(high.zero_phase(&constant).unwrap().iter().all(|v| *v == 0.0));
}

/// Worked by hand: a 5-sample centred window (5 s at 1 Hz) over a step of 10 at sample 4.
#[test]
fn moving_average_by_hand() {
    let step = [0.0, 0.0, 0.0, 0.0, 10.0, 10.0, 10.0, 10.0, 10.0, 10.0];
    let mean = moving_average(&step, 1.0, 5.0).unwrap();
    // Sample 0: mean of samples 0..=2 (no 10); sample 1: 0..=3 (none); sample 2: 0..=4 (one
    // 10 of five); sample 4: 2..=6 (three of five); sample 8: 6..=9 (four of four); sample 9:
    // 7..=9.
    let expected = [0.0, 0.0, 2.0, 4.0, 6.0, 8.0, 10.0, 10.0, 10.0, 10.0];
    for (i, (&got, &want)) in mean.iter().zip(&expected).enumerate() {
        assert!((got - want).abs() < 1e-12, "sample {i}: {got} vs {want}");
    }
}

#[test]
fn bad_parameters_are_named() {
    assert!(matches!(Butterworth::new(FilterKind::LowPass, 4, 450.0, 800.0), Err(EmgError::Cutoff { cutoff, .. }) if cutoff == 450.0));
    assert!(matches!(Butterworth::new(FilterKind::LowPass, 0, 6.0, 800.0), Err(EmgError::Order(0))));
    assert!(matches!(BandPass::new(450.0, 20.0, 4, 2000.0), Err(EmgError::Parameter(_))));
    let e = moving_average(&[1.0, f64::NAN, 2.0], 1000.0, 0.001).unwrap_err();
    assert!(matches!(e, EmgError::NotFinite { index: 1, time, .. } if time == 0.001), "{e}");
    assert!(e.to_string().contains("sample 1"), "{e}");
    assert!(matches!(moving_average(&[1.0; 10], 1000.0, 0.075), Err(EmgError::TooShort { samples: 10, .. })));
    assert!(matches!(moving_average(&[], 1000.0, 0.075), Err(EmgError::TooShort { samples: 0, .. })));
    assert!(matches!(moving_average(&[1.0; 10], 0.0, 0.075), Err(EmgError::Rate(_))));
}
