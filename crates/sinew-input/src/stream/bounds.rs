//! Bounds on what a datagram may say: a reading or a point beyond them rejects the whole
//! datagram (a sender that writes one absurd number is not trusted with the rest of it).

use super::StreamData;
use crate::{KinectBody, Landmark};
use nalgebra::Vector3;

/// The bounds a datagram's numbers must keep (`crates/sinew-input/STREAMS.md`, "Bounds").
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Limits {
    /// The largest `|time|` (s) of any datagram: 1e10 s (317 years: device clocks from power-on
    /// and Unix time both fit; 1e300 or a `timestamp_usec` of 1e18 do not).
    pub max_time: f64,
    /// The largest `|reading|` (N) of a `forces` sensor, per axis: 5 kN (a person leans on a
    /// door with a few hundred newtons; 5 kN is half a tonne).
    pub max_force: f64,
    /// The largest distance (m) of a tracked point from its frame's origin: 10 m (the Azure
    /// Kinect sees to 5.5 m, a Leap to 0.6 m from the device, MediaPipe's world landmarks are
    /// about the hips).
    pub max_distance: f64,
}

impl Default for Limits {
    fn default() -> Limits {
        Limits { max_time: 1e10, max_force: 5e3, max_distance: 10.0 }
    }
}

/// What is out of bounds, and where.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct OutOfBounds {
    /// The field (`sensors.fx`, `bodies[1].joint_positions[14]`, ...).
    pub place: String,
    /// Its value (a reading, or a point's distance from its origin).
    pub value: f64,
    /// The bound it broke.
    pub limit: f64,
}

impl Limits {
    /// The first number of `data` (and of the Kinect frame's `bodies`) beyond these bounds.
    pub(crate) fn check(&self, data: &StreamData, bodies: &[KinectBody]) -> Result<(), OutOfBounds> {
        let far = |place: String, p: &Vector3<f64>| {
            let d = p.norm();
            (d > self.max_distance).then_some(OutOfBounds { place, value: d, limit: self.max_distance })
        };
        let landmarks = |name: &str, points: &[Option<Landmark>]| {
            points.iter().enumerate().find_map(|(i, p)| p.as_ref().and_then(|l| far(format!("{name}[{i}]"), &l.position)))
        };
        let found = match data {
            StreamData::Kinect(_) => bodies.iter().enumerate().find_map(|(b, body)| {
                body.skeleton.joints.iter().enumerate().find_map(|(j, p)| p.as_ref().and_then(|p| far(format!("bodies[{b}].joint_positions[{j}]"), p)))
            }),
            StreamData::MediaPipe(frame) => landmarks("pose_world_landmarks", &frame.pose)
                .or_else(|| frame.right_hand.as_ref().and_then(|h| landmarks("right_hand_world_landmarks", h)))
                .or_else(|| frame.left_hand.as_ref().and_then(|h| landmarks("left_hand_world_landmarks", h))),
            StreamData::Leap(frame) => frame.hands.iter().enumerate().find_map(|(h, hand)| {
                landmarks(&format!("hands[{h}].joints"), &hand.joints)
                    .or_else(|| hand.wrist.as_ref().and_then(|l| far(format!("hands[{h}].wrist"), &l.position)))
                    .or_else(|| hand.palm.as_ref().and_then(|l| far(format!("hands[{h}].palm"), &l.position)))
            }),
            StreamData::Coordinates { .. } => None,
            StreamData::Forces { sensors, .. } => sensors.iter().find(|(_, f)| f.abs() > self.max_force).map(|(name, f)| OutOfBounds {
                place: format!("sensors.{name}"),
                value: *f,
                limit: self.max_force,
            }),
        };
        found.map_or(Ok(()), Err)
    }
}
