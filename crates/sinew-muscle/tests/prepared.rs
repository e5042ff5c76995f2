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

use sinew_muscle::{tension_and_slopes, PreparedMuscle, PreparedMuscles};

#[test]
fn prepared_curves_equal_mujocos_formulas_to_rounding() {
    let mut compared = 0;
    for p in common::deltoid_and_derived() {
        let prepared = PreparedMuscle::new(&p);
        let (optimal, force) = (p.optimal_length(), p.peak_force());
        for common::GridPoint { l_norm, v_norm, activation: a, length, velocity } in common::grid_points(&p) {
            let (t, k_l, k_v) = tension_and_slopes(&p, length, velocity, a);
            let (pt, pk_l, pk_v) = prepared.tension_and_slopes(length, velocity, a);
            let at = format!("L {l_norm}, V {v_norm}, a {a}");
            assert!((t - pt).abs() <= 1e-13 * force, "{at}: tension {pt} against {t}");
            assert!((k_l - pk_l).abs() <= 1e-13 * force / optimal, "{at}: ∂T/∂l {pk_l} against {k_l}");
            assert!((k_v - pk_v).abs() <= 1e-13 * force / (optimal * p.vmax), "{at}: ∂T/∂l̇ {pk_v} against {k_v}");
            compared += 1;
        }
    }
    assert!(compared > 20_000, "{compared}");
}

/// [`PreparedMuscles`] (eight muscles a block, every piece computed and one selected) against
/// each muscle's [`PreparedMuscle::tension_and_slopes`]: the same operations on the piece that
/// applies, so equal bit for bit, in every register width the processor has. Eleven muscles (a
/// block of eight and a padded one of three) of different constants, each at its own point of
/// the grid, knots and NaN included.
#[test]
fn muscles_in_lanes_equal_each_muscle_bit_for_bit() {
    use sinew_model::lanes::{self as registers, Registers};
    const COUNT: usize = 11;
    let parameters: Vec<_> = (0..COUNT)
        .map(|k| {
            let mut p = common::deltoid_like();
            p.lmin = 0.45 + 0.02 * k as f64;
            p.lmax = 1.55 + 0.03 * k as f64;
            p.fvmax = 1.1 + 0.05 * k as f64;
            p.force = if k == 3 { -1.0 } else { 900.0 + 50.0 * k as f64 };
            p
        })
        .collect();
    let single: Vec<PreparedMuscle> = parameters.iter().map(PreparedMuscle::new).collect();
    let together = PreparedMuscles::new(&single);
    assert_eq!(together.len(), COUNT);
    let (knots, speeds) = common::length_and_speed_grid(&parameters[0]);
    let mut out = vec![(0.0, 0.0, 0.0); COUNT];
    let mut compared = 0;
    let widest = registers::widest_registers();
    for width in [Registers::Portable, Registers::Avx2, Registers::Avx512].into_iter().filter(|&width| width <= widest) {
        registers::use_registers(width);
        // Round `i = knots.len()`: every muscle at a NaN length.
        for i in 0..=knots.len() {
            for j in 0..speeds.len() {
                // Each muscle at another point of the grid, so that the lanes take different pieces.
                let point = |m: usize| (if i == knots.len() { f64::NAN } else { knots[(i + 3 * m) % knots.len()] }, speeds[(j + 5 * m) % speeds.len()]);
                let (lengths, velocities): (Vec<f64>, Vec<f64>) = (0..COUNT)
                    .map(|m| {
                        let p = &parameters[m];
                        let (l, v) = point(m);
                        (p.length_range[0] + (l - p.range[0]) * p.optimal_length(), v * p.optimal_length() * p.vmax)
                    })
                    .unzip();
                let activations: Vec<f64> = (0..COUNT).map(|m| [0.0, 0.3, 1.0][(i + j + m) % 3]).collect();
                together.tensions_and_slopes(&lengths, &velocities, &activations, &mut out);
                for m in 0..COUNT {
                    let expected = single[m].tension_and_slopes(lengths[m], velocities[m], activations[m]);
                    let bits = |(a, b, c): (f64, f64, f64)| (a.to_bits(), b.to_bits(), c.to_bits());
                    assert_eq!(bits(out[m]), bits(expected), "muscle {m} at {:?}: {:?} against {expected:?}", point(m), out[m]);
                    compared += 1;
                }
            }
        }
    }
    registers::use_registers(widest);
    assert!(compared > 20_000, "{compared}");
}
