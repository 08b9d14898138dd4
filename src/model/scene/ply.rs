//! Stanford PLY, ASCII and binary (either byte order): vertex positions, and normals, texture coordinates and
//! colours where the file has them; faces as index lists, polygons fanned into triangles; other elements skipped. The
//! counts the header declares are checked against the bytes that follow before anything is allocated.

use std::path::Path;

use glam::{Vec2, Vec3, Vec4};

use super::SceneError;
use super::geometry::NormalMode;
use super::mesh::{Mesh, Vertex};
use super::part::{LoadedModel, single_part};

#[derive(Debug, Clone, Copy, PartialEq)]
enum Encoding {
    Ascii,
    Binary { little: bool },
}

#[derive(Debug, Clone, Copy, PartialEq)]
enum Scalar {
    I8,
    U8,
    I16,
    U16,
    I32,
    U32,
    F32,
    F64,
}

impl Scalar {
    fn parse(name: &str) -> Option<Self> {
        Some(match name {
            "char" | "int8" => Self::I8,
            "uchar" | "uint8" => Self::U8,
            "short" | "int16" => Self::I16,
            "ushort" | "uint16" => Self::U16,
            "int" | "int32" => Self::I32,
            "uint" | "uint32" => Self::U32,
            "float" | "float32" => Self::F32,
            "double" | "float64" => Self::F64,
            _ => return None,
        })
    }

    fn size(self) -> usize {
        match self {
            Self::I8 | Self::U8 => 1,
            Self::I16 | Self::U16 => 2,
            Self::I32 | Self::U32 | Self::F32 => 4,
            Self::F64 => 8,
        }
    }
}

#[derive(Debug, Clone)]
struct Property {
    name: String,
    /// `Some(count type)` for a list.
    list: Option<Scalar>,
    ty: Scalar,
}

#[derive(Debug, Clone)]
struct Element {
    name: String,
    count: usize,
    properties: Vec<Property>,
}

struct Header {
    encoding: Encoding,
    elements: Vec<Element>,
    /// The texture a `comment TextureFile NAME` line names (MeshLab's and VCG's convention), beside the file.
    texture: Option<String>,
    /// Where the body starts, and the line it starts on (ASCII errors name lines).
    body: usize,
    body_line: usize,
}

fn parse_header(bytes: &[u8]) -> Result<Header, String> {
    // The header ends at a line that is `end_header` (text, so a line-by-line scan of its bytes finds it).
    let mut end = None;
    let mut start = 0;
    for line in bytes.split(|&b| b == b'\n').take(100_000) {
        if line.trim_ascii() == b"end_header" {
            end = Some(start);
            break;
        }
        start += line.len() + 1;
    }
    let end = end.ok_or("not a PLY file: no `end_header` line (or the header is cut short)")?;
    let text = std::str::from_utf8(&bytes[..end]).map_err(|_| "the PLY header is not text")?;
    let mut lines = text.lines();
    if lines.next().map(str::trim) != Some("ply") {
        return Err("not a PLY file: the first line is not `ply`".into());
    }
    let mut encoding = None;
    let mut elements: Vec<Element> = Vec::new();
    let mut texture = None;
    for (i, line) in lines.enumerate() {
        let at = |m: String| format!("header line {}: {m}", i + 2);
        let words: Vec<&str> = line.split_whitespace().collect();
        match words.as_slice() {
            ["comment", "TextureFile", name @ ..] if !name.is_empty() => texture = Some(name.join(" ")),
            [] | ["comment", ..] | ["obj_info", ..] => {}
            ["format", kind, _version] => {
                encoding = Some(match *kind {
                    "ascii" => Encoding::Ascii,
                    "binary_little_endian" => Encoding::Binary { little: true },
                    "binary_big_endian" => Encoding::Binary { little: false },
                    other => return Err(at(format!("unknown format {other:?}"))),
                })
            }
            ["element", name, count] => {
                let count = count.parse().map_err(|_| at(format!("element {name} has count {count:?}")))?;
                elements.push(Element { name: name.to_string(), count, properties: Vec::new() });
            }
            ["property", "list", count, item, name] => {
                let (Some(count), Some(item)) = (Scalar::parse(count), Scalar::parse(item)) else {
                    return Err(at(format!("list property {name} has an unknown type")));
                };
                let e = elements.last_mut().ok_or_else(|| at("a property before any element".into()))?;
                e.properties.push(Property { name: name.to_string(), list: Some(count), ty: item });
            }
            ["property", ty, name] => {
                let ty = Scalar::parse(ty).ok_or_else(|| at(format!("property {name} has unknown type {ty:?}")))?;
                let e = elements.last_mut().ok_or_else(|| at("a property before any element".into()))?;
                e.properties.push(Property { name: name.to_string(), list: None, ty });
            }
            _ => return Err(at(format!("cannot read {line:?}"))),
        }
    }
    let encoding = encoding.ok_or("the PLY header has no `format` line")?;
    // The body starts after the end_header line's newline.
    let body = bytes[end..].iter().position(|&b| b == b'\n').map_or(bytes.len(), |p| end + p + 1);
    let body_line = text.lines().count() + 2;
    Ok(Header { encoding, elements, texture, body, body_line })
}

/// Reads the body's values in order, whatever the encoding.
struct Values<'a> {
    bytes: &'a [u8],
    at: usize,
    encoding: Encoding,
    line: usize,
}

impl Values<'_> {
    fn next(&mut self, ty: Scalar) -> Result<f64, String> {
        match self.encoding {
            Encoding::Ascii => {
                while self.at < self.bytes.len() && self.bytes[self.at].is_ascii_whitespace() {
                    self.line += usize::from(self.bytes[self.at] == b'\n');
                    self.at += 1;
                }
                let start = self.at;
                while self.at < self.bytes.len() && !self.bytes[self.at].is_ascii_whitespace() {
                    self.at += 1;
                }
                let word = std::str::from_utf8(&self.bytes[start..self.at]).unwrap_or("");
                if word.is_empty() {
                    return Err("the file ends before the elements its header declares".into());
                }
                word.parse::<f64>().map_err(|_| format!("line {}: {word:?} is not a number", self.line))
            }
            Encoding::Binary { little } => {
                let n = ty.size();
                let b = self
                    .bytes
                    .get(self.at..self.at + n)
                    .ok_or("the file ends before the elements its header declares (cut short?)")?;
                self.at += n;
                let mut a = [0u8; 8];
                if little {
                    a[..n].copy_from_slice(b);
                } else {
                    a[..n].iter_mut().zip(b.iter().rev()).for_each(|(d, s)| *d = *s);
                }
                Ok(match ty {
                    Scalar::I8 => f64::from(a[0] as i8),
                    Scalar::U8 => f64::from(a[0]),
                    Scalar::I16 => f64::from(i16::from_le_bytes([a[0], a[1]])),
                    Scalar::U16 => f64::from(u16::from_le_bytes([a[0], a[1]])),
                    Scalar::I32 => f64::from(i32::from_le_bytes([a[0], a[1], a[2], a[3]])),
                    Scalar::U32 => f64::from(u32::from_le_bytes([a[0], a[1], a[2], a[3]])),
                    Scalar::F32 => f64::from(f32::from_le_bytes([a[0], a[1], a[2], a[3]])),
                    Scalar::F64 => f64::from_le_bytes(a),
                })
            }
        }
    }

    /// A list's length, bounded by what the rest of the file can hold.
    fn length(&mut self, ty: Scalar, item: Scalar) -> Result<usize, String> {
        let n = self.next(ty)?;
        let room = (self.bytes.len() - self.at) / if self.encoding == Encoding::Ascii { 2 } else { item.size() } + 1;
        if !(n >= 0.0 && n.fract() == 0.0 && n <= room as f64) {
            return Err(format!("a list declares {n} items; the rest of the file holds at most {room}"));
        }
        Ok(n as usize)
    }
}

/// The least bytes one element takes, to check a declared count against the file's size.
fn least_bytes(e: &Element, encoding: Encoding) -> usize {
    e.properties
        .iter()
        .map(|p| match encoding {
            Encoding::Ascii => 2,
            Encoding::Binary { .. } => p.list.map_or(p.ty.size(), Scalar::size),
        })
        .sum::<usize>()
        .max(1)
}

/// Loads the PLY file `path` as one part named after the file, with the texture its header names (one that
/// cannot be read is a warning, the part going without it).
pub fn load(path: &Path, normals: Option<NormalMode>) -> Result<LoadedModel, SceneError> {
    let bytes =
        crate::util::read_limited(path, crate::util::limits::OBJ, "PLY file").map_err(|e| SceneError::io(path, &e))?;
    let Read { mesh, had_normals, texture, textured } = read(&bytes).map_err(|e| SceneError::at(path, None, e))?;
    let mut warnings = Vec::new();
    let texture = texture.and_then(|name| {
        let file = match crate::util::beside(path.parent().unwrap_or(Path::new(".")), &name) {
            Ok(f) => f,
            Err(e) => {
                warnings.push(format!("{}: its texture (comment TextureFile) {e}; drawn without it", path.display()));
                return None;
            }
        };
        match super::texture::Texture::load(&file) {
            Ok(t) if textured => Some(std::sync::Arc::new(t)),
            Ok(_) => {
                warnings.push(format!(
                    "{}: names the texture {name:?} (comment TextureFile) but no texture coordinates; drawn without it",
                    path.display()
                ));
                None
            }
            Err(e) => {
                warnings.push(format!(
                    "{}: the texture {name:?} its header names (comment TextureFile): {e}; drawn without it",
                    path.display()
                ));
                None
            }
        }
    });
    let mut model = single_part(path, mesh, had_normals, normals, warnings);
    model.parts[0].texture = texture;
    Ok(model)
}

/// What a PLY body holds.
struct Read {
    mesh: Mesh,
    had_normals: bool,
    /// The texture the header names.
    texture: Option<String>,
    /// Whether the vertices or the faces gave texture coordinates.
    textured: bool,
}

fn read(bytes: &[u8]) -> Result<Read, String> {
    let header = parse_header(bytes)?;
    let mut left = bytes.len() - header.body;
    for e in &header.elements {
        let least = e.count.saturating_mul(least_bytes(e, header.encoding));
        if least > left {
            return Err(format!(
                "the header declares {} {} elements (at least {least} bytes) but only {left} bytes follow: the file \
                 is cut short or its header is wrong",
                e.count, e.name
            ));
        }
        left -= least;
    }
    let vertex_element = header.elements.iter().find(|e| e.name == "vertex").ok_or("the PLY file has no vertices")?;
    let find = |names: &[&str]| vertex_element.properties.iter().position(|p| names.contains(&p.name.as_str()));
    let position = [find(&["x"]), find(&["y"]), find(&["z"])];
    let [Some(px), Some(py), Some(pz)] = position else { return Err("the vertices have no x, y and z".into()) };
    let normal = match [find(&["nx"]), find(&["ny"]), find(&["nz"])] {
        [Some(x), Some(y), Some(z)] => Some([x, y, z]),
        _ => None,
    };
    let uv = match [find(&["u", "s", "texture_u"]), find(&["v", "t", "texture_v"])] {
        [Some(u), Some(v)] => Some([u, v]),
        _ => None,
    };
    // Vertex colours: 8-bit codes, or floats in [0, 1] (scaled to codes), taken as sRGB.
    let colour = match [
        find(&["red", "r", "diffuse_red"]),
        find(&["green", "g", "diffuse_green"]),
        find(&["blue", "b", "diffuse_blue"]),
    ] {
        [Some(r), Some(g), Some(b)] => Some([r, g, b]),
        _ => None,
    };
    let colour_scale = |k: usize| match vertex_element.properties[k].ty {
        Scalar::F32 | Scalar::F64 => 255.0,
        Scalar::U16 | Scalar::I16 => 255.0 / 65535.0,
        _ => 1.0,
    };
    let mut values = Values { bytes, at: header.body, encoding: header.encoding, line: header.body_line };
    let mut vertices: Vec<Vertex> = Vec::new();
    let mut indices: Vec<u32> = Vec::new();
    // Per-face texture coordinates (MeshLab's `property list uchar float texcoord`: u, v for each corner), one
    // per triangle corner as the faces are fanned.
    let mut corner_uvs: Vec<Vec2> = Vec::new();
    let mut faces_seen = false;
    for e in &header.elements {
        let is_vertex = e.name == "vertex";
        let face_list = (e.name == "face")
            .then(|| e.properties.iter().position(|p| p.list.is_some() && p.name.starts_with("vertex_ind")))
            .flatten();
        let uv_list = (e.name == "face")
            .then(|| e.properties.iter().position(|p| p.list.is_some() && p.name == "texcoord"))
            .flatten();
        faces_seen |= face_list.is_some();
        if is_vertex {
            vertices.reserve(e.count);
        }
        let mut row = vec![0.0f64; e.properties.len()];
        let mut list: Vec<f64> = Vec::new();
        for _ in 0..e.count {
            let mut face: (Vec<u32>, Vec<Vec2>) = (Vec::new(), Vec::new());
            for (k, p) in e.properties.iter().enumerate() {
                match p.list {
                    None => row[k] = values.next(p.ty)?,
                    Some(count) => {
                        let n = values.length(count, p.ty)?;
                        list.clear();
                        for _ in 0..n {
                            list.push(values.next(p.ty)?);
                        }
                        if Some(k) == face_list {
                            let index = |i: f64| {
                                if i >= 0.0 && i.fract() == 0.0 && i < u32::MAX as f64 { i as u32 } else { u32::MAX }
                            };
                            face.0 = list.iter().map(|&i| index(i)).collect();
                        }
                        if Some(k) == uv_list {
                            // PLY's v runs upwards, shadelab's downwards (as OBJ's).
                            face.1 = list.chunks_exact(2).map(|c| Vec2::new(c[0] as f32, 1.0 - c[1] as f32)).collect();
                        }
                    }
                }
            }
            let corners = &face.0;
            if uv_list.is_some() && face.1.len() != corners.len() {
                return Err(format!(
                    "face {} has {} corners but {} texture coordinate pairs",
                    indices.len() / 3,
                    corners.len(),
                    face.1.len()
                ));
            }
            for j in 1..corners.len().saturating_sub(1) {
                indices.extend([corners[0], corners[j], corners[j + 1]]);
                if uv_list.is_some() {
                    corner_uvs.extend([face.1[0], face.1[j], face.1[j + 1]]);
                }
            }
            if is_vertex {
                let p = Vec3::new(row[px] as f32, row[py] as f32, row[pz] as f32);
                let n = normal.map_or(Vec3::ZERO, |[x, y, z]| Vec3::new(row[x] as f32, row[y] as f32, row[z] as f32));
                // PLY's v runs upwards, shadelab's downwards (as OBJ's).
                let t = uv.map_or(Vec2::ZERO, |[u, v]| Vec2::new(row[u] as f32, 1.0 - row[v] as f32));
                if !p.is_finite() {
                    return Err(format!("vertex {} has a coordinate that is not a finite number", vertices.len()));
                }
                let mut vertex = Vertex::new(p, n, t, Vec4::ZERO);
                if let Some(rgb) = colour {
                    let code = |k: usize| (row[k] * colour_scale(k)).round().clamp(0.0, 255.0) as u8;
                    vertex.colour = [code(rgb[0]), code(rgb[1]), code(rgb[2]), 255];
                }
                vertices.push(vertex);
            }
        }
    }
    if !faces_seen || indices.is_empty() {
        return Err("the mesh has no faces: a `face` element with a `vertex_indices` list of 3 or more".into());
    }
    if let Some(&bad) = indices.iter().find(|&&i| i as usize >= vertices.len()) {
        let n = vertices.len();
        return Err(if bad == u32::MAX {
            format!(
                "a face names a vertex index that is negative or not a whole number; indices are 0 to {}",
                n.saturating_sub(1)
            )
        } else {
            format!("a face names vertex {bad}; the file has {n} vertices (0 to {})", n.saturating_sub(1))
        });
    }
    let had_normals = normal.is_some();
    let textured = uv.is_some() || !corner_uvs.is_empty();
    if !corner_uvs.is_empty() {
        // Texture coordinates per face corner: each corner its own vertex (the normals, if computed, are still
        // smooth across a seam: they are made from positions).
        let corners: Vec<Vertex> = indices
            .iter()
            .zip(&corner_uvs)
            .map(|(&i, &t)| Vertex { uv: t.to_array(), ..vertices[i as usize] })
            .collect();
        indices = (0..corners.len() as u32).collect();
        vertices = corners;
    }
    Ok(Read { mesh: Mesh::new(vertices, indices), had_normals, texture: header.texture, textured })
}

#[cfg(test)]
mod tests {
    use super::*;

    const SQUARE: &str = "ply\nformat ascii 1.0\ncomment a unit square\nelement vertex 4\nproperty float x\n\
        property float y\nproperty float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n\
        0 0 0\n1 0 0\n1 1 0\n0 1 0\n4 0 1 2 3\n";

    fn binary(little: bool) -> Vec<u8> {
        let mut b = format!(
            "ply\nformat binary_{}_endian 1.0\nelement vertex 3\nproperty float x\nproperty float y\n\
             property float z\nproperty float nx\nproperty float ny\nproperty float nz\nelement face 1\n\
             property list uchar uint vertex_indices\nend_header\n",
            if little { "little" } else { "big" }
        )
        .into_bytes();
        let f = |v: f32| if little { v.to_le_bytes() } else { v.to_be_bytes() };
        for p in [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]] {
            for c in p.into_iter().chain([0.0, 0.0, 1.0]) {
                b.extend(f(c));
            }
        }
        b.push(3);
        for i in [0u32, 1, 2] {
            b.extend(if little { i.to_le_bytes() } else { i.to_be_bytes() });
        }
        b
    }

    #[test]
    fn ascii_polygons_are_fanned_and_binary_reads_either_byte_order() {
        let Read { mesh, had_normals, .. } = read(SQUARE.as_bytes()).unwrap();
        assert_eq!((mesh.vertices.len(), mesh.indices.as_slice(), had_normals), (4, &[0, 1, 2, 0, 2, 3][..], false));
        for little in [true, false] {
            let Read { mesh, had_normals, .. } = read(&binary(little)).unwrap();
            assert!(had_normals);
            assert_eq!(mesh.vertices[1].position, [1.0, 0.0, 0.0], "little endian: {little}");
            assert_eq!(mesh.vertices[2].normal, [0.0, 0.0, 1.0]);
            assert_eq!(mesh.indices, [0, 1, 2]);
        }
    }

    #[test]
    fn per_face_texture_coordinates_and_the_texture_a_comment_names_are_read() {
        let text = SQUARE
            .replace("comment a unit square", "comment TextureFile my uv.jpg ")
            .replace(
                "property list uchar int vertex_indices",
                "property list uchar int vertex_indices\nproperty list uchar float texcoord",
            )
            .replace("4 0 1 2 3", "4 0 1 2 3 8 0 0 1 0 1 1 0 1");
        let Read { mesh, texture, textured, .. } = read(text.as_bytes()).unwrap();
        assert_eq!(texture.as_deref(), Some("my uv.jpg"), "the name with its space, trailing spaces trimmed");
        assert!(textured);
        // Fanned into two triangles, each corner its own vertex with the face's (u, 1 - v).
        assert_eq!(mesh.indices, [0, 1, 2, 3, 4, 5]);
        let uvs: Vec<[f32; 2]> = mesh.vertices.iter().map(|v| v.uv).collect();
        assert_eq!(uvs, [[0.0, 1.0], [1.0, 1.0], [1.0, 0.0], [0.0, 1.0], [1.0, 0.0], [0.0, 0.0]]);
        assert_eq!(mesh.vertices[4].position, mesh.vertices[2].position, "corners keep their positions");
        let short = text.replace("4 0 1 2 3 8 0 0 1 0 1 1 0 1", "4 0 1 2 3 6 0 0 1 0 1 1");
        let Err(e) = read(short.as_bytes()) else { panic!("a count mismatch read") };
        assert!(e.contains("4 corners but 3 texture coordinate pairs"), "{e}");
    }

    #[test]
    fn lying_headers_cut_bodies_and_bad_indices_are_named() {
        let err = |bytes: &[u8]| match read(bytes) {
            Ok(_) => panic!("read"),
            Err(e) => e,
        };
        let e = err(SQUARE.replace("element vertex 4", "element vertex 4000000000").as_bytes());
        assert!(e.contains("4000000000 vertex elements") && e.contains("cut short"), "{e}");
        let b = binary(true);
        let e = err(&b[..b.len() - 5]);
        assert!(e.contains("cut short") || e.contains("ends before") || e.contains("list declares 3"), "{e}");
        assert!(err(SQUARE.replace("4 0 1 2 3", "3 0 1 9").as_bytes()).contains("vertex 9; the file has 4"));
        assert!(err(SQUARE.replace("4 0 1 2 3", "200 0 1 2").as_bytes()).contains("list declares 200"));
        assert!(err(b"ply\nformat ascii 1.0\nelement vertex 1\n").contains("end_header"));
        assert!(err(SQUARE.replace("0 0 0\n1", "0 zero 0\n1").as_bytes()).contains("\"zero\" is not a number"));
        assert!(err(SQUARE.replace("float x", "quad x").as_bytes()).contains("unknown type"));
    }
}
