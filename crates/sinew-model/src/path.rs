//! Geometry paths: the ordered points and wrap surfaces a muscle or ligament runs over.

use crate::function::Function;
use serde::{Deserialize, Serialize};

/// The path of a musculotendon unit or ligament.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GeometryPath {
    /// Path points from origin to insertion.
    pub points: Vec<PathPoint>,
    /// Wrap surfaces the path may wrap over, in the order they are applied.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub wraps: Vec<PathWrap>,
}

/// A point of a path, on a body.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PathPoint {
    /// Name (unique within the path as far as the source model guarantees).
    pub name: String,
    /// Body the point is on (or `"ground"`).
    pub body: String,
    /// Fixed, conditional or moving.
    pub kind: PathPointKind,
}

/// How a path point's location is determined.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "type", rename_all = "snake_case")]
pub enum PathPointKind {
    /// Always active, at a fixed location in the body frame (m).
    Fixed {
        /// Location in the body frame (m).
        location: [f64; 3],
    },
    /// Active only while `coordinate` is inside `range` (inclusive, rad or m); OpenSim's
    /// `ConditionalPathPoint`.
    Conditional {
        /// Location in the body frame (m).
        location: [f64; 3],
        /// The coordinate whose value switches the point on.
        coordinate: String,
        /// `[min, max]` in which the point is active.
        range: [f64; 2],
    },
    /// Always active; each component of the location in the body frame is a function of a
    /// coordinate; OpenSim's `MovingPathPoint`.
    Moving {
        /// x, y and z components (m); boxed, as they are 432 bytes and the other kinds 64 at most.
        location: Box<[CoordinateFunction; 3]>,
    },
}

/// `value = function(coordinate)`; with no coordinate the function must be constant.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CoordinateFunction {
    /// The coordinate the value follows.
    pub coordinate: Option<String>,
    /// The relation.
    pub function: Function,
}

/// Assignment of a wrap surface to a path.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PathWrap {
    /// Name of the wrap surface.
    pub surface: String,
    /// OpenSim's wrapping method for ellipsoids.
    pub method: WrapMethod,
    /// `[first, last]` path points (1-based, inclusive) between which the surface may wrap,
    /// OpenSim's `range`; `-1` stands for the path's first (or last) point.
    pub range: [i32; 2],
}

/// OpenSim's ellipsoid wrapping methods (other shapes ignore this).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum WrapMethod {
    /// Axial, then midpoint where axial fails.
    Hybrid,
    /// Midpoint.
    Midpoint,
    /// Axial.
    Axial,
}
