//! Rigid placements of frames on bodies.

use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};
use serde::{Deserialize, Serialize};

/// Name of the ground frame in body references.
pub const GROUND: &str = "ground";

/// A frame fixed on a body: its origin in the body frame (m) and its orientation as
/// body-fixed (intrinsic) X-Y-Z rotations (rad), `R = Rx(r[0])·Ry(r[1])·Rz(r[2])`, the
/// convention of OpenSim's `orientation` and `xyz_body_rotation` properties.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Placement {
    /// Origin of the frame in the body frame (m).
    pub translation: [f64; 3],
    /// Body-fixed X-Y-Z rotation angles (rad).
    pub rotation_xyz: [f64; 3],
}

impl Placement {
    /// The placement as the transform `x_body = T · x_frame`.
    pub fn isometry(&self) -> Isometry3<f64> {
        Isometry3::from_parts(Translation3::from(Vector3::from(self.translation)), body_fixed_xyz(self.rotation_xyz))
    }

    /// True when the frame coincides with the body frame.
    pub fn is_identity(&self) -> bool {
        self.translation == [0.0; 3] && self.rotation_xyz.iter().all(|a| *a == 0.0)
    }
}

/// `Rx(a[0])·Ry(a[1])·Rz(a[2])`.
pub fn body_fixed_xyz(a: [f64; 3]) -> UnitQuaternion<f64> {
    UnitQuaternion::from_axis_angle(&Vector3::x_axis(), a[0])
        * UnitQuaternion::from_axis_angle(&Vector3::y_axis(), a[1])
        * UnitQuaternion::from_axis_angle(&Vector3::z_axis(), a[2])
}
