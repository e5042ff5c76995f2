//! The kinematic tree: `<worldbody>`'s bodies, frames, joints, inertials, geoms and sites, and
//! `<equality>`'s joint couplings.

use crate::attributes;
use crate::inertia::{self, MassProperties};
use crate::mesh::MeshAssets;
use crate::orientation::{placement, read_pose};
use crate::types::{JointProperties, Site};
use crate::xml::{elements, Defaults, Element, Reader, Result};
use nalgebra::{Isometry3, Vector3};
use roxmltree::Node;
use sinew_model::{AxisMotion, Body, Coordinate, CoordinateKind, Coupling, Function, Joint, Placement, TransformAxis, GROUND};
use std::collections::HashMap;
use std::path::{Path, PathBuf};

/// `inertiafromgeom`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum InertiaFromGeom {
    /// Only for bodies without `<inertial>` (MuJoCo's default).
    Auto,
    /// Always.
    Always,
    /// Never.
    Never,
}

/// `<compiler>` settings.
pub(crate) struct Compiler {
    /// `angle="degree"` (MuJoCo's default) or `"radian"`.
    pub degrees: bool,
    pub euler_sequence: [u8; 3],
    pub inertia_from_geom: InertiaFromGeom,
    pub inertia_groups: [f64; 2],
    /// `boundmass` and `boundinertia`: lower bounds on every moving body's mass and principal
    /// moments (0: none).
    pub bounds: [f64; 2],
    pub mesh_dir: PathBuf,
}

impl Compiler {
    /// Reads `<compiler>` (`element` is the root when there is none: then only defaults).
    pub fn read(element: &Element, base: &Path) -> Result<Compiler> {
        let present = element.node.tag_name().name() == "compiler";
        if present {
            element.reader.check_attributes(element.node, attributes::COMPILER)?;
            element.reader.check_children(element.node, &[])?;
        }
        let get = |name: &str| if present { element.text(name) } else { None };
        let degrees = match get("angle").unwrap_or("degree") {
            "degree" => true,
            "radian" => false,
            other => return Err(element.error(format!("angle=\"{other}\" is neither degree nor radian"))),
        };
        let sequence = get("eulerseq").unwrap_or("xyz");
        let euler_sequence: [u8; 3] = match <[u8; 3]>::try_from(sequence.as_bytes()) {
            Ok(s) if s.iter().all(|c| b"xyzXYZ".contains(c)) => s,
            _ => return Err(element.error(format!("eulerseq=\"{sequence}\" is not three of x, y, z, X, Y, Z"))),
        };
        let inertia_from_geom = match get("inertiafromgeom").unwrap_or("auto") {
            "auto" => InertiaFromGeom::Auto,
            "true" => InertiaFromGeom::Always,
            "false" => InertiaFromGeom::Never,
            other => return Err(element.error(format!("inertiafromgeom=\"{other}\" is not auto, true or false"))),
        };
        let inertia_groups = if present { element.array("inertiagrouprange", [0.0, 5.0])? } else { [0.0, 5.0] };
        if get("autolimits").is_some_and(|v| v != "true") {
            return Err(element.error("autolimits=\"false\" is outside the supported subset"));
        }
        let asset_dir = get("assetdir").unwrap_or("");
        let mesh_dir = base.join(get("meshdir").unwrap_or(asset_dir));
        let bounds = if present { [element.number("boundmass", 0.0)?, element.number("boundinertia", 0.0)?] } else { [0.0; 2] };
        Ok(Compiler { degrees, euler_sequence, inertia_from_geom, inertia_groups, bounds, mesh_dir })
    }

    /// An angle in the file's unit, in radians.
    pub fn angle(&self, value: f64) -> f64 {
        if self.degrees {
            value.to_radians()
        } else {
            value
        }
    }
}

/// A geom as the importer keeps it: for tendons to wrap over, and for inertia.
#[derive(Clone, Debug)]
pub(crate) struct GeomRecord {
    pub body: Option<usize>,
    pub placement: Isometry3<f64>,
    pub kind: &'static str,
    pub size: [f64; 3],
    /// The element's line, for errors.
    pub line: u32,
}

/// The tree being built, in MuJoCo's order.
#[derive(Default)]
pub(crate) struct Tree {
    pub bodies: Vec<Body>,
    pub joints: Vec<Joint>,
    pub coordinates: Vec<Coordinate>,
    pub joint_properties: Vec<JointProperties>,
    pub sites: Vec<Site>,
    pub site_index: HashMap<String, usize>,
    pub geoms: HashMap<String, GeomRecord>,
    /// For each body whose mass comes from its geoms: the mass of each geom that counts, in
    /// the body frame (`None`: the body's `<inertial>` gives it, its geoms are not read for it).
    geom_masses: Vec<Option<Vec<MassProperties>>>,
}

/// The context of one walk: reader, defaults, compiler and meshes.
struct Walk<'r, 'a, 'n, 'input> {
    reader: &'r Reader<'a, 'input>,
    defaults: &'r Defaults<'n, 'input>,
    compiler: &'r Compiler,
    meshes: &'r MeshAssets,
}

impl<'n, 'input> Walk<'_, '_, 'n, 'input> {
    fn element(&self, node: Node<'n, 'input>, kind: &'static str, childclass: &str) -> Result<Element<'_, '_, 'n, 'input>> {
        let class = node.attribute("class").unwrap_or(childclass).to_string();
        if !self.defaults.has(&class) {
            return Err(self.reader.error(node, format!("default class {class} is not defined")));
        }
        Ok(Element { reader: self.reader, defaults: self.defaults, node, class, kind })
    }
}

impl Tree {
    /// Reads one `<worldbody>`.
    pub fn read_world<'n, 'input>(
        &mut self,
        reader: &Reader<'_, 'input>,
        defaults: &Defaults<'n, 'input>,
        compiler: &Compiler,
        meshes: &MeshAssets,
        world: Node<'n, 'input>,
    ) -> Result<()> {
        reader.check_attributes(world, &[])?;
        let walk = Walk { reader, defaults, compiler, meshes };
        self.read_children(&walk, world, None, Isometry3::identity(), "main")
    }

    /// The children of a body, frame or the world: `owner` is the moving body they are on
    /// (`None`: ground) and `offset` this element's frame in the owner's frame.
    fn read_children<'n, 'input>(
        &mut self,
        walk: &Walk<'_, '_, 'n, 'input>,
        node: Node<'n, 'input>,
        owner: Option<usize>,
        offset: Isometry3<f64>,
        childclass: &str,
    ) -> Result<()> {
        for child in elements(node) {
            match child.tag_name().name() {
                "body" => self.read_body(walk, child, owner, offset, childclass)?,
                "frame" => {
                    walk.reader.check_attributes(child, attributes::FRAME)?;
                    let class = child.attribute("childclass").unwrap_or(childclass);
                    let frame = walk.element(child, "frame", class)?;
                    let pose = offset * read_pose(&frame, walk.compiler)?;
                    self.read_children(walk, child, owner, pose, class)?;
                }
                "geom" => self.read_geom(walk, walk.element(child, "geom", childclass)?, owner, &offset)?,
                "site" => {
                    let site = walk.element(child, "site", childclass)?;
                    walk.reader.check_attributes(child, attributes::SITE)?;
                    let position = (offset * read_pose(&site, walk.compiler)?).translation.vector;
                    let name = child.attribute("name").unwrap_or("").to_string();
                    if !name.is_empty() && self.site_index.insert(name.clone(), self.sites.len()).is_some() {
                        return Err(walk.reader.error(child, format!("site {name} is defined twice")));
                    }
                    self.sites.push(Site { name, body: owner, position: [position.x, position.y, position.z] });
                }
                "joint" | "inertial" if node.tag_name().name() == "body" => {}
                "camera" | "light" => {}
                other => return Err(walk.reader.error(child, format!("<{other}> in <{}> is outside the supported subset", node.tag_name().name()))),
            }
        }
        Ok(())
    }

    fn read_body<'n, 'input>(
        &mut self,
        walk: &Walk<'_, '_, 'n, 'input>,
        node: Node<'n, 'input>,
        owner: Option<usize>,
        offset: Isometry3<f64>,
        childclass: &str,
    ) -> Result<()> {
        walk.reader.check_attributes(node, attributes::BODY)?;
        let class = node.attribute("childclass").unwrap_or(childclass).to_string();
        let body = walk.element(node, "body", &class)?;
        let local = offset * read_pose(&body, walk.compiler)?;
        let joint_nodes: Vec<_> = elements(node).filter(|c| c.tag_name().name() == "joint").collect();
        if owner.is_none() && joint_nodes.is_empty() {
            // Welded to the world: part of ground.
            return self.read_children(walk, node, None, local, &class);
        }
        let name = walk.reader.name(node)?;
        if name == GROUND || self.bodies.iter().any(|b| b.name == name) {
            return Err(walk.reader.error(node, format!("body name {name} is taken")));
        }
        let index = self.bodies.len();
        let mut axes = Vec::new();
        let mut coordinates = Vec::new();
        for joint in &joint_nodes {
            let joint = walk.element(*joint, "joint", &class)?;
            let axis = self.read_joint(walk, &joint, &name, axes.iter().any(|a: &TransformAxis| a.motion == AxisMotion::Rotation))?;
            coordinates.extend(axis.coordinate.clone());
            axes.push(axis);
        }
        let parent = owner.map(|i| self.bodies[i].name.clone()).unwrap_or_else(|| GROUND.to_string());
        self.joints.push(Joint {
            name: name.clone(),
            parent,
            child: name.clone(),
            parent_frame: placement(&local),
            child_frame: Placement::default(),
            coordinates,
            axes,
        });
        self.bodies.push(Body { name: name.clone(), mass: 0.0, mass_center: [0.0; 3], inertia: [0.0; 6], meshes: Vec::new() });
        let inertial_nodes: Vec<_> = elements(node).filter(|c| c.tag_name().name() == "inertial").collect();
        let explicit = match inertial_nodes.as_slice() {
            [] => None,
            [one] => {
                walk.reader.check_attributes(*one, attributes::INERTIAL)?;
                let element = walk.element(*one, "inertial", &class)?;
                Some(inertia::read_inertial(&element, &read_pose(&element, walk.compiler)?)?)
            }
            [_, second, ..] => return Err(walk.reader.error(*second, "a body has one <inertial> at most")),
        };
        let from_geoms = match walk.compiler.inertia_from_geom {
            InertiaFromGeom::Always => true,
            InertiaFromGeom::Auto => explicit.is_none(),
            InertiaFromGeom::Never => false,
        };
        self.geom_masses.push(from_geoms.then(Vec::new));
        self.read_children(walk, node, Some(index), Isometry3::identity(), &class)?;
        let properties = match &self.geom_masses[index] {
            Some(parts) => MassProperties::combined(parts),
            None => explicit.unwrap_or(MassProperties::zero()),
        }
        .bounded(walk.compiler.bounds);
        let b = &mut self.bodies[index];
        b.mass = properties.mass;
        b.mass_center = [properties.centre.x, properties.centre.y, properties.centre.z];
        b.inertia = properties.inertia_entries();
        Ok(())
    }

    /// A hinge or slide: its coordinate and properties are recorded, its motion returned.
    fn read_joint(&mut self, walk: &Walk, joint: &Element, body: &str, after_rotation: bool) -> Result<TransformAxis> {
        walk.reader.check_attributes(joint.node, attributes::JOINT)?;
        let name = walk.reader.name(joint.node)?;
        if self.coordinates.iter().any(|c| c.name == name) {
            return Err(joint.error(format!("joint name {name} is taken")));
        }
        let hinge = joint.keyword("type", &["hinge", "slide"], "hinge")? == "hinge";
        if !hinge && after_rotation {
            return Err(joint.error("a slide after a hinge in the same body is outside the supported subset"));
        }
        if joint.array("pos", [0.0; 3])? != [0.0; 3] {
            return Err(joint.error("a joint pos other than the body origin is outside the supported subset"));
        }
        let convert = |v: f64| if hinge { walk.compiler.angle(v) } else { v };
        if joint.number("ref", 0.0)? != 0.0 {
            return Err(joint.error("a nonzero ref (qpos0) is outside the supported subset"));
        }
        let axis = Vector3::from(joint.array("axis", [0.0, 0.0, 1.0])?);
        if axis.norm() < 1e-15 {
            return Err(joint.error("axis is zero"));
        }
        let axis = axis.normalize();
        let range = joint.array("range", [0.0, 0.0])?.map(convert);
        let limited = match joint.keyword("limited", &["true", "false", "auto"], "auto")? {
            "true" => true,
            "false" => false,
            _ => joint.has("range"),
        };
        if limited && range[0] >= range[1] {
            return Err(joint.error(format!("range [{}, {}] is empty", range[0], range[1])));
        }
        let nominal = if hinge { std::f64::consts::PI } else { 1.0 };
        self.coordinates.push(Coordinate {
            name: name.clone(),
            joint: body.to_string(),
            kind: if hinge { CoordinateKind::Rotational } else { CoordinateKind::Translational },
            range: if limited { range } else { [-nominal, nominal] },
            default_value: 0.0,
            default_speed: 0.0,
            clamped: limited,
            locked: false,
        });
        self.joint_properties.push(JointProperties {
            name: name.clone(),
            armature: joint.number("armature", 0.0)?,
            damping: joint.number("damping", 0.0)?,
            stiffness: joint.number("stiffness", 0.0)?,
            spring_reference: convert(joint.number("springref", 0.0)?),
            friction_loss: joint.number("frictionloss", 0.0)?,
            limited,
            limit_solref: joint.prefix("solreflimit", [0.02, 1.0])?,
            limit_solimp: joint.prefix("solimplimit", [0.9, 0.95, 0.001, 0.5, 2.0])?,
            margin: joint.number("margin", 0.0)?,
        });
        Ok(TransformAxis {
            motion: if hinge { AxisMotion::Rotation } else { AxisMotion::Translation },
            axis: [axis.x, axis.y, axis.z],
            coordinate: Some(name),
            function: Function::identity(),
        })
    }

    fn read_geom(&mut self, walk: &Walk, geom: Element, owner: Option<usize>, offset: &Isometry3<f64>) -> Result<()> {
        walk.reader.check_attributes(geom.node, attributes::GEOM)?;
        let kind = geom.keyword("type", &["plane", "sphere", "capsule", "ellipsoid", "cylinder", "box", "mesh"], "sphere")?;
        let size = geom.prefix("size", [0.0; 3])?;
        let pose = offset * read_pose(&geom, walk.compiler)?;
        let line = walk.reader.doc.text_pos_at(geom.node.range().start).row;
        if let Some(name) = geom.node.attribute("name") {
            if self.geoms.insert(name.to_string(), GeomRecord { body: owner, placement: pose, kind, size, line }).is_some() {
                return Err(geom.error(format!("geom {name} is defined twice")));
            }
        }
        let Some(body) = owner else { return Ok(()) };
        if self.geom_masses[body].is_none() {
            return Ok(());
        }
        let group = geom.number("group", 0.0)?;
        let [low, high] = walk.compiler.inertia_groups;
        let given_mass = geom.numbers("mass")?.map(|m| m.first().copied().unwrap_or(0.0));
        if group < low || group > high || given_mass.is_some_and(|m| m <= 1e-14) {
            return Ok(());
        }
        let density = geom.number("density", 1000.0)?;
        let (volume, unit) = if kind == "mesh" {
            let mesh = geom.text("mesh").ok_or_else(|| geom.error("a mesh geom needs a mesh"))?;
            let asset = walk.meshes.meshes.get(mesh).ok_or_else(|| geom.error(format!("mesh {mesh} is not defined")))?;
            asset.unit_density_properties(walk.reader.file)?
        } else {
            let (volume, per_mass) =
                inertia::primitive(kind, &size).ok_or_else(|| geom.error(format!("a {kind} geom cannot give a moving body its inertia")))?;
            (volume, MassProperties { mass: volume, centre: Vector3::zeros(), inertia: per_mass * volume })
        };
        let mass = given_mass.unwrap_or(density * volume);
        if mass <= 1e-14 {
            return Ok(());
        }
        let scaled = MassProperties { mass, centre: unit.centre, inertia: unit.inertia * (mass / unit.mass) };
        if let Some(parts) = &mut self.geom_masses[body] {
            parts.push(scaled.transformed(&pose));
        }
        Ok(())
    }

    /// The coordinate index of the joint `name`.
    pub fn coordinate(&self, name: &str) -> Option<usize> {
        self.coordinates.iter().position(|c| c.name == name)
    }
}

/// `<equality>`'s `<joint>` elements: `joint1 = c0 + c1·joint2 + … + c4·joint2⁴` (MuJoCo's
/// polynomial with both joints' `qpos0` zero, as the importer requires) becomes a coupling;
/// without `joint2`, `joint1 = c0` locks the coordinate at `c0` (its default value).
pub(crate) fn read_equalities<'n, 'input>(
    reader: &Reader<'_, 'input>,
    defaults: &Defaults<'n, 'input>,
    tree: &mut Tree,
    sections: impl Iterator<Item = Node<'n, 'input>>,
) -> Result<Vec<Coupling>> {
    let mut couplings = Vec::new();
    for section in sections {
        reader.check_attributes(section, &[])?;
        reader.check_children(section, &["joint", "weld"])?;
        for node in elements(section) {
            if node.tag_name().name() == "weld" {
                reader.check_attributes(node, attributes::EQUALITY_WELD)?;
                if node.attribute("active") != Some("false") {
                    return Err(reader.error(node, "an active <weld> is outside the supported subset"));
                }
                continue;
            }
            reader.check_attributes(node, attributes::EQUALITY_JOINT)?;
            let class = node.attribute("class").unwrap_or("main").to_string();
            if !defaults.has(&class) {
                return Err(reader.error(node, format!("default class {class} is not defined")));
            }
            let element = Element { reader, defaults, node, class, kind: "equality" };
            if !element.boolean("active", true)? {
                continue;
            }
            let joint = |attribute: &str| -> Result<String> {
                let name = node
                    .attribute(attribute)
                    .ok_or_else(|| reader.error(node, format!("a joint equality without {attribute} is outside the supported subset")))?;
                tree.coordinate(name).map(|_| name.to_string()).ok_or_else(|| reader.error(node, format!("{attribute} {name} is not a joint")))
            };
            let dependent = joint("joint1")?;
            let c = element.prefix("polycoef", [0.0, 1.0, 0.0, 0.0, 0.0])?;
            if node.attribute("joint2").is_none() {
                let index = tree.coordinate(&dependent).expect("joint1 was found above");
                let coordinate = &mut tree.coordinates[index];
                coordinate.locked = true;
                coordinate.default_value = c[0];
                continue;
            }
            let independent = joint("joint2")?;
            let name = node.attribute("name").map(str::to_string).unwrap_or_else(|| format!("{dependent}_equality"));
            couplings.push(Coupling {
                name,
                dependent,
                independent,
                scale: 1.0,
                function: Function::Polynomial { coefficients: c.iter().rev().copied().collect() },
            });
        }
    }
    Ok(couplings)
}
