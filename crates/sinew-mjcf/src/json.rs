//! An imported MJCF model in sinew's own JSON format (what `sinew import <file>.xml` writes and
//! the embedded MyoArm is), so that a model is read without its XML and meshes.

use crate::{MjcfError, MjcfModel};
use sinew_model::FORMAT_VERSION;

/// The embedded MyoSuite MyoArm (`assets/models/myoarm_r.json`, written by `sinew import` from
/// `myoarm_r.xml`; attribution and licence in `assets/models/README.md`).
pub const MYOARM_JSON: &str = include_str!("../../../assets/models/myoarm_r.json");

/// The names of the embedded MJCF models.
pub const EMBEDDED: [&str; 1] = ["myoarm"];

/// The embedded MJCF model called `name` ([`EMBEDDED`]); `None` for another name.
pub fn embedded(name: &str) -> Option<Result<MjcfModel, MjcfError>> {
    match name {
        "myoarm" => Some(MjcfModel::from_json(MYOARM_JSON, "embedded myoarm")),
        _ => None,
    }
}

impl MjcfModel {
    /// The model as pretty-printed JSON, arrays of numbers on one line, ending in a newline
    /// (exact: every number round-trips), as sinew's models are written.
    pub fn to_json(&self) -> String {
        let pretty = serde_json::to_string_pretty(self).expect("an MJCF model always serialises");
        let mut text = sinew_model::collapse_number_arrays(&pretty);
        text.push('\n');
        text
    }

    /// Parses a model written by [`MjcfModel::to_json`] (`file` names it in errors) and checks
    /// it: its skeleton as sinew's models are checked, and every index (bodies, sites, geoms,
    /// tendons, coordinates) within its list.
    pub fn from_json(text: &str, file: &str) -> Result<MjcfModel, MjcfError> {
        let model: MjcfModel = serde_json::from_str(text).map_err(|e| MjcfError::file(file, format!("line {}, column {}: {e}", e.line(), e.column())))?;
        if model.model.format_version != FORMAT_VERSION {
            return Err(MjcfError::file(file, format!("format version {}, this sinew reads {FORMAT_VERSION}", model.model.format_version)));
        }
        model.model.validate().map_err(|e| MjcfError::file(file, e.to_string()))?;
        model.check_indices().map_err(|e| MjcfError::file(file, e))?;
        Ok(model)
    }

    /// Every index within its list, one joint per coordinate.
    fn check_indices(&self) -> Result<(), String> {
        let (bodies, sites, geoms, tendons, coordinates) =
            (self.model.bodies.len(), self.sites.len(), self.wrap_geoms.len(), self.tendons.len(), self.model.coordinates.len());
        if self.joints.len() != coordinates {
            return Err(format!("{} joint property sets for {coordinates} coordinates", self.joints.len()));
        }
        let body_ok = |b: Option<usize>| b.is_none_or(|b| b < bodies);
        if let Some(s) = self.sites.iter().find(|s| !body_ok(s.body)) {
            return Err(format!("site `{}` is on body {:?} of {bodies}", s.name, s.body));
        }
        if let Some(g) = self.wrap_geoms.iter().find(|g| !body_ok(g.body)) {
            return Err(format!("geom `{}` is on body {:?} of {bodies}", g.name, g.body));
        }
        for tendon in &self.tendons {
            let bad = match &tendon.path {
                crate::TendonPath::Spatial(elements) => elements.iter().any(|e| match *e {
                    crate::SpatialElement::Site(s) => s >= sites,
                    crate::SpatialElement::Geom { geom, side_site } => geom >= geoms || side_site.is_some_and(|s| s >= sites),
                }),
                crate::TendonPath::Fixed(terms) => terms.iter().any(|&(c, _)| c >= coordinates),
            };
            if bad {
                return Err(format!("tendon `{}` names a site, geom or coordinate the model lacks", tendon.name));
            }
        }
        if let Some(m) = self.muscles.iter().find(|m| m.tendon >= tendons) {
            return Err(format!("muscle `{}` is on tendon {} of {tendons}", m.name, m.tendon));
        }
        Ok(())
    }
}
