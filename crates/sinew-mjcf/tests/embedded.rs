//! The embedded MyoArm (`assets/models/myoarm_r.json`) is what sinew's importer makes of the
//! committed `myoarm_r.xml` today, and the JSON format reads back what it wrote; broken or
//! inconsistent JSON is an error naming the file and what is wrong.

use sinew_mjcf::{MjcfModel, MYOARM_JSON};

fn imported() -> MjcfModel {
    sinew_mjcf::import_file(concat!(env!("CARGO_MANIFEST_DIR"), "/tests/data/myoarm_r/myoarm_r.xml")).expect("MyoArm imports")
}

#[test]
fn the_embedded_myoarm_is_the_importers_output() {
    // Regenerate with `cargo run --release -p sinew-cli -- import crates/sinew-mjcf/tests/data/myoarm_r/myoarm_r.xml -o assets/models/myoarm_r.json`.
    assert!(imported().to_json() == MYOARM_JSON, "assets/models/myoarm_r.json is stale: regenerate it (command in this test)");
    let embedded = sinew_mjcf::embedded("myoarm").expect("an embedded name").expect("it reads");
    assert_eq!(embedded.to_json(), MYOARM_JSON, "reading and writing the JSON is exact");
    assert_eq!((embedded.tendons.len(), embedded.muscles.len(), embedded.model.coordinates.len()), (67, 63, 38));
    assert!(sinew_mjcf::embedded("mobl_arms").is_none());
}

#[test]
fn broken_json_is_named() {
    let text = MYOARM_JSON;
    let truncated = &text[..text.len() / 2];
    let error = MjcfModel::from_json(truncated, "half.json").unwrap_err().to_string();
    assert!(error.contains("half.json") && error.contains("line"), "{error}");
    // A muscle on a tendon the model lacks.
    let mut model = imported();
    model.muscles[3].tendon = 500;
    let error = MjcfModel::from_json(&model.to_json(), "bad.json").unwrap_err().to_string();
    assert!(error.contains("bad.json") && error.contains(&model.muscles[3].name) && error.contains("tendon 500"), "{error}");
    // A site on a body the model lacks.
    let mut model = imported();
    model.sites[10].body = Some(99);
    let error = MjcfModel::from_json(&model.to_json(), "bad.json").unwrap_err().to_string();
    assert!(error.contains("site") && error.contains("99"), "{error}");
    // A quaternion that is not a rotation.
    let mut model = imported();
    let start = model.to_json();
    let placement = start.find("\"placement\": [").expect("a wrapping geom's placement");
    let w = placement + start[placement..].match_indices(", ").nth(2).expect("a 7-number placement").0 + 2;
    let broken = format!("{}2.5{}", &start[..w], &start[w + start[w..].find(',').unwrap()..]);
    let error = MjcfModel::from_json(&broken, "q.json").unwrap_err().to_string();
    assert!(error.contains("q.json") && error.contains("norm"), "{error}");
    model.tendons.clear();
    assert!(MjcfModel::from_json(&model.to_json(), "t.json").unwrap_err().to_string().contains("tendon"));
}
