//! Mesh assets and MuJoCo's default ("legacy") mesh inertia, read only for bodies whose mass
//! comes from their geoms. Binary STL only.
//!
//! MuJoCo's legacy inertia: with `c_f` the area-weighted centroid of the faces, each face
//! `(D, E, F)` (area `A`, unit normal `n`, centroid `c`) spans a pyramid of volume
//! `|n·(c − c_f)| A / 3` with its apex at `c_f` (absolute values: a mesh that is not closed or
//! not star-shaped still gets a positive volume); the centre of mass `g` is the pyramids'
//! volume-weighted `¾ c + ¼ c_f`; then, about `g`, each face's pyramid (apex `g`, volume
//! `V = |n·(c − g)| A / 3`) adds `V/20 · (2 Σ D_a D_b + D_a E_b + D_b E_a + D_a F_b + D_b F_a +
//! E_a F_b + E_b F_a)` to the second moments `P_ab`, the volume is their sum, and the inertia
//! per unit density is `P_yy + P_zz, …, −P_xy, …`.

use crate::bodies::Compiler;
use crate::inertia::MassProperties;
use crate::xml::{elements, Defaults, Element, Reader, Result};
use crate::MjcfError;
use nalgebra::{Matrix3, Vector3};
use roxmltree::Node;
use std::collections::HashMap;
use std::path::PathBuf;

/// A mesh asset: where its file is and how it is scaled.
#[derive(Clone, Debug)]
pub(crate) struct MeshAsset {
    pub path: PathBuf,
    pub scale: [f64; 3],
    /// The `<mesh>` element's line, for errors.
    pub line: u32,
}

/// The meshes of `<asset>`, by name.
pub(crate) struct MeshAssets {
    pub meshes: HashMap<String, MeshAsset>,
}

impl MeshAssets {
    /// Reads every `<asset>`: meshes are recorded, textures and materials skipped.
    pub fn read<'n, 'input>(
        reader: &Reader<'_, 'input>,
        defaults: &Defaults<'n, 'input>,
        assets: impl Iterator<Item = Node<'n, 'input>>,
        compiler: &Compiler,
    ) -> Result<MeshAssets> {
        let mut meshes = HashMap::new();
        for asset in assets {
            reader.check_attributes(asset, &[])?;
            reader.check_children(asset, &["mesh", "texture", "material"])?;
            for node in elements(asset).filter(|n| n.tag_name().name() == "mesh") {
                reader.check_attributes(node, crate::attributes::MESH)?;
                let class = node.attribute("class").unwrap_or("main").to_string();
                if !defaults.has(&class) {
                    return Err(reader.error(node, format!("default class {class} is not defined")));
                }
                let element = Element { reader, defaults, node, class, kind: "mesh" };
                element.keyword("inertia", &["legacy"], "legacy")?;
                let file = element.text("file").ok_or_else(|| element.error("a mesh needs a file"))?;
                let name = match node.attribute("name") {
                    Some(n) => n.to_string(),
                    None => std::path::Path::new(file).file_stem().map(|s| s.to_string_lossy().into_owned()).unwrap_or_default(),
                };
                let scale = element.array("scale", [1.0; 3])?;
                let line = reader.doc.text_pos_at(node.range().start).row;
                meshes.insert(name, MeshAsset { path: compiler.mesh_dir.join(file), scale, line });
            }
        }
        Ok(MeshAssets { meshes })
    }
}

impl MeshAsset {
    /// The mesh's volume and its legacy inertia per unit density about its centre of mass,
    /// in the mesh's frame (mass 1 means density 1).
    pub fn unit_density_properties(&self, file: &str) -> std::result::Result<(f64, MassProperties), MjcfError> {
        let located = |message: String| MjcfError { file: file.to_string(), element: "mesh".to_string(), line: Some(self.line), message };
        let bytes = std::fs::read(&self.path).map_err(|e| located(format!("{}: {e}", self.path.display())))?;
        let triangles = read_binary_stl(&bytes).ok_or_else(|| located(format!("{} is not a binary STL file", self.path.display())))?;
        let scale = Vector3::from(self.scale);
        let triangles: Vec<[Vector3<f64>; 3]> = triangles.iter().map(|t| t.map(|v| v.component_mul(&scale))).collect();
        let (volume, properties) = legacy_inertia(&triangles);
        if volume < 1e-15 {
            return Err(located(format!("{}: the mesh's volume is too small", self.path.display())));
        }
        Ok((volume, properties))
    }
}

/// The triangles of a binary STL file (vertices widened from `f32`), or `None`.
fn read_binary_stl(bytes: &[u8]) -> Option<Vec<[Vector3<f64>; 3]>> {
    let count = u32::from_le_bytes(bytes.get(80..84)?.try_into().ok()?) as usize;
    if bytes.len() != 84 + 50 * count {
        return None;
    }
    let float = |at: usize| f32::from_le_bytes([bytes[at], bytes[at + 1], bytes[at + 2], bytes[at + 3]]) as f64;
    Some(
        (0..count)
            .map(|t| {
                let start = 84 + 50 * t + 12;
                [0, 1, 2].map(|v| {
                    let at = start + 12 * v;
                    Vector3::new(float(at), float(at + 4), float(at + 8))
                })
            })
            .collect(),
    )
}

/// Area, unit normal (zero for a degenerate face) and centroid of a triangle.
fn face(t: &[Vector3<f64>; 3]) -> (f64, Vector3<f64>, Vector3<f64>) {
    let cross = (t[1] - t[0]).cross(&(t[2] - t[0]));
    let length = cross.norm();
    let centroid = (t[0] + t[1] + t[2]) / 3.0;
    if length < 1e-15 {
        return (0.0, cross, centroid);
    }
    (0.5 * length, cross / length, centroid)
}

/// MuJoCo's legacy mesh volume and inertia (module docs), per unit density.
fn legacy_inertia(triangles: &[[Vector3<f64>; 3]]) -> (f64, MassProperties) {
    let (mut area_sum, mut weighted) = (0.0, Vector3::zeros());
    for t in triangles {
        let (area, _, centroid) = face(t);
        area_sum += area;
        weighted += centroid * area;
    }
    let face_centre = if area_sum >= 1e-15 { weighted / area_sum } else { weighted };
    let (mut volume, mut moment) = (0.0, Vector3::zeros());
    for t in triangles {
        let (area, normal, centroid) = face(t);
        let v = ((centroid - face_centre).dot(&normal) * area / 3.0).abs();
        volume += v;
        moment += (centroid * 0.75 + face_centre * 0.25) * v;
    }
    let centre = if volume >= 1e-15 { moment / volume } else { moment };
    let mut p = Matrix3::<f64>::zeros();
    let mut total = 0.0;
    for t in triangles {
        let [d, e, f] = t.map(|v| v - centre);
        let (area, normal, centroid) = face(&[d, e, f]);
        let v = (centroid.dot(&normal) * area / 3.0).abs();
        total += v;
        for a in 0..3 {
            for b in a..3 {
                let s = 2.0 * (d[a] * d[b] + e[a] * e[b] + f[a] * f[b]) + d[a] * e[b] + d[b] * e[a] + d[a] * f[b] + d[b] * f[a] + e[a] * f[b] + e[b] * f[a];
                p[(a, b)] += v / 20.0 * s;
            }
        }
    }
    let inertia = Matrix3::new(
        p[(1, 1)] + p[(2, 2)],
        -p[(0, 1)],
        -p[(0, 2)],
        -p[(0, 1)],
        p[(0, 0)] + p[(2, 2)],
        -p[(1, 2)],
        -p[(0, 2)],
        -p[(1, 2)],
        p[(0, 0)] + p[(1, 1)],
    );
    (total, MassProperties { mass: total, centre, inertia })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The 12 outward triangles of the box `[0, a] × [0, b] × [0, c]`.
    fn cuboid(a: f64, b: f64, c: f64) -> Vec<[Vector3<f64>; 3]> {
        let v = |x: f64, y: f64, z: f64| Vector3::new(x * a, y * b, z * c);
        let quads = [
            [v(0., 0., 0.), v(0., 1., 0.), v(1., 1., 0.), v(1., 0., 0.)],
            [v(0., 0., 1.), v(1., 0., 1.), v(1., 1., 1.), v(0., 1., 1.)],
            [v(0., 0., 0.), v(1., 0., 0.), v(1., 0., 1.), v(0., 0., 1.)],
            [v(0., 1., 0.), v(0., 1., 1.), v(1., 1., 1.), v(1., 1., 0.)],
            [v(0., 0., 0.), v(0., 0., 1.), v(0., 1., 1.), v(0., 1., 0.)],
            [v(1., 0., 0.), v(1., 1., 0.), v(1., 1., 1.), v(1., 0., 1.)],
        ];
        quads.iter().flat_map(|q| [[q[0], q[1], q[2]], [q[0], q[2], q[3]]]).collect()
    }

    #[test]
    fn a_closed_convex_mesh_gets_the_solids_volume_centre_and_inertia() {
        let (a, b, c) = (0.3, 0.5, 0.7);
        let (volume, p) = legacy_inertia(&cuboid(a, b, c));
        let v = a * b * c;
        assert!((volume - v).abs() < 1e-15);
        assert!((p.centre - Vector3::new(a, b, c) / 2.0).norm() < 1e-15);
        let expected = Matrix3::from_diagonal(&Vector3::new(b * b + c * c, a * a + c * c, a * a + b * b)) * (v / 12.0);
        assert!((p.inertia - expected).abs().max() < 1e-16);
    }
}
