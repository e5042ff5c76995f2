//! [`PreparedMuscle::tension_and_slopes`] (the divisions of a muscle's constants done once,
//! reciprocals multiplied in) against [`tension_and_slopes`] (MuJoCo's formulas operation by
//! operation), over a grid of lengths and speeds past every knot, knots included.
//!
//! The tolerance: a reciprocal multiplied in differs from the division by one rounding, and a
//! value passes through at most four of them (the normalised length, a piece's width, the
//! speed scale, the final scale), each ≤ 1.1e-16 relative; 1e-13 of the peak force (per metre
//! and per m/s for the slopes) leaves room for the products' amplification by the curves'
//! squares and for a knot where either side's piece is taken (the curves are C¹ there).

mod common;

use sinew_muscle::{tension_and_slopes, PreparedMuscle};

#[test]
fn prepared_curves_equal_mujocos_formulas_to_rounding() {
    let mut derived = common::deltoid_like();
    derived.force = -1.0;
    let mut compared = 0;
    for p in [common::deltoid_like(), derived] {
        let prepared = PreparedMuscle::new(&p);
        let (optimal, force) = (p.optimal_length(), p.peak_force());
        let (knots, speeds) = common::length_and_speed_grid(&p);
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
