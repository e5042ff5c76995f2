//! Eq. 17 against values worked by hand.

use sinew_emg::{on_off_agreement, success_rate, Action, OnOff};

fn on(intervals: &[(f64, f64)]) -> OnOff {
    OnOff { intervals: intervals.to_vec(), threshold: 0.0, baseline_mean: 0.0, baseline_sd: 0.0 }
}

fn action(start: f64, end: f64) -> Action {
    Action::new(start, end).unwrap()
}

#[test]
fn eq17_by_hand() {
    // On 1-4 s against 2-5 s over 0-6 s: they disagree over 1-2 and 4-5 s, 2 s of 6.
    let s = on_off_agreement(&on(&[(1.0, 4.0)]), &on(&[(2.0, 5.0)]), action(0.0, 6.0));
    assert!((s - (1.0 - 2.0 / 6.0)).abs() < 1e-12, "{s}");
    // Two stretches against one over 0-4 s: disagreement 0.5-0.8 (0.3), 1.0-2.0 (1.0) and
    // 2.5-3.0 (0.5) s, 1.8 s of 4: S = 0.55.
    let s = on_off_agreement(&on(&[(0.5, 1.0), (2.0, 3.0)]), &on(&[(0.8, 2.5)]), action(0.0, 4.0));
    assert!((s - 0.55).abs() < 1e-12, "{s}");
    // Only the part inside the action counts: on -1-1 s against never, over 0-2 s: 1 s of 2.
    let s = on_off_agreement(&on(&[(-1.0, 1.0)]), &on(&[]), action(0.0, 2.0));
    assert!((s - 0.5).abs() < 1e-12, "{s}");
    // Identical patterns agree fully; opposite ones not at all.
    assert_eq!(on_off_agreement(&on(&[(1.0, 2.0)]), &on(&[(1.0, 2.0)]), action(0.0, 3.0)), 1.0);
    assert!(on_off_agreement(&on(&[(0.0, 1.0)]), &on(&[(1.0, 2.0)]), action(0.0, 2.0)).abs() < 1e-12);
}

#[test]
fn success_rate_is_the_mean_over_actions() {
    let rate = success_rate(&on(&[(1.0, 4.0)]), &on(&[(2.0, 5.0)]), &[action(0.0, 6.0), action(1.0, 2.0), action(4.0, 5.0)]).unwrap();
    // 4/6; 0 over 1-2 s (EMG on, simulation off); 0 over 4-5 s.
    assert_eq!(rate.per_action.len(), 3);
    assert!((rate.per_action[0] - 4.0 / 6.0).abs() < 1e-12 && rate.per_action[1].abs() < 1e-12 && rate.per_action[2].abs() < 1e-12);
    assert!((rate.mean - 4.0 / 18.0).abs() < 1e-12);
    assert!(success_rate(&on(&[]), &on(&[]), &[]).is_err());
}

#[test]
fn actions_parse_as_the_command_line_gives_them() {
    assert_eq!(Action::parse("1.5:3").unwrap(), action(1.5, 3.0));
    for bad in ["3:1.5", "1.5", "a:b", "1:inf", ":"] {
        assert!(Action::parse(bad).is_err(), "{bad}");
    }
}
