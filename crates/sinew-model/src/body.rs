//! Rigid bodies and markers.

use serde::{Deserialize, Serialize};

/// A rigid body. Its frame is placed by the joint that connects it to its parent.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Body {
    /// Unique name.
    pub name: String,
    /// Mass (kg).
    pub mass: f64,
    /// Centre of mass in the body frame (m).
    pub mass_center: [f64; 3],
    /// Inertia about the centre of mass in body-frame axes (kg m²):
    /// `[Ixx, Iyy, Izz, Ixy, Ixz, Iyz]`.
    pub inertia: [f64; 6],
    /// Mesh files attached for display (as named in the source model; may be absent on disk).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub meshes: Vec<String>,
}

impl Body {
    /// A body whose mass is tiny but whose inertia is not: a "phantom" that exists to carry
    /// inertia on a joint, as MoBL-ARMS's clavphant, scapphant, humphant and humphant1 do.
    pub fn is_phantom(&self) -> bool {
        self.mass < 1e-3 && self.inertia[..3].iter().any(|i| *i >= 1e-2)
    }
}

/// A named point fixed on a body (motion-capture marker).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Marker {
    /// Unique name.
    pub name: String,
    /// Body the marker is fixed on (or `"ground"`).
    pub body: String,
    /// Location in the body frame (m).
    pub location: [f64; 3],
    /// Whether the marker stays where it is when a model is fitted to a subject (OpenSim's
    /// `fixed`: kept during the marker-placement step of scaling). IK uses every marker alike.
    /// Written only when true, so models whose markers are all free read and write as before.
    #[serde(default, skip_serializing_if = "is_false")]
    pub fixed: bool,
}

fn is_false(value: &bool) -> bool {
    !*value
}
