//! sinew's own model format: round trip, version check, and errors that say where.

use sinew::model::{embedded, Model, ModelError};

#[test]
fn embedded_models_round_trip_through_json() {
    for name in embedded::NAMES {
        let model = embedded::model(name).unwrap();
        let again = Model::from_json(&model.to_json()).unwrap();
        assert_eq!(model, again, "{name}");
    }
}

#[test]
fn unknown_embedded_name_is_an_error_listing_the_names() {
    let e = embedded::model("stanford_va").unwrap_err();
    assert!(e.to_string().contains("mobl_arms, arm26"), "{e}");
}

#[test]
fn malformed_json_reports_line_and_column() {
    let text = embedded::ARM26_JSON.replacen("\"mass\": ", "\"mass\": ,", 1);
    match Model::from_json(&text).unwrap_err() {
        ModelError::Json { line, column, .. } => assert!(line > 1 && column > 1),
        other => panic!("{other}"),
    }
}

#[test]
fn wrong_version_and_unknown_fields_are_refused() {
    let text = embedded::ARM26_JSON.replacen("\"format_version\": 1", "\"format_version\": 99", 1);
    assert_eq!(Model::from_json(&text).unwrap_err(), ModelError::UnsupportedVersion(99));
    let text = embedded::ARM26_JSON.replacen("\"format_version\": 1", "\"format_version\": 1, \"colour\": 3", 1);
    assert!(Model::from_json(&text).unwrap_err().to_string().contains("unknown field `colour`"));
}

#[test]
fn inconsistent_models_name_the_part() {
    let mut model = embedded::model("arm26").unwrap();
    model.muscles[0].path.points[0].body = "pelvis".into();
    let e = model.validate().unwrap_err().to_string();
    assert!(e.contains("muscle TRIlong, path point") && e.contains("body pelvis does not exist"), "{e}");

    let mut model = embedded::model("arm26").unwrap();
    model.bodies[1].mass = f64::NAN;
    let e = model.validate().unwrap_err().to_string();
    assert!(e.contains("body r_humerus") && e.contains("not a finite number"), "{e}");

    let mut model = embedded::model("arm26").unwrap();
    let first = model.joints[0].clone();
    model.joints.push(sinew::model::Joint { name: "again".into(), ..first });
    let e = model.validate().unwrap_err().to_string();
    assert!(e.contains("child of two joints"), "{e}");
}

#[test]
fn a_file_error_names_the_file() {
    let dir = std::env::temp_dir().join(format!("sinew-model-format-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("broken.json");
    std::fs::write(&file, "{ \"format_version\": 1, ").unwrap();
    let e = Model::load(&file).unwrap_err().to_string();
    assert!(e.contains("broken.json") && e.contains("line 1"), "{e}");
    let e = Model::load(dir.join("missing.json")).unwrap_err().to_string();
    assert!(e.contains("missing.json"), "{e}");
}
