//! Bodies, wrap objects and markers.

use crate::xml::{child, last_component, set_objects, Reader, Result};
use roxmltree::Node;
use sinew_model::{Body, Marker, Model, Placement, Quadrant, WrapShape, WrapSurface, GROUND};

pub(crate) fn read_bodies(r: &mut Reader, model_node: Node, model: &mut Model) -> Result<()> {
    if let Some(ground) = child(model_node, "Ground") {
        read_wrap_objects(r, ground, GROUND, model)?;
    }
    for node in set_objects(model_node, "BodySet") {
        if node.tag_name().name() != "Body" {
            return Err(r.error(node, format!("<{}> in the BodySet is not supported", node.tag_name().name())));
        }
        let name = r.name(node)?;
        if name == GROUND {
            return Err(r.error(node, "a body may not be called \"ground\""));
        }
        let body = Body {
            mass: r.positive(node, "mass", true)?,
            mass_center: r.array::<3>(node, "mass_center")?,
            inertia: read_inertia(r, node)?,
            meshes: child(node, "attached_geometry")
                .into_iter()
                .flat_map(|g| g.children().filter(|c| c.tag_name().name() == "Mesh"))
                .filter_map(|mesh| child(mesh, "mesh_file").and_then(|f| f.text()))
                .map(|f| f.trim().to_string())
                .collect(),
            name: name.clone(),
        };
        if body.is_phantom() {
            r.warn(
                node,
                format!(
                    "phantom body: mass {} kg but inertia {:?} kg m^2; imported as given (it dominates \
                     the mass matrix of the coordinates that turn it)",
                    body.mass,
                    &body.inertia[..3]
                ),
            );
        }
        if let Some(components) = child(node, "components") {
            if components.children().any(|c| c.is_element()) {
                r.warn(components, "components attached to a body are not supported; skipped");
            }
        }
        model.bodies.push(body);
        read_wrap_objects(r, node, &name, model)?;
    }
    Ok(())
}

/// `inertia` holds six numbers `xx yy zz xy xz yz` (OpenSim 4) or a 3x3 matrix (9 numbers).
fn read_inertia(r: &Reader, node: Node) -> Result<[f64; 6]> {
    let element = r.child(node, "inertia")?;
    let v = r.numbers(element)?;
    match v.len() {
        6 => Ok([v[0], v[1], v[2], v[3], v[4], v[5]]),
        9 => Ok([v[0], v[4], v[8], v[1], v[2], v[5]]),
        n => Err(r.error(element, format!("expected 6 numbers (xx yy zz xy xz yz), found {n}"))),
    }
}

fn read_wrap_objects(r: &mut Reader, frame: Node, body: &str, model: &mut Model) -> Result<()> {
    let Some(objects) = child(frame, "WrapObjectSet").and_then(|s| child(s, "objects")) else {
        return Ok(());
    };
    for node in objects.children().filter(|c| c.is_element()) {
        let shape = match node.tag_name().name() {
            "WrapSphere" => WrapShape::Sphere { radius: r.number(node, "radius")? },
            "WrapCylinder" => WrapShape::Cylinder { radius: r.number(node, "radius")?, length: r.number(node, "length")? },
            "WrapEllipsoid" => WrapShape::Ellipsoid { radii: r.array::<3>(node, "dimensions")? },
            "WrapTorus" => WrapShape::Torus { inner_radius: r.number(node, "inner_radius")?, outer_radius: r.number(node, "outer_radius")? },
            other => return Err(r.error(node, format!("wrap object type {other} is not supported"))),
        };
        if let Some(d) = shape.dimensions().into_iter().find(|d| *d <= 0.0) {
            return Err(r.error(node, format!("dimension {d} is not positive")));
        }
        let quadrant_text = child(node, "quadrant").and_then(|q| q.text()).unwrap_or("all").trim();
        let quadrant = match quadrant_text.to_ascii_lowercase().as_str() {
            "all" | "" => Quadrant::All,
            "+x" | "x" => Quadrant::PosX,
            "-x" => Quadrant::NegX,
            "+y" | "y" => Quadrant::PosY,
            "-y" => Quadrant::NegY,
            "+z" | "z" => Quadrant::PosZ,
            "-z" => Quadrant::NegZ,
            other => return Err(r.error(node, format!("quadrant \"{other}\" is not one of all, ±x, ±y, ±z"))),
        };
        model.wrap_surfaces.push(WrapSurface {
            name: r.name(node)?,
            body: body.to_string(),
            placement: Placement { translation: optional_vec3(r, node, "translation")?, rotation_xyz: optional_vec3(r, node, "xyz_body_rotation")? },
            quadrant,
            active: r.boolean_or(node, "active", true)?,
            shape,
        });
    }
    Ok(())
}

fn optional_vec3(r: &Reader, node: Node, tag: &str) -> Result<[f64; 3]> {
    if child(node, tag).is_some() {
        r.array::<3>(node, tag)
    } else {
        Ok([0.0; 3])
    }
}

/// The body named by the socket path in `<tag>` of `node`.
pub(crate) fn socket_body(r: &Reader, node: Node, tag: &str, model: &Model) -> Result<String> {
    let element = r.child(node, tag)?;
    let path = element.text().unwrap_or("").trim();
    let name = last_component(path);
    if name == GROUND || model.body_index(name).is_some() {
        Ok(name.to_string())
    } else {
        Err(r.error(element, format!("\"{path}\" names a body that does not exist")))
    }
}

/// The `<MarkerSet>`: each `<Marker>`'s name, parent frame (a body or ground), location in it
/// (m) and `fixed` flag (false when absent, as OpenSim's default). A name given twice, another
/// element type or a frame that is not a body is an error at that element.
pub(crate) fn read_markers(r: &mut Reader, model_node: Node, model: &mut Model) -> Result<()> {
    for node in set_objects(model_node, "MarkerSet") {
        if node.tag_name().name() != "Marker" {
            return Err(r.error(node, format!("<{}> in the MarkerSet is not supported (only <Marker>)", node.tag_name().name())));
        }
        let name = r.name(node)?;
        if model.markers.iter().any(|m| m.name == name) {
            return Err(r.error(node, format!("a second marker named \"{name}\"")));
        }
        let marker = Marker {
            name,
            body: socket_body(r, node, "socket_parent_frame", model)?,
            location: r.array::<3>(node, "location")?,
            fixed: r.boolean_or(node, "fixed", false)?,
        };
        model.markers.push(marker);
    }
    Ok(())
}
