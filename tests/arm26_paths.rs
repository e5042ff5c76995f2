//! A second model: Arm26's six muscle paths (ellipsoid and cylinder wraps) against OpenSim 4.6,
//! at 24 poses of shoulder and elbow (`tests/data/arm26_opensim_paths.json`, computed with
//! OpenSim's Python API from `../shared/models/arm26/opensim/arm26.osim`; moment arms there are
//! −dL/dq by central differences of OpenSim's lengths, h = 1e-6 rad).
//!
//! Tolerances: length 1e-9 m (sinew follows OpenSim's algorithms; rounding separates them);
//! moment arm 1e-6 m (the reference's own difference error is ~1e-10/h·L ≈ 1e-7 m).

use sinew::model::embedded;
use sinew::path::PathSet;

#[test]
fn arm26_lengths_and_moment_arms_match_opensim() {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/arm26_opensim_paths.json");
    let data: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap();
    let model = embedded::model("arm26").unwrap();
    let paths = PathSet::new(&model).unwrap();
    let skeleton = paths.skeleton();
    let mut state = skeleton.new_state();
    let mut results = paths.new_results();
    let (mut worst_length, mut worst_arm) = (0.0f64, 0.0f64);
    let rows = data["rows"].as_array().unwrap();
    for row in rows {
        let free = [row["r_shoulder_elev_deg"].as_f64().unwrap().to_radians(), row["r_elbow_flex_deg"].as_f64().unwrap().to_radians()];
        skeleton.update(&free, &mut state);
        let muscle = row["muscle"].as_str().unwrap();
        let m = paths.names().iter().position(|n| n == muscle).unwrap();
        paths.evaluate(&state, m, &mut results[m]);
        let r = &results[m];
        let length_error = (r.length - row["length_m"].as_f64().unwrap()).abs();
        let arm_error = (r.moment_arms[0] - row["moment_arm_shoulder_m"].as_f64().unwrap())
            .abs()
            .max((r.moment_arms[1] - row["moment_arm_elbow_m"].as_f64().unwrap()).abs());
        assert!(length_error < 1e-9, "{muscle} at {free:?}: length off by {length_error:e} m");
        assert!(arm_error < 1e-6, "{muscle} at {free:?}: moment arm off by {arm_error:e} m");
        worst_length = worst_length.max(length_error);
        worst_arm = worst_arm.max(arm_error);
    }
    assert_eq!(rows.len(), 144);
    println!("Arm26, 144 rows: worst length {worst_length:.1e} m, worst moment arm {worst_arm:.1e} m");
}
