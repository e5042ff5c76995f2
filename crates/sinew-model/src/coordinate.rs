//! Generalized coordinates and the constraints that couple them.

use crate::function::Function;
use serde::{Deserialize, Serialize};

/// A generalized coordinate of the model.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Coordinate {
    /// Unique name.
    pub name: String,
    /// The joint that owns it.
    pub joint: String,
    /// Rotational (rad) or translational (m).
    pub kind: CoordinateKind,
    /// `[min, max]` of its range (rad or m).
    pub range: [f64; 2],
    /// Default value (rad or m).
    pub default_value: f64,
    /// Default speed (rad/s or m/s).
    #[serde(default)]
    pub default_speed: f64,
    /// Whether the value is clamped to `range` in simulation.
    #[serde(default)]
    pub clamped: bool,
    /// Whether the coordinate is locked at its value.
    #[serde(default)]
    pub locked: bool,
}

/// Unit of a coordinate.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum CoordinateKind {
    /// An angle (rad).
    Rotational,
    /// A distance (m).
    Translational,
}

/// `dependent = scale · function(independent)`: OpenSim's `CoordinateCouplerConstraint`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Coupling {
    /// Unique name.
    pub name: String,
    /// The coordinate that is set by the constraint.
    pub dependent: String,
    /// The coordinate it follows.
    pub independent: String,
    /// Factor applied to the function's value.
    pub scale: f64,
    /// The relation.
    pub function: Function,
}

impl Coupling {
    /// The dependent coordinate's value for a value of the independent one.
    pub fn value(&self, independent: f64) -> f64 {
        self.scale * self.function.value(independent)
    }

    /// `d dependent / d independent`.
    pub fn derivative(&self, independent: f64) -> f64 {
        self.scale * self.function.derivative(independent)
    }
}
