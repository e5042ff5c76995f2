//! How late the ticks start: a histogram of 10 µs bins up to 100 ms (fixed memory however long
//! the session), for its quantiles.

use std::time::Duration;

/// Bin width (s).
const BIN: f64 = 10e-6;
/// Bins (10 µs × 10 000 = 100 ms); later ticks are counted beyond the last.
const BINS: usize = 10_000;

/// A histogram of tick lateness: how long after its 1 ms slot each tick started (0 when on
/// time).
#[derive(Clone, Debug)]
pub struct TickLateness {
    bins: Vec<u64>,
    beyond: u64,
    count: u64,
    max: f64,
}

impl Default for TickLateness {
    fn default() -> TickLateness {
        TickLateness { bins: vec![0; BINS], beyond: 0, count: 0, max: 0.0 }
    }
}

impl TickLateness {
    /// Counts one tick that started `late` after its slot.
    pub fn record(&mut self, late: Duration) {
        let s = late.as_secs_f64();
        match self.bins.get_mut((s / BIN) as usize) {
            Some(bin) => *bin += 1,
            None => self.beyond += 1,
        }
        self.count += 1;
        self.max = self.max.max(s);
    }

    /// Ticks counted.
    pub fn count(&self) -> u64 {
        self.count
    }

    /// The latest start (s).
    pub fn max(&self) -> f64 {
        self.max
    }

    /// The `q`-quantile (s): the upper edge of the 10 µs bin that holds it (the maximum when it
    /// is beyond 100 ms); `None` before any tick.
    pub fn quantile(&self, q: f64) -> Option<f64> {
        if self.count == 0 {
            return None;
        }
        let rank = ((self.count - 1) as f64 * q.clamp(0.0, 1.0)).round() as u64;
        let mut seen = 0;
        for (i, n) in self.bins.iter().enumerate() {
            seen += n;
            if seen > rank {
                return Some(((i + 1) as f64 * BIN).min(self.max));
            }
        }
        Some(self.max)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quantiles_to_the_bin() {
        let mut h = TickLateness::default();
        for k in 0..100u64 {
            h.record(Duration::from_micros(if k < 99 { 5 } else { 3000 }));
        }
        assert_eq!(h.quantile(0.5), Some(10e-6));
        assert_eq!(h.quantile(0.98), Some(10e-6));
        assert!((h.quantile(1.0).unwrap() - 3e-3).abs() < 1e-12);
        h.record(Duration::from_secs(2));
        assert_eq!((h.count(), h.quantile(1.0)), (101, Some(2.0)));
    }
}
