//! glTF 2.0, `.gltf` (JSON with external or `data:` buffers) and `.glb` (binary), through the gltf crate: the
//! default scene's node tree with its transforms, each triangle primitive a part with its positions, normals and
//! texture coordinates, and its material's base colour (factor and texture). Metallic-roughness is mapped to the
//! lecture's parameters (docs/scene-files.md, "glTF"). Every accessor's byte range is checked against its buffer before it is
//! read, and buffers and images are read within the same limits as every other file.

use std::path::Path;

use glam::{Mat3, Mat4, Vec2, Vec3, Vec4};

use super::geometry::NormalMode;
use super::gltf_uri::read_uri;
use super::mesh::{Mesh, Vertex};
use super::part::{FileCamera, FileLight, LoadedModel, ModelPart, finish_mesh};
use super::{LightKind, MAX_MESH_BYTES, SceneError, Shape, gltf_material};

/// Loads the glTF or GLB file `path`.
pub fn load(path: &Path, normals: Option<NormalMode>) -> Result<LoadedModel, SceneError> {
    let at = |e: String| SceneError::at(path, None, e);
    let bytes =
        crate::util::read_limited(path, crate::util::limits::OBJ, "glTF file").map_err(|e| SceneError::io(path, &e))?;
    let gltf = parse(&bytes).map_err(|e| at(e.message()))?;
    let dir = path.parent().unwrap_or(Path::new(".")).to_path_buf();
    let mut buffers = Vec::new();
    for buffer in gltf.document.buffers() {
        let data = match buffer.source() {
            ::gltf::buffer::Source::Bin => {
                gltf.blob.clone().ok_or_else(|| at("a buffer is the GLB's binary chunk, which it lacks".into()))?
            }
            ::gltf::buffer::Source::Uri(uri) => read_uri(&dir, uri).map_err(|e| at(format!("buffer {uri:?}: {e}")))?,
        };
        if data.len() < buffer.length() {
            return Err(at(format!(
                "buffer {} declares {} bytes but holds {}",
                buffer.index(),
                buffer.length(),
                data.len()
            )));
        }
        buffers.push(data);
    }
    let mut warnings = Vec::new();
    // Optional extensions: the file reads without them, drawn as if they were not there (one notice).
    let used: Vec<&str> = gltf.document.extensions_used().filter(|e| !IMPLEMENTED.contains(e)).collect();
    if !used.is_empty() {
        warnings.push(format!(
            "{}: uses the glTF extension{} {}, which shadelab does not implement: drawn without {}",
            path.display(),
            if used.len() > 1 { "s" } else { "" },
            used.join(", "),
            if used.len() > 1 { "them" } else { "it" }
        ));
    }
    let mut textures = gltf_material::Textures::new();
    let mut parts = Vec::new();
    let (mut lights, mut cameras) = (Vec::new(), Vec::new());
    let scene = gltf.document.default_scene().or_else(|| gltf.document.scenes().next());
    let roots: Vec<::gltf::Node> = match &scene {
        Some(s) => s.nodes().collect(),
        None => gltf.document.nodes().collect(),
    };
    instance_count(&roots).map_err(at)?;
    let mut stack: Vec<(::gltf::Node, Mat4, usize)> = roots.into_iter().map(|n| (n, Mat4::IDENTITY, 0)).collect();
    while let Some((node, parent, depth)) = stack.pop() {
        if depth > 256 {
            return Err(at("the node tree is deeper than 256 levels (a cycle?)".into()));
        }
        let world = parent * Mat4::from_cols_array_2d(&node.transform().matrix());
        stack.extend(node.children().map(|c| (c, world, depth + 1)));
        if let Some(light) = node.light() {
            lights.push(file_light(&light, world));
        }
        if let Some(camera) = node.camera() {
            match file_camera(&camera, world) {
                Some(c) => cameras.push(c),
                None => warnings.push(format!(
                    "{}: camera {} is orthographic or degenerate, which shadelab does not draw (--view camera:N \
                     takes the file's perspective cameras)",
                    path.display(),
                    camera.index()
                )),
            }
        }
        let Some(mesh) = node.mesh() else { continue };
        let mesh_name = mesh.name().map_or_else(|| format!("mesh {}", mesh.index()), str::to_string);
        // Primitives of one mesh that share a material (and whether the file gave normals) are one part, as an
        // exporter that splits a mesh at 65,536 vertices meant: one object, one draw.
        let materials: Vec<Option<usize>> = mesh.primitives().map(|p| p.material().index()).collect();
        let one_material = materials.windows(2).all(|w| w[0] == w[1]);
        let mut joined: Vec<(Option<usize>, bool, usize)> = Vec::new();
        for (k, primitive) in mesh.primitives().enumerate() {
            let name = if one_material { mesh_name.clone() } else { format!("{mesh_name}/{k}") };
            if primitive.mode() != ::gltf::mesh::Mode::Triangles {
                warnings.push(format!(
                    "{}: {name}: {:?} primitives are skipped (triangles only)",
                    path.display(),
                    primitive.mode()
                ));
                continue;
            }
            let (raw, had_normals) = read_primitive(&primitive, &buffers).map_err(|e| at(format!("{name}: {e}")))?;
            let placed = transformed(&raw, world);
            let surface =
                gltf_material::material(path, &dir, &buffers, &primitive.material(), &mut textures, &mut warnings)
                    .map_err(|e| at(format!("{name}: {e}")))?;
            let mut placed = placed;
            if let Some(map) = surface.uv {
                placed.vertices.iter_mut().for_each(|v| v.uv = map.transform_point2(Vec2::from(v.uv)).into());
            }
            let mesh = finish_mesh(path, &name, placed, had_normals, normals, &mut warnings);
            let key = primitive.material().index();
            if let Some(&(_, _, part)) = joined.iter().find(|j| j.0 == key && j.1 == had_normals) {
                let part: &mut ModelPart = &mut parts[part];
                part.mesh.append(mesh);
                continue;
            }
            joined.push((key, had_normals, parts.len()));
            let gltf_material::Surface { material, texture, maps, .. } = surface;
            parts.push(ModelPart { name, mesh, material, texture, maps, had_normals });
        }
    }
    if parts.is_empty() {
        return Err(at("the file has no triangle meshes in its scene".into()));
    }
    Ok(LoadedModel { parts, warnings, lights, cameras })
}

/// The most node instances a file's tree may make (a node listed as the child of several is placed once for each
/// path to it: a DAG of n nodes can make 2^n).
pub const MAX_NODE_INSTANCES: u64 = 1 << 20;

/// The most primitives a file's tree may place, counting every instance.
pub const MAX_PRIMITIVE_INSTANCES: u64 = 1 << 16;

/// Counts, before any is placed, the node instances, primitive instances and mesh bytes the tree from `roots`
/// makes — each node once, its counts summed over its children (a DAG counted, not walked) — and fails past
/// [`MAX_NODE_INSTANCES`], [`MAX_PRIMITIVE_INSTANCES`] or [`MAX_MESH_BYTES`], or on a cycle.
fn instance_count(roots: &[::gltf::Node]) -> Result<(), String> {
    #[derive(Clone, Copy)]
    struct Count {
        nodes: u64,
        primitives: u64,
        bytes: u64,
    }
    let add = |a: Count, b: Count| Count {
        nodes: a.nodes.saturating_add(b.nodes),
        primitives: a.primitives.saturating_add(b.primitives),
        bytes: a.bytes.saturating_add(b.bytes),
    };
    let own = |node: &::gltf::Node| {
        let mut count = Count { nodes: 1, primitives: 0, bytes: 0 };
        for primitive in node.mesh().iter().flat_map(|m| m.primitives()) {
            let vertices = primitive.get(&::gltf::Semantic::Positions).map_or(0, |a| a.count() as u64);
            let indices = primitive.indices().map_or(vertices, |a| a.count() as u64);
            count.primitives += 1;
            count.bytes = count.bytes.saturating_add(Shape::mesh_bytes((vertices, indices)));
        }
        count
    };
    // None: on the path being counted (met again, a cycle); Some: counted.
    let mut counts: std::collections::HashMap<usize, Option<Count>> = std::collections::HashMap::new();
    let mut total = Count { nodes: 0, primitives: 0, bytes: 0 };
    for root in roots {
        let mut stack = vec![(root.clone(), false)];
        while let Some((node, children_done)) = stack.pop() {
            let index = node.index();
            if children_done {
                let sum = node.children().fold(own(&node), |sum, c| match counts.get(&c.index()) {
                    Some(Some(count)) => add(sum, *count),
                    _ => sum,
                });
                counts.insert(index, Some(sum));
                continue;
            }
            match counts.get(&index) {
                Some(Some(_)) => continue,
                Some(None) => return Err(format!("node {index} is its own descendant (the node tree has a cycle)")),
                None => {}
            }
            counts.insert(index, None);
            stack.push((node.clone(), true));
            for child in node.children() {
                match counts.get(&child.index()) {
                    Some(Some(_)) => {}
                    Some(None) => {
                        return Err(format!(
                            "node {} is its own descendant (the node tree has a cycle)",
                            child.index()
                        ));
                    }
                    None => stack.push((child, false)),
                }
            }
        }
        if let Some(Some(count)) = counts.get(&root.index()) {
            total = add(total, *count);
        }
    }
    let shared = "a node listed as the child of several is placed once for each path to it";
    if total.nodes > MAX_NODE_INSTANCES {
        return Err(format!(
            "its node tree places {} node instances, more than the {MAX_NODE_INSTANCES} shadelab takes ({shared}): \
             give each node one parent",
            total.nodes
        ));
    }
    if total.primitives > MAX_PRIMITIVE_INSTANCES {
        return Err(format!(
            "its node tree places {} primitives, more than the {MAX_PRIMITIVE_INSTANCES} shadelab takes ({shared}): \
             join primitives that share a material",
            total.primitives
        ));
    }
    if total.bytes > MAX_MESH_BYTES {
        return Err(format!(
            "its node tree places {} MiB of meshes, more than the {} MiB shadelab takes ({shared})",
            total.bytes >> 20,
            MAX_MESH_BYTES >> 20
        ));
    }
    Ok(())
}

/// A KHR_lights_punctual light at its node's place: a point or spot at the node's origin, shining (directional,
/// spot) along its −Z; cone angles clamped to glTF's 0 ≤ inner ≤ outer ≤ π/2.
fn file_light(light: &::gltf::khr_lights_punctual::Light, world: Mat4) -> FileLight {
    use ::gltf::khr_lights_punctual::Kind;
    let position = world.transform_point3(Vec3::ZERO);
    let direction = world.transform_vector3(Vec3::NEG_Z).normalize_or(Vec3::NEG_Z);
    let kind = match light.kind() {
        Kind::Directional => LightKind::Directional { direction },
        Kind::Point => LightKind::Point { position },
        Kind::Spot { inner_cone_angle, outer_cone_angle } => {
            let right = std::f32::consts::FRAC_PI_2;
            let outer = if outer_cone_angle.is_finite() { outer_cone_angle.clamp(0.0, right) } else { right / 2.0 };
            let inner = if inner_cone_angle.is_finite() { inner_cone_angle.clamp(0.0, outer) } else { 0.0 };
            LightKind::Spot { position, direction, inner, outer }
        }
    };
    let intensity = if light.intensity().is_finite() { light.intensity().max(0.0) } else { 0.0 };
    let colour = Vec3::from(light.color()).max(Vec3::ZERO);
    FileLight { kind, intensity: if colour.is_finite() { colour * intensity } else { Vec3::ZERO } }
}

/// A perspective camera at its node's place, looking along its −Z with +Y up (`None` for an orthographic one or
/// a node that flattens it).
fn file_camera(camera: &::gltf::Camera, world: Mat4) -> Option<FileCamera> {
    let ::gltf::camera::Projection::Perspective(p) = camera.projection() else { return None };
    let position = world.transform_point3(Vec3::ZERO);
    let forward = world.transform_vector3(Vec3::NEG_Z).try_normalize()?;
    let up = world.transform_vector3(Vec3::Y).try_normalize()?;
    let fov = p.yfov().to_degrees();
    let fine = position.is_finite() && fov.is_finite() && fov > 0.0 && fov < 180.0 && p.znear().is_finite();
    fine.then_some(FileCamera {
        position,
        forward,
        up,
        fov_y_degrees: fov,
        near: p.znear(),
        far: p.zfar().filter(|f| f.is_finite() && *f > p.znear()),
    })
}

/// The extensions this reader implements: a file requiring only these is read; the rest are refused when
/// required and named once when used.
pub const IMPLEMENTED: [&str; 4] =
    ["KHR_lights_punctual", "KHR_materials_emissive_strength", "KHR_materials_ior", "KHR_texture_transform"];

/// Why a glTF file was not read.
enum Unread {
    /// It requires extensions shadelab does not implement.
    Requires(Vec<String>),
    /// It is not valid glTF.
    Invalid(String),
}

impl From<String> for Unread {
    fn from(e: String) -> Self {
        Self::Invalid(e)
    }
}

impl Unread {
    fn message(self) -> String {
        match self {
            Self::Requires(names) => format!(
                "requires the glTF extension{} {}, which shadelab does not implement; export the model without it \
                 (in Blender's glTF export: Compression off)",
                if names.len() > 1 { "s" } else { "" },
                names.join(", ")
            ),
            Self::Invalid(e) => format!("not a valid glTF file: {e}"),
        }
    }
}

/// The document and binary chunk of a `.gltf` or `.glb` file. Every index the JSON holds is checked against the
/// array it names before the gltf crate validates the rest: its validation indexes some arrays unchecked.
fn parse(bytes: &[u8]) -> Result<::gltf::Gltf, Unread> {
    let (json, blob) = if bytes.starts_with(b"glTF") {
        let glb = ::gltf::binary::Glb::from_slice(bytes).map_err(|e| e.to_string())?;
        (glb.json.into_owned(), glb.bin.map(std::borrow::Cow::into_owned))
    } else {
        (bytes.to_vec(), None)
    };
    // A byte order mark before the JSON (some exporters write one; JSON allows none) is not part of it.
    let json = json.strip_prefix(b"\xEF\xBB\xBF".as_slice()).map_or(json.clone(), <[u8]>::to_vec);
    let value: serde_json::Value = serde_json::from_slice(&json).map_err(|e| e.to_string())?;
    let mut required = extensions(&value, "extensionsRequired");
    required.retain(|e| !IMPLEMENTED.contains(&e.as_str()));
    if !required.is_empty() {
        // Checked first: a required extension changes how the file must be read (Draco's accessors have no
        // buffer view), so whatever else would be said of it is beside the point.
        return Err(Unread::Requires(required));
    }
    check_indices(&value, &value, "")?;
    let root: ::gltf::json::Root = serde_json::from_value(value).map_err(|e| e.to_string())?;
    let document = ::gltf::Document::from_json(root).map_err(|e| e.to_string())?;
    Ok(::gltf::Gltf { document, blob })
}

/// The names in the top-level string array `key` (`extensionsRequired`, `extensionsUsed`) of a glTF document.
fn extensions(value: &serde_json::Value, key: &str) -> Vec<String> {
    value.get(key).and_then(|v| v.as_array()).map_or_else(Vec::new, |names| {
        names.iter().map(|n| n.as_str().map_or_else(|| n.to_string(), str::to_string)).collect()
    })
}

/// The top-level array an index under `key` names (at `parent`, the key holding the object it is in).
fn indexed_array(parent: &str, key: &str) -> Option<&'static str> {
    Some(match (parent, key) {
        (_, "bufferView") => "bufferViews",
        (_, "buffer") => "buffers",
        (_, "mesh") => "meshes",
        (_, "skin") => "skins",
        (_, "camera") => "cameras",
        (_, "material") => "materials",
        (_, "children" | "joints" | "skeleton" | "node") => "nodes",
        ("scenes", "nodes") => "nodes",
        ("", "scene") => "scenes",
        ("textures", "source") => "images",
        ("textures", "sampler") => "samplers",
        (_, "index") => "textures",
        ("primitives", "indices") => "accessors",
        (_, "attributes" | "targets" | "input" | "output" | "inverseBindMatrices") => "accessors",
        _ => return None,
    })
}

/// Fails on an index in `value` (found under `parent`) past the end of the array of `root` it names.
fn check_indices(root: &serde_json::Value, value: &serde_json::Value, parent: &str) -> Result<(), String> {
    use serde_json::Value;
    match value {
        Value::Array(items) => items.iter().try_for_each(|v| check_indices(root, v, parent)),
        Value::Object(fields) => {
            for (key, v) in fields {
                // Animation samplers index their own animation's samplers: not a top-level array.
                let target = if parent == "channels" && key == "sampler" { None } else { indexed_array(parent, key) };
                // A node's light names one of the lights KHR_lights_punctual lists at the top.
                let target = if parent == "KHR_lights_punctual" && key == "light" { Some("lights") } else { target };
                if let Some(array) = target {
                    let at = if array == "lights" {
                        "/extensions/KHR_lights_punctual/lights".to_string()
                    } else {
                        format!("/{array}")
                    };
                    let len = root.pointer(&at).and_then(Value::as_array).map_or(0, Vec::len);
                    let mut indices: Vec<&Value> = match v {
                        Value::Array(a) => a.iter().collect(),
                        Value::Object(o) => o.values().collect(),
                        other => vec![other],
                    };
                    if let Value::Array(targets) = v {
                        // Morph targets: an array of objects of accessor indices.
                        if targets.iter().all(Value::is_object) {
                            indices = targets
                                .iter()
                                .flat_map(|t| t.as_object().into_iter().flat_map(|o| o.values()))
                                .collect();
                        }
                    }
                    for i in indices {
                        if let Some(n) = i.as_u64().filter(|&n| n >= len as u64) {
                            return Err(format!("`{key}` names {array} {n}, but the file has {len}"));
                        } else if i.is_number() && i.as_u64().is_none() {
                            return Err(format!("`{key}` is {i}, not an index"));
                        }
                    }
                }
                check_indices(root, v, key)?;
            }
            Ok(())
        }
        _ => Ok(()),
    }
}

/// Checks that `accessor` lies inside its buffer, has the `dimensions` and one of the `types` expected, and is
/// not sparse (which this reader does not take).
fn check_accessor(
    accessor: &::gltf::Accessor,
    buffers: &[Vec<u8>],
    what: &str,
    dimensions: ::gltf::accessor::Dimensions,
    types: &[::gltf::accessor::DataType],
) -> Result<(), String> {
    if accessor.sparse().is_some() {
        return Err(format!("its {what} accessor is sparse, which shadelab does not read"));
    }
    if accessor.dimensions() != dimensions || !types.contains(&accessor.data_type()) {
        return Err(format!(
            "its {what} accessor is {:?} {:?}; expected {dimensions:?} of {types:?}",
            accessor.dimensions(),
            accessor.data_type()
        ));
    }
    let view = accessor.view().ok_or_else(|| format!("its {what} accessor has no buffer view"))?;
    let buffer = &buffers[view.buffer().index()];
    let view_end = view.offset().checked_add(view.length()).filter(|&e| e <= buffer.len());
    let view_end = view_end.ok_or_else(|| format!("its {what} buffer view reaches past its buffer's end"))?;
    let size = accessor.size();
    let stride = view.stride().unwrap_or(size);
    let count = accessor.count();
    if count == 0 {
        return Err(format!("its {what} accessor has no elements (count 0): give it some, or remove the primitive"));
    }
    let end = (count.checked_sub(1))
        .and_then(|n| n.checked_mul(stride))
        .and_then(|n| n.checked_add(size))
        .and_then(|n| n.checked_add(accessor.offset()));
    match end {
        Some(end) if count > 0 && stride >= size && end <= view_end - view.offset() => Ok(()),
        _ => Err(format!(
            "its {what} accessor ({count} items of {size} bytes, stride {stride}, from byte {}) reaches past its \
             buffer view ({} bytes)",
            accessor.offset(),
            view.length()
        )),
    }
}

/// The primitive's vertices and triangles in its own space, and whether it had normals.
fn read_primitive(primitive: &::gltf::Primitive, buffers: &[Vec<u8>]) -> Result<(Mesh, bool), String> {
    use ::gltf::Semantic;
    use ::gltf::accessor::{DataType as T, Dimensions as D};
    let float = [T::F32];
    for (semantic, accessor) in primitive.attributes() {
        match semantic {
            Semantic::Positions => check_accessor(&accessor, buffers, "POSITION", D::Vec3, &float)?,
            Semantic::Normals => check_accessor(&accessor, buffers, "NORMAL", D::Vec3, &float)?,
            Semantic::TexCoords(0) => {
                check_accessor(&accessor, buffers, "TEXCOORD_0", D::Vec2, &[T::F32, T::U8, T::U16])?
            }
            Semantic::Colors(0) => {
                let dimensions = accessor.dimensions();
                let ok = [D::Vec3, D::Vec4].contains(&dimensions);
                let dims = if ok { dimensions } else { D::Vec4 };
                check_accessor(&accessor, buffers, "COLOR_0", dims, &[T::F32, T::U8, T::U16])?
            }
            _ => {}
        }
    }
    if let Some(indices) = primitive.indices() {
        check_accessor(&indices, buffers, "indices", D::Scalar, &[T::U8, T::U16, T::U32])?;
    }
    let reader = primitive.reader(|b| buffers.get(b.index()).map(Vec::as_slice));
    let positions: Vec<[f32; 3]> = reader.read_positions().ok_or("it has no POSITION attribute")?.collect();
    let normals: Option<Vec<[f32; 3]>> = reader.read_normals().map(Iterator::collect);
    let uvs: Option<Vec<[f32; 2]>> = reader.read_tex_coords(0).map(|t| t.into_f32().collect());
    // COLOR_0 is linear and scales the base colour: kept as the sRGB codes a vertex colour is.
    let colours: Option<Vec<[f32; 4]>> = reader.read_colors(0).map(|c| c.into_rgba_f32().collect());
    if normals.as_ref().is_some_and(|n| n.len() != positions.len())
        || uvs.as_ref().is_some_and(|t| t.len() != positions.len())
        || colours.as_ref().is_some_and(|c| c.len() != positions.len())
    {
        return Err("its attributes have different counts".into());
    }
    let vertices: Vec<Vertex> = positions
        .iter()
        .enumerate()
        .map(|(i, &p)| {
            let n = normals.as_ref().map_or(Vec3::ZERO, |n| Vec3::from(n[i]));
            let uv = uvs.as_ref().map_or(Vec2::ZERO, |t| Vec2::from(t[i]));
            let mut vertex = Vertex::new(Vec3::from(p), n, uv, Vec4::ZERO);
            if let Some(c) = &colours {
                let [r, g, b, _] = c[i].map(|v| crate::model::image::encode_srgb(v.clamp(0.0, 1.0)));
                vertex.colour = [r, g, b, 255];
            }
            vertex
        })
        .collect();
    if let Some(i) = vertices.iter().position(|v| !Vec3::from(v.position).is_finite()) {
        return Err(format!("vertex {i} has a coordinate that is not a finite number"));
    }
    let indices: Vec<u32> = match reader.read_indices() {
        Some(i) => i.into_u32().collect(),
        None => (0..vertices.len() as u32).collect(),
    };
    if let Some(&bad) = indices.iter().find(|&&i| i as usize >= vertices.len()) {
        return Err(format!("an index names vertex {bad}; it has {} vertices", vertices.len()));
    }
    let whole = indices.len() / 3 * 3;
    if whole == 0 {
        return Err("it has no triangles".into());
    }
    Ok((Mesh::new(vertices, indices[..whole].to_vec()), normals.is_some()))
}

/// The mesh placed by its node's world matrix: positions by it, normals by its inverse transpose; a mirroring
/// matrix turns the faces so that their front stays where the normals point.
fn transformed(mesh: &Mesh, world: Mat4) -> Mesh {
    let normal_matrix = Mat3::from_mat4(world).inverse().transpose();
    let mut out = mesh.clone();
    for v in &mut out.vertices {
        v.position = world.transform_point3(Vec3::from(v.position)).into();
        v.normal = (normal_matrix * Vec3::from(v.normal)).normalize_or_zero().into();
    }
    if Mat3::from_mat4(world).determinant() < 0.0 {
        out.indices.chunks_exact_mut(3).for_each(|t| t.swap(1, 2));
    }
    out
}
