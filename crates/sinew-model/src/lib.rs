//! sinew's model description: bodies, joints, coordinates and their couplings, muscles with
//! their paths, wrap surfaces, and passive forces, in SI units, with forward kinematics.
//!
//! A [`Model`] is plain data (serde), readable as JSON (see [`Model::from_json`]); names link
//! its parts. [`Model::validate`] checks every reference and number; [`Skeleton`] compiles the
//! kinematic tree for fast evaluation of body poses.

#![warn(missing_docs)]

mod body;
mod coordinate;
pub mod embedded;
mod error;
mod forces;
mod frame;
pub mod function;
mod joint;
pub mod kinematics;
pub mod lanes;
mod muscle;
mod path;
mod summary;
mod validate;
mod wrap;

pub use body::{Body, Marker};
pub use coordinate::{Coordinate, CoordinateKind, Coupling, MotionType};
pub use error::ModelError;
pub use forces::{CoordinateLimitForce, Ligament};
pub use frame::{body_fixed_xyz, Placement, GROUND};
pub use function::{Function, Knots, Spline};
pub use joint::{AxisMotion, Joint, TransformAxis};
pub use kinematics::{FrameJet, KinematicLanes, KinematicState, Skeleton, Twist};
pub use muscle::{
    millard_defaults, ActiveForceLengthCurve, FiberForceLengthCurve, ForceVelocityCurve, Muscle, MuscleModel, TendonForceLengthCurve, Thelen2003Parameters,
};
pub use nalgebra;
pub use path::{CoordinateFunction, GeometryPath, PathPoint, PathPointKind, PathWrap, WrapMethod};
pub use summary::Summary;
pub use wrap::{Quadrant, WrapShape, WrapSurface};

use serde::{Deserialize, Serialize};

/// Version of the file format written by this crate.
pub const FORMAT_VERSION: u32 = 1;

/// A musculoskeletal model. Units are SI (m, kg, s, rad, N).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Model {
    /// File format version ([`FORMAT_VERSION`]).
    pub format_version: u32,
    /// The model's name.
    pub name: String,
    /// Where the model came from, authors and licence, as known.
    pub provenance: Provenance,
    /// Gravity in ground (m/s²).
    pub gravity: [f64; 3],
    /// Rigid bodies (ground is implicit and named [`GROUND`]).
    pub bodies: Vec<Body>,
    /// Joints; each body is the child of exactly one.
    pub joints: Vec<Joint>,
    /// Generalized coordinates, free and coupled.
    pub coordinates: Vec<Coordinate>,
    /// Coupling constraints: each sets one dependent coordinate.
    pub couplings: Vec<Coupling>,
    /// Wrap surfaces.
    pub wrap_surfaces: Vec<WrapSurface>,
    /// Musculotendon units.
    pub muscles: Vec<Muscle>,
    /// Coordinate-limit springs.
    pub coordinate_limit_forces: Vec<CoordinateLimitForce>,
    /// Ligaments.
    pub ligaments: Vec<Ligament>,
    /// Markers.
    #[serde(default)]
    pub markers: Vec<Marker>,
}

/// Origin and attribution of a model.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Provenance {
    /// File the model was imported from (file name only).
    pub source_file: String,
    /// Authors as given in the source.
    pub credits: String,
    /// Publications as given in the source.
    pub publications: String,
}

impl Model {
    /// Parses a model from sinew's JSON format and validates it.
    pub fn from_json(text: &str) -> Result<Model, ModelError> {
        let model: Model =
            serde_json::from_str(text).map_err(|e| ModelError::Json { line: e.line(), column: e.column(), message: e.to_string(), file: None })?;
        if model.format_version != FORMAT_VERSION {
            return Err(ModelError::UnsupportedVersion(model.format_version));
        }
        model.validate()?;
        Ok(model)
    }

    /// Reads and validates a model file in sinew's JSON format.
    pub fn load(path: impl AsRef<std::path::Path>) -> Result<Model, ModelError> {
        let path = path.as_ref();
        let text = std::fs::read_to_string(path).map_err(|e| ModelError::Io { path: path.display().to_string(), message: e.to_string() })?;
        Model::from_json(&text).map_err(|e| e.in_file(path))
    }

    /// The model as pretty-printed JSON, ending in a newline; arrays of numbers stay on one line.
    pub fn to_json(&self) -> String {
        let pretty = serde_json::to_string_pretty(self).expect("a model always serialises");
        let mut text = collapse_number_arrays(&pretty);
        text.push('\n');
        text
    }

    /// Index of the body with `name`.
    pub fn body_index(&self, name: &str) -> Option<usize> {
        self.bodies.iter().position(|b| b.name == name)
    }

    /// Index of the coordinate with `name`.
    pub fn coordinate_index(&self, name: &str) -> Option<usize> {
        self.coordinates.iter().position(|c| c.name == name)
    }

    /// Names of the coordinates that no coupling sets, in model order.
    pub fn free_coordinates(&self) -> Vec<&str> {
        self.coordinates.iter().filter(|c| !self.couplings.iter().any(|k| k.dependent == c.name)).map(|c| c.name.as_str()).collect()
    }

    /// Counts of the model's parts.
    pub fn summary(&self) -> Summary {
        Summary::of(self)
    }
}

/// Joins pretty-printed arrays whose elements are all numbers onto one line.
pub fn collapse_number_arrays(pretty: &str) -> String {
    let lines: Vec<&str> = pretty.lines().collect();
    let mut out = String::with_capacity(pretty.len());
    let mut i = 0;
    while i < lines.len() {
        let line = lines[i];
        if line.ends_with('[') {
            let numbers: Vec<&str> = lines[i + 1..].iter().map(|l| l.trim().trim_end_matches(',')).take_while(|l| l.parse::<f64>().is_ok()).collect();
            let close = lines.get(i + 1 + numbers.len()).map(|l| l.trim());
            if !numbers.is_empty() && close.is_some_and(|c| c == "]" || c == "],") {
                out.push_str(line);
                out.push_str(&numbers.join(", "));
                out.push_str(close.unwrap_or("]"));
                out.push('\n');
                i += numbers.len() + 2;
                continue;
            }
        }
        out.push_str(line);
        out.push('\n');
        i += 1;
    }
    out.pop();
    out
}
