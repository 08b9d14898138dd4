//! STL, binary and ASCII: a soup of triangles with face normals. The vertices are not shared in the file, so the
//! normals are computed ([`NormalMode::AUTO`]: smooth within 60°, creased beyond), which welds them by position.
//! A binary file's triangle count is checked against its size before anything is allocated. A binary file's
//! per-facet colours, in either convention of its attribute bytes ([`facet_colour`]), become its vertices'.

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
    let colours = binary_colours(&bytes, triangles.len());
    let vertices: Vec<Vertex> = triangles
        .iter()
        .enumerate()
        .flat_map(|(t, tri)| {
            let colour = colours.as_ref().and_then(|c| c[t]);
            tri.iter().map(move |&p| {
                let mut v = Vertex::new(p, Vec3::ZERO, Vec2::ZERO, Vec4::ZERO);
                if let Some([r, g, b]) = colour {
                    v.colour = [r, g, b, 255];
                }
                v
            })
        })
        .collect();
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

/// The per-facet colours of a binary STL of `count` triangles (`None` for ASCII or a file without any).
fn binary_colours(bytes: &[u8], count: usize) -> Option<Vec<Option<[u8; 3]>>> {
    if bytes.len() as u64 != 84 + 50 * count as u64 {
        return None;
    }
    // Materialise Magics: "COLOR=" and the object's RGBA in the header.
    let header = &bytes[..80];
    let object = header.windows(6).position(|w| w == b"COLOR=").and_then(|i| header.get(i + 6..i + 9));
    let object = object.map(|c| [c[0], c[1], c[2]]);
    let colours: Vec<Option<[u8; 3]>> = (0..count)
        .map(|t| {
            let at = 84 + 50 * t + 48;
            facet_colour(u16::from_le_bytes([bytes[at], bytes[at + 1]]), object)
        })
        .collect();
    colours.iter().any(Option::is_some).then_some(colours)
}

/// A facet's colour from its 2 attribute bytes, as sRGB codes. With an object colour in the header (Materialise
/// Magics' `COLOR=`): bit 15 clear gives the facet its own colour, red in bits 0–4, green 5–9, blue 10–14; set,
/// the object's. Without one (VisCAM and SolidView): bit 15 set marks a colour, blue in bits 0–4, green 5–9, red
/// 10–14; clear, none (a plain STL's zero attribute). Five bits scale to eight as 31 → 255.
fn facet_colour(attribute: u16, object: Option<[u8; 3]>) -> Option<[u8; 3]> {
    let five = |shift: u16| (((attribute >> shift) & 31) as u32 * 255 / 31) as u8;
    let flagged = attribute & 0x8000 != 0;
    match object {
        Some(colour) if flagged => Some(colour),
        Some(_) => Some([five(0), five(5), five(10)]),
        None if flagged => Some([five(10), five(5), five(0)]),
        None => None,
    }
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
    fn facet_colours_are_read_in_both_conventions() {
        // VisCAM / SolidView: valid bit, then red in the high bits.
        assert_eq!(facet_colour(0x8000 | (31 << 10), None), Some([255, 0, 0]));
        assert_eq!(facet_colour(31, None), None, "no valid bit: no colour");
        // Materialise: red in the low bits, bit 15 the object's colour.
        assert_eq!(facet_colour(31, Some([9, 9, 9])), Some([255, 0, 0]));
        assert_eq!(facet_colour(0x8000, Some([9, 8, 7])), Some([9, 8, 7]));
        let mut file = binary_file(&[[0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0]; 2]);
        let attribute = 84 + 48;
        file[attribute..attribute + 2].copy_from_slice(&(0x8000u16 | (31 << 5)).to_le_bytes());
        assert_eq!(binary_colours(&file, 2), Some(vec![Some([0, 255, 0]), None]));
        assert_eq!(binary_colours(&binary_file(&[[0.0; 9]]), 1), None, "a plain STL has none");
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
