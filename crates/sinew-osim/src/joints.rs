//! Joints, their coordinates, and coordinate coupler constraints.

use crate::bodies::socket_body;
use crate::xml::{child, last_component, set_objects, Reader, Result};
use roxmltree::Node;
use sinew_model::{AxisMotion, Coordinate, CoordinateKind, Coupling, Function, Joint, Model, Placement, TransformAxis, GROUND};

pub(crate) fn read_joints(r: &mut Reader, model_node: Node, model: &mut Model) -> Result<()> {
    for node in set_objects(model_node, "JointSet") {
        let joint = read_joint(r, node, model)?;
        model.joints.push(joint);
    }
    Ok(())
}

fn read_joint(r: &mut Reader, node: Node, model: &mut Model) -> Result<Joint> {
    let name = r.name(node)?;
    let kind = node.tag_name().name();
    if !["CustomJoint", "WeldJoint", "PinJoint", "SliderJoint"].contains(&kind) {
        return Err(r.error(node, format!("joint type {kind} is not supported (supported: CustomJoint, WeldJoint, PinJoint, SliderJoint)")));
    }
    let (parent, parent_frame) = joint_frame(r, node, "socket_parent_frame", model)?;
    let (child_body, child_frame) = joint_frame(r, node, "socket_child_frame", model)?;
    if child_body == GROUND {
        return Err(r.error(node, "the child frame is on ground"));
    }
    let coordinate_nodes: Vec<Node> =
        child(node, "coordinates").map(|c| c.children().filter(|n| n.tag_name().name() == "Coordinate").collect()).unwrap_or_default();
    let coordinate_names = coordinate_nodes.iter().map(|c| r.name(*c)).collect::<Result<Vec<_>>>()?;
    let axes = match kind {
        "CustomJoint" => read_spatial_transform(r, r.child(node, "SpatialTransform")?, &coordinate_names)?,
        "WeldJoint" => Vec::new(),
        _ => {
            let [coordinate] = coordinate_names.as_slice() else {
                return Err(r.error(node, format!("a {kind} has exactly one coordinate")));
            };
            let (motion, axis) = if kind == "PinJoint" { (AxisMotion::Rotation, [0.0, 0.0, 1.0]) } else { (AxisMotion::Translation, [1.0, 0.0, 0.0]) };
            vec![TransformAxis { motion, axis, coordinate: Some(coordinate.clone()), function: Function::identity() }]
        }
    };
    for (coordinate_node, coordinate_name) in coordinate_nodes.iter().zip(&coordinate_names) {
        let motion = axes.iter().find(|a| a.coordinate.as_ref() == Some(coordinate_name)).map(|a| a.motion);
        let kind = match motion {
            Some(AxisMotion::Translation) => CoordinateKind::Translational,
            _ => CoordinateKind::Rotational,
        };
        let range = match child(*coordinate_node, "range") {
            Some(_) => r.array::<2>(*coordinate_node, "range")?,
            None => [-std::f64::consts::PI, std::f64::consts::PI],
        };
        if range[0] > range[1] {
            return Err(r.error(*coordinate_node, format!("range [{}, {}] is reversed", range[0], range[1])));
        }
        model.coordinates.push(Coordinate {
            name: coordinate_name.clone(),
            joint: name.clone(),
            kind,
            range,
            default_value: r.number_or(*coordinate_node, "default_value", 0.0)?,
            default_speed: r.number_or(*coordinate_node, "default_speed_value", 0.0)?,
            clamped: r.boolean_or(*coordinate_node, "clamped", false)?,
            locked: r.boolean_or(*coordinate_node, "locked", false)?,
        });
    }
    Ok(Joint { name, parent, child: child_body, parent_frame, child_frame, coordinates: coordinate_names, axes })
}

/// Resolves a joint's socket to a body and the joint frame's placement on it: the socket names
/// either one of the joint's own `PhysicalOffsetFrame`s or a body directly.
fn joint_frame(r: &Reader, joint: Node, socket: &str, model: &Model) -> Result<(String, Placement)> {
    let element = r.child(joint, socket)?;
    let path = element.text().unwrap_or("").trim();
    let frame_name = last_component(path);
    let offset = child(joint, "frames").into_iter().flat_map(|f| f.children().filter(|c| c.is_element())).find(|f| f.attribute("name") == Some(frame_name));
    match offset {
        Some(frame) => {
            if frame.tag_name().name() != "PhysicalOffsetFrame" {
                return Err(r.error(frame, format!("frame type {} is not supported", frame.tag_name().name())));
            }
            let body = socket_body(r, frame, "socket_parent", model)?;
            let placement = Placement { translation: r.array::<3>(frame, "translation")?, rotation_xyz: r.array::<3>(frame, "orientation")? };
            Ok((body, placement))
        }
        None => Ok((socket_body(r, joint, socket, model)?, Placement::default())),
    }
}

fn read_spatial_transform(r: &mut Reader, node: Node, joint_coordinates: &[String]) -> Result<Vec<TransformAxis>> {
    let mut axes = Vec::new();
    for name in ["rotation1", "rotation2", "rotation3", "translation1", "translation2", "translation3"] {
        let Some(axis_node) = node.children().find(|c| c.tag_name().name() == "TransformAxis" && c.attribute("name") == Some(name)) else {
            continue;
        };
        let motion = if name.starts_with("rotation") { AxisMotion::Rotation } else { AxisMotion::Translation };
        let coordinates: Vec<&str> = child(axis_node, "coordinates").and_then(|c| c.text()).unwrap_or("").split_whitespace().collect();
        let coordinate = match coordinates.as_slice() {
            [] => None,
            [c] if joint_coordinates.iter().any(|j| j == c) => Some(c.to_string()),
            [c] => return Err(r.error(axis_node, format!("coordinate {c} is not one of the joint's coordinates"))),
            _ => return Err(r.error(axis_node, "a transform axis of more than one coordinate is not supported")),
        };
        let has_function = axis_node.children().any(|c| c.is_element() && c.attribute("name") == Some("function")) || child(axis_node, "function").is_some();
        let function = if has_function {
            r.function_property(axis_node, "function")?
        } else if coordinate.is_some() {
            r.warn(axis_node, "no function given; the coordinate's value is used as it is (identity)");
            Function::identity()
        } else {
            Function::Constant { value: 0.0 }
        };
        let raw = r.array::<3>(axis_node, "axis")?;
        let norm = raw.iter().map(|a| a * a).sum::<f64>().sqrt();
        let zero_motion = matches!(function, Function::Constant { value } if value == 0.0);
        if zero_motion {
            continue; // A motion of zero along any axis changes nothing.
        }
        if norm < 1e-12 {
            return Err(r.error(axis_node, "the axis is the zero vector"));
        }
        let coordinate = if function.is_constant() { None } else { coordinate };
        if coordinate.is_none() && !function.is_constant() {
            return Err(r.error(axis_node, "a function of no coordinate must be constant"));
        }
        axes.push(TransformAxis { motion, axis: raw.map(|a| a / norm), coordinate, function });
    }
    Ok(axes)
}

pub(crate) fn read_constraints(r: &mut Reader, model_node: Node, model: &mut Model) -> Result<()> {
    for node in set_objects(model_node, "ConstraintSet") {
        let kind = node.tag_name().name();
        if kind != "CoordinateCouplerConstraint" {
            return Err(r.error(node, format!("constraint type {kind} is not supported")));
        }
        let name = r.name(node)?;
        if !r.boolean_or(node, "isEnforced", true)? {
            r.warn(node, "the constraint is not enforced; skipped");
            continue;
        }
        let independent: Vec<&str> = r.text(node, "independent_coordinate_names")?.split_whitespace().collect();
        let [independent] = independent.as_slice() else {
            return Err(r.error(node, "exactly one independent coordinate is supported"));
        };
        let dependent = r.text(node, "dependent_coordinate_name")?;
        for coordinate in [*independent, dependent] {
            if model.coordinate_index(coordinate).is_none() {
                return Err(r.error(node, format!("coordinate {coordinate} does not exist")));
            }
        }
        model.couplings.push(Coupling {
            name,
            dependent: dependent.to_string(),
            independent: independent.to_string(),
            scale: r.number_or(node, "scale_factor", 1.0)?,
            function: r.function_property(node, "coupled_coordinates_function")?,
        });
    }
    Ok(())
}
