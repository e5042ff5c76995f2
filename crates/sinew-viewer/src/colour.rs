//! The activation colour map: resting muscles blue, fully active ones red, through violet.
//! The blend follows the square root of the activation, so that the few percent of everyday
//! moves (the door's muscles average 4%, peak 47%) show: 0.04 is a fifth of the way to red.

/// The colour (sRGB, 0-1) of a muscle at activation `a` (clamped to 0-1; NaN as 0).
pub fn activation(a: f64) -> [f32; 3] {
    let a = if a.is_finite() { a.clamp(0.0, 1.0).sqrt() as f32 } else { 0.0 };
    let rest = [0.15, 0.35, 1.0];
    let full = [1.0, 0.08, 0.05];
    [rest[0] + (full[0] - rest[0]) * a, rest[1] + (full[1] - rest[1]) * a, rest[2] + (full[2] - rest[2]) * a]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rest_is_blue_and_full_is_red() {
        let rest = activation(0.0);
        let full = activation(1.0);
        assert!(rest[2] > 0.9 && rest[0] < 0.2);
        assert!(full[0] > 0.9 && full[2] < 0.1);
        assert_eq!(activation(f64::NAN), rest);
        assert_eq!(activation(7.0), full);
        let quarter = activation(0.25);
        assert!((quarter[0] - (rest[0] + full[0]) / 2.0).abs() < 1e-6, "0.25 is halfway");
    }
}
