//! Imports OpenSim 4.x `.osim` models into sinew's [`Model`].
//!
//! What is read: bodies (mass, centre of mass, inertia, attached meshes), `CustomJoint`,
//! `WeldJoint`, `PinJoint` and `SliderJoint` with their offset frames, coordinates,
//! `CoordinateCouplerConstraint`s, wrap objects (sphere, cylinder, ellipsoid, torus) on bodies
//! and ground, `Millard2012EquilibriumMuscle` and `Thelen2003Muscle` with their paths (fixed,
//! conditional and moving path points; path wraps), `CoordinateLimitForce`s (converted from
//! OpenSim's degree-based units to SI), `Ligament`s and markers.
//!
//! Anything that would change the kinematics and is not understood (another joint or
//! constraint type, a function type without an equivalent) is an error; other parts that are
//! skipped (other force types, controllers, probes, contact geometry) are listed in
//! [`Import::warnings`]. Display-only properties (appearance, frame geometry) are ignored.

#![warn(missing_docs)]

mod bodies;
mod depth;
mod forces;
mod function;
mod joints;
mod xml;

use sinew_model::{Model, Provenance, FORMAT_VERSION};
use std::path::Path;
use thiserror::Error;

pub use depth::MAX_DEPTH;
use xml::{child, Reader};

/// A model read from an `.osim` file, and what the importer skipped or found suspicious.
#[derive(Debug, Clone)]
pub struct Import {
    /// The model, validated.
    pub model: Model,
    /// Skipped elements and suspicious values, each naming its element and line.
    pub warnings: Vec<String>,
}

/// Why an `.osim` file could not be imported.
#[derive(Debug, Clone, Error, PartialEq)]
#[error("{file}{}: {}{message}", line.map(|l| format!(":{l}")).unwrap_or_default(), if element.is_empty() { String::new() } else { format!("{element}: ") })]
pub struct ImportError {
    /// The file.
    pub file: String,
    /// The element, as a path from the document root (`…/Body[humerus]/mass`).
    pub element: String,
    /// The line (1-based), where the parser knows it.
    pub line: Option<u32>,
    /// What is wrong.
    pub message: String,
}

/// Reads and imports an `.osim` file.
pub fn import_file(path: impl AsRef<Path>) -> Result<Import, ImportError> {
    let path = path.as_ref();
    let file = path.display().to_string();
    let bytes = std::fs::read(path).map_err(|e| ImportError { file: file.clone(), element: String::new(), line: None, message: e.to_string() })?;
    let text = String::from_utf8(bytes).map_err(|e| ImportError {
        file: file.clone(),
        element: String::new(),
        line: None,
        message: format!("the file is not UTF-8 text (byte {})", e.utf8_error().valid_up_to()),
    })?;
    let name = path.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default();
    import_str(&text, &file).map(|mut import| {
        import.model.provenance.source_file = name;
        import
    })
}

/// Imports the `.osim` document `text`; `file` names it in errors and warnings.
pub fn import_str(text: &str, file: &str) -> Result<Import, ImportError> {
    let whole = |message: String| ImportError { file: file.to_string(), element: String::new(), line: None, message };
    if text.trim().is_empty() {
        return Err(whole("the file is empty".into()));
    }
    if let Some(line) = depth::too_deep(text, MAX_DEPTH) {
        return Err(ImportError {
            file: file.to_string(),
            element: String::new(),
            line: Some(line),
            message: format!("elements are nested more than {MAX_DEPTH} deep (an OpenSim model nests about a dozen); refused before parsing"),
        });
    }
    let options = roxmltree::ParsingOptions { allow_dtd: false, nodes_limit: 10_000_000 };
    let doc = roxmltree::Document::parse_with_options(text, options).map_err(|e| malformed(text, file, e))?;
    let mut reader = Reader { file, doc: &doc, warnings: Vec::new() };
    let root = doc.root_element();
    if root.tag_name().name() != "OpenSimDocument" {
        return Err(reader.error(root, "the root element is not <OpenSimDocument>"));
    }
    let version: u32 = root.attribute("Version").and_then(|v| v.trim().parse().ok()).unwrap_or(0);
    if version < 40000 {
        return Err(reader.error(root, format!("document version {version} is OpenSim 3.x syntax; open and save the model in OpenSim 4 first")));
    }
    let model_node = reader.child(root, "Model")?;
    let model = read_model(&mut reader, model_node)?;
    model.validate().map_err(|e| reader.error(model_node, e.to_string()))?;
    Ok(Import { model, warnings: reader.warnings })
}

const KNOWN_MODEL_CHILDREN: [&str; 16] = [
    "Ground",
    "gravity",
    "credits",
    "publications",
    "length_units",
    "force_units",
    "BodySet",
    "JointSet",
    "ConstraintSet",
    "ForceSet",
    "MarkerSet",
    "ContactGeometrySet",
    "ControllerSet",
    "ProbeSet",
    "ComponentSet",
    "defaults",
];

fn read_model(r: &mut Reader, node: roxmltree::Node) -> xml::Result<Model> {
    for (tag, expected) in [("length_units", "meters"), ("force_units", "N")] {
        if let Some(unit) = child(node, tag) {
            let text = unit.text().unwrap_or("").trim();
            if !text.is_empty() && text != expected {
                return Err(r.error(unit, format!("units \"{text}\" are not supported; sinew reads {expected}")));
            }
        }
    }
    for element in node.children().filter(|c| c.is_element()) {
        let tag = element.tag_name().name();
        if !KNOWN_MODEL_CHILDREN.contains(&tag) && !tag.ends_with("geometry") {
            r.warn(element, format!("<{tag}> is not supported and was skipped"));
        }
    }
    for set in ["ContactGeometrySet", "ControllerSet", "ProbeSet", "ComponentSet"] {
        for object in xml::set_objects(node, set) {
            r.warn(object, format!("{set} entries are not supported; skipped"));
        }
    }
    let gravity = match child(node, "gravity") {
        Some(_) => r.array::<3>(node, "gravity")?,
        None => [0.0, -9.80665, 0.0],
    };
    let text_of = |tag: &str| child(node, tag).and_then(|n| n.text()).unwrap_or("").trim().to_string();
    let mut model = Model {
        format_version: FORMAT_VERSION,
        name: node.attribute("name").unwrap_or("model").to_string(),
        provenance: Provenance { source_file: String::new(), credits: text_of("credits"), publications: text_of("publications") },
        gravity,
        bodies: Vec::new(),
        joints: Vec::new(),
        coordinates: Vec::new(),
        couplings: Vec::new(),
        wrap_surfaces: Vec::new(),
        muscles: Vec::new(),
        coordinate_limit_forces: Vec::new(),
        ligaments: Vec::new(),
        markers: Vec::new(),
    };
    bodies::read_bodies(r, node, &mut model)?;
    joints::read_joints(r, node, &mut model)?;
    joints::read_constraints(r, node, &mut model)?;
    forces::read_forces(r, node, &mut model)?;
    bodies::read_markers(r, node, &mut model)?;
    Ok(model)
}

/// The error for XML that does not parse. A file cut short is reported at its last line, inside
/// the elements still open there.
fn malformed(text: &str, file: &str, error: roxmltree::Error) -> ImportError {
    use roxmltree::Error as E;
    let truncated = matches!(error, E::UnexpectedEndOfStream | E::UnclosedRootNode);
    if truncated {
        ImportError {
            file: file.to_string(),
            element: open_elements_at_end(text).join("/"),
            line: Some(text.lines().count().max(1) as u32),
            message: "malformed XML: the file ends before its elements are closed (truncated?)".into(),
        }
    } else {
        ImportError { file: file.to_string(), element: String::new(), line: Some(error.pos().row), message: format!("malformed XML: {error}") }
    }
}

/// Names of the elements left open at the end of `text`, outermost first (a light scan of the
/// tags; comments, declarations and self-closing tags are passed over).
fn open_elements_at_end(text: &str) -> Vec<String> {
    let mut open: Vec<String> = Vec::new();
    let mut rest = text;
    while let Some(start) = rest.find('<') {
        rest = &rest[start + 1..];
        if let Some(body) = rest.strip_prefix("!--") {
            rest = body.find("-->").map_or("", |end| &body[end + 3..]);
            continue;
        }
        let Some(end) = rest.find('>') else { break };
        let tag = &rest[..end];
        rest = &rest[end + 1..];
        if tag.starts_with('?') || tag.starts_with('!') || tag.ends_with('/') {
            continue;
        }
        if let Some(closing) = tag.strip_prefix('/') {
            if open.last().is_some_and(|o| o.split('[').next() == Some(closing.trim())) {
                open.pop();
            }
            continue;
        }
        let name = tag.split_whitespace().next().unwrap_or("");
        let label = match tag.split("name=\"").nth(1).and_then(|v| v.split('"').next()) {
            Some(n) => format!("{name}[{n}]"),
            None => name.to_string(),
        };
        open.push(label);
    }
    open
}
