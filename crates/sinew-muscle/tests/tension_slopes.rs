//! The analytic slopes of the pulling force ([`tension_slopes`], what the implicit step's
//! muscle stiffness and damping are made of) against central differences of [`tension`].
//!
//! Every curve is a piecewise quadratic (or linear), for which a central difference is exact
//! except for rounding when both samples lie on one piece: the difference then carries
//! `~ε·T/h` of rounding (1e-16 · 2,000 N / 1e-7 m ≈ 2e-6 N/m), so the tolerance is 1e-5
//! relative to the slope with a floor of 1e-4 N/m (resp. N s/m). Samples within `h` of a knot
//! (where the one-sided slopes differ) are skipped and counted.

mod common;

use sinew_muscle::{tension, tension_and_slopes, tension_slopes};

#[test]
fn slopes_match_central_differences_of_the_tension() {
    let p = common::deltoid_like();
    let optimal = p.optimal_length();
    let knots_l = [p.lmin, 0.5 * (p.lmin + 1.0), 1.0, 0.5 * (1.0 + p.lmax), p.lmax];
    let knots_v = [-1.0, 0.0, p.fvmax - 1.0];
    let (h_l, h_v) = (1e-7, 1e-6);
    let (mut compared, mut near_knots) = (0, 0);
    // Normalised lengths 0.4-1.9 and velocities -1.3..0.5 optimal lengths per vmax, activations 0-1.
    for i in 0..=60 {
        for j in 0..=36 {
            for &a in &[0.0, 0.3, 1.0] {
                let l_norm = 0.4 + 1.5 * i as f64 / 60.0 + 1e-4;
                let v_norm = -1.3 + 1.8 * j as f64 / 36.0 + 1e-4;
                let length = p.length_range[0] + (l_norm - p.range[0]) * optimal;
                let velocity = v_norm * optimal * p.vmax;
                let near = |x: f64, knots: &[f64], h: f64| knots.iter().any(|k| (x - k).abs() <= 2.0 * h);
                if near(l_norm, &knots_l, h_l / optimal) || near(v_norm, &knots_v, h_v / (optimal * p.vmax)) {
                    near_knots += 1;
                    continue;
                }
                let (k_l, k_v) = tension_slopes(&p, length, velocity, a);
                let d_l = (tension(&p, length + h_l, velocity, a) - tension(&p, length - h_l, velocity, a)) / (2.0 * h_l);
                let d_v = (tension(&p, length, velocity + h_v, a) - tension(&p, length, velocity - h_v, a)) / (2.0 * h_v);
                assert!((k_l - d_l).abs() <= 1e-5 * d_l.abs() + 1e-4, "∂T/∂l at L {l_norm:.4}, V {v_norm:.4}, a {a}: {k_l} analytic, {d_l} by differences");
                assert!((k_v - d_v).abs() <= 1e-5 * d_v.abs() + 1e-4, "∂T/∂v at L {l_norm:.4}, V {v_norm:.4}, a {a}: {k_v} analytic, {d_v} by differences");
                compared += 1;
            }
        }
    }
    assert!(compared > 6000, "{compared} samples compared ({near_knots} near knots skipped)");
}

/// [`tension_and_slopes`] (one evaluation for the engine's MuscleForce stage) gives the same
/// bits as [`tension`] and [`tension_slopes`] apart, over the same grid extended past every
/// knot, knots included, and with a force derived from `scale / acc0`.
#[test]
fn tension_and_slopes_equal_the_two_apart() {
    for p in common::deltoid_and_derived() {
        for common::GridPoint { l_norm, v_norm, activation: a, length, velocity } in common::grid_points(&p) {
            let (t, k_l, k_v) = tension_and_slopes(&p, length, velocity, a);
            let (apart_l, apart_v) = tension_slopes(&p, length, velocity, a);
            let apart_t = tension(&p, length, velocity, a);
            assert_eq!((t.to_bits(), k_l.to_bits(), k_v.to_bits()), (apart_t.to_bits(), apart_l.to_bits(), apart_v.to_bits()), "L {l_norm}, V {v_norm}, a {a}");
        }
    }
}
