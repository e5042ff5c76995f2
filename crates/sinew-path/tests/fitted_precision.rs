//! The engine's evaluation of the fitted paths ([`FittedPaths::mixed_precision`]: every term
//! after a muscle's first eight summed in single precision) against the double-precision one,
//! over the whole range of MoBL-ARMS's free coordinates.
//!
//! The budget: a hundredth of the fits' own tolerances against OpenSim (0.1 mm in length, 1 mm
//! in moment arm; `tests/fitted_paths.rs`), i.e. 1 µm and 10 µm. The rounding it allows for:
//! single precision keeps 24 bits, so each coefficient and basis value is off by up to 6e-8 of
//! itself, and the shoulder's fits carry up to 0.26 m of coefficients beyond their first eight
//! terms (high-order terms of alternating sign), so a few 1e-8 m are expected in length and,
//! the slopes' coefficients being larger by the degree squared over the half-width, some
//! 1e-7 m in moment arm.

mod common;

#[test]
fn mixed_precision_stays_within_a_hundredth_of_the_fit_tolerances() {
    let (ranges, double, mixed) = common::mobl_arms_fits();
    let (mut a, mut b) = (double.new_state(), mixed.new_state());
    let n = ranges.len();
    let mut uniform = common::Uniform(0x2545_f491_4f6c_dd1d);
    let (mut length_worst, mut arm_worst) = (0.0f64, 0.0f64);
    for _ in 0..2000 {
        let q: Vec<f64> = ranges.iter().map(|[low, high]| low + (high - low) * uniform.next()).collect();
        double.evaluate(&q, &mut a);
        mixed.evaluate(&q, &mut b);
        for m in 0..double.muscle_count() {
            length_worst = length_worst.max((a.lengths[m] - b.lengths[m]).abs());
            for j in 0..n {
                arm_worst = arm_worst.max((a.moment_arms[m * n + j] - b.moment_arms[m * n + j]).abs());
            }
        }
    }
    println!("mixed against double precision over 2,000 poses: lengths within {length_worst:.2e} m, moment arms within {arm_worst:.2e} m");
    assert!(length_worst < 1e-6, "lengths {length_worst:.3e} m apart");
    assert!(arm_worst < 1e-5, "moment arms {arm_worst:.3e} m apart");
    assert!(length_worst > 0.0, "the mixed evaluation should round differently from the double one");
}
