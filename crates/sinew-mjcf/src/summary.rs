//! Counts of an imported MJCF model's parts, as `sinew summary` prints them.

use crate::types::{MjcfModel, SpatialElement, TendonPath};
use crate::WrapKind;
use serde::Serialize;

/// Counts of an [`MjcfModel`]'s parts: the skeleton's, and MuJoCo's tendons and actuators.
#[derive(Clone, Debug, PartialEq, Eq, Serialize)]
pub struct MjcfSummary {
    /// Moving bodies (bodies welded to the world are ground).
    pub bodies: usize,
    /// Coordinates (MuJoCo's hinge and slide joints).
    pub coordinates: usize,
    /// Coordinates no joint equality sets.
    pub free_coordinates: usize,
    /// Joint equalities (couplings).
    pub couplings: usize,
    /// Sites.
    pub sites: usize,
    /// Spatial tendons.
    pub spatial_tendons: usize,
    /// Fixed tendons.
    pub fixed_tendons: usize,
    /// Elements of spatial tendon paths: sites, geoms and side sites (MuJoCo's `nwrap` counts
    /// sites and geoms).
    pub path_sites: usize,
    /// Geom elements of spatial tendon paths.
    pub path_geoms: usize,
    /// Geom elements with a side site.
    pub side_sites: usize,
    /// Distinct wrapping spheres.
    pub wrap_spheres: usize,
    /// Distinct wrapping cylinders.
    pub wrap_cylinders: usize,
    /// Muscle actuators.
    pub muscles: usize,
}

impl MjcfSummary {
    /// Counts the parts of `model`.
    pub fn of(model: &MjcfModel) -> MjcfSummary {
        let spatial: Vec<&Vec<SpatialElement>> =
            model.tendons.iter().filter_map(|t| if let TendonPath::Spatial(e) = &t.path { Some(e) } else { None }).collect();
        let elements = || spatial.iter().flat_map(|e| e.iter());
        MjcfSummary {
            bodies: model.model.bodies.len(),
            coordinates: model.model.coordinates.len(),
            free_coordinates: model.model.free_coordinates().len(),
            couplings: model.model.couplings.len(),
            sites: model.sites.len(),
            spatial_tendons: spatial.len(),
            fixed_tendons: model.tendons.len() - spatial.len(),
            path_sites: elements().filter(|e| matches!(e, SpatialElement::Site(_))).count(),
            path_geoms: elements().filter(|e| matches!(e, SpatialElement::Geom { .. })).count(),
            side_sites: elements().filter(|e| matches!(e, SpatialElement::Geom { side_site: Some(_), .. })).count(),
            wrap_spheres: model.wrap_geoms.iter().filter(|g| g.kind == WrapKind::Sphere).count(),
            wrap_cylinders: model.wrap_geoms.iter().filter(|g| g.kind == WrapKind::Cylinder).count(),
            muscles: model.muscles.len(),
        }
    }

    /// The counts as one line of JSON.
    pub fn to_json_line(&self) -> String {
        serde_json::to_string(self).expect("a summary always serialises")
    }
}

impl std::fmt::Display for MjcfSummary {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        writeln!(f, "bodies                 {}", self.bodies)?;
        writeln!(f, "coordinates            {} ({} free)", self.coordinates, self.free_coordinates)?;
        writeln!(f, "couplings              {}", self.couplings)?;
        writeln!(f, "sites                  {}", self.sites)?;
        writeln!(f, "tendons                {} ({} spatial, {} fixed)", self.spatial_tendons + self.fixed_tendons, self.spatial_tendons, self.fixed_tendons)?;
        writeln!(
            f,
            "tendon path elements   {} ({} sites, {} geoms, {} with side sites)",
            self.path_sites + self.path_geoms,
            self.path_sites,
            self.path_geoms,
            self.side_sites
        )?;
        writeln!(f, "wrapping geoms         {} ({} sphere, {} cylinder)", self.wrap_spheres + self.wrap_cylinders, self.wrap_spheres, self.wrap_cylinders)?;
        write!(f, "muscles                {}", self.muscles)
    }
}

impl MjcfModel {
    /// Counts of the model's parts.
    pub fn summary(&self) -> MjcfSummary {
        MjcfSummary::of(self)
    }
}
