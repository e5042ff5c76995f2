//! On/off detection and Eq. 17 on synthetic EMG with known bursts: seeded Gaussian noise
//! modulated by a known activation (`common::BURSTS`), as the issue asks.

mod common;

use common::{activation, emg, times, BURSTS, DURATION, RATE};
use sinew_emg::{detect, envelope, normalise, success_rate, Action, Normalisation, OnOff, OnOffRule, Processing};

/// The five actions, each holding one burst (the longest lasts 3.5 s).
fn actions() -> Vec<Action> {
    [(0.5, 3.5), (3.5, 6.0), (6.0, 9.5), (9.5, 11.6), (11.6, 13.8)].iter().map(|&(a, b)| Action::new(a, b).unwrap()).collect()
}

/// The EMG's on stretches, its samples timed from `start`.
fn emg_on_off(processing: &Processing, seed: u64, start: f64) -> OnOff {
    let raw = emg(seed);
    let env = normalise(&envelope(&raw, RATE, processing).unwrap(), Normalisation::TrialMax).unwrap();
    detect(&env, &times(env.len(), RATE, start), &OnOffRule::default()).unwrap()
}

/// The simulation's on stretches: the known activation sampled at 100 Hz (as `muscles.sto`).
fn simulated_on_off() -> OnOff {
    let t = times((DURATION * 100.0) as usize, 100.0, 0.0);
    let a: Vec<f64> = t.iter().map(|&t| activation(t)).collect();
    detect(&a, &t, &OnOffRule::default()).unwrap()
}

/// Asserts every burst is found with its on and off within `tolerance`; prints the worst error.
fn assert_bursts_found(found: &OnOff, tolerance: f64, what: &str) {
    assert_eq!(found.intervals.len(), BURSTS.len(), "{what}: {:?}", found.intervals);
    let mut worst: f64 = 0.0;
    for (&(on, off), &(true_on, true_off, _)) in found.intervals.iter().zip(&BURSTS) {
        assert!(
            (on - true_on).abs() <= tolerance && (off - true_off).abs() <= tolerance,
            "{what}: found {on:.3}-{off:.3} s for the burst {true_on}-{true_off} s"
        );
        worst = worst.max((on - true_on).abs()).max((off - true_off).abs());
    }
    println!("{what}: worst on/off error {:.1} ms (tolerance {:.1} ms)", worst * 1e3, tolerance * 1e3);
}

/// With the article's moving-window average, every burst's on and off are found within one
/// window of the truth, for its 75 ms (clean) and 750 ms (noisy) windows, on three seeds.
#[test]
fn on_off_within_one_window_of_the_truth() {
    for window in [0.075, 0.75] {
        for seed in [1, 2, 3] {
            let found = emg_on_off(&Processing::moving_average(window), seed, 0.0);
            assert_bursts_found(&found, window, &format!("{window} s window, seed {seed}"));
        }
    }
}

/// The linear envelope (6 Hz, 2nd order, zero phase) finds them too, within 75 ms: its step
/// response reaches the 10% threshold about 40 ms before the step (zero phase spreads it to
/// both sides).
#[test]
fn linear_envelope_finds_the_bursts() {
    for seed in [1, 2] {
        assert_bursts_found(&emg_on_off(&Processing::linear_envelope(), seed, 0.0), 0.075, &format!("linear envelope, seed {seed}"));
    }
}

/// The known activation itself, sampled at 100 Hz, is on exactly over the bursts (to a sample).
#[test]
fn simulated_activation_on_off_is_exact() {
    assert_bursts_found(&simulated_on_off(), 0.01 + 1e-9, "activation");
}

/// Eq. 17 by brute force on a 0.1 ms grid, per action: the fraction of the action's samples
/// where the truth shifted by `shift` and the truth agree on on/off. Exact to the grid: each
/// burst edge is off by at most one 0.1 ms cell.
fn shifted_truth_agreement(shift: f64, action: &Action) -> f64 {
    let dt = 1e-4;
    let n = (action.duration() / dt).round() as usize;
    let agree = (0..n).filter(|&k| {
        let t = action.start + (k as f64 + 0.5) * dt;
        (activation(t - shift) > 0.0) == (activation(t) > 0.0)
    });
    agree.count() as f64 / n as f64
}

/// The burst edges of the truth shifted by `shift` that fall inside `action`.
fn shifted_edges_inside(shift: f64, action: &Action) -> usize {
    BURSTS.iter().flat_map(|&(on, off, _)| [on + shift, off + shift]).filter(|&t| t > action.start && t < action.end).count()
}

/// Aligned, EMG and simulation agree on all but at most two windows (one per burst edge, the
/// bound `on_off_within_one_window_of_the_truth` checks) of every action. Shifting the EMG by
/// 3.6 s, more than the longest action (3.5 s), gives per action what the shifted truth gives
/// (brute force, [`shifted_truth_agreement`]) within one window per shifted EMG edge inside the
/// action (the simulation's edges are exact) and two grid cells per edge; and its success rate
/// falls far below the aligned one.
#[test]
fn shifting_the_emg_lowers_the_success_rate() {
    let window = 0.075;
    let processing = Processing::moving_average(window);
    let simulated = simulated_on_off();
    let actions = actions();
    let aligned = success_rate(&emg_on_off(&processing, 7, 0.0), &simulated, &actions).unwrap();
    for (k, (&s, action)) in aligned.per_action.iter().zip(&actions).enumerate() {
        assert!(s >= 1.0 - 2.0 * window / action.duration(), "action {k}: {s}");
    }
    for shift in [3.6, -3.6, 5.0] {
        let shifted = success_rate(&emg_on_off(&processing, 7, shift), &simulated, &actions).unwrap();
        let mut truth_mean = 0.0;
        for (k, (&s, action)) in shifted.per_action.iter().zip(&actions).enumerate() {
            let truth = shifted_truth_agreement(shift, action);
            let edges = shifted_edges_inside(shift, action) as f64;
            let tolerance = (edges * window + 2.0 * (edges + 2.0) * 1e-4) / action.duration();
            assert!((s - truth).abs() <= tolerance, "shift {shift} s, action {k}: {s} against the shifted truth's {truth} ({edges} edges inside)");
            truth_mean += truth / actions.len() as f64;
        }
        println!("shift {shift} s: success rate {:.3} (the shifted truth's {truth_mean:.3}), aligned {:.3}", shifted.mean, aligned.mean);
        assert!(shifted.mean < aligned.mean, "shift {shift} s: {} against {} aligned", shifted.mean, aligned.mean);
    }
}
