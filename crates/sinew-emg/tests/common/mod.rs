//! Synthetic EMG: seeded Gaussian noise modulated by a known activation.

#![allow(dead_code)]

/// SplitMix64: a small seeded generator, so every run sees the same noise.
pub struct Noise(u64);

impl Noise {
    pub fn new(seed: u64) -> Noise {
        Noise(seed)
    }

    fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// Uniform in (0, 1].
    fn uniform(&mut self) -> f64 {
        ((self.next_u64() >> 11) as f64 + 1.0) / (1u64 << 53) as f64
    }

    /// Standard normal (Box-Muller).
    pub fn gaussian(&mut self) -> f64 {
        let (u, v) = (self.uniform(), self.uniform());
        (-2.0 * u.ln()).sqrt() * (2.0 * std::f64::consts::PI * v).cos()
    }
}

/// The known bursts: `(on, off, amplitude)` (s, s, of the activation), after 1.5 s of rest.
pub const BURSTS: [(f64, f64, f64); 5] = [(1.5, 3.0, 0.6), (4.2, 5.0, 1.0), (6.5, 8.5, 0.35), (10.0, 11.2, 0.8), (12.0, 13.0, 0.5)];

/// The trial's length (s).
pub const DURATION: f64 = 14.0;

/// The EMG's sampling rate (Hz): the Delsys Trigno's, as in the article.
pub const RATE: f64 = 2000.0;

/// The known activation at `t`: the burst's amplitude inside a burst, 0 outside.
pub fn activation(t: f64) -> f64 {
    BURSTS.iter().find(|&&(on, off, _)| t >= on && t < off).map_or(0.0, |b| b.2)
}

/// Raw EMG: unit Gaussian noise times the activation, plus resting noise of 0.02 (a 2% floor).
pub fn emg(seed: u64) -> Vec<f64> {
    let mut noise = Noise::new(seed);
    (0..(DURATION * RATE) as usize)
        .map(|i| {
            let t = i as f64 / RATE;
            activation(t) * noise.gaussian() + 0.02 * noise.gaussian()
        })
        .collect()
}

/// Sample times starting at `start`.
pub fn times(n: usize, rate: f64, start: f64) -> Vec<f64> {
    (0..n).map(|i| start + i as f64 / rate).collect()
}
