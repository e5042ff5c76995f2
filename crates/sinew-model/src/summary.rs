//! Counts of a model's parts, as `sinew import` prints them.

use crate::{Model, PathPointKind};
use serde::Serialize;
use std::collections::BTreeMap;

/// Counts of a model's parts. Path points and wrap assignments count muscles only (ligament
/// paths are counted under `ligaments`).
#[derive(Clone, Debug, PartialEq, Eq, Serialize)]
pub struct Summary {
    /// Rigid bodies, ground excluded.
    pub bodies: usize,
    /// Joints.
    pub joints: usize,
    /// All coordinates.
    pub coordinates: usize,
    /// Coordinates not set by a coupling.
    pub free_coordinates: usize,
    /// Coupling constraints.
    pub couplings: usize,
    /// Muscles.
    pub muscles: usize,
    /// Muscle path points by kind (`fixed`, `moving`, `conditional`).
    pub path_points: BTreeMap<&'static str, usize>,
    /// Wrap surfaces by shape (`sphere`, `cylinder`, `ellipsoid`, `torus`).
    pub wrap_surfaces: BTreeMap<&'static str, usize>,
    /// Wrap-surface assignments over all muscle paths.
    pub wrap_assignments: usize,
    /// Muscles whose path has at least one wrap surface.
    pub muscles_with_wrapping: usize,
    /// Coordinate-limit springs.
    pub coordinate_limit_forces: usize,
    /// Ligaments.
    pub ligaments: usize,
    /// Markers.
    pub markers: usize,
}

impl Summary {
    /// Counts the parts of `model`.
    pub fn of(model: &Model) -> Summary {
        let mut path_points = BTreeMap::from([("fixed", 0), ("moving", 0), ("conditional", 0)]);
        for point in model.muscles.iter().flat_map(|m| &m.path.points) {
            let kind = match point.kind {
                PathPointKind::Fixed { .. } => "fixed",
                PathPointKind::Moving { .. } => "moving",
                PathPointKind::Conditional { .. } => "conditional",
            };
            *path_points.entry(kind).or_default() += 1;
        }
        let mut wrap_surfaces: BTreeMap<&'static str, usize> = BTreeMap::new();
        for surface in &model.wrap_surfaces {
            *wrap_surfaces.entry(surface.shape.kind()).or_default() += 1;
        }
        Summary {
            bodies: model.bodies.len(),
            joints: model.joints.len(),
            coordinates: model.coordinates.len(),
            free_coordinates: model.free_coordinates().len(),
            couplings: model.couplings.len(),
            muscles: model.muscles.len(),
            path_points,
            wrap_surfaces,
            wrap_assignments: model.muscles.iter().map(|m| m.path.wraps.len()).sum(),
            muscles_with_wrapping: model.muscles.iter().filter(|m| !m.path.wraps.is_empty()).count(),
            coordinate_limit_forces: model.coordinate_limit_forces.len(),
            ligaments: model.ligaments.len(),
            markers: model.markers.len(),
        }
    }

    /// The counts as one line of JSON.
    pub fn to_json_line(&self) -> String {
        serde_json::to_string(self).expect("a summary always serialises")
    }
}

impl std::fmt::Display for Summary {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let list = |m: &BTreeMap<&str, usize>| m.iter().map(|(k, v)| format!("{v} {k}")).collect::<Vec<_>>().join(", ");
        writeln!(f, "bodies                 {}", self.bodies)?;
        writeln!(f, "joints                 {}", self.joints)?;
        writeln!(f, "coordinates            {} ({} free)", self.coordinates, self.free_coordinates)?;
        writeln!(f, "couplings              {}", self.couplings)?;
        writeln!(f, "muscles                {} ({} wrap)", self.muscles, self.muscles_with_wrapping)?;
        writeln!(f, "path points            {} ({})", self.path_points.values().sum::<usize>(), list(&self.path_points))?;
        writeln!(f, "wrap surfaces          {} ({})", self.wrap_surfaces.values().sum::<usize>(), list(&self.wrap_surfaces))?;
        writeln!(f, "wrap assignments       {}", self.wrap_assignments)?;
        writeln!(f, "coordinate limits      {}", self.coordinate_limit_forces)?;
        writeln!(f, "ligaments              {}", self.ligaments)?;
        write!(f, "markers                {}", self.markers)
    }
}
