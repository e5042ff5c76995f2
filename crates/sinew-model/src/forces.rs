//! Passive forces other than muscles: coordinate-limit springs and ligaments.

use crate::function::Function;
use crate::path::GeometryPath;
use serde::{Deserialize, Serialize};

/// A spring-damper that resists a coordinate beyond its limits: OpenSim's
/// `CoordinateLimitForce`, converted to SI.
///
/// OpenSim reads the limits, stiffnesses, damping and transition of a rotational coordinate in
/// degrees (N m/deg, N m s/deg); the importer converts them to radians. The values below are
/// therefore what OpenSim itself applies, whatever the source file's numbers look like.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CoordinateLimitForce {
    /// Unique name.
    pub name: String,
    /// The coordinate it acts on.
    pub coordinate: String,
    /// Stiffness above the upper limit (N m/rad or N/m).
    pub upper_stiffness: f64,
    /// Upper limit (rad or m).
    pub upper_limit: f64,
    /// Stiffness below the lower limit (N m/rad or N/m).
    pub lower_stiffness: f64,
    /// Lower limit (rad or m).
    pub lower_limit: f64,
    /// Damping outside the limits (N m s/rad or N s/m).
    pub damping: f64,
    /// Width of the smooth transition into full stiffness (rad or m).
    pub transition: f64,
}

/// A passive elastic band along a path: OpenSim's `Ligament`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Ligament {
    /// Unique name.
    pub name: String,
    /// The ligament's path.
    pub path: GeometryPath,
    /// Length at which tension starts (m).
    pub resting_length: f64,
    /// Force scale (N).
    pub pcsa_force: f64,
    /// Normalised force as a function of length / resting length.
    pub force_length_curve: Function,
}
