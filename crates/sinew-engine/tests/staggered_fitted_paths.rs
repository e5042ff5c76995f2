//! Fitted paths evaluated only where a coordinate has moved by more than
//! [`SimulationOptions::fitted_max_drift`], carried to first order in between, against the fit
//! evaluated at every tick: during `sinew bench`'s vigorous pattern (every muscle at
//! `0.5 + 0.5 sin(2πt + phase)`), each tick's carried lengths and moment arms are compared with
//! the fit's at the same state.

mod common;

use sinew_engine::SimulationOptions;

/// Per tick of 2 s of the pattern under `drift`: the largest and 99th-percentile length and
/// moment-arm differences from the fit at the same pose (m), and the share of muscles
/// evaluated.
fn carried_against_every_tick(drift: f64) -> (f64, f64, f64, f64, f64) {
    let mut sim = common::simulation(SimulationOptions { fitted_max_drift: drift, ..SimulationOptions::default() });
    let fit = sim.path_fit().expect("the default model runs on its fit");
    let mut state = fit.new_state();
    let n = sim.muscle_names().len();
    let free = sim.coordinates().len();
    let (mut lengths, mut arms) = (Vec::new(), Vec::new());
    let mut evaluated = 0usize;
    let mut last: Vec<f64> = Vec::new();
    for _ in 0..2000 {
        let t = sim.time();
        let u: Vec<f64> = (0..n).map(|k| 0.5 + 0.5 * (2.0 * std::f64::consts::PI * (t + k as f64 / n as f64)).sin()).collect();
        sim.set_excitations(&u).unwrap();
        let q = sim.coordinates().to_vec();
        sim.step().unwrap();
        fit.evaluate(&q, &mut state);
        for m in 0..n {
            lengths.push((sim.muscle_lengths()[m] - state.lengths[m]).abs());
            let worst = (0..free).map(|j| (sim.moment_arms(m)[j] - state.moment_arms[m * free + j]).abs()).fold(0.0, f64::max);
            arms.push(worst);
        }
        let now: Vec<f64> = (0..n).flat_map(|m| sim.moment_arms(m).to_vec()).collect();
        if last.is_empty() {
            evaluated += n;
        } else {
            evaluated += (0..n).filter(|&m| now[m * free..(m + 1) * free] != last[m * free..(m + 1) * free]).count();
        }
        last = now;
    }
    let sorted = |mut v: Vec<f64>| {
        v.sort_by(f64::total_cmp);
        (v[v.len() - 1], v[(v.len() - 1) * 99 / 100])
    };
    let ((length_max, length_99), (arm_max, arm_99)) = (sorted(lengths), sorted(arms));
    (length_max, length_99, arm_max, arm_99, evaluated as f64 / (2000 * n) as f64)
}

/// At the default drift (0) every group of muscles whose coordinates moved at all is
/// evaluated, so the lengths and moment arms are the fit's own bits at every tick (only still
/// groups are skipped). With a drift the carry's error is first order in it for the moment
/// arms (held) and second order for the lengths (carried along the held arms): measured
/// 2026-12-24, drift 0.005 rad: lengths 2.5e-5 m at most (99th percentile 1.3e-6), moment arms
/// 1.6e-3 m (4.7e-4), 53% of the muscles evaluated a tick; 0.01 rad: 5.7e-5 m (5.1e-6),
/// 3.1e-3 m (9.6e-4), 31%. The moment arms' 99th percentile at 0.01 rad is the fit's own
/// tolerance against OpenSim (1 mm), which is why the default does not carry.
#[test]
fn carried_fitted_paths_stay_close_to_the_fit() {
    let mut measured = Vec::new();
    for drift in [0.0, 0.005, 0.01] {
        let (length_max, length_99, arm_max, arm_99, share) = carried_against_every_tick(drift);
        println!(
            "drift {drift} rad: lengths max {length_max:.2e} m (99th percentile {length_99:.2e}), moment arms max {arm_max:.2e} m ({arm_99:.2e}); {:.0}% of muscles evaluated a tick",
            100.0 * share
        );
        measured.push((length_max, length_99, arm_max, arm_99, share));
    }
    let (exact, half, full) = (measured[0], measured[1], measured[2]);
    assert_eq!((exact.0, exact.2), (0.0, 0.0), "the default must give the fit's own values");
    // First order in the drift for the held moment arms (twice the drift, about twice the
    // error), second order for the carried lengths (about four times).
    let arm_ratio = full.2 / half.2;
    assert!((1.5..2.5).contains(&arm_ratio), "moment-arm error ratio {arm_ratio:.2} for twice the drift");
    let length_ratio = full.1 / half.1;
    assert!(length_ratio > 3.0, "length error ratio {length_ratio:.2} for twice the drift");
    // And the carry is bounded by the fit's own length tolerance against OpenSim (0.1 mm).
    assert!(full.0 < 1e-4, "carried lengths {:.2e} m off", full.0);
    assert!(full.4 < half.4 && half.4 < exact.4, "a larger drift must evaluate fewer muscles");
}
