//! Wrap surfaces that muscle paths wrap over.

use crate::frame::Placement;
use serde::{Deserialize, Serialize};

/// A smooth obstacle fixed on a body.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WrapSurface {
    /// Unique name.
    pub name: String,
    /// Body it is fixed on (or `"ground"`).
    pub body: String,
    /// Its frame on the body.
    pub placement: Placement,
    /// Half-space in which wrapping is allowed.
    pub quadrant: Quadrant,
    /// Whether paths wrap over it at all.
    pub active: bool,
    /// Shape and dimensions.
    pub shape: WrapShape,
}

/// Shape of a wrap surface, in its own frame (centred at the origin).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "type", rename_all = "snake_case")]
pub enum WrapShape {
    /// Sphere of `radius` (m).
    Sphere {
        /// Radius (m).
        radius: f64,
    },
    /// Cylinder along the local z axis, of `radius` and `length` (m).
    Cylinder {
        /// Radius (m).
        radius: f64,
        /// Length along z (m), centred on the origin.
        length: f64,
    },
    /// Ellipsoid with semi-axes `radii` along local x, y, z (m).
    Ellipsoid {
        /// Semi-axes (m).
        radii: [f64; 3],
    },
    /// Torus about the local z axis: tube radius `inner_radius`, centre-line radius
    /// `outer_radius` (m), OpenSim's naming.
    Torus {
        /// Radius of the tube (m).
        inner_radius: f64,
        /// Radius of the tube's centre circle (m).
        outer_radius: f64,
    },
}

impl WrapShape {
    /// Short name of the kind: `sphere`, `cylinder`, `ellipsoid` or `torus`.
    pub fn kind(&self) -> &'static str {
        match self {
            WrapShape::Sphere { .. } => "sphere",
            WrapShape::Cylinder { .. } => "cylinder",
            WrapShape::Ellipsoid { .. } => "ellipsoid",
            WrapShape::Torus { .. } => "torus",
        }
    }

    /// The dimensions, for validation.
    pub fn dimensions(&self) -> Vec<f64> {
        match self {
            WrapShape::Sphere { radius } => vec![*radius],
            WrapShape::Cylinder { radius, length } => vec![*radius, *length],
            WrapShape::Ellipsoid { radii } => radii.to_vec(),
            WrapShape::Torus { inner_radius, outer_radius } => vec![*inner_radius, *outer_radius],
        }
    }
}

/// The half-space, in the surface's frame, where a path may wrap: OpenSim's `quadrant`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Quadrant {
    /// Unconstrained.
    All,
    /// `x ≥ 0`.
    PosX,
    /// `x ≤ 0`.
    NegX,
    /// `y ≥ 0`.
    PosY,
    /// `y ≤ 0`.
    NegY,
    /// `z ≥ 0`.
    PosZ,
    /// `z ≤ 0`.
    NegZ,
}
