//! The support a person rising from a bed needs from their hands (sit-to-stand with the RT-1).
//!
//! MoBL-ARMS has no legs, so sinew does not simulate how the legs lift the body; it models
//! what the arm must add. The share of body weight `W` the hand must supply while rising grows
//! as the seat gets lower than knee height: `s(h) = s_max · clamp((h_knee − h)/h_knee, 0, 1)`
//! with `h_knee = 0.55 m` (from a seat at knee height people rise without help) and
//! `s_max = 0.3` (the most a walker handle takes in assisted sit-to-stand). Over the rising
//! phase it follows `sin²(π·progress)`, zero at seat-off and at full standing. The handle pulls
//! the hand towards itself, away from the shoulder: the person pulls on the handle to bring the
//! trunk forward and up.
//!
//! **This is an assumption, not a prediction.** Lower beds give more arm force here because the
//! model says so; whether the muscles that respond are the ones the article reports (biceps and
//! coracobrachialis) is what the simulation adds.

/// Knee height of a seat from which no help is needed (m).
pub const KNEE_HEIGHT: f64 = 0.55;
/// The largest share of body weight taken at the hand.
pub const MAX_SHARE: f64 = 0.3;

/// The share of body weight the hand supplies when rising from a seat `height` m high.
pub fn share(height: f64) -> f64 {
    MAX_SHARE * ((KNEE_HEIGHT - height) / KNEE_HEIGHT).clamp(0.0, 1.0)
}

/// The support force magnitude (N) at time `t` for body weight `weight` (N), rising from a seat
/// `height` m high between `start` and `end`.
pub fn magnitude(t: f64, start: f64, end: f64, height: f64, weight: f64) -> f64 {
    if t <= start || t >= end {
        return 0.0;
    }
    let progress = (t - start) / (end - start);
    share(height) * weight * (std::f64::consts::PI * progress).sin().powi(2)
}

/// Rising progress in [0, 1] at `t`.
pub fn progress(t: f64, start: f64, end: f64) -> f64 {
    ((t - start) / (end - start)).clamp(0.0, 1.0)
}
