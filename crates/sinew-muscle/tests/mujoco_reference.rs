//! sinew's muscle functions against MuJoCo 4.0's own (`tests/data/mujoco_muscle_*.csv`,
//! written by `mju_muscleGain`, `mju_muscleBias` and `mju_muscleDynamics`). The same formulas in
//! the same floating-point order: the tolerance is the 1e-9 relative (with a floor of
//! 1e-12 for values that are exactly zero).
//!
//! One caveat of the reference, not of the formulas: the CSV prints inputs to 9 significant
//! digits, so an input such as 1/6 m is written 0.166666667 and MuJoCo evaluated a number up to
//! 5e-10 m away from the one the test can read. For such rows the test adds what that input
//! uncertainty alone can change (`|∂f/∂length| · half a unit of the last printed digit`) to the
//! 1e-9 relative tolerance; rows whose inputs are printed exactly get 1e-9 relative alone. The
//! test counts both kinds.

use sinew_muscle::{activation_rate, bias, gain, ActivationDynamics, MuscleParameters};
use std::path::Path;

/// A table of `tests/data/` (committed with the crate: provenance, licence and the script that
/// regenerates it in its README.md), so a missing one fails the test.
fn reference(name: &str) -> csv::Reader<std::fs::File> {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data").join(name);
    csv::Reader::from_path(&path).unwrap_or_else(|e| panic!("{}: {e} (the table is committed with the crate)", path.display()))
}

fn close(a: f64, b: f64) -> bool {
    within(a, b, 0.0)
}

fn within(a: f64, b: f64, input_uncertainty: f64) -> bool {
    (a - b).abs() <= 1e-9 * b.abs().max(1e-3) + input_uncertainty
}

/// Half a unit in the last digit of a printed decimal when it was rounded to 9 significant
/// digits (the writer's precision); 0 for a value printed in fewer digits, hence exact.
fn printed_uncertainty(text: &str) -> f64 {
    let digits: String = text.chars().filter(|c| c.is_ascii_digit()).collect();
    let significant = digits.trim_start_matches('0').len();
    if significant < 9 {
        return 0.0;
    }
    let decimals = text.split('.').nth(1).map_or(0, |d| d.len()) as i32;
    0.5 * 10f64.powi(-decimals)
}

#[test]
fn gain_and_bias_equal_mujoco() {
    let mut reader = reference("mujoco_muscle_functions.csv");
    let (mut rows, mut rounded) = (0, 0);
    for record in reader.records() {
        let r = record.unwrap();
        let f = |i: usize| r[i].parse::<f64>().unwrap();
        let p = MuscleParameters {
            range: [f(1), f(2)],
            force: f(3),
            scale: f(4),
            lmin: f(5),
            lmax: f(6),
            vmax: f(7),
            fpmax: f(8),
            fvmax: f(9),
            length_range: [f(10), f(11)],
            acc0: f(12),
        };
        let (length, velocity) = (f(13), f(14));
        let (g, b) = (gain(&p, length, velocity), bias(&p, length));
        let delta = printed_uncertainty(&r[13]).max(printed_uncertainty(&r[14]));
        let (mut gain_slack, mut bias_slack) = (0.0, 0.0);
        if delta > 0.0 {
            let h = 1e-7;
            let slope_l = |fun: &dyn Fn(f64) -> f64| ((fun(length + h) - fun(length - h)) / (2.0 * h)).abs();
            let slope_v = ((gain(&p, length, velocity + h) - gain(&p, length, velocity - h)) / (2.0 * h)).abs();
            gain_slack = (slope_l(&|l| gain(&p, l, velocity)) + slope_v) * delta;
            bias_slack = slope_l(&|l| bias(&p, l)) * delta;
            rounded += 1;
        }
        assert!(within(g, f(15), gain_slack), "set {} at L {length} V {velocity}: gain {g} vs MuJoCo {}", &r[0], f(15));
        assert!(within(b, f(16), bias_slack), "set {} at L {length}: bias {b} vs MuJoCo {}", &r[0], f(16));
        rows += 1;
    }
    assert_eq!(rows, 468);
    println!("{} rows at 1e-9 relative; {rounded} rows whose printed inputs are rounded, within 1e-9 relative plus their input uncertainty", rows - rounded);
}

#[test]
fn activation_dynamics_equal_mujoco() {
    let mut reader = reference("mujoco_muscle_dynamics.csv");
    let mut rows = 0;
    for record in reader.records() {
        let r = record.unwrap();
        let f = |i: usize| r[i].parse::<f64>().unwrap();
        let dynamics = ActivationDynamics { tau_activation: f(0), tau_deactivation: f(1), smoothing_width: f(2) };
        let rate = activation_rate(&dynamics, f(3), f(4));
        assert!(close(rate, f(5)), "{dynamics:?} u {} a {}: {rate} vs MuJoCo {}", f(3), f(4), f(5));
        rows += 1;
    }
    assert_eq!(rows, 108);
}
