//! Reading STL triangle meshes (binary or ASCII), as the bone meshes beside the models come.

use crate::snapshot::TriangleMesh;
use std::path::Path;
use thiserror::Error;

/// Why an STL file cannot be read.
#[derive(Debug, Error)]
pub enum StlError {
    /// The file cannot be read.
    #[error("{file}: {source}")]
    Read {
        /// The file.
        file: String,
        /// The I/O error.
        source: std::io::Error,
    },
    /// The contents are not an STL mesh.
    #[error("{file}: {reason}")]
    Malformed {
        /// The file.
        file: String,
        /// What is wrong.
        reason: String,
    },
}

/// Reads the STL file at `path`.
pub fn read(path: &Path) -> Result<TriangleMesh, StlError> {
    let file = path.display().to_string();
    let bytes = std::fs::read(path).map_err(|source| StlError::Read { file: file.clone(), source })?;
    parse(&bytes).map_err(|reason| StlError::Malformed { file, reason })
}

/// Parses STL bytes: binary when the triangle count in the header matches the size, ASCII
/// (`solid ... facet ... vertex x y z`) otherwise.
pub fn parse(bytes: &[u8]) -> Result<TriangleMesh, String> {
    if bytes.len() >= 84 {
        let count = u32::from_le_bytes([bytes[80], bytes[81], bytes[82], bytes[83]]) as usize;
        if count.checked_mul(50).and_then(|n| n.checked_add(84)) == Some(bytes.len()) {
            return Ok(parse_binary(&bytes[84..], count));
        }
    }
    let text = std::str::from_utf8(bytes).map_err(|_| "neither a binary STL (the size disagrees with the triangle count) nor ASCII text".to_string())?;
    parse_ascii(text)
}

fn parse_binary(body: &[u8], count: usize) -> TriangleMesh {
    let float = |chunk: &[u8], i: usize| f32::from_le_bytes([chunk[4 * i], chunk[4 * i + 1], chunk[4 * i + 2], chunk[4 * i + 3]]);
    let mut positions = Vec::with_capacity(count * 3);
    for record in body.chunks_exact(50).take(count) {
        for v in 1..4 {
            positions.push([float(record, 3 * v), float(record, 3 * v + 1), float(record, 3 * v + 2)]);
        }
    }
    with_normals(positions)
}

fn parse_ascii(text: &str) -> Result<TriangleMesh, String> {
    let mut positions = Vec::new();
    for (number, line) in text.lines().enumerate() {
        let mut words = line.split_whitespace();
        if words.next() != Some("vertex") {
            continue;
        }
        let mut v = [0.0f32; 3];
        for value in &mut v {
            let word = words.next().ok_or_else(|| format!("line {}: a vertex needs three coordinates", number + 1))?;
            *value = word.parse().map_err(|_| format!("line {}: `{word}` is not a number", number + 1))?;
        }
        positions.push(v);
    }
    if positions.is_empty() || positions.len() % 3 != 0 {
        return Err(format!("{} vertices: not whole triangles", positions.len()));
    }
    Ok(with_normals(positions))
}

/// Flat normals from the triangles' winding (the files' stored normals are often zero).
fn with_normals(positions: Vec<[f32; 3]>) -> TriangleMesh {
    let mut normals = Vec::with_capacity(positions.len());
    for t in positions.chunks_exact(3) {
        let e1 = [t[1][0] - t[0][0], t[1][1] - t[0][1], t[1][2] - t[0][2]];
        let e2 = [t[2][0] - t[0][0], t[2][1] - t[0][1], t[2][2] - t[0][2]];
        let n = [e1[1] * e2[2] - e1[2] * e2[1], e1[2] * e2[0] - e1[0] * e2[2], e1[0] * e2[1] - e1[1] * e2[0]];
        let length = (n[0] * n[0] + n[1] * n[1] + n[2] * n[2]).sqrt();
        let n = if length > 0.0 { [n[0] / length, n[1] / length, n[2] / length] } else { [0.0, 1.0, 0.0] };
        normals.extend([n; 3]);
    }
    TriangleMesh { positions, normals, indices: Vec::new() }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reads_an_ascii_triangle_with_its_normal() {
        let mesh =
            parse(b"solid t\nfacet normal 0 0 0\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\nendloop\nendfacet\nendsolid t\n").expect("parses");
        assert_eq!(mesh.positions.len(), 3);
        assert_eq!(mesh.normals[0], [0.0, 0.0, 1.0]);
    }

    #[test]
    fn reads_a_binary_triangle() {
        let mut bytes = vec![0u8; 80];
        bytes.extend(1u32.to_le_bytes());
        for value in [0.0f32, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0] {
            bytes.extend(value.to_le_bytes());
        }
        bytes.extend([0u8, 0]);
        let mesh = parse(&bytes).expect("parses");
        assert_eq!(mesh.positions[2], [0.0, 1.0, 0.0]);
    }

    #[test]
    fn refuses_garbage_with_a_reason() {
        assert!(parse(b"solid x\nvertex 1 2\n").unwrap_err().contains("three coordinates"));
        assert!(parse(&[0xff; 10]).is_err());
    }
}
