//! The importer reads OpenSim's `<MarkerSet>`: name, parent frame, location and `fixed`; a bad
//! marker is an error naming its element and line. MoBL-ARMS's ten markers are read as its
//! `.osim` file states them (when `../shared` is there).

use sinew_osim::{import_file, import_str, ImportError};
use std::io::Write;
use std::path::Path;

const FILE: &str = "markers.osim";

/// One body on a hinge and the marker set `MARKERS` stands for.
const TEMPLATE: &str = r#"<?xml version="1.0" encoding="UTF-8" ?>
<OpenSimDocument Version="40000">
  <Model name="tiny">
    <Ground name="ground"/>
    <BodySet name="bodyset">
      <objects>
        <Body name="arm">
          <mass>1.5</mass>
          <mass_center>0 -0.1 0</mass_center>
          <inertia>0.01 0.002 0.01 0 0 0</inertia>
        </Body>
      </objects>
    </BodySet>
    <JointSet name="jointset">
      <objects>
        <PinJoint name="shoulder">
          <socket_parent_frame>/ground</socket_parent_frame>
          <socket_child_frame>/bodyset/arm</socket_child_frame>
          <coordinates>
            <Coordinate name="elevation"><default_value>0</default_value><range>-1 2</range></Coordinate>
          </coordinates>
        </PinJoint>
      </objects>
    </JointSet>
    <MarkerSet name="markerset">
      <objects>
MARKERS
      </objects>
    </MarkerSet>
  </Model>
</OpenSimDocument>
"#;

const GOOD_MARKERS: &str = r#"        <Marker name="elbow">
          <socket_parent_frame>/bodyset/arm</socket_parent_frame>
          <location>0.01 -0.3 0.02</location>
          <fixed>true</fixed>
        </Marker>
        <Marker name="sternum">
          <socket_parent_frame>/ground</socket_parent_frame>
          <location>0.05 0 0</location>
        </Marker>"#;

fn model_with(markers: &str) -> String {
    TEMPLATE.replace("MARKERS", markers)
}

fn import_error(text: &str) -> ImportError {
    match import_str(text, FILE) {
        Ok(_) => panic!("the broken marker set was accepted"),
        Err(e) => e,
    }
}

fn line_of(needle: &str, text: &str) -> u32 {
    text.lines().position(|l| l.contains(needle)).expect("needle in text") as u32 + 1
}

/// The last line holding `needle` (a duplicate is reported where it is repeated).
fn last_line_of(needle: &str, text: &str) -> u32 {
    text.lines().enumerate().filter(|(_, l)| l.contains(needle)).last().expect("needle in text").0 as u32 + 1
}

#[test]
fn markers_are_read_with_their_frame_location_and_fixed_flag() {
    let model = import_str(&model_with(GOOD_MARKERS), FILE).unwrap().model;
    assert_eq!(model.markers.len(), 2);
    let elbow = &model.markers[0];
    assert_eq!((elbow.name.as_str(), elbow.body.as_str(), elbow.location, elbow.fixed), ("elbow", "arm", [0.01, -0.3, 0.02], true));
    let sternum = &model.markers[1];
    // No <fixed>: OpenSim's default, false.
    assert_eq!((sternum.name.as_str(), sternum.body.as_str(), sternum.location, sternum.fixed), ("sternum", "ground", [0.05, 0.0, 0.0], false));
}

#[test]
fn the_fixed_flag_round_trips_and_is_written_only_when_true() {
    let model = import_str(&model_with(GOOD_MARKERS), FILE).unwrap().model;
    let json = model.to_json();
    assert_eq!(json.matches("\"fixed\"").count(), 1, "{json}");
    assert_eq!(sinew_model::Model::from_json(&json).unwrap(), model);
}

#[test]
fn bad_markers_name_their_element_and_line() {
    let cases = [
        (
            "<socket_parent_frame>/bodyset/arm</socket_parent_frame>",
            "<socket_parent_frame>/bodyset/leg</socket_parent_frame>",
            "/bodyset/leg",
            "names a body that does not exist",
        ),
        ("<location>0.01 -0.3 0.02</location>", "<location>0.01 -0.3</location>", "<location>0.01 -0.3<", "expected 3 numbers"),
        ("<location>0.01 -0.3 0.02</location>", "<location>0.01 NaN 0.02</location>", "NaN", "not a finite number"),
        ("<fixed>true</fixed>", "<fixed>maybe</fixed>", "maybe", "not true or false"),
        ("<Marker name=\"sternum\">", "<Marker name=\"elbow\">", "<Marker name=\"elbow\">", "a second marker named \"elbow\""),
        ("<Marker name=\"sternum\">", "<Marker>", "<Marker>", "has no name"),
    ];
    for (from, to, needle, expected) in cases {
        let text = model_with(GOOD_MARKERS).replacen(from, to, 1);
        let e = import_error(&text);
        assert_eq!(e.file, FILE);
        assert!(e.to_string().contains(expected), "{from} -> {to}: {e}");
        assert!(e.element.contains("MarkerSet[markerset]/objects/Marker"), "{e}");
        assert_eq!(e.line, Some(last_line_of(needle, &text)), "{from} -> {to}: {e}");
    }
    let other = model_with("        <Station name=\"s\"><location>0 0 0</location></Station>");
    let e = import_error(&other);
    assert!(e.message.contains("<Station> in the MarkerSet is not supported"), "{e}");
    assert_eq!(e.line, Some(line_of("<Station", &other)));
}

/// MoBL-ARMS's `.osim`, or `None` after saying the test is skipped (failing under `CI`).
fn mobl_arms_osim(test: &str) -> Option<std::path::PathBuf> {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../../shared/models/mobl_arms/MOBL_ARMS_fixed_41.osim");
    if path.is_file() {
        return Some(path);
    }
    if std::env::var_os("CI").is_some() {
        panic!("{test}: {} is missing; CI must provide ../shared beside the clone", path.display());
    }
    let _ = writeln!(std::io::stderr(), "SKIPPED: {test}: {} not found (OpenSim's own .osim files are not copied into the repository)", path.display());
    None
}

#[test]
fn mobl_arms_markers_are_those_of_its_osim_file() {
    let Some(path) = mobl_arms_osim("mobl_arms_markers_are_those_of_its_osim_file") else { return };
    let model = import_file(&path).unwrap().model;
    // The file's ten <Marker>s, read here with a plain text scan (not the importer's XML reader).
    let text = std::fs::read_to_string(&path).unwrap();
    let mut expected = Vec::new();
    for block in text.split("<Marker name=\"").skip(1) {
        let name = &block[..block.find('"').unwrap()];
        let between = |open: &str, close: &str| block[block.find(open).unwrap() + open.len()..block.find(close).unwrap()].trim().to_string();
        let frame = between("<socket_parent_frame>", "</socket_parent_frame>");
        let location: Vec<f64> = between("<location>", "</location>").split_whitespace().map(|v| v.parse().unwrap()).collect();
        let fixed = between("<fixed>", "</fixed>") == "true";
        expected.push((name.to_string(), frame.rsplit('/').next().unwrap().to_string(), location, fixed));
    }
    assert_eq!(expected.len(), 10);
    let got: Vec<_> = model.markers.iter().map(|m| (m.name.clone(), m.body.clone(), m.location.to_vec(), m.fixed)).collect();
    // Exact: both parse the same decimal text to the nearest double.
    assert_eq!(got, expected);
}
