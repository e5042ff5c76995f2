//! Joints: the placement of a child body relative to its parent as a function of coordinates.

use crate::frame::Placement;
use crate::function::Function;
use serde::{Deserialize, Serialize};

/// A joint between a parent body (or ground) and a child body.
///
/// The child body's frame in ground is
/// `X_G_child = X_G_parent · parent_frame · X_FM(q) · child_frame⁻¹`, where `X_FM(q)` is the
/// product of the [`TransformAxis`] motions in `axes`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Joint {
    /// Unique name.
    pub name: String,
    /// The parent body's name, or `"ground"`.
    pub parent: String,
    /// The child body's name.
    pub child: String,
    /// The joint frame on the parent (OpenSim's parent offset frame, "F").
    pub parent_frame: Placement,
    /// The joint frame on the child (OpenSim's child offset frame, "M").
    pub child_frame: Placement,
    /// The coordinates this joint owns, in order.
    pub coordinates: Vec<String>,
    /// The elementary motions from F to M. Rotations compose in a body-fixed sequence (each axis
    /// is expressed in the frame left by the rotations before it); translations are along axes
    /// of F. An empty list is a weld.
    pub axes: Vec<TransformAxis>,
}

/// One elementary motion of a joint: a rotation about, or a translation along, a unit axis,
/// by `function(q)` of one coordinate (or a constant).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TransformAxis {
    /// Rotation or translation.
    pub motion: AxisMotion,
    /// Unit axis (normalised on import).
    pub axis: [f64; 3],
    /// The coordinate the motion depends on; `None` when `function` is a constant.
    pub coordinate: Option<String>,
    /// Angle (rad) or distance (m) as a function of the coordinate.
    pub function: Function,
}

/// The kind of an elementary joint motion.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum AxisMotion {
    /// Rotation about the axis (rad).
    Rotation,
    /// Translation along the axis (m).
    Translation,
}
