//! Malformed `.osim` input: each case must give an error that names the file, the element and
//! the line, and none may panic.

use sinew::osim::{import_str, ImportError};

const FILE: &str = "test-model.osim";

/// A small but complete OpenSim 4 model: one body on a hinge, a coupled coordinate, one muscle.
const GOOD: &str = r#"<?xml version="1.0" encoding="UTF-8" ?>
<OpenSimDocument Version="40000">
  <Model name="tiny">
    <Ground name="ground"/>
    <gravity>0 -9.80665 0</gravity>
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
        <CustomJoint name="shoulder">
          <socket_parent_frame>ground_offset</socket_parent_frame>
          <socket_child_frame>arm_offset</socket_child_frame>
          <coordinates>
            <Coordinate name="elevation"><default_value>0.2</default_value><range>-1 2</range></Coordinate>
            <Coordinate name="follower"><default_value>0</default_value><range>-9 9</range></Coordinate>
          </coordinates>
          <frames>
            <PhysicalOffsetFrame name="ground_offset">
              <socket_parent>/ground</socket_parent>
              <translation>0 1 0</translation>
              <orientation>0 0 0</orientation>
            </PhysicalOffsetFrame>
            <PhysicalOffsetFrame name="arm_offset">
              <socket_parent>/bodyset/arm</socket_parent>
              <translation>0 0 0</translation>
              <orientation>0 0 0</orientation>
            </PhysicalOffsetFrame>
          </frames>
          <SpatialTransform>
            <TransformAxis name="rotation1">
              <coordinates>elevation</coordinates>
              <axis>0 0 1</axis>
              <LinearFunction name="function"><coefficients>1 0</coefficients></LinearFunction>
            </TransformAxis>
            <TransformAxis name="rotation2">
              <coordinates>follower</coordinates>
              <axis>1 0 0</axis>
              <LinearFunction name="function"><coefficients>1 0</coefficients></LinearFunction>
            </TransformAxis>
          </SpatialTransform>
        </CustomJoint>
      </objects>
    </JointSet>
    <ConstraintSet name="constraintset">
      <objects>
        <CoordinateCouplerConstraint name="follower_con">
          <coupled_coordinates_function>
            <SimmSpline><x>0 1 2</x><y>0 0.5 0.7</y></SimmSpline>
          </coupled_coordinates_function>
          <independent_coordinate_names>elevation</independent_coordinate_names>
          <dependent_coordinate_name>follower</dependent_coordinate_name>
        </CoordinateCouplerConstraint>
      </objects>
    </ConstraintSet>
    <ForceSet name="forceset">
      <objects>
        <Millard2012EquilibriumMuscle name="flexor">
          <GeometryPath name="path">
            <PathPointSet>
              <objects>
                <PathPoint name="origin">
                  <socket_parent_frame>/ground</socket_parent_frame>
                  <location>0.05 1.05 0</location>
                </PathPoint>
                <PathPoint name="insertion">
                  <socket_parent_frame>/bodyset/arm</socket_parent_frame>
                  <location>0.02 -0.1 0</location>
                </PathPoint>
              </objects>
            </PathPointSet>
          </GeometryPath>
          <max_isometric_force>500</max_isometric_force>
          <optimal_fiber_length>0.1</optimal_fiber_length>
          <tendon_slack_length>0.05</tendon_slack_length>
        </Millard2012EquilibriumMuscle>
      </objects>
    </ForceSet>
  </Model>
</OpenSimDocument>
"#;

fn import_error(text: &str) -> ImportError {
    match import_str(text, FILE) {
        Ok(_) => panic!("the broken model was accepted"),
        Err(e) => {
            assert_eq!(e.file, FILE);
            println!("{e}");
            e
        }
    }
}

fn line_of(needle: &str, text: &str) -> u32 {
    text.lines().position(|l| l.contains(needle)).expect("needle in text") as u32 + 1
}

#[test]
fn the_good_model_imports() {
    let import = import_str(GOOD, FILE).unwrap();
    assert_eq!(import.model.summary().muscles, 1);
    assert_eq!(import.model.free_coordinates(), vec!["elevation"]);
}

#[test]
fn truncated_xml() {
    let cut = &GOOD[..GOOD.find("<ForceSet").unwrap() + 30];
    let e = import_error(cut);
    assert!(e.message.contains("malformed XML") && e.message.contains("truncated"), "{e}");
    assert_eq!(e.line, Some(cut.lines().count() as u32), "{e}");
    assert!(e.element.ends_with("Model[tiny]/ForceSet[forceset]"), "{e}");
}

#[test]
fn empty_file() {
    for text in ["", "   \n\t "] {
        let e = import_error(text);
        assert!(e.message.contains("empty"), "{e}");
        assert_eq!(e.to_string(), "test-model.osim: the file is empty");
    }
}

#[test]
fn muscle_path_names_a_missing_body() {
    let text = GOOD.replace("<socket_parent_frame>/bodyset/arm</socket_parent_frame>", "<socket_parent_frame>/bodyset/forearm</socket_parent_frame>");
    let e = import_error(&text);
    assert!(e.message.contains("/bodyset/forearm") && e.message.contains("does not exist"), "{e}");
    assert!(e.element.contains("Millard2012EquilibriumMuscle[flexor]") && e.element.contains("PathPoint[insertion]"), "{e}");
    assert_eq!(e.line, Some(line_of("/bodyset/forearm", &text)));
}

#[test]
fn spline_with_unsorted_knots() {
    let text = GOOD.replace("<x>0 1 2</x>", "<x>0 2 1</x>");
    let e = import_error(&text);
    assert!(e.message.contains("not strictly increasing"), "{e}");
    assert!(e.element.contains("CoordinateCouplerConstraint[follower_con]") && e.element.ends_with("SimmSpline"), "{e}");
    assert_eq!(e.line, Some(line_of("<x>0 2 1</x>", &text)));
}

#[test]
fn nan_in_a_parameter() {
    let text = GOOD.replace("<max_isometric_force>500<", "<max_isometric_force>NaN<");
    let e = import_error(&text);
    assert!(e.message.contains("not a finite number"), "{e}");
    assert!(e.element.ends_with("Millard2012EquilibriumMuscle[flexor]/max_isometric_force"), "{e}");
    assert_eq!(e.line, Some(line_of("NaN", &text)));
}

#[test]
fn unknown_joint_type() {
    let text = GOOD.replace("<CustomJoint name=\"shoulder\">", "<EllipsoidJoint name=\"shoulder\">").replace("</CustomJoint>", "</EllipsoidJoint>");
    let e = import_error(&text);
    assert!(e.message.contains("joint type EllipsoidJoint is not supported"), "{e}");
    assert!(e.element.ends_with("EllipsoidJoint[shoulder]"), "{e}");
    assert_eq!(e.line, Some(line_of("EllipsoidJoint", &text)));
}

#[test]
fn other_bad_numbers_and_references() {
    let cases = [
        ("<mass>1.5</mass>", "<mass>-1.5</mass>", "mass must not be negative"),
        ("<mass>1.5</mass>", "<mass>heavy</mass>", "not a number"),
        ("<mass_center>0 -0.1 0</mass_center>", "<mass_center>0 -0.1</mass_center>", "expected 3 numbers"),
        ("<optimal_fiber_length>0.1<", "<optimal_fiber_length>-0.1<", "optimal_fiber_length must be positive"),
        ("<independent_coordinate_names>elevation<", "<independent_coordinate_names>nothing<", "does not exist"),
        ("<range>-1 2</range>", "<range>2 -1</range>", "reversed"),
        ("<x>0 1 2</x>", "<x>0 1</x>", "2 x values but 3 y values"),
        ("<OpenSimDocument Version=\"40000\">", "<OpenSimDocument Version=\"30000\">", "OpenSim 3.x"),
        ("<SimmSpline>", "<GCVSpline>", "function type GCVSpline is not supported"),
    ];
    for (from, to, expected) in cases {
        let text = GOOD.replacen(from, to, 1).replace("</SimmSpline>", if to == "<GCVSpline>" { "</GCVSpline>" } else { "</SimmSpline>" });
        let e = import_error(&text);
        assert!(e.to_string().contains(expected), "{from} -> {to}: {e}");
        assert!(e.line.is_some(), "{e}");
    }
}

#[test]
fn skipped_parts_are_listed_as_warnings() {
    let text = GOOD.replace("</objects>\n    </ForceSet>", "  <PointActuator name=\"push\"/>\n      </objects>\n    </ForceSet>");
    let import = import_str(&text, FILE).unwrap();
    assert!(import.warnings.iter().any(|w| w.contains("PointActuator") && w.contains("skipped")), "{:?}", import.warnings);
}

/// Issue 20: a file nested 15,000 elements deep (105 kB) overflowed the stack of `sinew import`
/// and `sinew summary`; it is refused before parsing, naming the file, the line and the bound.
#[test]
fn nesting_fifteen_thousand_deep_is_refused_not_a_stack_overflow() {
    let deep =
        format!("<OpenSimDocument Version=\"40000\">\n<Model name=\"m\">\n{}{}</Model></OpenSimDocument>\n", "<a>".repeat(15_000), "</a>".repeat(15_000));
    assert!(deep.len() > 105_000);
    let e = import_error(&deep);
    assert_eq!(e.line, Some(3), "{e}");
    assert_eq!(
        e.to_string(),
        format!(
            "test-model.osim:3: elements are nested more than {} deep (an OpenSim model nests about a dozen); refused before parsing",
            sinew::osim::MAX_DEPTH
        )
    );
    // A file on disk is named by its path.
    let path = std::env::temp_dir().join(format!("sinew-deep-{}.osim", std::process::id()));
    std::fs::write(&path, &deep).unwrap();
    let e = sinew::osim::import_file(&path).unwrap_err();
    assert_eq!(e.file, path.display().to_string());
    assert!(e.message.contains("nested more than 256 deep"), "{e}");
    // At the bound itself (256 deep) the file imports: an empty model, its unknown <a> skipped.
    let at_bound = format!("<OpenSimDocument Version=\"40000\"><Model name=\"m\">{}{}</Model></OpenSimDocument>", "<a>".repeat(254), "</a>".repeat(254));
    let import = import_str(&at_bound, FILE).unwrap();
    assert_eq!(import.warnings.len(), 1, "{:?}", import.warnings);
    assert!(import.warnings[0].contains("<a> is not supported and was skipped"), "{:?}", import.warnings);
}
