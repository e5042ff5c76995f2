//! [`PreparedMuscle::tension_and_slopes`] (the divisions of a muscle's constants done once,
//! reciprocals multiplied in) against [`tension_and_slopes`] (MuJoCo's formulas operation by
//! operation), over a grid of lengths and speeds past every knot, knots included.
//!
//! The tolerance: a reciprocal multiplied in differs from the division by one rounding, and a
//! value passes through at most four of them (the normalised length, a piece's width, the
//! speed scale, the final scale), each ≤ 1.1e-16 relative; 1e-13 of the peak force (per metre
//! and per m/s for the slopes) leaves room for the products' amplification by the curves'
//! squares and for a knot where either side's piece is taken (the curves are C¹ there).

use sinew_muscle::{tension_and_slopes, MuscleParameters, PreparedMuscle};

/// A deltoid-like muscle on MuJoCo's default curves: 1,142 N, length range 0.10-0.16 m.
fn parameters() -> MuscleParameters {
    MuscleParameters {
        range: [0.75, 1.05],
        force: 1142.6,
        scale: 200.0,
        lmin: 0.5,
        lmax: 1.6,
        vmax: 1.5,
        fpmax: 1.3,
        fvmax: 1.2,
        length_range: [0.10, 0.16],
        acc0: 1.0,
    }
}

#[test]
fn prepared_curves_equal_mujocos_formulas_to_rounding() {
    let mut derived = parameters();
    derived.force = -1.0;
    let mut compared = 0;
    for p in [parameters(), derived] {
        let prepared = PreparedMuscle::new(&p);
        let (optimal, force) = (p.optimal_length(), p.peak_force());
        let mut knots: Vec<f64> = vec![p.lmin, 0.5 * (p.lmin + 1.0), 1.0, 0.5 * (1.0 + p.lmax), p.lmax];
        knots.extend((0..=80).map(|i| 0.2 + 2.0 * i as f64 / 80.0));
        let speeds: Vec<f64> = [-1.0, 0.0, p.fvmax - 1.0].into_iter().chain((0..=40).map(|j| -1.5 + 2.2 * j as f64 / 40.0)).collect();
        for &l_norm in &knots {
            for &v_norm in &speeds {
                for &a in &[0.0, 0.3, 1.0] {
                    let length = p.length_range[0] + (l_norm - p.range[0]) * optimal;
                    let velocity = v_norm * optimal * p.vmax;
                    let (t, k_l, k_v) = tension_and_slopes(&p, length, velocity, a);
                    let (pt, pk_l, pk_v) = prepared.tension_and_slopes(length, velocity, a);
                    let at = format!("L {l_norm}, V {v_norm}, a {a}");
                    assert!((t - pt).abs() <= 1e-13 * force, "{at}: tension {pt} against {t}");
                    assert!((k_l - pk_l).abs() <= 1e-13 * force / optimal, "{at}: ∂T/∂l {pk_l} against {k_l}");
                    assert!((k_v - pk_v).abs() <= 1e-13 * force / (optimal * p.vmax), "{at}: ∂T/∂l̇ {pk_v} against {k_v}");
                    compared += 1;
                }
            }
        }
    }
    assert!(compared > 20_000, "{compared}");
}
