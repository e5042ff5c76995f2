//! `Model::motion_type` against OpenSim 4.6's own `Coordinate::getMotionType` for MoBL-ARMS
//! (the `motion_type` of every coordinate in `tests/data/reference/mobl_arms_summary.json`, written by
//! `tools/reference/opensim_mobl_arms.py`): OpenSim writes a coupled coordinate in radians in
//! a `.mot` in degrees, so a reader must know which ones are.

use sinew_model::{embedded, MotionType};

#[test]
fn mobl_arms_motion_types_equal_opensims() {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../tests/data/reference/mobl_arms_summary.json");
    let summary: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap();
    let model = embedded::default_model();
    let coordinates = summary["coordinates"].as_array().unwrap();
    assert_eq!(coordinates.len(), model.coordinates.len());
    let mut coupled = Vec::new();
    for entry in coordinates {
        let name = entry["name"].as_str().unwrap();
        let index = model.coordinate_index(name).unwrap();
        let expected = match entry["motion_type"].as_str().unwrap() {
            "rotational" => MotionType::Rotational,
            "translational" => MotionType::Translational,
            "coupled" => MotionType::Coupled,
            other => panic!("{name}: OpenSim's motion type {other}"),
        };
        assert_eq!(model.motion_type(index), expected, "{name}");
        if expected == MotionType::Coupled {
            coupled.push(name);
        }
    }
    assert_eq!(coupled, ["deviation", "flexion"]);
}
