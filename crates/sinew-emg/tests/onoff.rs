//! The on/off rule on signals worked by hand, normalisation, and bad input named.

use sinew_emg::onoff::Baseline;
use sinew_emg::{detect, normalise, EmgError, Normalisation, OnOffRule};

fn times(n: usize) -> Vec<f64> {
    (0..n).map(|i| i as f64 * 0.01).collect()
}

/// Baseline 0 ± 0 (the quietest 0.5 s), peak 1: threshold 0.1. A 30 ms dip inside a burst is
/// filled (shorter than 50 ms); a 40 ms blip is dropped (shorter than 50 ms).
#[test]
fn threshold_and_minimum_durations() {
    let mut signal = vec![0.0; 300];
    signal[100..200].fill(1.0); // on 1.00-2.00 s
    signal[140..143].fill(0.0); // a 30 ms dip
    signal[250..254].fill(0.9); // a 40 ms blip
    let found = detect(&signal, &times(300), &OnOffRule::default()).unwrap();
    assert_eq!(found.threshold, 0.1);
    assert_eq!(found.intervals.len(), 1, "{:?}", found.intervals);
    let (on, off) = found.intervals[0];
    assert!((on - 1.0).abs() < 1e-12 && (off - 2.0).abs() < 1e-12, "{on} {off}");
    assert!(found.is_on(1.5) && !found.is_on(2.0) && !found.is_on(0.99));
}

/// Noise on the baseline raises the threshold to μ + 3σ when that is above 10% of the range.
#[test]
fn threshold_over_a_noisy_baseline() {
    // Baseline alternating 0.1 and 0.3 (μ 0.2, σ 0.1) then a plateau of 1.0: μ + 3σ = 0.5 >
    // μ + 0.1 (1 − μ) = 0.28.
    let mut signal: Vec<f64> = (0..100).map(|i| if i % 2 == 0 { 0.1 } else { 0.3 }).collect();
    signal.extend(std::iter::repeat_n(1.0, 100));
    let rule = OnOffRule { baseline: Baseline::Interval { start: 0.0, end: 1.0 }, ..OnOffRule::default() };
    let found = detect(&signal, &times(200), &rule).unwrap();
    assert!((found.baseline_mean - 0.2).abs() < 1e-12 && (found.baseline_sd - 0.1).abs() < 1e-12);
    assert!((found.threshold - 0.5).abs() < 1e-12);
    assert_eq!(found.intervals.len(), 1);
    assert!((found.intervals[0].0 - 1.0).abs() < 1e-12 && (found.intervals[0].1 - 1.99).abs() < 1e-12, "{:?}", found.intervals);
}

#[test]
fn normalisation() {
    assert_eq!(normalise(&[1.0, 2.0, 4.0], Normalisation::TrialMax).unwrap(), [0.25, 0.5, 1.0]);
    assert_eq!(normalise(&[1.0, 2.0, 4.0], Normalisation::Peak(2.0)).unwrap(), [0.5, 1.0, 2.0]);
    assert!(normalise(&[0.0, 0.0], Normalisation::TrialMax).is_err());
    assert!(normalise(&[1.0], Normalisation::Peak(f64::NAN)).is_err());
}

#[test]
fn bad_input_is_named_not_a_panic() {
    assert!(matches!(detect(&[1.0, 2.0], &[0.0], &OnOffRule::default()), Err(EmgError::Parameter(_))));
    let e = detect(&[1.0, 2.0, 3.0], &[0.0, 0.1, 0.1], &OnOffRule::default()).unwrap_err();
    assert!(e.to_string().contains("sample 2"), "{e}");
    assert!(matches!(detect(&[0.0, f64::INFINITY], &[0.0, 1.0], &OnOffRule::default()), Err(EmgError::NotFinite { index: 1, .. })));
    assert!(matches!(detect(&[], &[], &OnOffRule::default()), Err(EmgError::TooShort { .. })));
    assert!(matches!(detect(&[0.0; 10], &times(10), &OnOffRule::default()), Err(EmgError::TooShort { .. })), "0.09 s is shorter than the 0.5 s baseline");
    let rule = OnOffRule { baseline: Baseline::Interval { start: 5.0, end: 6.0 }, ..OnOffRule::default() };
    assert!(matches!(detect(&[0.0; 10], &times(10), &rule), Err(EmgError::Parameter(_))));
}
