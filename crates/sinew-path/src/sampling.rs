//! Quasi-random sampling of coordinate boxes (shared by the path fits and the engine's length
//! calibration).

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

#[cfg(test)]
mod tests {
    #[test]
    fn halton_points_are_van_der_corput_in_prime_bases() {
        // Base 2: 1/2, 1/4, 3/4; base 3: 1/3, 2/3, 1/9.
        assert_eq!([1, 2, 3].map(|i| super::halton(i, 0)), [0.5, 0.25, 0.75]);
        assert_eq!([1, 2, 3].map(|i| super::halton(i, 1)), [1.0 / 3.0, 2.0 / 3.0, 1.0 / 9.0]);
        assert_eq!(super::halton(5, 10), super::halton(5, 0));
    }
}
