//! `<tendon>`: spatial tendons (sites, wrapping geoms with side sites) and fixed tendons
//! (linear in joint positions).

use crate::attributes;
use crate::bodies::Tree;
use crate::types::{SpatialElement, Tendon, TendonPath, WrapGeom};
use crate::xml::{elements, Defaults, Element, Reader, Result};
use roxmltree::Node;
use sinew_path::mujoco_wrap::WrapKind;

/// The tendons in order, and the geoms they wrap over.
pub(crate) fn read<'n, 'input>(
    reader: &Reader<'_, 'input>,
    defaults: &Defaults<'n, 'input>,
    tree: &Tree,
    sections: impl Iterator<Item = Node<'n, 'input>>,
) -> Result<(Vec<Tendon>, Vec<WrapGeom>)> {
    let mut tendons: Vec<Tendon> = Vec::new();
    let mut geoms: Vec<WrapGeom> = Vec::new();
    for section in sections {
        reader.check_attributes(section, &[])?;
        reader.check_children(section, &["spatial", "fixed"])?;
        for node in elements(section) {
            reader.check_attributes(node, attributes::TENDON)?;
            let class = node.attribute("class").unwrap_or("main").to_string();
            if !defaults.has(&class) {
                return Err(reader.error(node, format!("default class {class} is not defined")));
            }
            let element = Element { reader, defaults, node, class, kind: "tendon" };
            let name = reader.name(node)?;
            if tendons.iter().any(|t| t.name == name) {
                return Err(element.error(format!("tendon name {name} is taken")));
            }
            let path = if node.tag_name().name() == "spatial" { spatial(reader, tree, node, &mut geoms)? } else { fixed(reader, tree, node)? };
            let range = element.array("range", [0.0, 0.0])?;
            let limited = match element.keyword("limited", &["true", "false", "auto"], "auto")? {
                "true" => true,
                "false" => false,
                _ => element.has("range"),
            };
            let spring_length = match element.numbers("springlength")? {
                None => [-1.0, -1.0],
                Some(v) if v.len() == 1 => [v[0], v[0]],
                Some(v) if v.len() == 2 => [v[0], v[1]],
                Some(v) => return Err(element.error(format!("springlength needs 1 or 2 numbers, has {}", v.len()))),
            };
            tendons.push(Tendon {
                name,
                path,
                stiffness: element.number("stiffness", 0.0)?,
                damping: element.number("damping", 0.0)?,
                spring_length,
                limited,
                range,
                friction_loss: element.number("frictionloss", 0.0)?,
            });
        }
    }
    Ok((tendons, geoms))
}

/// A spatial tendon's elements: it starts and ends at sites, and a geom sits between two sites.
fn spatial(reader: &Reader, tree: &Tree, node: Node, geoms: &mut Vec<WrapGeom>) -> Result<TendonPath> {
    let mut path = Vec::new();
    let site = |element: Node, attribute: &str| -> Result<usize> {
        let name = element.attribute(attribute).ok_or_else(|| reader.error(element, format!("<{}> needs {attribute}", element.tag_name().name())))?;
        tree.site_index.get(name).copied().ok_or_else(|| reader.error(element, format!("site {name} is not defined")))
    };
    for child in elements(node) {
        match child.tag_name().name() {
            "site" => {
                reader.check_attributes(child, &["site"])?;
                path.push(SpatialElement::Site(site(child, "site")?));
            }
            "geom" => {
                reader.check_attributes(child, &["geom", "sidesite"])?;
                let name = child.attribute("geom").ok_or_else(|| reader.error(child, "<geom> needs geom"))?;
                let record = tree.geoms.get(name).ok_or_else(|| reader.error(child, format!("geom {name} is not defined")))?;
                let kind = match record.kind {
                    "sphere" => WrapKind::Sphere,
                    "cylinder" => WrapKind::Cylinder,
                    other => {
                        return Err(reader.error(child, format!("geom {name} is a {other} (line {}); tendons wrap over spheres and cylinders", record.line)))
                    }
                };
                let index = match geoms.iter().position(|g| g.name == name) {
                    Some(i) => i,
                    None => {
                        geoms.push(WrapGeom { name: name.to_string(), body: record.body, placement: record.placement, kind, radius: record.size[0] });
                        geoms.len() - 1
                    }
                };
                let side_site = if child.attribute("sidesite").is_some() { Some(site(child, "sidesite")?) } else { None };
                path.push(SpatialElement::Geom { geom: index, side_site });
            }
            other => return Err(reader.error(child, format!("<{other}> in a spatial tendon is outside the supported subset"))),
        }
    }
    let is_site = |e: Option<&SpatialElement>| matches!(e, Some(SpatialElement::Site(_)));
    if path.len() < 2 || !is_site(path.first()) || !is_site(path.last()) {
        return Err(reader.error(node, "a spatial tendon needs at least two sites, and starts and ends at a site"));
    }
    for (i, e) in path.iter().enumerate() {
        if matches!(e, SpatialElement::Geom { .. }) && !(is_site(path.get(i - 1)) && is_site(path.get(i + 1))) {
            return Err(reader.error(node, "a wrapping geom needs a site on each side"));
        }
    }
    Ok(TendonPath::Spatial(path))
}

/// A fixed tendon's `(coordinate, coef)` pairs.
fn fixed(reader: &Reader, tree: &Tree, node: Node) -> Result<TendonPath> {
    let mut terms = Vec::new();
    for child in elements(node) {
        if child.tag_name().name() != "joint" {
            return Err(reader.error(child, format!("<{}> in a fixed tendon is outside the supported subset", child.tag_name().name())));
        }
        reader.check_attributes(child, &["joint", "coef"])?;
        let name = child.attribute("joint").ok_or_else(|| reader.error(child, "<joint> needs joint"))?;
        let coordinate = tree.coordinate(name).ok_or_else(|| reader.error(child, format!("joint {name} is not defined")))?;
        let coef = child.attribute("coef").ok_or_else(|| reader.error(child, "<joint> needs coef"))?;
        let coef: f64 =
            coef.trim().parse().ok().filter(|c: &f64| c.is_finite()).ok_or_else(|| reader.error(child, format!("coef=\"{coef}\" is not a finite number")))?;
        terms.push((coordinate, coef));
    }
    if terms.is_empty() {
        return Err(reader.error(node, "a fixed tendon needs a joint"));
    }
    Ok(TendonPath::Fixed(terms))
}
