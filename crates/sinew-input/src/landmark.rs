//! A tracked point with the tracker's confidence in it: the common unit of the MediaPipe and
//! Leap Motion readers, and what they hand to the IK through [`crate::SkeletonFrame`].

use nalgebra::Vector3;

/// One tracked point.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Landmark {
    /// Position (m) in the source's frame (see each reader).
    pub position: Vector3<f64>,
    /// The tracker's confidence in [0, 1] (MediaPipe's `visibility`); `None` where the source
    /// gives none.
    pub confidence: Option<f64>,
}

impl Landmark {
    /// The point midway between `a` and `b`, as confident as the less confident of the two;
    /// `None` unless both are present.
    pub fn midpoint(a: Option<Landmark>, b: Option<Landmark>) -> Option<Landmark> {
        Landmark::between(a, b, 0.5)
    }

    /// The point `a + s·(b − a)`, as confident as the less confident of the two; `None` unless
    /// both are present.
    pub fn between(a: Option<Landmark>, b: Option<Landmark>, s: f64) -> Option<Landmark> {
        let (a, b) = (a?, b?);
        let confidence = match (a.confidence, b.confidence) {
            (Some(x), Some(y)) => Some(x.min(y)),
            (x, y) => x.or(y),
        };
        Some(Landmark { position: a.position + (b.position - a.position) * s, confidence })
    }
}
