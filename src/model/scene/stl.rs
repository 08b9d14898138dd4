//! STL, binary and ASCII: a soup of triangles with face normals. The vertices are not shared in the file, so the
//! normals are computed ([`NormalMode::AUTO`]: smooth within 60°, creased beyond), which welds them by position.
//! A binary file's triangle count is checked against its size before anything is allocated.

use std::path::Path;

use glam::{Vec2, Vec3, Vec4};

use super::SceneError;
use super::geometry::NormalMode;
use super::mesh::{Mesh, Vertex};
use super::part::{LoadedModel, single_part};

/// Loads the STL file `path` as one part named after the file.
pub fn load(path: &Path, normals: Option<NormalMode>) -> Result<LoadedModel, SceneError> {
    let bytes =
        crate::util::read_limited(path, crate::util::limits::OBJ, "STL file").map_err(|e| SceneError::io(path, &e))?;
    let triangles = read(&bytes).map_err(|e| SceneError::at(path, None, e))?;
    let vertices: Vec<Vertex> =
        triangles.iter().flatten().map(|&p| Vertex::new(p, Vec3::ZERO, Vec2::ZERO, Vec4::ZERO)).collect();
    let indices = (0..vertices.len() as u32).collect();
    Ok(single_part(path, Mesh::new(vertices, indices), false, normals, Vec::new()))
}

/// A binary file is 80 bytes of header, a triangle count and 50 bytes a triangle; anything else that starts with
/// `solid` is read as ASCII.
fn read(bytes: &[u8]) -> Result<Vec<[Vec3; 3]>, String> {
    let count = bytes.get(80..84).map(|c| u32::from_le_bytes([c[0], c[1], c[2], c[3]]) as usize);
    let binary_size = count.map(|n| 84 + 50 * n as u64);
    if binary_size == Some(bytes.len() as u64) {
        return binary(bytes, count.unwrap_or(0));
    }
    if let Some(text) = bytes.starts_with(b"solid").then(|| std::str::from_utf8(bytes).ok()).flatten() {
        return ascii(text);
    }
    match count {
        Some(n) => Err(format!(
            "a binary STL declaring {n} triangles is {} bytes long, but this file has {} bytes (cut short, or not \
             an STL file)",
            binary_size.unwrap_or(0),
            bytes.len()
        )),
        None => Err("not an STL file: shorter than a binary STL's header and not ASCII `solid …`".into()),
    }
}

fn binary(bytes: &[u8], count: usize) -> Result<Vec<[Vec3; 3]>, String> {
    if count == 0 {
        return Err("the STL file has no triangles".into());
    }
    let float = |at: usize| f32::from_le_bytes([bytes[at], bytes[at + 1], bytes[at + 2], bytes[at + 3]]);
    let mut out = Vec::with_capacity(count);
    for t in 0..count {
        // 12 bytes of normal, then three vertices, then a 2-byte attribute.
        let base = 84 + 50 * t + 12;
        let p = |k: usize| Vec3::new(float(base + 12 * k), float(base + 12 * k + 4), float(base + 12 * k + 8));
        let tri = [p(0), p(1), p(2)];
        if !tri.iter().all(|v| v.is_finite()) {
            return Err(format!("triangle {t} has a coordinate that is not a finite number"));
        }
        out.push(tri);
    }
    Ok(out)
}

fn ascii(text: &str) -> Result<Vec<[Vec3; 3]>, String> {
    let mut out = Vec::new();
    let mut corners: Vec<Vec3> = Vec::with_capacity(3);
    for (i, line) in text.lines().enumerate() {
        let at = |m: String| format!("line {}: {m}", i + 1);
        let words: Vec<&str> = line.split_whitespace().collect();
        match words.as_slice() {
            ["vertex", x, y, z] => {
                let n = |s: &str| s.parse::<f32>().ok().filter(|v| v.is_finite());
                let (Some(x), Some(y), Some(z)) = (n(x), n(y), n(z)) else {
                    return Err(at(format!("{line:?} is not a vertex of three finite numbers")));
                };
                corners.push(Vec3::new(x, y, z));
            }
            ["vertex", ..] => return Err(at(format!("{line:?}: a vertex takes three numbers"))),
            ["endloop"] => {
                if corners.len() < 3 {
                    return Err(at(format!("a facet with {} vertices (3 or more)", corners.len())));
                }
                for k in 1..corners.len() - 1 {
                    out.push([corners[0], corners[k], corners[k + 1]]);
                }
                corners.clear();
            }
            _ => {}
        }
    }
    if out.is_empty() {
        return Err("the STL file has no facets (`facet … outer loop … vertex … endloop … endfacet`)".into());
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn binary_file(triangles: &[[f32; 9]]) -> Vec<u8> {
        let mut b = vec![0u8; 80];
        b.extend((triangles.len() as u32).to_le_bytes());
        for t in triangles {
            b.extend([0u8; 12]);
            t.iter().for_each(|v| b.extend(v.to_le_bytes()));
            b.extend([0u8; 2]);
        }
        b
    }

    #[test]
    fn binary_and_ascii_read_the_same_triangle() {
        let tri = [0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0];
        let b = read(&binary_file(&[tri])).unwrap();
        let a = read(
            b"solid t\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\nendloop\nendfacet\n\
              endsolid t\n",
        )
        .unwrap();
        assert_eq!(a, b);
        assert_eq!(b[0][1], Vec3::X);
    }

    #[test]
    fn a_count_larger_than_the_file_and_broken_text_are_named() {
        let mut lying = binary_file(&[[0.0; 9]]);
        lying[80..84].copy_from_slice(&1_000_000u32.to_le_bytes());
        let e = read(&lying).unwrap_err();
        assert!(e.contains("1000000 triangles") && e.contains("134 bytes"), "{e}");
        let e = read(b"solid x\nfacet\nouter loop\nvertex 0 0\nendloop\n").unwrap_err();
        assert!(e.contains("line 4") && e.contains("three numbers"), "{e}");
        assert!(read(b"solid x\nendsolid x\n").unwrap_err().contains("no facets"));
        assert!(read(b"tiny").unwrap_err().contains("not an STL"));
    }
}
