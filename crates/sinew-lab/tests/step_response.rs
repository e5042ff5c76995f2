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
        println!(
            "50/(100 per frame = 3.33 per s)/0.01 at {speed} rad/s: settles {:?} s after the target, overshoot {:.1}%, lag {:?} s, final {:.1}",
            c.settling, c.overshoot, c.lag, c.final_angle
        );
    }
}

#[test]
fn computed_muscle_control_settles_at_once_at_every_speed_from_30_hz_frames() {
    use sinew_engine::CmcGains;
    let model = embedded::default_model();
    let cases = sinew_lab::experiment::run_cmc(&model, CmcGains::default(), |_| {}).expect("runs");
    println!("{}", table(&cases));
    for c in &cases {
        assert!((c.final_angle - 90.0).abs() < 1.0, "{} rad/s, {}: ends at {}", c.speed, c.controller, c.final_angle);
    }
    // Issue 15: settled (inside ±5% of the step for good) within 50 ms of the target's
    // arrival, overshoot at most 5%, at 1, 2.5 and 10 rad/s, the ramp read as every tracked
    // motion is read (30 Hz frames, splined). Measured with the default 1600/80: 0 ms and
    // 0.0/0.4/0.3% overshoot.
    let framed: Vec<_> = cases.iter().filter(|c| c.controller.contains("30 Hz")).collect();
    assert_eq!(framed.len(), 3);
    for c in framed {
        assert!(c.settling.is_some_and(|s| s <= 0.05), "{} rad/s: settles {:?} s after the target", c.speed, c.settling);
        assert!(c.overshoot <= 5.0, "{} rad/s: overshoot {}%", c.speed, c.overshoot);
    }
    // The exact ramp (a speed step to 10 rad/s and back to zero at once, an infinite
    // acceleration) is printed above, not asserted: at 10 rad/s it overshoots about 9% whatever
    // the gains, the stop taking the triceps' activation time and peak torque.
}
