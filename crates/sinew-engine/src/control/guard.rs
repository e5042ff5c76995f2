//! Bad targets kept out of the controller: a tick's [`TargetFrame`] checked before Control.
//!
//! - A frame with any value that is not finite (NaN or infinite pose, speed, acceleration or
//!   target length: a lost keypoint, a broken recording) is replaced whole by the last good
//!   frame; such ticks are counted.
//! - A target pose beyond a coordinate's range is clamped to the range, its target speed and
//!   acceleration set to zero there (a target outside the joint would only drive the arm into
//!   its limit); the clamped ticks and the largest excess are counted per coordinate.
//!
//! Every driver runs it (`sinew_lab::Pipeline::tick`), so the warnings say the same in every
//! report.

use super::TargetFrame;

/// What the guard did to one coordinate's targets.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ClampCount {
    /// Ticks whose target was beyond the range.
    pub ticks: usize,
    /// The largest excess beyond the range (rad).
    pub largest: f64,
}

/// Checks every tick's targets against the coordinates' ranges (see the module doc).
#[derive(Clone, Debug)]
pub struct TargetGuard {
    ranges: Vec<[f64; 2]>,
    last_good: Option<TargetFrame>,
    /// Ticks whose frame had a value that was not finite (the last good frame was used).
    pub not_finite: usize,
    /// Ticks whose frame was not finite before any good frame came (held as they were given
    /// to the controller's own safe default: the frame's finite values, the others zero).
    pub not_finite_before_any: usize,
    /// Clamps per coordinate (model order).
    pub clamped: Vec<ClampCount>,
}

impl TargetGuard {
    /// A guard for coordinates with `ranges` (rad, `[low, high]`, model order).
    pub fn new(ranges: &[[f64; 2]]) -> TargetGuard {
        TargetGuard { ranges: ranges.to_vec(), last_good: None, not_finite: 0, not_finite_before_any: 0, clamped: vec![ClampCount::default(); ranges.len()] }
    }

    /// Checks and, where needed, repairs `frame` in place.
    pub fn check(&mut self, frame: &mut TargetFrame) {
        let finite = frame.pose.iter().chain(&frame.velocity).chain(&frame.acceleration).chain(&frame.lengths).all(|v| v.is_finite());
        if !finite {
            match &self.last_good {
                Some(good) => {
                    self.not_finite += 1;
                    frame.clone_from(good);
                }
                None => {
                    // Nothing good yet: zero what is not finite (the pose's centre of range).
                    self.not_finite_before_any += 1;
                    for (j, q) in frame.pose.iter_mut().enumerate() {
                        if !q.is_finite() {
                            *q = self.ranges.get(j).map_or(0.0, |r| 0.5 * (r[0] + r[1]));
                        }
                    }
                    for v in frame.velocity.iter_mut().chain(frame.acceleration.iter_mut()) {
                        if !v.is_finite() {
                            *v = 0.0;
                        }
                    }
                    frame.lengths.clear();
                }
            }
        }
        for (j, range) in self.ranges.iter().enumerate() {
            let Some(q) = frame.pose.get_mut(j) else { break };
            let clamped = q.clamp(range[0], range[1]);
            if clamped != *q {
                let count = &mut self.clamped[j];
                count.ticks += 1;
                count.largest = count.largest.max((*q - clamped).abs());
                *q = clamped;
                if let Some(v) = frame.velocity.get_mut(j) {
                    *v = 0.0;
                }
                if let Some(a) = frame.acceleration.get_mut(j) {
                    *a = 0.0;
                }
            }
        }
        if finite {
            match &mut self.last_good {
                Some(good) => good.clone_from(frame),
                None => self.last_good = Some(frame.clone()),
            }
        }
    }

    /// What it did, as report warnings (`names`: the coordinates' names, model order); empty
    /// when every target was good.
    pub fn warnings(&self, names: &[String]) -> Vec<String> {
        let mut warnings = Vec::new();
        if self.not_finite > 0 {
            warnings.push(format!("{} ticks' targets were not finite (NaN or infinite): the last good targets were kept", self.not_finite));
        }
        if self.not_finite_before_any > 0 {
            warnings.push(format!(
                "{} ticks' targets were not finite before any good one: their non-finite values were replaced by the middle of the range and zero speed",
                self.not_finite_before_any
            ));
        }
        let clamped: Vec<String> = self
            .clamped
            .iter()
            .enumerate()
            .filter(|(_, c)| c.ticks > 0)
            .map(|(j, c)| format!("{} on {} ticks (up to {:.1}° beyond)", names.get(j).map_or("?", String::as_str), c.ticks, c.largest.to_degrees()))
            .collect();
        if !clamped.is_empty() {
            warnings.push(format!("targets beyond the coordinates' ranges were clamped to them: {}", clamped.join(", ")));
        }
        warnings
    }

    /// Forgets the last good frame and the counts.
    pub fn reset(&mut self) {
        *self = TargetGuard::new(&self.ranges);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn frame(pose: &[f64]) -> TargetFrame {
        TargetFrame::still(pose)
    }

    #[test]
    fn a_nan_frame_is_replaced_by_the_last_good_one_and_counted() {
        let mut guard = TargetGuard::new(&[[-1.0, 1.0], [0.0, 2.0]]);
        let mut good = frame(&[0.5, 1.0]);
        good.velocity[0] = 0.25;
        guard.check(&mut good);
        let mut bad = frame(&[f64::NAN, 1.5]);
        guard.check(&mut bad);
        assert_eq!(bad, good);
        let mut infinite = frame(&[0.1, 1.5]);
        infinite.acceleration[1] = f64::INFINITY;
        guard.check(&mut infinite);
        assert_eq!(infinite, good);
        assert_eq!(guard.not_finite, 2);
        assert!(guard.warnings(&["a".into(), "b".into()])[0].starts_with("2 ticks' targets were not finite"));
    }

    #[test]
    fn targets_beyond_the_range_are_clamped_with_their_speed_zeroed() {
        let mut guard = TargetGuard::new(&[[-1.0, 1.0], [0.0, 2.0]]);
        let mut f = frame(&[1.5, -0.25]);
        f.velocity = vec![3.0, -1.0];
        f.acceleration = vec![1.0, 2.0];
        guard.check(&mut f);
        assert_eq!(f.pose, vec![1.0, 0.0]);
        assert_eq!(f.velocity, vec![0.0, 0.0]);
        assert_eq!(f.acceleration, vec![0.0, 0.0]);
        assert_eq!(guard.clamped[0], ClampCount { ticks: 1, largest: 0.5 });
        assert_eq!(guard.clamped[1], ClampCount { ticks: 1, largest: 0.25 });
        let text = guard.warnings(&["elbow".into(), "wrist".into()]);
        assert_eq!(text.len(), 1);
        assert!(text[0].contains("elbow on 1 ticks (up to 28.6° beyond)"), "{}", text[0]);
    }

    #[test]
    fn a_bad_first_frame_is_made_safe() {
        let mut guard = TargetGuard::new(&[[-1.0, 3.0]]);
        let mut f = frame(&[f64::NAN]);
        f.velocity[0] = f64::NAN;
        guard.check(&mut f);
        assert_eq!(f.pose, vec![1.0]);
        assert_eq!(f.velocity, vec![0.0]);
        assert_eq!(guard.not_finite_before_any, 1);
    }
}
