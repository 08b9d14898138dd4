//! OBJ + MTL loading through tobj: triangulated, single-indexed meshes, one object per (OBJ object, material),
//! MTL parameters mapped onto the model's. Before tobj parses a file, a line scanner checks what tobj reports
//! without a line number — unparsable or non-finite numbers, out-of-range face indices, short faces — so every
//! error names the file and the line.
//!
//! MTL mapping: Ka → m_amb (Kd when absent), Kd → m_diff, Ks → m_spec, Ke → m_emi, Ns → m_shi, map_Kd → diffuse
//! texture, map_d and map_Kd's alpha → a cut-out, map_Ka → ambient map, map_Ke → emission map
//! ([`super::mtl_maps`]), Ni → index of refraction, Pr (PBR extension) → roughness, aniso (PBR extension) →
//! Schlick isotropy 1 − aniso.
//! Without Pr, roughness is derived from Ns as √(2 / (Ns + 2)), the Beckmann width that matches a Blinn-Phong
//! exponent (Walter et al. 2007), so the physical models look like the Phong ones by default.
//!
//! What warns and continues (collected in [`LoadedModel::warnings`] and logged): a missing MTL file, a `usemtl`
//! naming no material, a missing or unreadable texture (the object falls back to m_diff), parameters outside
//! the model's range (clamped), lines and points (skipped). Everything else is an error.

use std::collections::HashMap;
use std::path::{Path, PathBuf};

use glam::{Vec2, Vec3, Vec4};

use super::SceneError;
use super::geometry::NormalMode;
use super::mesh::{Mesh, Vertex};
use super::mtl_maps::{MtlMaps, Statements};
use super::part::{LoadedModel, ModelPart, finish_mesh};
use crate::model::shading::Material;

/// Loads the OBJ file `path` with its MTL materials and textures. `normals` overrides the normal source; `None`
/// keeps the file's normals where it has them and computes [`NormalMode::AUTO`] normals elsewhere.
pub fn load_obj(path: &Path, normals: Option<NormalMode>) -> Result<LoadedModel, SceneError> {
    let start = std::time::Instant::now();
    // Read as a stream, twice at once (by tobj and by the checks), never held whole: the text of millions of
    // triangles is hundreds of MB, more than the mesh made of it.
    let open = || {
        crate::util::open_text_limited(path, crate::util::limits::OBJ, "OBJ file").map_err(|e| SceneError::io(path, &e))
    };
    let mut reader = open()?;
    let scan_reader = open()?;
    let dir = path.parent().unwrap_or(Path::new(".")).to_path_buf();
    let mut warnings = Vec::new();
    let mtl_errors = std::cell::RefCell::new(Vec::new());
    let mtl_sources = std::cell::RefCell::new(HashMap::new());
    // The checks that name a line run on a thread of their own beside tobj's parse; their error comes first.
    let (scanned, loaded) = std::thread::scope(|scope| {
        let scan = scope.spawn(|| scan_obj(path, scan_reader));
        let loaded = tobj::load_obj_buf(&mut reader, &LOAD_OPTIONS, |mtl| {
            let mtl_path = match crate::util::beside(&dir, &mtl.to_string_lossy()) {
                Ok(p) => p,
                Err(e) => {
                    mtl_errors.borrow_mut().push(SceneError::at(
                        path,
                        None,
                        format!("mtllib {e}; using the default material"),
                    ));
                    return Err(tobj::LoadError::OpenFileFailed);
                }
            };
            match crate::util::read_text_limited(&mtl_path, crate::util::limits::MTL, "material library") {
                Ok(mtl_text) => {
                    let lines = match scan_mtl(&mtl_path, &mtl_text) {
                        Ok(lines) => lines,
                        Err(e) => {
                            mtl_errors.borrow_mut().push(e);
                            return Err(tobj::LoadError::MaterialParseError);
                        }
                    };
                    // tobj takes colours as three numbers (it fails on one): `Kd 0.5` is handed on as a grey.
                    let result = tobj::load_mtl_buf(&mut greys_as_triples(&mtl_text).as_bytes());
                    if let Ok((materials, _)) = &result {
                        for m in materials {
                            let lines = lines.get(&m.name).cloned().unwrap_or_default();
                            mtl_sources
                                .borrow_mut()
                                .insert(m.name.clone(), MtlSource { path: mtl_path.clone(), lines });
                        }
                    }
                    result
                }
                Err(e) => {
                    mtl_errors.borrow_mut().push(SceneError::at(
                        path,
                        None,
                        format!(
                            "material library {} cannot be read ({e}); using the default material",
                            mtl_path.display()
                        ),
                    ));
                    Err(tobj::LoadError::OpenFileFailed)
                }
            }
        });
        (scan.join().unwrap_or_else(|p| std::panic::resume_unwind(p)), loaded)
    });
    let scanned = scanned?;
    let (models, materials) = match loaded {
        Ok(r) => r,
        Err(e) => return Err(SceneError::at(path, None, format!("not a valid OBJ file: {e}"))),
    };
    log::info!("{}: read and parsed in {:.2} s", path.display(), start.elapsed().as_secs_f64());
    // A broken MTL is an error; an unreadable one a warning (tobj reports both only as "no materials").
    let mut mtl_errors = mtl_errors.into_inner();
    if let Some(pos) = mtl_errors.iter().position(|e| e.line.is_some()) {
        return Err(mtl_errors.swap_remove(pos));
    }
    warnings.extend(mtl_errors.into_iter().map(|e| e.to_string()));
    let materials = materials.unwrap_or_default();
    warnings.extend(unknown_materials(path, &scanned.materials, &materials));
    let skipped = scanned.skipped;

    let mtl_sources = mtl_sources.into_inner();
    let mut maps = MtlMaps::default();
    let mut parts = Vec::new();
    for model in models {
        let m = &model.mesh;
        if m.indices.is_empty() {
            continue;
        }
        let had_normals = !m.normals.is_empty();
        let mtl = m.material_id.and_then(|i| materials.get(i));
        let mut built = build_mesh(m);
        // The colour map's -s and -o, applied to the coordinates (so tangents follow them).
        if let Some(map) = mtl.and_then(super::mtl_maps::uv_map) {
            built.vertices.iter_mut().for_each(|v| v.uv = map.transform_point2(glam::Vec2::from(v.uv)).into());
        }
        let mesh = finish_mesh(path, &model.name, built, had_normals, normals, &mut warnings);
        let (material, texture, maps) = match mtl {
            Some(mtl) => {
                let source = mtl_sources.get(&mtl.name);
                let at = Statements {
                    file: source.map_or(path, |s| &s.path),
                    dir: source.and_then(|s| s.path.parent()).unwrap_or(&dir),
                    lines: source.map(|s| &s.lines),
                    material: &mtl.name,
                };
                let material = map_material(source, path, mtl, &mut warnings);
                maps.resolve(mtl, material, &at, &mut warnings)?
            }
            None => (Material::default(), None, Default::default()),
        };
        let name = match mtl {
            Some(mtl) => format!("{}/{}", model.name, mtl.name),
            None => model.name.clone(),
        };
        parts.push(ModelPart { name, mesh, material, texture, maps, had_normals });
    }
    // Parts are named `object/material`; an object with a single material keeps its plain name.
    let objects: Vec<String> = parts.iter().map(|p| p.name.split('/').next().unwrap_or("").to_string()).collect();
    for (i, part) in parts.iter_mut().enumerate() {
        if objects.iter().filter(|o| **o == objects[i]).count() == 1 {
            part.name = objects[i].clone();
        }
    }
    if parts.is_empty() {
        let what = if skipped > 0 {
            "it has only lines or points — shadelab draws triangles (faces `f` with 3 or more vertices)"
        } else {
            "it has no faces — add `f` statements with 3 or more vertices"
        };
        return Err(SceneError::at(path, None, format!("the mesh is empty: {what}")));
    }
    if skipped > 0 {
        warnings.push(format!(
            "{}: {skipped} line and point statements skipped (shadelab draws triangles)",
            path.display()
        ));
    }
    Ok(LoadedModel { parts, warnings, ..LoadedModel::default() })
}

fn build_mesh(m: &tobj::Mesh) -> Mesh {
    let count = m.positions.len() / 3;
    let vertices = (0..count)
        .map(|i| {
            let p = Vec3::from_slice(&m.positions[3 * i..3 * i + 3]);
            let n =
                if m.normals.len() >= 3 * count { Vec3::from_slice(&m.normals[3 * i..3 * i + 3]) } else { Vec3::ZERO };
            // OBJ's v runs upwards; image rows run downwards.
            let uv = if m.texcoords.len() >= 2 * count {
                Vec2::new(m.texcoords[2 * i], 1.0 - m.texcoords[2 * i + 1])
            } else {
                Vec2::ZERO
            };
            let mut vertex = Vertex::new(p, n, uv, Vec4::ZERO);
            // `v x y z r g b`: vertex colours in [0, 1], taken as sRGB (as MeshLab writes them, and PLY's are).
            if m.vertex_color.len() >= 3 * count {
                let code = |c: f32| if c.is_finite() { (c * 255.0).round().clamp(0.0, 255.0) as u8 } else { 255 };
                let c = &m.vertex_color[3 * i..3 * i + 3];
                vertex.colour = [code(c[0]), code(c[1]), code(c[2]), 255];
            }
            vertex
        })
        .collect();
    Mesh::new(vertices, m.indices.clone())
}

/// Where a material was defined: its MTL file and the line of each keyword in it.
struct MtlSource {
    path: PathBuf,
    lines: HashMap<String, usize>,
}

fn map_material(source: Option<&MtlSource>, obj: &Path, mtl: &tobj::Material, warnings: &mut Vec<String>) -> Material {
    let defaults = Material::default();
    let diffuse = mtl.diffuse.map(Vec3::from).unwrap_or(defaults.diffuse);
    let shininess = mtl.shininess.unwrap_or(defaults.shininess);
    // Each warning names the MTL file and the line of the value at fault.
    let mut warn = |keyword: &str, what: String| {
        let at = match source {
            Some(s) => match s.lines.get(keyword) {
                Some(line) => format!("{}:{line}", s.path.display()),
                None => s.path.display().to_string(),
            },
            None => obj.display().to_string(),
        };
        warnings.push(format!("{at}: material {:?}: {what}", mtl.name));
    };
    let number = |key: &str| mtl.unknown_param.get(key).and_then(|v| v.split_whitespace().next()?.parse::<f32>().ok());
    let mut m = Material {
        ambient: mtl.ambient.map(Vec3::from).unwrap_or(diffuse),
        diffuse,
        specular: mtl.specular.map(Vec3::from).unwrap_or(Vec3::ZERO),
        shininess,
        roughness: number("Pr").unwrap_or_else(|| (2.0 / (shininess.max(0.0) + 2.0)).sqrt()),
        ior: mtl.optical_density.unwrap_or(defaults.ior),
        isotropy: number("aniso").map_or(defaults.isotropy, |a| 1.0 - a),
        emission: mtl.emissive.map(Vec3::from).unwrap_or(Vec3::ZERO),
        ..defaults
    };
    if !(1.0..=10.0).contains(&m.ior) {
        warn("Ni", format!("Ni {} is outside [1, 10]; using {}", m.ior, defaults.ior));
        m.ior = defaults.ior;
    }
    let mut metallic = number("Pm").unwrap_or(0.0);
    for (name, value, lo, hi) in [
        ("Ns", &mut m.shininess, 0.0, 1.0e4),
        ("Pr", &mut m.roughness, 0.0, 1.0),
        ("aniso", &mut m.isotropy, 0.0, 1.0),
        ("Pm", &mut metallic, 0.0, 1.0),
    ] {
        if !(lo..=hi).contains(value) || value.is_nan() {
            warn(name, format!("{name} gives {value}, outside [{lo}, {hi}]; clamped"));
            *value = if value.is_nan() { lo } else { value.clamp(lo, hi) };
        }
    }
    // The PBR extension (Pr, Pm, …, as Blender writes it) describes the surface as glTF does: physical.
    if PBR_KEYS.iter().any(|k| mtl.unknown_param.contains_key(*k)) {
        physical(&mut m, number("Pr").is_some(), metallic);
        let unread: Vec<&str> =
            UNREAD_PBR_KEYS.iter().copied().filter(|k| mtl.unknown_param.contains_key(*k)).collect();
        if !unread.is_empty() {
            warn(
                unread[0],
                format!(
                    "{} (sheen, clearcoat, their maps) not drawn: shadelab draws base colour, metallic and roughness",
                    unread.join(", ")
                ),
            );
        }
    }
    for (name, c) in [("Ka", &mut m.ambient), ("Kd", &mut m.diffuse), ("Ks", &mut m.specular), ("Ke", &mut m.emission)]
    {
        if c.min_element() < 0.0 {
            warn(name, format!("{name} {c} has negative components; clamped to 0"));
            *c = c.max(Vec3::ZERO);
        }
        if c.max_element() > crate::model::shading::MAX_COLOUR {
            warn(name, format!("{name} {c} is above {:e}; clamped", crate::model::shading::MAX_COLOUR));
            *c = c.min(Vec3::splat(crate::model::shading::MAX_COLOUR));
        }
    }
    m
}

/// The keys of MTL's PBR extension that make a material physical.
const PBR_KEYS: [&str; 9] = ["Pr", "Pm", "Ps", "Pc", "Pcr", "map_Pr", "map_Pm", "map_Ps", "aniso"];
/// Those of them shadelab does not draw.
const UNREAD_PBR_KEYS: [&str; 6] = ["Ps", "Pc", "Pcr", "map_Pr", "map_Pm", "map_Ps"];

/// `m` read as a PBR MTL material, as glTF's is (gltf_file.rs): its Kd the base colour, `metallic` (Pm) of it a
/// metal's F0 (mix(F0 of Ni, Kd, Pm), a conductor of k = 0) and the rest diffuse; its Pr perceptual, the
/// roughness α = Pr² (without Pr, the Beckmann width of its Ns lobe as it is); m_spec 1 (the Fresnel term is the
/// colour) and m_amb what it reflects of uniform light; declared glTF's model.
fn physical(m: &mut Material, perceptual: bool, metallic: f32) {
    use crate::model::shading::{Pbr, Reflection, albedo, blinn_exponent};
    let base = m.diffuse;
    let alpha = if perceptual { (m.roughness * m.roughness).max(0.01) } else { m.roughness.max(0.01) };
    let dielectric = ((m.ior - 1.0) / (m.ior + 1.0)).powi(2);
    let f0 = Vec3::splat(dielectric).lerp(base, metallic);
    m.roughness = alpha;
    m.shininess = blinn_exponent(f64::from(alpha)) as f32;
    m.diffuse = base * (1.0 - metallic);
    m.specular = Vec3::ONE;
    m.conductor = (metallic > 0.0).then(|| Pbr::conductor(f0));
    m.ambient = albedo::uniform_albedo(m.diffuse, f0, alpha);
    m.physical = true;
    m.declared = Some(Reflection::Gltf);
}

/// `usemtl` names (with their lines) that no loaded material has.
fn unknown_materials(path: &Path, used: &[(usize, String)], materials: &[tobj::Material]) -> Vec<String> {
    used.iter()
        .filter(|(_, name)| !materials.iter().any(|m| m.name == *name))
        .map(|(line, name)| {
            format!("{}:{line}: material {name:?} is not defined; using the default material", path.display())
        })
        .collect()
}

/// What the checks gather beside tobj's parse.
struct Scanned {
    /// Line and point statements (`l`, `p`), which tobj skips.
    skipped: usize,
    /// Each `usemtl`'s line and name.
    materials: Vec<(usize, String)>,
}

/// Checks numbers and face indices line by line, so errors carry a line number; counts the statements tobj
/// skips and notes the materials used.
fn scan_obj(path: &Path, mut reader: impl std::io::BufRead) -> Result<Scanned, SceneError> {
    let mut counts = [0usize; 3]; // v, vt, vn
    let mut scanned = Scanned { skipped: 0, materials: Vec::new() };
    let mut raw = String::new();
    for i in 0.. {
        raw.clear();
        match reader.read_line(&mut raw) {
            Ok(0) => break,
            Ok(_) => {}
            Err(e) if e.kind() == std::io::ErrorKind::InvalidData => {
                return Err(SceneError::io(path, &crate::util::not_utf8("OBJ file")));
            }
            Err(e) => return Err(SceneError::io(path, &e)),
        }
        if let Some(name) = raw.trim().strip_prefix("usemtl").map(str::trim).filter(|n| !n.is_empty()) {
            scanned.materials.push((i + 1, name.to_string()));
        }
        let line = raw.split('#').next().unwrap_or("").trim();
        let mut words = line.split_whitespace();
        let Some(keyword) = words.next() else { continue };
        let err = |message: String| SceneError::at(path, Some(i + 1), message);
        match keyword {
            "v" | "vt" | "vn" => {
                let slot = ["v", "vt", "vn"].iter().position(|k| *k == keyword).expect("matched above");
                let needed = if keyword == "vt" { 1 } else { 3 };
                let values: Vec<&str> = words.collect();
                if values.len() < needed {
                    return Err(err(format!("`{keyword}` needs {needed} numbers, found {}", values.len())));
                }
                for v in values.iter().take(if keyword == "vt" { 2 } else { 3 }) {
                    match v.parse::<f32>() {
                        Ok(x) if x.is_finite() => {}
                        Ok(_) => return Err(err(format!("coordinate {v:?} is not a finite number"))),
                        Err(_) => return Err(err(format!("coordinate {v:?} is not a number"))),
                    }
                }
                counts[slot] += 1;
            }
            "f" => {
                let count = words.clone().count();
                if count < 3 {
                    return Err(err(format!("a face needs at least 3 vertices, this one has {count}")));
                }
                for corner in words {
                    for (k, index) in corner.split('/').enumerate().take(3) {
                        if index.is_empty() && k > 0 {
                            continue;
                        }
                        let (what, plural) = [
                            ("vertex", "vertices"),
                            ("texture coordinate", "texture coordinates"),
                            ("normal", "normals"),
                        ][k];
                        let n: i64 =
                            index.parse().map_err(|_| err(format!("face index {index:?} is not an integer")))?;
                        let available = counts[k] as i64;
                        let resolved = if n < 0 { available + n + 1 } else { n };
                        if n == 0 || resolved < 1 || resolved > available {
                            return Err(err(format!(
                                "face {what} index {n} is out of range: {available} {plural} are defined above this line \
                                 (indices start at 1; negative ones count back from the last)"
                            )));
                        }
                    }
                }
            }
            "l" | "p" => scanned.skipped += 1,
            _ => {}
        }
    }
    Ok(scanned)
}

/// How tobj parses an OBJ for shadelab (and for `bench --only load`'s floor): one index a corner, polygons
/// triangulated, points and lines skipped.
pub const LOAD_OPTIONS: tobj::LoadOptions =
    tobj::LoadOptions { single_index: true, triangulate: true, ignore_points: true, ignore_lines: true };

/// The MTL statements that take a colour: three numbers, or one for a grey.
const COLOUR_KEYWORDS: [&str; 5] = ["Ka", "Kd", "Ks", "Ke", "Tf"];

/// The MTL text with each colour statement of one number (`Kd 0.5`, a grey as the format allows) written as
/// three.
fn greys_as_triples(text: &str) -> std::borrow::Cow<'_, str> {
    let colour = |l: &str| {
        let mut words = l.split('#').next().unwrap_or("").split_whitespace();
        words.next().is_some_and(|k| COLOUR_KEYWORDS.contains(&k)) && words.count() == 1
    };
    if !text.lines().any(colour) {
        return std::borrow::Cow::Borrowed(text);
    }
    let lines: Vec<String> = text
        .lines()
        .map(|l| {
            if !colour(l) {
                return l.to_string();
            }
            let mut words = l.split('#').next().unwrap_or("").split_whitespace();
            let (keyword, v) = (words.next().unwrap_or(""), words.next().unwrap_or(""));
            format!("{keyword} {v} {v} {v}")
        })
        .collect();
    std::borrow::Cow::Owned(lines.join("\n") + "\n")
}

/// Checks an MTL's numbers; returns, per material, the line of each keyword (for messages).
fn scan_mtl(path: &Path, text: &str) -> Result<HashMap<String, HashMap<String, usize>>, SceneError> {
    let mut lines: HashMap<String, HashMap<String, usize>> = HashMap::new();
    let mut current: Option<String> = None;
    let mut in_material = false;
    for (i, raw) in text.lines().enumerate() {
        let line = raw.split('#').next().unwrap_or("").trim();
        let mut words = line.split_whitespace();
        let Some(keyword) = words.next() else { continue };
        let err = |message: String| SceneError::at(path, Some(i + 1), message);
        let count = match keyword {
            "newmtl" => {
                let Some(name) = words.next() else {
                    return Err(err("`newmtl` needs a material name".into()));
                };
                current = Some(name.to_string());
                in_material = true;
                continue;
            }
            k if COLOUR_KEYWORDS.contains(&k) => 3,
            "Ns" | "Ni" | "d" | "Tr" | "Pr" | "Pm" | "aniso" | "illum" => 1,
            _ => 0,
        };
        if let Some(name) = current.as_ref().filter(|_| in_material) {
            lines.entry(name.clone()).or_default().insert(keyword.to_string(), i + 1);
        }
        if count == 0 {
            continue; // a texture or other statement: its line is kept for messages
        }
        if !in_material {
            return Err(err(format!("`{keyword}` before any `newmtl`")));
        }
        let values: Vec<&str> = words.collect();
        if values.len() < count.min(1) || (count == 3 && values.len() != 1 && values.len() < 3) {
            return Err(err(format!("`{keyword}` needs {count} number(s)")));
        }
        for v in values.iter().take(count) {
            // Read as f64: a value beyond f32's range (Ns 1e39) is a number, clamped later, not a broken file.
            if !v.parse::<f64>().is_ok_and(f64::is_finite) {
                return Err(err(format!("`{keyword}` value {v:?} is not a finite number")));
            }
        }
    }
    Ok(lines)
}
