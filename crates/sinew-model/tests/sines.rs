//! `Lanes::sin_cos_polynomial` against `f64::sin_cos` (the platform's libm), in units in the
//! last place of libm's result: over a dense seeded sample of [−8, 8] (every quadrant several
//! times, the joint half-angles live in [−2, 2]), near the quadrant boundaries `k·π/4`, near
//! the zeros `k·π/2` (where the reduction's accuracy counts), out to 10⁵, and the fallback's
//! non-finite and huge arguments (which must equal libm's; zeros of either sign).
//!
//! The bound asserted, 2.55 ulp, is the sum of the polynomial's (Cephes: relative error
//! ≤ 2.2e-16, i.e. ≤ 1 ulp, on [−π/4, π/4]), the reduction's (≤ 1 ulp of `r`, whose relative
//! error carries into `sin r`) and libm's own (≤ 0.55 ulp, glibc's stated bound for `sin` and
//! `cos`). Measured: 2 ulp at worst, 0-1 ulp next to the multiples of π/2 and π/4.

use sinew_model::lanes::Lanes;

/// `|a − b|` in units in the last place of `b`.
fn ulps(a: f64, b: f64) -> f64 {
    if a == b {
        return 0.0;
    }
    let ulp = f64::from_bits(b.abs().to_bits() + 1) - b.abs();
    (a - b).abs() / ulp.max(f64::MIN_POSITIVE)
}

fn worst(xs: &[f64]) -> f64 {
    let mut worst = 0.0f64;
    for chunk in xs.chunks_exact(8) {
        let x = Lanes::<8>(chunk.try_into().unwrap());
        let (sin, cos) = x.sin_cos_polynomial();
        for l in 0..8 {
            let (s, c) = x.0[l].sin_cos();
            worst = worst.max(ulps(sin.0[l], s)).max(ulps(cos.0[l], c));
        }
    }
    worst
}

#[test]
fn within_two_and_a_half_ulp_of_libm() {
    let mut seed = 1u64;
    let mut uniform = move || {
        seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        (seed >> 11) as f64 / (1u64 << 53) as f64
    };
    let dense: Vec<f64> = (0..400_000).map(|_| 16.0 * uniform() - 8.0).collect();
    let boundaries: Vec<f64> = (-40..40).flat_map(|k| (-4..4).map(move |e| k as f64 * std::f64::consts::FRAC_PI_4 + e as f64 * 1e-15)).collect();
    let zeros: Vec<f64> = (-400..400).flat_map(|k| (-4..4).map(move |e| k as f64 * std::f64::consts::FRAC_PI_2 * (1.0 + e as f64 * 1e-16))).collect();
    let far: Vec<f64> = (0..80_000).map(|_| 2e5 * uniform() - 1e5).collect();
    for (name, xs) in [("dense [−8, 8]", dense), ("near k·π/4", boundaries), ("near k·π/2", zeros), ("out to 1e5", far)] {
        let w = worst(&xs);
        println!("{name}: worst {w:.2} ulp");
        assert!(w <= 2.55, "{name}: {w} ulp");
    }
    let odd = Lanes([f64::NAN, f64::INFINITY, -f64::INFINITY, 1e7, -3e9, 1e300, 0.0, -0.0]);
    let (sin, cos) = odd.sin_cos_polynomial();
    for l in 0..8 {
        let (s, c) = odd.0[l].sin_cos();
        assert!(sin.0[l] == s || (s.is_nan() && sin.0[l].is_nan()), "sin {}", odd.0[l]);
        assert!(cos.0[l] == c || (c.is_nan() && cos.0[l].is_nan()), "cos {}", odd.0[l]);
    }
}
