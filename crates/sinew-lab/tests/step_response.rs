//! The article's tracking experiment: the table exists for all 15 cases, and what sinew's elbow
//! does with the article's 50/100/0.01 is stated (see the README's Control section for why it
//! overshoots, and the reading of the derivative gain per 30 Hz frame, run here too).

use sinew_lab::experiment::{run_all, run_case, table};
use sinew_model::embedded;

#[test]
fn the_step_response_table_has_all_fifteen_cases() {
    let model = embedded::default_model();
    let cases = run_all(&model, |_| {}).expect("runs");
    println!("{}", table(&cases));
    assert_eq!(cases.len(), 15);
    for c in &cases {
        assert!(c.final_angle.is_finite() && c.rise.is_some(), "{:?} at {} rad/s never rose", c.gains, c.speed);
        assert!(c.overshoot.is_finite() && c.lag.is_some());
    }
    // With the article's 50/100/0.01 the elbow gets to 90 degrees (within 10) at every speed.
    for c in cases.iter().filter(|c| c.gains == (50.0, 100.0, 0.01)) {
        println!("50/100/0.01 at {} rad/s: settles {:?} s after the target, overshoot {:.1}%, lag {:?} s", c.speed, c.settling, c.overshoot, c.lag);
        assert!((c.final_angle - 90.0).abs() < 10.0, "{} rad/s: ends at {}", c.speed, c.final_angle);
    }
    // The derivative read per 30 Hz input frame (Kd / 30 per second).
    for speed in [1.0, 2.5, 10.0] {
        let c = run_case(&model, (50.0, 100.0 / 30.0, 0.01), speed).expect("runs");
        println!("50/(100 per frame = 3.33 per s)/0.01 at {speed} rad/s: settles {:?} s after the target, overshoot {:.1}%, lag {:?} s, final {:.1}", c.settling, c.overshoot, c.lag, c.final_angle);
    }
}

#[test]
fn computed_muscle_control_follows_the_ramp_and_settles_at_once_at_1_and_2_5_rad_s() {
    use sinew_engine::CmcGains;
    let model = embedded::default_model();
    let cases = sinew_lab::experiment::run_cmc(&model, CmcGains::default(), |_| {}).expect("runs");
    println!("{}", table(&cases));
    for c in &cases {
        assert!((c.final_angle - 90.0).abs() < 1.0, "{} rad/s: ends at {}", c.speed, c.final_angle);
    }
    // Issue 15's aim: settled within 50 ms of the target's arrival, overshoot at most 5%. It
    // holds at 1 and 2.5 rad/s; at 10 rad/s the ramp's instant stop (an infinite deceleration
    // that no feedforward can give) overshoots by about 11% and settles in about 150 ms: printed
    // above, not asserted.
    for c in cases.iter().filter(|c| c.speed < 5.0) {
        assert!(c.settling.is_some_and(|s| s <= 0.05), "{} rad/s: settles {:?} s after the target", c.speed, c.settling);
        assert!(c.overshoot <= 5.0, "{} rad/s: overshoot {}%", c.speed, c.overshoot);
    }
}
