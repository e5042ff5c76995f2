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

/// How OpenSim classifies a coordinate (its `Coordinate::MotionType`). It decides how storage
/// files carry it: OpenSim writes and reads only [`MotionType::Rotational`] coordinates in
/// degrees when a file says `inDegrees=yes`; a [`MotionType::Coupled`] one (MoBL-ARMS's
/// `deviation` and `flexion`) stays in radians (or metres) there.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum MotionType {
    /// It turns some joint axis by exactly its value (a linear function of slope ±1).
    Rotational,
    /// It moves some joint axis by exactly its value (a linear function of slope ±1).
    Translational,
    /// Every axis it drives is a scaled or nonlinear function of it.
    Coupled,
}

impl crate::Model {
    /// The OpenSim motion type of coordinate `index`, by OpenSim 4's rule for a `CustomJoint`:
    /// over the axes the coordinate drives, in order, an axis whose function is linear with
    /// slope ±1 makes it rotational or translational (as the axis moves), any other function
    /// makes it coupled unless an exact axis has already decided. A coordinate that drives no
    /// axis takes its [`Coordinate::kind`].
    pub fn motion_type(&self, index: usize) -> MotionType {
        use crate::joint::AxisMotion;
        let name = &self.coordinates[index].name;
        let mut decided = None;
        for axis in self.joints.iter().flat_map(|j| &j.axes).filter(|a| a.coordinate.as_ref() == Some(name)) {
            let exact = matches!(axis.function, Function::Linear { slope, .. } if slope == 1.0 || slope == -1.0);
            if exact {
                decided = Some(match axis.motion {
                    AxisMotion::Rotation => MotionType::Rotational,
                    AxisMotion::Translation => MotionType::Translational,
                });
            } else if decided.is_none() {
                decided = Some(MotionType::Coupled);
            }
        }
        decided.unwrap_or(match self.coordinates[index].kind {
            CoordinateKind::Rotational => MotionType::Rotational,
            CoordinateKind::Translational => MotionType::Translational,
        })
    }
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
