//! MJCF outside the supported subset, or broken, is an error naming the element and its line.

use sinew_mjcf::{import_str, MjcfError};
use std::path::Path;

fn error(text: &str) -> MjcfError {
    match import_str(text, "bad.xml", Path::new("."), "bad.xml") {
        Ok(_) => panic!("imported:\n{text}"),
        Err(e) => e,
    }
}

/// A model with `body` as the only body's content, on line 4.
fn with_body(body: &str) -> String {
    format!("<mujoco>\n  <worldbody>\n    <body name=\"b\">\n{body}\n    </body>\n  </worldbody>\n</mujoco>\n")
}

#[test]
fn broken_xml_names_its_line() {
    let e = error("<mujoco>\n  <worldbody>\n    <body name=\"a\">\n  </worldbody>\n</mujoco>\n");
    assert_eq!(e.line, Some(4), "{e}");
    assert!(e.message.starts_with("broken XML"), "{e}");
}

#[test]
fn a_ball_joint_is_outside_the_subset() {
    let e = error(&with_body("      <joint name=\"ball\" type=\"ball\"/>"));
    assert_eq!((e.element.as_str(), e.line), ("joint[ball]", Some(4)), "{e}");
    assert!(e.message.contains("type=\"ball\""), "{e}");
    assert!(e.to_string().starts_with("bad.xml:4: <joint[ball]>: "), "{e}");
}

#[test]
fn an_unknown_attribute_or_element_is_named() {
    let e = error(&with_body("      <joint name=\"j\"/>\n      <geom size=\"0.1\" fromto=\"0 0 0 1 0 0\"/>"));
    assert_eq!((e.element.as_str(), e.line), ("geom", Some(5)), "{e}");
    assert!(e.message.contains("fromto"), "{e}");
    let e = error("<mujoco>\n  <sensor/>\n</mujoco>");
    assert_eq!((e.element.as_str(), e.line), ("sensor", Some(2)), "{e}");
    let e = error(&with_body("      <joint name=\"j\"/>\n      <camera/>\n      <light/>\n      <composite/>"));
    assert_eq!((e.element.as_str(), e.line), ("composite", Some(7)), "{e}");
}

#[test]
fn an_undefined_class_a_missing_site_and_a_box_to_wrap_over_are_errors() {
    let e = error(&with_body("      <joint name=\"j\" class=\"nowhere\"/>"));
    assert!(e.message.contains("class nowhere"), "{e}");
    let tendon = |path: &str| {
        format!(
            "<mujoco>\n  <worldbody>\n    <site name=\"s\"/>\n    <geom name=\"g\" type=\"box\" size=\"1 1 1\"/>\n    <geom name=\"ball\" size=\"1\"/>\n  </worldbody>\n  <tendon>\n    <spatial name=\"t\">\n{path}\n    </spatial>\n  </tendon>\n</mujoco>"
        )
    };
    let e = error(&tendon("      <site site=\"s\"/>\n      <site site=\"missing\"/>"));
    assert_eq!((e.element.as_str(), e.line), ("site", Some(10)), "{e}");
    let e = error(&tendon("      <site site=\"s\"/>\n      <geom geom=\"g\"/>\n      <site site=\"s\"/>"));
    assert_eq!(e.line, Some(10), "{e}");
    assert!(e.message.contains("box"), "{e}");
    let e = error(&tendon("      <geom geom=\"ball\"/>\n      <site site=\"s\"/>"));
    assert_eq!((e.element.as_str(), e.line), ("spatial[t]", Some(8)), "{e}");
}

#[test]
fn a_mesh_the_inertia_needs_must_be_readable() {
    let text = "<mujoco>\n  <asset>\n    <mesh name=\"m\" file=\"no_such.stl\"/>\n  </asset>\n  <worldbody>\n    <body name=\"b\">\n      <joint name=\"j\"/>\n      <geom type=\"mesh\" mesh=\"m\"/>\n    </body>\n  </worldbody>\n</mujoco>";
    let e = error(text);
    assert_eq!((e.element.as_str(), e.line), ("mesh", Some(3)), "{e}");
    assert!(e.message.contains("no_such.stl"), "{e}");
}

#[test]
fn actuators_other_than_tendon_muscles_are_outside_the_subset() {
    let text = "<mujoco>\n  <worldbody>\n    <body name=\"b\">\n      <joint name=\"j\"/>\n      <inertial mass=\"1\" diaginertia=\"1 1 1\"/>\n    </body>\n  </worldbody>\n  <actuator>\n    <general name=\"motor\" joint=\"j\"/>\n  </actuator>\n</mujoco>";
    let e = error(text);
    assert_eq!((e.element.as_str(), e.line), ("general[motor]", Some(9)), "{e}");
}

#[test]
fn an_active_weld_is_outside_the_subset() {
    let text = "<mujoco>\n  <worldbody>\n    <body name=\"b\">\n      <joint name=\"j\"/>\n      <inertial mass=\"1\" diaginertia=\"1 1 1\"/>\n    </body>\n  </worldbody>\n  <equality>\n    <weld body1=\"b\"/>\n  </equality>\n</mujoco>";
    let e = error(text);
    assert_eq!((e.element.as_str(), e.line), ("weld", Some(9)), "{e}");
}
