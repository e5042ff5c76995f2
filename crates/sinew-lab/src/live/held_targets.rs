//! The live mode's targets: the newest pose from the streams, held until the next, with each
//! coordinate's speed estimated from the last two samples of it that one source gave, on that
//! source's own clock (the device times the Kinect, MediaPipe and Leap frames carry, the sender
//! times of `coordinates` datagrams).
//!
//! Arrival times are not used for the speed: datagrams reach the port with the jitter of the
//! network, the sender's scheduling and the IK worker (two frames 33 ms apart on the camera's
//! clock may arrive 5 ms apart), and a speed divided by that gap is several times too large,
//! which computed muscle control, with its velocity gain, turns into bursts of co-contraction
//! that throw the light forearm and wrist off their targets. No look-ahead exists live: the
//! pose is carried forward at its speed for at most [`HeldTargets::MAX_EXTRAPOLATION`] s after
//! it arrived, and the acceleration is taken as zero.

use crate::lab::Lab;
use crate::motion::TargetLengths;
use crate::pipeline::TargetSource;
use crate::LabError;
use sinew_engine::TargetFrame;

/// Which stream gave a pose (each has its own clock).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum PoseSource {
    /// A camera's body frame (Kinect, MediaPipe) through the IK: every free coordinate.
    Body,
    /// A Leap hand refitting the wrist.
    Hand,
    /// A `coordinates` datagram: the coordinates it names.
    Coordinates,
}

/// One sample of a coordinate from one source: the source's time (s) and the value.
type Sample = Option<(f64, f64)>;

/// The held targets (see the module's documentation).
pub(crate) struct HeldTargets {
    pose: Vec<f64>,
    velocity: Vec<f64>,
    /// Each coordinate's last sample from each source (by [`PoseSource`] as an index).
    samples: Vec<[Sample; 3]>,
    /// When the pose arrived (s since the start, wall clock).
    at: f64,
    /// Wall-clock time of the tick (s since the start).
    pub(crate) now: f64,
    /// Target lengths at `pose`, recomputed when it changes (for controllers that read them).
    lengths: Option<Vec<f64>>,
}

impl HeldTargets {
    /// How far ahead of its last pose a live target is carried (s): one 30 Hz frame.
    pub(crate) const MAX_EXTRAPOLATION: f64 = 1.0 / 30.0;

    /// Two samples of one source closer than this (s) give no speed: the same instant sent
    /// twice, or a clock too coarse to divide by.
    const MIN_SAMPLE_GAP: f64 = 1e-3;

    /// Two samples of one source farther apart than this (s) give no speed: the stream paused
    /// or its clock jumped (a restart), and a difference across the gap is not a speed.
    const MAX_SAMPLE_GAP: f64 = 0.2;

    /// Held at `pose`, at rest.
    pub(crate) fn new(pose: &[f64]) -> HeldTargets {
        HeldTargets { pose: pose.to_vec(), velocity: vec![0.0; pose.len()], samples: vec![[None; 3]; pose.len()], at: 0.0, now: 0.0, lengths: None }
    }

    /// `source` gave `value` for free coordinate `j` at `time` on its clock (s): the
    /// coordinate's speed becomes the difference from that source's previous sample of it over
    /// their time apart, or 0 when they are too close or too far apart in time to tell.
    pub(crate) fn observe(&mut self, source: PoseSource, time: f64, j: usize, value: f64) {
        let slot = &mut self.samples[j][source as usize];
        self.velocity[j] = match *slot {
            Some((last_time, last_value)) if (Self::MIN_SAMPLE_GAP..Self::MAX_SAMPLE_GAP).contains(&(time - last_time)) => {
                (value - last_value) / (time - last_time)
            }
            _ => 0.0,
        };
        *slot = Some((time, value));
    }

    /// The pose the streams give now, taken up at wall-clock `arrival` (s since the start);
    /// the speeds are those [`HeldTargets::observe`] estimated.
    pub(crate) fn set(&mut self, pose: &[f64], arrival: f64) {
        self.pose.copy_from_slice(pose);
        self.at = arrival;
        self.lengths = None;
    }
}

impl TargetSource for HeldTargets {
    fn targets(&mut self, _lab: &Lab, lengths: Option<&mut TargetLengths>, frame: &mut TargetFrame) -> Result<(), LabError> {
        let ahead = (self.now - self.at).clamp(0.0, Self::MAX_EXTRAPOLATION);
        frame.pose.clear();
        frame.pose.extend(self.pose.iter().zip(&self.velocity).map(|(q, v)| q + v * ahead));
        frame.velocity.clone_from(&self.velocity);
        frame.acceleration.clear();
        frame.acceleration.resize(self.pose.len(), 0.0);
        if let Some(lengths) = lengths {
            // The length PID reads the held pose's lengths, as the article's live loop does.
            let values = self.lengths.get_or_insert_with(|| lengths.at(&self.pose));
            frame.lengths.clone_from(values);
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Samples 33.3 ms apart on the camera's clock give the speed they span whatever their
    /// arrival; a gap of over 0.2 s (a pause) or a repeated time gives none.
    #[test]
    fn speeds_come_from_the_sources_clock_not_the_arrivals() {
        let mut held = HeldTargets::new(&[0.0, 0.0]);
        let period = 1.0 / 30.0;
        held.observe(PoseSource::Body, 10.0, 0, 0.0);
        held.observe(PoseSource::Body, 10.0 + period, 0, 0.01);
        assert!((held.velocity[0] - 0.3).abs() < 1e-12, "{}", held.velocity[0]);
        // Another source's sample of the same coordinate does not pair with the camera's.
        held.observe(PoseSource::Hand, 3.0, 0, 0.5);
        assert_eq!(held.velocity[0], 0.0);
        held.observe(PoseSource::Hand, 3.01, 0, 0.51);
        assert!((held.velocity[0] - 1.0).abs() < 1e-9);
        held.observe(PoseSource::Body, 10.0 + 2.0 * period, 0, 0.02);
        assert!((held.velocity[0] - 0.3).abs() < 1e-9);
        held.observe(PoseSource::Body, 10.5, 0, 0.1); // after a pause
        assert_eq!(held.velocity[0], 0.0);
        held.observe(PoseSource::Body, 10.5, 0, 0.1); // the same instant again
        assert_eq!(held.velocity[0], 0.0);
        assert_eq!(held.velocity[1], 0.0);
    }
}
