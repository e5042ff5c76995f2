//! Sampling coordinate boxes: quasi-random points (shared by the path fits and the engine's
//! length calibration) and one-coordinate sweeps (issue 3's continuity check, its tools).

/// The first primes: the Halton bases of dimensions 0, 1, 2, … (wrapping after ten).
const PRIMES: [usize; 10] = [2, 3, 5, 7, 11, 13, 17, 19, 23, 29];

/// Coordinate `dimension` of the `index`-th Halton point, in `[0, 1)`: the van der Corput
/// sequence in the `dimension`-th prime base.
pub fn halton(mut index: usize, dimension: usize) -> f64 {
    let base = PRIMES[dimension % PRIMES.len()];
    let (mut value, mut scale) = (0.0, 1.0);
    while index > 0 {
        scale /= base as f64;
        value += scale * (index % base) as f64;
        index /= base;
    }
    value
}

/// The poses of a sweep of one coordinate at a time: each coordinate `j` in turn over its whole
/// `ranges[j]` (rad) in `n = round(width in degrees / step_degrees)` equal steps
/// (`q_j = low + (high − low)·k/n`, both ends included), the others at `defaults`;
/// `visit(j, k, q)` sees each pose in that order.
pub fn coordinate_sweeps(ranges: &[[f64; 2]], defaults: &[f64], step_degrees: f64, mut visit: impl FnMut(usize, usize, &[f64])) {
    let mut q = defaults.to_vec();
    for (j, &[low, high]) in ranges.iter().enumerate() {
        let steps = (((high - low).to_degrees() / step_degrees).round() as usize).max(1);
        for k in 0..=steps {
            q[j] = low + (high - low) * k as f64 / steps as f64;
            visit(j, k, &q);
        }
        q[j] = defaults[j];
    }
}

#[cfg(test)]
mod tests {
    #[test]
    fn halton_points_are_van_der_corput_in_prime_bases() {
        // Base 2: 1/2, 1/4, 3/4; base 3: 1/3, 2/3, 1/9.
        assert_eq!([1, 2, 3].map(|i| super::halton(i, 0)), [0.5, 0.25, 0.75]);
        assert_eq!([1, 2, 3].map(|i| super::halton(i, 1)), [1.0 / 3.0, 2.0 / 3.0, 1.0 / 9.0]);
        assert_eq!(super::halton(5, 10), super::halton(5, 0));
    }

    #[test]
    fn sweeps_vary_one_coordinate_at_a_time_over_its_range() {
        let mut poses = Vec::new();
        super::coordinate_sweeps(&[[0.0, 1f64.to_radians()], [-1.0, 1.0]], &[0.5, 0.25], 0.5, |j, k, q| poses.push((j, k, q.to_vec())));
        // 1° in 0.5° steps: 3 poses; 2 rad = 114.6° in 0.5° steps: 229 steps, 230 poses.
        assert_eq!(poses.len(), 3 + 230);
        assert_eq!(poses[0], (0, 0, vec![0.0, 0.25]));
        assert_eq!(poses[2], (0, 2, vec![1f64.to_radians(), 0.25]));
        assert_eq!(poses[3], (1, 0, vec![0.5, -1.0]));
        assert_eq!(poses[232], (1, 229, vec![0.5, 1.0]));
    }
}
