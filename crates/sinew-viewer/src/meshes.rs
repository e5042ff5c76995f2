//! The bone meshes of MoBL-ARMS, embedded in the viewer from `assets/meshes/mobl_arms/` (STL
//! copies of the model's own `.vtp` bones; provenance and licence in that folder's README.md),
//! so that it draws them with no file beside the repository.

/// The embedded meshes as (file stem, STL bytes), sorted by stem: every bone MoBL-ARMS
/// (`assets/models/mobl_arms.json`) names, and `thorax` for the trunk.
pub const MOBL_ARMS: &[(&str, &[u8])] = &[
    ("capitate", include_bytes!("../../../assets/meshes/mobl_arms/capitate.stl")),
    ("clavicle", include_bytes!("../../../assets/meshes/mobl_arms/clavicle.stl")),
    ("hand_1mc", include_bytes!("../../../assets/meshes/mobl_arms/hand_1mc.stl")),
    ("hand_2distph", include_bytes!("../../../assets/meshes/mobl_arms/hand_2distph.stl")),
    ("hand_2midph", include_bytes!("../../../assets/meshes/mobl_arms/hand_2midph.stl")),
    ("hand_2proxph", include_bytes!("../../../assets/meshes/mobl_arms/hand_2proxph.stl")),
    ("hand_3distph", include_bytes!("../../../assets/meshes/mobl_arms/hand_3distph.stl")),
    ("hand_3midph", include_bytes!("../../../assets/meshes/mobl_arms/hand_3midph.stl")),
    ("hand_3proxph", include_bytes!("../../../assets/meshes/mobl_arms/hand_3proxph.stl")),
    ("hand_4distph", include_bytes!("../../../assets/meshes/mobl_arms/hand_4distph.stl")),
    ("hand_4midph", include_bytes!("../../../assets/meshes/mobl_arms/hand_4midph.stl")),
    ("hand_4proxph", include_bytes!("../../../assets/meshes/mobl_arms/hand_4proxph.stl")),
    ("hand_5distph", include_bytes!("../../../assets/meshes/mobl_arms/hand_5distph.stl")),
    ("hand_5midph", include_bytes!("../../../assets/meshes/mobl_arms/hand_5midph.stl")),
    ("hand_5proxph", include_bytes!("../../../assets/meshes/mobl_arms/hand_5proxph.stl")),
    ("hand_thumbdist", include_bytes!("../../../assets/meshes/mobl_arms/hand_thumbdist.stl")),
    ("hand_thumbprox", include_bytes!("../../../assets/meshes/mobl_arms/hand_thumbprox.stl")),
    ("humerus", include_bytes!("../../../assets/meshes/mobl_arms/humerus.stl")),
    ("lunate", include_bytes!("../../../assets/meshes/mobl_arms/lunate.stl")),
    ("radius", include_bytes!("../../../assets/meshes/mobl_arms/radius.stl")),
    ("scapula", include_bytes!("../../../assets/meshes/mobl_arms/scapula.stl")),
    ("sdfastPISIFORMw", include_bytes!("../../../assets/meshes/mobl_arms/sdfastPISIFORMw.stl")),
    ("sdfastSCAPHOIDw", include_bytes!("../../../assets/meshes/mobl_arms/sdfastSCAPHOIDw.stl")),
    ("sdfastTRIQUETRALw", include_bytes!("../../../assets/meshes/mobl_arms/sdfastTRIQUETRALw.stl")),
    ("sdfast_1seg_hand_fr_c_2mc", include_bytes!("../../../assets/meshes/mobl_arms/sdfast_1seg_hand_fr_c_2mc.stl")),
    ("sdfast_1seg_hand_fr_c_3mc", include_bytes!("../../../assets/meshes/mobl_arms/sdfast_1seg_hand_fr_c_3mc.stl")),
    ("sdfast_1seg_hand_fr_c_4mc", include_bytes!("../../../assets/meshes/mobl_arms/sdfast_1seg_hand_fr_c_4mc.stl")),
    ("sdfast_1seg_hand_fr_c_5mc", include_bytes!("../../../assets/meshes/mobl_arms/sdfast_1seg_hand_fr_c_5mc.stl")),
    ("sdfast_1seg_hand_fr_c_hamate", include_bytes!("../../../assets/meshes/mobl_arms/sdfast_1seg_hand_fr_c_hamate.stl")),
    ("sdfast_1seg_hand_fr_c_trapezium", include_bytes!("../../../assets/meshes/mobl_arms/sdfast_1seg_hand_fr_c_trapezium.stl")),
    ("sdfast_1seg_hand_fr_c_trapezoid", include_bytes!("../../../assets/meshes/mobl_arms/sdfast_1seg_hand_fr_c_trapezoid.stl")),
    ("thorax", include_bytes!("../../../assets/meshes/mobl_arms/thorax.stl")),
    ("ulna", include_bytes!("../../../assets/meshes/mobl_arms/ulna.stl")),
];

/// The embedded STL bytes of the mesh the model calls `name` (`humerus.vtp`: by its stem).
pub fn find(name: &str) -> Option<&'static [u8]> {
    let stem = std::path::Path::new(name).file_stem()?.to_str()?;
    MOBL_ARMS.binary_search_by(|(s, _)| (*s).cmp(stem)).ok().map(|i| MOBL_ARMS[i].1)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_embedded_mesh_parses_and_is_found_by_its_model_name() {
        assert!(MOBL_ARMS.windows(2).all(|w| w[0].0 < w[1].0), "sorted for the binary search");
        for (stem, bytes) in MOBL_ARMS {
            let mesh = crate::stl::parse(bytes).unwrap_or_else(|e| panic!("{stem}: {e}"));
            assert!(!mesh.positions.is_empty(), "{stem}");
            assert_eq!(find(&format!("{stem}.vtp")), Some(*bytes));
        }
        assert_eq!(find("skull.vtp"), None);
    }

    #[test]
    fn the_default_model_finds_all_its_meshes() {
        let model = sinew_model::embedded::default_model();
        for body in &model.bodies {
            for name in &body.meshes {
                assert!(find(name).is_some(), "{}: {name} not embedded", body.name);
            }
        }
    }
}
