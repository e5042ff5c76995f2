//! Which Kinect body to follow when a frame holds several (or the wrong one).
//!
//! The rule (`crates/sinew-input/STREAMS.md`, "Which body"):
//! 1. With a configured `body_id`, that body and no other.
//! 2. Otherwise, while a body is tracked (a frame of it chosen less than [`LOST_AFTER`] ago, on
//!    the receiver's clock): the body whose reference point — PELVIS, else SPINE_CHEST — is
//!    nearest to the tracked one's, if within [`MAX_JUMP`]; a frame with none that near has no
//!    followed body. Body ids are not trusted (a sender may reuse or forge them).
//! 3. When none is tracked yet, or the tracked one was lost: the body nearest to the last
//!    tracked one's reference point, or, before any, the body nearest to the camera; that is
//!    an acquisition, counted.
//!
//! A body with neither PELVIS nor SPINE_CHEST is never chosen under rules 2 and 3.

use crate::KinectBody;
use nalgebra::Vector3;

/// How far (m) the followed body's reference point may move from one chosen frame to the
/// next: 0.5 m (a person walking briskly moves 5 cm between 30 Hz frames).
pub const MAX_JUMP: f64 = 0.5;

/// After how long (s) without a frame of it the followed body counts as lost and another may
/// be acquired: 1 s.
pub const LOST_AFTER: f64 = 1.0;

const PELVIS: usize = 0;
const SPINE_CHEST: usize = 2;

#[derive(Clone, Copy, Debug)]
struct Tracked {
    reference: Vector3<f64>,
    seen: f64,
}

/// Chooses the Kinect body to follow, frame after frame.
#[derive(Clone, Debug, Default)]
pub struct BodyFollower {
    configured: Option<i64>,
    tracked: Option<Tracked>,
    acquisitions: u64,
}

/// A body's reference point: PELVIS, else SPINE_CHEST.
fn reference(body: &KinectBody) -> Option<Vector3<f64>> {
    body.skeleton.joints[PELVIS].or(body.skeleton.joints[SPINE_CHEST])
}

impl BodyFollower {
    /// Follows body `id` only (`None`: by position, the rule in the module docs).
    pub fn new(id: Option<i64>) -> BodyFollower {
        BodyFollower { configured: id, ..BodyFollower::default() }
    }

    /// Times a body was acquired (the first, and each after the followed one was lost).
    pub fn acquisitions(&self) -> u64 {
        self.acquisitions
    }

    /// The index in `bodies` of the body to follow in a frame that arrived at `arrival` (s,
    /// the receiver's monotonic clock), and records the choice.
    pub fn choose(&mut self, bodies: &[KinectBody], arrival: f64) -> Option<usize> {
        if let Some(id) = self.configured {
            return bodies.iter().position(|b| b.body_id == id);
        }
        let nearest =
            |to: Vector3<f64>| bodies.iter().enumerate().filter_map(|(i, b)| reference(b).map(|r| (i, r, (r - to).norm()))).min_by(|a, b| a.2.total_cmp(&b.2));
        let lost = self.tracked.is_none_or(|t| arrival - t.seen > LOST_AFTER);
        let chosen = match self.tracked {
            Some(t) if !lost => nearest(t.reference).filter(|c| c.2 <= MAX_JUMP),
            Some(t) => nearest(t.reference),
            None => nearest(Vector3::zeros()),
        };
        let (index, reference, _) = chosen?;
        self.acquisitions += u64::from(lost);
        self.tracked = Some(Tracked { reference, seen: arrival });
        Some(index)
    }
}
