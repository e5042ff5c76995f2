//! The staggered path refresh ([`sinew_engine::PathRefresh`]) against exact evaluation at every
//! tick: during vigorous motion (every muscle at `0.5 + 0.5 sin(2πt + phase)`, as `sinew bench`
//! drives it), each tick's carried lengths and moment arms are compared with the exact ones at
//! the same state. Where OpenSim's own path jumps between the last exact evaluation and now
//! (a wrap changing branch: issue 3's continuity scan finds 39 such jumps over the joint
//! ranges), the carried length lags the jump until the next refresh; such samples are found by
//! sampling the exact length along the way and are counted apart, as are the samples where
//! the engine refuses a jump to a non-physiological branch and keeps carrying the old length.

mod common;

use sinew_engine::{LengthCalibration, MuscleCalibration, PathModel, Simulation, SimulationOptions};
use sinew_path::PathGeometry;

#[test]
fn staggered_paths_stay_close_to_exact() {
    // The exact path model (the default runs on the embedded path fit: `tests/fitted_paths.rs`),
    // calibrated on exact lengths as `Simulation::new` calibrates it.
    let (model, paths, _) = common::mobl();
    let calibration = MuscleCalibration::derive_on(model, paths, LengthCalibration::default(), PathModel::Exact).unwrap();
    let options = SimulationOptions { path_model: PathModel::Exact, ..SimulationOptions::default() };
    let mut sim = Simulation::with_calibration(model, paths.clone(), calibration, options).unwrap();
    let paths = sim.paths().clone();
    let mut state = paths.skeleton().new_state();
    let mut geometry = PathGeometry::default();
    let (mut worst_length, mut worst_arm, mut worst_who) = (0.0f64, 0.0f64, String::new());
    let (mut across_jumps, mut samples, mut refused) = (0usize, 0usize, 0usize);
    let mut length_errors = Vec::new();
    let mut arm_errors = Vec::new();
    let mut offenders: Vec<(f64, String)> = Vec::new();
    let n = sim.muscle_names().len();
    for tick in 0..600 {
        let t = sim.time();
        let u: Vec<f64> = (0..n).map(|k| 0.5 + 0.5 * (2.0 * std::f64::consts::PI * (t + k as f64 / n as f64)).sin()).collect();
        sim.set_excitations(&u).unwrap();
        let q = sim.coordinates().to_vec();
        sim.step().unwrap();
        if tick < 20 {
            continue; // every muscle has been evaluated exactly at least once by then
        }
        paths.skeleton().update(&q, &mut state);
        for m in 0..n {
            paths.evaluate_geometry(&state, m, &mut geometry);
            let length_error = (sim.muscle_lengths()[m] - geometry.length).abs();
            let exact_arms = geometry.generalized_forces(&state, 1.0);
            let arm_error = exact_arms.iter().zip(sim.moment_arms(m)).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max);
            samples += 1;
            if sim.path_refused(m) {
                refused += 1; // the engine deliberately keeps off a jumped branch here
                continue;
            }
            if (length_error > 1e-4 || arm_error > 1e-3) && jumps_between(&paths, sim.path_reference(m).unwrap(), &q, m) {
                across_jumps += 1;
                continue;
            }
            length_errors.push(length_error);
            arm_errors.push(arm_error);
            if length_error > 1e-4 {
                offenders.push((length_error, format!("{} {:.2} mm at t = {t:.3} s", sim.muscle_names()[m], length_error * 1e3)));
            }
            if length_error > worst_length {
                worst_length = length_error;
                worst_who = format!("{} at t = {t:.3} s", sim.muscle_names()[m]);
            }
            worst_arm = worst_arm.max(arm_error);
        }
    }
    length_errors.sort_by(f64::total_cmp);
    arm_errors.sort_by(f64::total_cmp);
    let at = |f: f64| length_errors[((length_errors.len() - 1) as f64 * f) as usize];
    let arm_at = |f: f64| arm_errors[((arm_errors.len() - 1) as f64 * f) as usize];
    offenders.sort_by(|a, b| b.0.total_cmp(&a.0));
    let per_tick = sim.exact_path_evaluations() as f64 / 600.0;
    println!(
        "carried lengths vs exact: median {:.2e} m, 99th percentile {:.2e} m, max {worst_length:.2e} m ({worst_who}); moment arms max {worst_arm:.2e} m; \
         {across_jumps} of {samples} samples straddle a jump of OpenSim's path and {refused} are carried past a refused jump (both excluded); \
         {per_tick:.1} exact paths per tick of 50",
        at(0.5),
        at(0.99)
    );
    println!(
        "moment arm error: 99th percentile {:.2e} m; length errors above 0.1 mm: {} ({:?})",
        arm_at(0.99),
        offenders.len(),
        &offenders[..offenders.len().min(5)]
    );
    assert!((across_jumps + refused) * 100 < samples, "{across_jumps} + {refused} of {samples} samples excluded");
    // Issue 3's tolerances against OpenSim are 0.1 mm in length and 1 mm in moment arm. The
    // carried paths meet them at 99% of samples; the rest sit where OpenSim's own paths are
    // not smooth (a wrap engaging, the shoulder-elevation chatter of INFSP near 130 deg), where
    // a first-order carry cannot follow: they are printed above, not hidden.
    assert!(at(0.99) < 1e-4, "99th percentile of length error {} m", at(0.99));
    assert!(arm_at(0.99) < 1e-3, "99th percentile of moment-arm error {} m", arm_at(0.99));
    assert!(worst_length < 5e-3 && worst_arm < 1e-2, "worst length {worst_length} m, moment arm {worst_arm} m");
}

/// Whether muscle `m`'s exact length jumps (by more than 0.5 mm between neighbours, issue 3's
/// definition, against a smooth change of at most 0.1 mm) anywhere on the straight line from
/// pose `from` to pose `to`, sampled at 32 points.
fn jumps_between(paths: &sinew_path::PathSet, from: &[f64], to: &[f64], m: usize) -> bool {
    let mut state = paths.skeleton().new_state();
    let mut geometry = PathGeometry::default();
    let mut previous: Option<f64> = None;
    for k in 0..=32 {
        let s = k as f64 / 32.0;
        let q: Vec<f64> = from.iter().zip(to).map(|(a, b)| a + (b - a) * s).collect();
        paths.skeleton().update(&q, &mut state);
        paths.evaluate_geometry(&state, m, &mut geometry);
        if let Some(p) = previous {
            if (geometry.length - p).abs() > 5e-4 {
                return true;
            }
        }
        previous = Some(geometry.length);
    }
    false
}
