//! On/off detection: when a muscle is active, from its envelope (EMG) or its activation
//! (simulation).
//!
//! The rule ([`OnOffRule`]): the resting baseline is the quietest stretch of the signal (the
//! `baseline` seconds of lowest mean; or a given interval), of mean μ and standard deviation σ;
//! the threshold is `μ + max(h σ, f (peak − μ))`, with h = 3 (Hodges and Bui 1996) and f = 0.1
//! of the range above the baseline (so a noiseless signal, a simulated activation, is not
//! switched on by a rounding error); the muscle is on where the signal is above the threshold,
//! after gaps of less than `min_off` between two on stretches are filled and on stretches of less
//! than `min_on` are dropped.

use crate::EmgError;

/// Where the resting baseline is taken.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Baseline {
    /// The stretch of `duration` seconds with the lowest mean.
    Quietest {
        /// Its duration (s).
        duration: f64,
    },
    /// The samples with `start ≤ t < end`.
    Interval {
        /// Start (s).
        start: f64,
        /// End (s).
        end: f64,
    },
}

/// The on/off rule (see the module's documentation).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct OnOffRule {
    /// Where the resting baseline is taken.
    pub baseline: Baseline,
    /// h: standard deviations of the baseline above its mean.
    pub sd_factor: f64,
    /// f: the fraction of the range above the baseline.
    pub peak_fraction: f64,
    /// The shortest on stretch kept (s).
    pub min_on: f64,
    /// The shortest off gap kept between two on stretches (s).
    pub min_off: f64,
}

impl Default for OnOffRule {
    /// Baseline: the quietest 0.5 s; h = 3; f = 0.1; on and off held at least 50 ms.
    fn default() -> OnOffRule {
        OnOffRule { baseline: Baseline::Quietest { duration: 0.5 }, sd_factor: 3.0, peak_fraction: 0.1, min_on: 0.05, min_off: 0.05 }
    }
}

/// The detected on stretches of one signal.
#[derive(Clone, Debug, PartialEq)]
pub struct OnOff {
    /// On stretches `(on, off)` (s), in order, disjoint: `on` is the first sample above the
    /// threshold, `off` the first sample after the stretch (the last sample's time at the end).
    pub intervals: Vec<(f64, f64)>,
    /// The threshold used, in the signal's unit.
    pub threshold: f64,
    /// The baseline's mean.
    pub baseline_mean: f64,
    /// The baseline's standard deviation.
    pub baseline_sd: f64,
}

impl OnOff {
    /// Whether the muscle is on at time `t`.
    pub fn is_on(&self, t: f64) -> bool {
        let k = self.intervals.partition_point(|&(on, _)| on <= t);
        k > 0 && t < self.intervals[k - 1].1
    }

    /// The time the muscle is on within `[start, end]` (s).
    pub fn on_time(&self, start: f64, end: f64) -> f64 {
        self.intervals.iter().map(|&(on, off)| (off.min(end) - on.max(start)).max(0.0)).sum()
    }
}

/// Detects the on stretches of `signal` sampled at `times` (s, strictly increasing) by `rule`.
pub fn detect(signal: &[f64], times: &[f64], rule: &OnOffRule) -> Result<OnOff, EmgError> {
    if signal.len() != times.len() {
        return Err(EmgError::Parameter(format!("{} samples but {} times", signal.len(), times.len())));
    }
    if let Some(index) = signal.iter().position(|v| !v.is_finite()) {
        return Err(EmgError::NotFinite { index, time: times[index], value: signal[index] });
    }
    if let Some(k) = times.iter().position(|t| !t.is_finite()) {
        return Err(EmgError::Parameter(format!("time {} at sample {k} is not a finite number", times[k])));
    }
    if let Some(k) = times.windows(2).position(|w| w[1] <= w[0]) {
        return Err(EmgError::Parameter(format!("time {} at sample {} does not increase (previous {})", times[k + 1], k + 1, times[k])));
    }
    for (name, value) in [("sd_factor", rule.sd_factor), ("peak_fraction", rule.peak_fraction), ("min_on", rule.min_on), ("min_off", rule.min_off)] {
        if !(value.is_finite() && value >= 0.0) {
            return Err(EmgError::Parameter(format!("on/off rule: {name} = {value}: expected a non-negative number")));
        }
    }
    let (start, end) = baseline_range(signal, times, rule.baseline)?;
    let base = &signal[start..end];
    let mean = base.iter().sum::<f64>() / base.len() as f64;
    let sd = (base.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / base.len() as f64).sqrt();
    let peak = signal.iter().copied().fold(f64::MIN, f64::max);
    let threshold = mean + (rule.sd_factor * sd).max(rule.peak_fraction * (peak - mean));
    // Runs of samples above the threshold, as index ranges [a, b).
    let mut runs: Vec<(usize, usize)> = Vec::new();
    let mut open = None;
    for (i, &v) in signal.iter().enumerate() {
        match (v > threshold, open) {
            (true, None) => open = Some(i),
            (false, Some(a)) => {
                runs.push((a, i));
                open = None;
            }
            _ => {}
        }
    }
    if let Some(a) = open {
        runs.push((a, signal.len()));
    }
    let time_at = |i: usize| times[i.min(times.len() - 1)];
    // Fill short gaps, then drop short stretches.
    let mut merged: Vec<(usize, usize)> = Vec::new();
    for run in runs {
        match merged.last_mut() {
            Some(last) if time_at(run.0) - time_at(last.1) < rule.min_off => last.1 = run.1,
            _ => merged.push(run),
        }
    }
    let intervals = merged.into_iter().map(|(a, b)| (time_at(a), time_at(b))).filter(|(on, off)| off - on >= rule.min_on).collect();
    Ok(OnOff { intervals, threshold, baseline_mean: mean, baseline_sd: sd })
}

/// The sample range `[a, b)` of the baseline.
fn baseline_range(signal: &[f64], times: &[f64], baseline: Baseline) -> Result<(usize, usize), EmgError> {
    let span = || times.last().copied().unwrap_or(0.0) - times.first().copied().unwrap_or(0.0);
    match baseline {
        Baseline::Interval { start, end } => {
            let a = times.partition_point(|&t| t < start);
            let b = times.partition_point(|&t| t < end);
            if b <= a {
                return Err(EmgError::Parameter(format!(
                    "baseline {start}-{end} s holds no sample (the signal spans {}-{} s)",
                    times.first().unwrap_or(&0.0),
                    times.last().unwrap_or(&0.0)
                )));
            }
            Ok((a, b))
        }
        Baseline::Quietest { duration } => {
            if !(duration.is_finite() && duration > 0.0) || duration > span() {
                return Err(EmgError::TooShort { what: format!("a {duration} s resting baseline"), samples: signal.len(), seconds: span() });
            }
            // Two pointers: the window [a, b) of samples with t_a ≤ t < t_a + duration.
            let (mut best, mut best_mean) = ((0, 1), f64::MAX);
            let (mut b, mut sum) = (0, 0.0);
            for a in 0..signal.len() {
                if times[a] + duration > times[times.len() - 1] + 1e-12 {
                    break;
                }
                while b < signal.len() && times[b] < times[a] + duration {
                    sum += signal[b];
                    b += 1;
                }
                let mean = sum / (b - a) as f64;
                if mean < best_mean {
                    (best, best_mean) = ((a, b), mean);
                }
                sum -= signal[a];
            }
            Ok(best)
        }
    }
}
