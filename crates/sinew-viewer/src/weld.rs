//! Making the bone meshes cheap to draw: vertices closer than a cell merged into one (vertex
//! clustering), the triangles that collapse dropped, normals averaged over the triangles that
//! share a vertex, and the result indexed, so each vertex is shaded once. A software renderer
//! runs vertex shading on one thread: MoBL-ARMS's 119,000 triangles as unshared vertices cost
//! it more than the rest of a frame.

use crate::snapshot::TriangleMesh;
use std::collections::HashMap;

/// Merges `mesh`'s vertices on a grid of `cell` metres (0: only identical positions) and
/// indexes it, with smooth normals.
pub fn weld(mesh: &TriangleMesh, cell: f32) -> TriangleMesh {
    let key = |p: &[f32; 3]| -> [i64; 3] {
        if cell > 0.0 {
            [(p[0] / cell).round() as i64, (p[1] / cell).round() as i64, (p[2] / cell).round() as i64]
        } else {
            [p[0].to_bits() as i64, p[1].to_bits() as i64, p[2].to_bits() as i64]
        }
    };
    let mut slots: HashMap<[i64; 3], u32> = HashMap::new();
    let mut sums: Vec<([f64; 3], u32)> = Vec::new();
    let source: Vec<u32> = if mesh.indices.is_empty() { (0..mesh.positions.len() as u32).collect() } else { mesh.indices.clone() };
    let mut remap = Vec::with_capacity(source.len());
    for &i in &source {
        let Some(p) = mesh.positions.get(i as usize) else { continue };
        let slot = *slots.entry(key(p)).or_insert_with(|| {
            sums.push(([0.0; 3], 0));
            (sums.len() - 1) as u32
        });
        let sum = &mut sums[slot as usize];
        for (k, &c) in p.iter().enumerate() {
            sum.0[k] += c as f64;
        }
        sum.1 += 1;
        remap.push(slot);
    }
    let positions: Vec<[f32; 3]> = sums.iter().map(|(s, n)| [(s[0] / *n as f64) as f32, (s[1] / *n as f64) as f32, (s[2] / *n as f64) as f32]).collect();
    let mut indices = Vec::with_capacity(remap.len());
    let mut normals = vec![[0.0f32; 3]; positions.len()];
    for t in remap.chunks_exact(3) {
        if t[0] == t[1] || t[1] == t[2] || t[0] == t[2] {
            continue;
        }
        let [a, b, c] = [positions[t[0] as usize], positions[t[1] as usize], positions[t[2] as usize]];
        let (e1, e2) = ([b[0] - a[0], b[1] - a[1], b[2] - a[2]], [c[0] - a[0], c[1] - a[1], c[2] - a[2]]);
        let n = [e1[1] * e2[2] - e1[2] * e2[1], e1[2] * e2[0] - e1[0] * e2[2], e1[0] * e2[1] - e1[1] * e2[0]];
        for &v in t {
            for k in 0..3 {
                normals[v as usize][k] += n[k]; // area-weighted
            }
        }
        indices.extend_from_slice(t);
    }
    for n in &mut normals {
        let length = (n[0] * n[0] + n[1] * n[1] + n[2] * n[2]).sqrt();
        *n = if length > 0.0 { [n[0] / length, n[1] / length, n[2] / length] } else { [0.0, 1.0, 0.0] };
    }
    TriangleMesh { positions, normals, indices }
}

/// Joins meshes into one (one draw instead of many).
pub fn join(meshes: &[TriangleMesh]) -> TriangleMesh {
    let mut out = TriangleMesh::default();
    for mesh in meshes {
        let base = out.positions.len() as u32;
        out.positions.extend_from_slice(&mesh.positions);
        out.normals.extend_from_slice(&mesh.normals);
        if mesh.indices.is_empty() {
            out.indices.extend(base..base + mesh.positions.len() as u32);
        } else {
            out.indices.extend(mesh.indices.iter().map(|i| base + i));
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn two_triangles_sharing_an_edge_share_two_vertices() {
        let raw = TriangleMesh {
            positions: vec![[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [1.0, 0.0, 0.0], [1.0, 1.0, 0.0], [0.0, 1.0, 0.0]],
            normals: vec![[0.0, 0.0, 1.0]; 6],
            indices: Vec::new(),
        };
        let welded = weld(&raw, 0.0);
        assert_eq!(welded.positions.len(), 4);
        assert_eq!(welded.indices.len(), 6);
        assert!(welded.normals.iter().all(|n| (n[2] - 1.0).abs() < 1e-6));
    }

    #[test]
    fn a_triangle_smaller_than_the_cell_disappears() {
        let raw =
            TriangleMesh { positions: vec![[0.0, 0.0, 0.0], [0.0001, 0.0, 0.0], [0.0, 0.0001, 0.0]], normals: vec![[0.0, 0.0, 1.0]; 3], indices: Vec::new() };
        assert!(weld(&raw, 0.002).indices.is_empty());
    }
}
