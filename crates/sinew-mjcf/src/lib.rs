//! Imports MuJoCo MJCF models into sinew: the skeleton into sinew's [`Model`] (bodies,
//! inertias, hinge and slide joints as coordinates, joint equality polynomials as couplings),
//! and what sinew's model has no place for yet in [`MjcfModel`]: joint armature and damping,
//! sites, wrapping geoms, spatial and fixed tendons, and muscle actuators with MuJoCo's gain,
//! bias and dynamics parameters.
//!
//! The subset read is what MyoSuite's MyoArm uses (`src/attributes.rs` lists the attributes
//! of each element): default classes and `childclass`, `<frame>`, `compiler angle`,
//! `eulerseq`, `inertiafromgeom` (primitive geoms and binary STL meshes with MuJoCo's default
//! "legacy" mesh inertia), `<option timestep gravity integrator>`. Display-only and contact
//! elements (`<visual>`, textures, materials, cameras, lights, `<contact>`), memory sizes
//! (`<size>`) and stored states (`<keyframe>`) are skipped, as are inactive `<weld>`
//! equalities.
//! Anything else, and broken XML, is an [`MjcfError`] naming the element and its line.
//!
//! Bodies welded to the world (no joint between them and it) never move: they become part of
//! ground, their sites and geoms placed in ground, their mass unread. Every other body keeps
//! MuJoCo's frame (its joint's child frame is the identity), so MuJoCo's body, joint, site and
//! tendon order is the model's order. [`TendonPaths`] evaluates the tendons' lengths and
//! Jacobians (MuJoCo's `ten_length` and `ten_J`).

#![warn(missing_docs)]

mod actuators;
mod attributes;
mod bodies;
mod error;
mod inertia;
mod json;
mod mesh;
mod orientation;
mod paths;
mod summary;
mod tendons;
mod types;
mod xml;

pub use error::MjcfError;
pub use json::{embedded, EMBEDDED, MYOARM_JSON};
pub use paths::{TendonPaths, TendonState};
pub use sinew_path::mujoco_wrap::WrapKind;
pub use summary::MjcfSummary;
pub use types::{Integrator, JointProperties, MjcfModel, MuscleActuator, MuscleParameters, Site, SpatialElement, Tendon, TendonPath, WrapGeom};

use roxmltree::Document;
use sinew_model::{Model, Provenance, FORMAT_VERSION};
use std::path::Path;
use xml::{elements, Defaults, Element, Reader};

/// Reads and imports an MJCF file; meshes are looked up beside it (`compiler meshdir`).
pub fn import_file(path: impl AsRef<Path>) -> Result<MjcfModel, MjcfError> {
    let path = path.as_ref();
    let file = path.display().to_string();
    let text = std::fs::read_to_string(path).map_err(|e| MjcfError::file(&file, e.to_string()))?;
    let base = path.parent().unwrap_or(Path::new("."));
    let source = path.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default();
    import_str(&text, &file, base, &source)
}

/// Imports MJCF text; `file` names it in errors, `base` is the directory meshes are found
/// from, `source` the file name recorded in the model's provenance.
pub fn import_str(text: &str, file: &str, base: &Path, source: &str) -> Result<MjcfModel, MjcfError> {
    let doc = Document::parse(text).map_err(|e| {
        let pos = e.pos();
        MjcfError { file: file.to_string(), element: String::new(), line: Some(pos.row), message: format!("broken XML: {e}") }
    })?;
    let reader = Reader { file, doc: &doc };
    let root = doc.root_element();
    if root.tag_name().name() != "mujoco" {
        return Err(reader.error(root, "the root element is not <mujoco>"));
    }
    reader.check_attributes(root, &["model"])?;
    reader.check_children(
        root,
        &["compiler", "option", "size", "statistic", "keyframe", "visual", "default", "asset", "worldbody", "contact", "tendon", "equality", "actuator"],
    )?;
    let defaults = Defaults::read(&reader, root, &attributes::for_default)?;
    let child = |tag: &'static str| elements(root).filter(move |c| c.tag_name().name() == tag);
    let compiler_node = child("compiler").next().unwrap_or(root);
    let compiler = bodies::Compiler::read(&Element::main(&reader, &defaults, compiler_node, "compiler"), base)?;
    let (timestep, gravity, integrator) = match child("option").next() {
        Some(node) => types::read_option(&Element::main(&reader, &defaults, node, "option"))?,
        None => (0.002, [0.0, 0.0, -9.81], Integrator::Euler),
    };
    let meshes = mesh::MeshAssets::read(&reader, &defaults, child("asset"), &compiler)?;
    let worldbodies: Vec<_> = child("worldbody").collect();
    let mut tree = bodies::Tree::default();
    for world in &worldbodies {
        tree.read_world(&reader, &defaults, &compiler, &meshes, *world)?;
    }
    let couplings = bodies::read_equalities(&reader, &defaults, &mut tree, child("equality"))?;
    let (tendons, wrap_geoms) = tendons::read(&reader, &defaults, &tree, child("tendon"))?;
    let muscles = actuators::read(&reader, &defaults, &tendons, child("actuator"))?;
    let model = Model {
        format_version: FORMAT_VERSION,
        name: root.attribute("model").unwrap_or("mjcf").to_string(),
        provenance: Provenance { source_file: source.to_string(), credits: String::new(), publications: String::new() },
        gravity,
        bodies: tree.bodies,
        joints: tree.joints,
        coordinates: tree.coordinates,
        couplings,
        wrap_surfaces: Vec::new(),
        muscles: Vec::new(),
        coordinate_limit_forces: Vec::new(),
        ligaments: Vec::new(),
        markers: Vec::new(),
    };
    model.validate().map_err(|e| MjcfError::file(file, format!("the imported model is inconsistent: {e}")))?;
    Ok(MjcfModel { model, joints: tree.joint_properties, sites: tree.sites, wrap_geoms, tendons, muscles, timestep, integrator })
}
