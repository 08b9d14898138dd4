//! Model files beyond OBJ: PLY (ASCII and binary, with and without normals) and STL (binary and ASCII) open as
//! the same model the OBJ of the same mesh is, framed and rendered alike; a scene file's `mesh =` takes them.

use crate::common;

use common::temp_dir;

use std::path::Path;

use common::with_gpu;
use shadelab::gpu::capture::{HeadlessRenderer, RenderRequest};
use shadelab::model::image::Rgba8Image;
use shadelab::model::scene::{Mesh, Scene, Shape, obj_export};
use shadelab::model::shading::{Reflection, Variant};

fn ply_binary(mesh: &Mesh, normals: bool) -> Vec<u8> {
    let normal_props = if normals { "property float nx\nproperty float ny\nproperty float nz\n" } else { "" };
    let mut b = format!(
        "ply\nformat binary_little_endian 1.0\ncomment written by a shadelab test\nelement vertex {}\n\
         property float x\nproperty float y\nproperty float z\n{normal_props}element face {}\n\
         property list uchar int vertex_indices\nend_header\n",
        mesh.vertices.len(),
        mesh.triangle_count()
    )
    .into_bytes();
    for v in &mesh.vertices {
        let values = if normals { [v.position, v.normal].concat() } else { v.position.to_vec() };
        values.iter().for_each(|c| b.extend(c.to_le_bytes()));
    }
    for t in mesh.indices.chunks_exact(3) {
        b.push(3);
        t.iter().for_each(|&i| b.extend((i as i32).to_le_bytes()));
    }
    b
}

fn ply_ascii(mesh: &Mesh) -> String {
    let mut s = format!(
        "ply\nformat ascii 1.0\nelement vertex {}\nproperty float x\nproperty float y\nproperty float z\n\
         element face {}\nproperty list uchar int vertex_indices\nend_header\n",
        mesh.vertices.len(),
        mesh.triangle_count()
    );
    for v in &mesh.vertices {
        s += &format!("{} {} {}\n", v.position[0], v.position[1], v.position[2]);
    }
    for t in mesh.indices.chunks_exact(3) {
        s += &format!("3 {} {} {}\n", t[0], t[1], t[2]);
    }
    s
}

fn corners(mesh: &Mesh) -> impl Iterator<Item = [[f32; 3]; 3]> + '_ {
    mesh.indices.chunks_exact(3).map(|t| [t[0], t[1], t[2]].map(|i| mesh.vertices[i as usize].position))
}

fn stl_binary(mesh: &Mesh) -> Vec<u8> {
    let mut b = vec![0u8; 80];
    b.extend((mesh.triangle_count() as u32).to_le_bytes());
    for tri in corners(mesh) {
        b.extend([0u8; 12]);
        tri.iter().flatten().for_each(|c| b.extend(c.to_le_bytes()));
        b.extend([0u8; 2]);
    }
    b
}

fn stl_ascii(mesh: &Mesh) -> String {
    let mut s = "solid ball\n".to_string();
    for [a, b, c] in corners(mesh) {
        s += "facet normal 0 0 0\nouter loop\n";
        for p in [a, b, c] {
            s += &format!("vertex {} {} {}\n", p[0], p[1], p[2]);
        }
        s += "endloop\nendfacet\n";
    }
    s + "endsolid ball\n"
}

fn render(ctx: &std::sync::Arc<shadelab::gpu::vk::Context>, path: &Path) -> Rgba8Image {
    let scene = Scene::open(path.to_str().unwrap()).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let mut r = HeadlessRenderer::new(ctx, scene).unwrap();
    r.render_srgb8(&RenderRequest::new(Variant::default(), 160, 120)).unwrap()
}

/// The largest and the mean per-channel difference.
fn differences(a: &Rgba8Image, b: &Rgba8Image) -> (u8, f64) {
    let d: Vec<u8> = a.pixels.iter().zip(&b.pixels).map(|(x, y)| x.abs_diff(*y)).collect();
    (*d.iter().max().unwrap(), d.iter().map(|&x| f64::from(x)).sum::<f64>() / d.len() as f64)
}

#[test]
fn ply_and_stl_files_open_as_the_obj_of_the_same_mesh() {
    let dir = temp_dir("formats");
    let mesh = Shape::Sphere.mesh(Some(32));
    std::fs::write(dir.join("ball.obj"), obj_export::to_obj(&mesh, "ball", "test")).unwrap();
    std::fs::write(dir.join("normals.ply"), ply_binary(&mesh, true)).unwrap();
    std::fs::write(dir.join("bare.ply"), ply_binary(&mesh, false)).unwrap();
    std::fs::write(dir.join("text.ply"), ply_ascii(&mesh)).unwrap();
    std::fs::write(dir.join("ball.stl"), stl_binary(&mesh)).unwrap();
    std::fs::write(dir.join("text.stl"), stl_ascii(&mesh)).unwrap();
    for name in ["normals.ply", "bare.ply", "text.ply", "ball.stl", "text.stl"] {
        let scene = Scene::open(dir.join(name).to_str().unwrap()).unwrap();
        assert_eq!(scene.objects.len(), 1, "{name}");
        assert_eq!(scene.objects[0].name, name.split('.').next().unwrap(), "named by the file's stem");
        assert_eq!(scene.objects[0].mesh.triangle_count(), mesh.triangle_count(), "{name}");
    }
    with_gpu(|ctx| {
        let obj = render(ctx, &dir.join("ball.obj"));
        // The file's own normals: the same image.
        let (max, _) = differences(&obj, &render(ctx, &dir.join("normals.ply")));
        assert!(max <= 1, "a PLY with normals renders as the OBJ: up to {max} codes apart");
        // Normals computed from the faces (smooth within 60°) of a 32-segment sphere: close to the exact ones.
        for name in ["bare.ply", "text.ply", "ball.stl", "text.stl"] {
            let (max, mean) = differences(&obj, &render(ctx, &dir.join(name)));
            assert!(mean < 1.0 && max <= 40, "{name}: {mean:.2} codes apart on average, {max} at most");
        }
    });
    // A scene file's `mesh =` takes them too (and `obj =` still works).
    let scene = |key: &str, file: &str| {
        format!(
            "[camera]\nposition = [0.0, 0.0, 4.0]\ntarget = [0.0, 0.0, 0.0]\n\n[[object]]\n{key} = \"{file}\"\n\
             [[object]]\nobj = \"ball.obj\"\ntranslate = [2.0, 0.0, 0.0]\n"
        )
    };
    std::fs::write(dir.join("s.toml"), scene("mesh", "ball.stl")).unwrap();
    let s = shadelab::model::scene::load_scene(&dir.join("s.toml")).expect("mesh = takes an STL");
    assert_eq!(s.objects.iter().map(|o| o.name.as_str()).collect::<Vec<_>>(), ["ball", "ball"]);
    let _ = std::fs::remove_dir_all(&dir);
}

/// The mesh as glTF JSON: one buffer (positions, normals, u32 indices) as a `data:` URI, one node with `matrix`
/// (column-major), a material with `base` colour and `metallic`.
fn gltf_json(mesh: &Mesh, matrix: [f32; 16], base: [f32; 4], metallic: f32) -> (String, Vec<u8>) {
    let mut bin = Vec::new();
    mesh.vertices.iter().for_each(|v| v.position.iter().for_each(|c| bin.extend(c.to_le_bytes())));
    let normals_at = bin.len();
    mesh.vertices.iter().for_each(|v| v.normal.iter().for_each(|c| bin.extend(c.to_le_bytes())));
    let indices_at = bin.len();
    mesh.indices.iter().for_each(|i| bin.extend(i.to_le_bytes()));
    let n = mesh.vertices.len();
    let (lo, hi) = mesh.vertices.iter().fold(([f32::MAX; 3], [f32::MIN; 3]), |(lo, hi), v| {
        (std::array::from_fn(|k| lo[k].min(v.position[k])), std::array::from_fn(|k| hi[k].max(v.position[k])))
    });
    let json = serde_json::json!({
        "asset": { "version": "2.0" },
        "scene": 0,
        "scenes": [{ "nodes": [0] }],
        "nodes": [{ "mesh": 0, "matrix": matrix }],
        "meshes": [{ "name": "ball", "primitives": [{
            "attributes": { "POSITION": 0, "NORMAL": 1 }, "indices": 2, "material": 0 }] }],
        "materials": [{ "pbrMetallicRoughness": { "baseColorFactor": base, "metallicFactor": metallic,
            "roughnessFactor": 0.5 } }],
        "buffers": [{ "byteLength": bin.len() }],
        "bufferViews": [
            { "buffer": 0, "byteOffset": 0, "byteLength": normals_at },
            { "buffer": 0, "byteOffset": normals_at, "byteLength": indices_at - normals_at },
            { "buffer": 0, "byteOffset": indices_at, "byteLength": bin.len() - indices_at }],
        "accessors": [
            { "bufferView": 0, "componentType": 5126, "count": n, "type": "VEC3", "min": lo, "max": hi },
            { "bufferView": 1, "componentType": 5126, "count": n, "type": "VEC3" },
            { "bufferView": 2, "componentType": 5125, "count": mesh.indices.len(), "type": "SCALAR" }]
    });
    (json.to_string(), bin)
}

/// [`gltf_json`] at the identity, embedded, with the mesh's texture coordinates as TEXCOORD_0 (accessor 3).
fn gltf_with_uvs(mesh: &Mesh, base: [f32; 4], metallic: f32) -> serde_json::Value {
    let (json, mut bin) = gltf_json(mesh, glam::Mat4::IDENTITY.to_cols_array(), base, metallic);
    let uv_at = bin.len();
    mesh.vertices.iter().for_each(|v| v.uv.iter().for_each(|c| bin.extend(c.to_le_bytes())));
    let mut doc: serde_json::Value = serde_json::from_str(&gltf_embedded(&json, &bin)).unwrap();
    doc["buffers"][0]["byteLength"] = bin.len().into();
    doc["bufferViews"].as_array_mut().unwrap().push(serde_json::json!(
        { "buffer": 0, "byteOffset": uv_at, "byteLength": 8 * mesh.vertices.len() }));
    doc["accessors"].as_array_mut().unwrap().push(serde_json::json!(
        { "bufferView": 3, "componentType": 5126, "count": mesh.vertices.len(), "type": "VEC2" }));
    doc["meshes"][0]["primitives"][0]["attributes"]["TEXCOORD_0"] = 3.into();
    doc
}

/// The same as a `.gltf` whose buffer is a `data:` URI.
fn gltf_embedded(json: &str, bin: &[u8]) -> String {
    use base64::Engine as _;
    let uri = format!("data:application/octet-stream;base64,{}", base64::engine::general_purpose::STANDARD.encode(bin));
    let mut doc: serde_json::Value = serde_json::from_str(json).unwrap();
    doc["buffers"][0]["uri"] = serde_json::Value::String(uri);
    doc.to_string()
}

/// The same as a `.glb`: the JSON chunk and the binary chunk, each padded to 4 bytes.
fn glb(json: &str, bin: &[u8]) -> Vec<u8> {
    let mut j = json.as_bytes().to_vec();
    j.resize(j.len().div_ceil(4) * 4, b' ');
    let mut b = bin.to_vec();
    b.resize(b.len().div_ceil(4) * 4, 0);
    let total = 12 + 8 + j.len() + 8 + b.len();
    let mut out = Vec::new();
    out.extend(b"glTF");
    out.extend(2u32.to_le_bytes());
    out.extend((total as u32).to_le_bytes());
    out.extend((j.len() as u32).to_le_bytes());
    out.extend(b"JSON");
    out.extend(j);
    out.extend((b.len() as u32).to_le_bytes());
    out.extend(b"BIN\0");
    out.extend(b);
    out
}

#[test]
fn gltf_and_glb_open_with_their_node_transforms_and_materials() {
    let dir = temp_dir("gltf");
    let mesh = Shape::Sphere.mesh(Some(32));
    std::fs::write(dir.join("ball.obj"), obj_export::to_obj(&mesh, "ball", "test")).unwrap();
    let identity = glam::Mat4::IDENTITY.to_cols_array();
    let (json, bin) = gltf_json(&mesh, identity, [0.8, 0.2, 0.1, 1.0], 0.0);
    std::fs::write(dir.join("ball.gltf"), gltf_embedded(&json, &bin)).unwrap();
    // Moved, scaled and mirrored by its node: framed as it is, the same sphere.
    let placed = glam::Mat4::from_scale_rotation_translation(
        glam::Vec3::new(-2.0, 2.0, 2.0),
        glam::Quat::IDENTITY,
        glam::Vec3::new(5.0, 1.0, -3.0),
    );
    let (json, bin) = gltf_json(&mesh, placed.to_cols_array(), [0.9, 0.9, 0.9, 1.0], 1.0);
    std::fs::write(dir.join("placed.glb"), glb(&json, &bin)).unwrap();
    let scene = Scene::open(dir.join("ball.gltf").to_str().unwrap()).unwrap();
    assert_eq!(scene.objects[0].name, "ball");
    let m = scene.objects[0].material;
    assert_eq!((m.diffuse, m.ior, m.roughness), (glam::Vec3::new(0.8, 0.2, 0.1), 1.5, 0.25), "dielectric: {m:?}");
    assert!(m.physical && m.conductor.is_none(), "glTF's materials are physical, a dielectric's F0 its ior's: {m:?}");
    let metal = Scene::open(dir.join("placed.glb").to_str().unwrap()).unwrap().objects[0].material;
    // A metal reflects its base colour at normal incidence: F0 = 0.9, a conductor's of k = 0.
    let f0 = metal.fresnel().normal();
    assert!(metal.diffuse == glam::Vec3::ZERO && metal.physical, "metal: {metal:?}");
    assert!((f0 - glam::DVec3::splat(0.9)).abs().max_element() < 1e-4, "metal's F0 {f0}: {metal:?}");
    with_gpu(|ctx| {
        let obj = render(ctx, &dir.join("ball.obj"));
        let gltf = render(ctx, &dir.join("ball.gltf"));
        let coverage = |i: &Rgba8Image| i.pixels.chunks(4).filter(|p| p[..3] != i.pixels[..3]).count();
        let (a, b) = (coverage(&obj), coverage(&gltf));
        assert!(a.abs_diff(b) * 100 < a, "the glTF sphere covers {b} pixels, the OBJ {a}");
        let placed = render(ctx, &dir.join("placed.glb"));
        let c = coverage(&placed);
        assert!(a.abs_diff(c) * 100 < a, "moved, scaled and mirrored it still frames alike: {c} vs {a}");
    });
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn gltf_alpha_modes_become_the_alpha_test() {
    let dir = temp_dir("gltf-alpha");
    let mesh = Shape::Sphere.mesh(Some(8));
    let (json, bin) = gltf_json(&mesh, glam::Mat4::IDENTITY.to_cols_array(), [0.8, 0.2, 0.1, 0.8], 0.0);
    let cases = [(None, None, (0.0, 1.0)), (Some("MASK"), Some(0.3), (0.3, 0.8)), (Some("MASK"), None, (0.5, 0.8))];
    let blend = [(Some("BLEND"), None, (0.5, 0.8)), (Some("OPAQUE"), Some(0.3), (0.0, 1.0))];
    for (i, (mode, cutoff, (want_cutoff, want_opacity))) in cases.into_iter().chain(blend).enumerate() {
        let mut doc: serde_json::Value = serde_json::from_str(&gltf_embedded(&json, &bin)).unwrap();
        if let Some(mode) = mode {
            doc["materials"][0]["alphaMode"] = mode.into();
        }
        if let Some(cutoff) = cutoff {
            doc["materials"][0]["alphaCutoff"] = cutoff.into();
        }
        let path = dir.join(format!("a{i}.gltf"));
        std::fs::write(&path, doc.to_string()).unwrap();
        let m = Scene::open(path.to_str().unwrap()).unwrap().objects[0].material;
        assert_eq!((m.alpha_cutoff, m.opacity), (want_cutoff, want_opacity), "{mode:?} {cutoff:?}");
    }
    let _ = std::fs::remove_dir_all(&dir);
}

/// A PNG of `w` × `h` texels of one colour, as a `data:` URI.
fn png_uri(w: u32, h: u32, rgb: [u8; 3]) -> String {
    use base64::Engine as _;
    let mut bytes = Vec::new();
    image::RgbImage::from_pixel(w, h, image::Rgb(rgb))
        .write_to(&mut std::io::Cursor::new(&mut bytes), image::ImageFormat::Png)
        .unwrap();
    format!("data:image/png;base64,{}", base64::engine::general_purpose::STANDARD.encode(bytes))
}

#[test]
fn gltf_base_colour_emissive_and_normal_textures_become_the_texture_and_maps() {
    let dir = temp_dir("gltf-textures");
    let mesh = Shape::Plane.mesh(Some(1));
    let (json, bin) = gltf_json(&mesh, glam::Mat4::IDENTITY.to_cols_array(), [1.0; 4], 0.0);
    let mut doc: serde_json::Value = serde_json::from_str(&gltf_embedded(&json, &bin)).unwrap();
    let images = [png_uri(4, 2, [200, 100, 50]), png_uri(2, 2, [0, 255, 0]), png_uri(2, 2, [128, 140, 250])];
    doc["images"] = serde_json::json!(images.map(|uri| serde_json::json!({ "uri": uri })));
    doc["textures"] = serde_json::json!([{ "source": 0 }, { "source": 1 }, { "source": 2 }]);
    doc["materials"][0]["normalTexture"] = serde_json::json!({ "index": 2, "scale": 0.5 });
    doc["materials"][0]["pbrMetallicRoughness"]["baseColorTexture"] = serde_json::json!({ "index": 0 });
    doc["materials"][0]["emissiveTexture"] = serde_json::json!({ "index": 1 });
    doc["materials"][0]["emissiveFactor"] = serde_json::json!([0.5, 0.5, 0.5]);
    doc["materials"][0]["doubleSided"] = true.into();
    let path = dir.join("lit.gltf");
    std::fs::write(&path, doc.to_string()).unwrap();
    let object = &Scene::open(path.to_str().unwrap()).unwrap().objects[0];
    let colour = object.texture.as_ref().expect("the base colour texture");
    assert_eq!((colour.width, colour.height, &colour.pixels[..4]), (4, 2, &[200, 100, 50, 255][..]));
    let emission = object.maps.emission.as_ref().expect("the emissive texture as the emission map");
    assert_eq!(&emission.pixels[..4], &[0, 255, 0, 255]);
    assert_eq!(object.material.emission, glam::Vec3::splat(0.5), "the factor the map scales");
    assert!(object.maps.ambient.is_none());
    assert!(object.material.double_sided, "glTF's doubleSided");
    let normal = object.maps.normal.as_ref().expect("the normal texture");
    assert_eq!(normal.encoding, shadelab::model::scene::TexelEncoding::Unorm8, "a normal map is data, not sRGB");
    assert_eq!((&normal.pixels[..3], object.material.normal_scale), (&[128, 140, 250][..], 0.5));
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn gltf_colour_0_becomes_the_vertex_colours_as_srgb_codes() {
    let dir = temp_dir("gltf-colours");
    let mesh = Shape::Plane.mesh(Some(1));
    let (json, mut bin) = gltf_json(&mesh, glam::Mat4::IDENTITY.to_cols_array(), [1.0; 4], 0.0);
    let n = mesh.vertices.len();
    // Floats (VEC3) and normalised bytes (VEC4), both linear as glTF defines COLOR_0.
    let floats_at = bin.len();
    (0..n).for_each(|_| [0.0f32, 0.5, 1.0].iter().for_each(|c| bin.extend(c.to_le_bytes())));
    let bytes_at = bin.len();
    (0..n).for_each(|_| bin.extend([128u8, 0, 255, 255]));
    for (i, (view, kind, component)) in
        [((floats_at, 12 * n), "VEC3", 5126), ((bytes_at, 4 * n), "VEC4", 5121)].into_iter().enumerate()
    {
        let mut doc: serde_json::Value = serde_json::from_str(&gltf_embedded(&json, &bin)).unwrap();
        doc["buffers"][0]["byteLength"] = bin.len().into();
        doc["bufferViews"].as_array_mut().unwrap().push(serde_json::json!(
            { "buffer": 0, "byteOffset": view.0, "byteLength": view.1 }));
        doc["accessors"].as_array_mut().unwrap().push(serde_json::json!(
            { "bufferView": 3, "componentType": component, "normalized": component != 5126, "count": n, "type": kind }));
        doc["meshes"][0]["primitives"][0]["attributes"]["COLOR_0"] = 3.into();
        let path = dir.join(format!("c{i}.gltf"));
        std::fs::write(&path, doc.to_string()).unwrap();
        let mesh = &Scene::open(path.to_str().unwrap()).unwrap().objects[0].mesh;
        assert!(mesh.coloured, "{kind}");
        // Linear 0.5 (or 128/255) is sRGB code 188.
        let want = if component == 5126 { [0, 188, 255, 255] } else { [188, 0, 255, 255] };
        assert!(mesh.vertices.iter().all(|v| v.colour == want), "{kind}: {:?}", mesh.vertices[0].colour);
    }
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_gltf_of_default_roughness_is_drawn_as_the_same_surface_under_every_reflection_model() {
    // BoxTextured (Cesium, CC BY 4.0; tests/data/content/README.md) keeps glTF's default roughness 1: unmatched,
    // Blinn-Phong's exponent was 0 and its lobe white everywhere, the box a white silhouette.
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/data/content/BoxTextured/BoxTextured.gltf");
    let scene = Scene::open(path).unwrap();
    assert!(scene.objects.iter().all(|o| o.material.physical && o.material.roughness == 1.0));
    with_gpu(|ctx| {
        let mut r = HeadlessRenderer::new(ctx, scene.clone()).unwrap();
        let background =
            r.render_srgb8(&RenderRequest::new(Variant::default(), 200, 150)).unwrap().pixels[..3].to_vec();
        let mut means = Vec::new();
        for &reflection in Reflection::ALL {
            let variant = Variant::new(shadelab::model::shading::Interpolation::Phong, reflection);
            let image = r.render_srgb8(&RenderRequest::new(variant, 200, 150)).unwrap();
            let object: Vec<&[u8]> = image.pixels.chunks(4).filter(|p| p[..3] != background[..]).collect();
            assert!(object.len() > 3000, "{reflection}: the box covers {} pixels", object.len());
            let white = object.iter().filter(|p| p[..3] == [255, 255, 255]).count();
            assert!(white * 100 < object.len(), "{reflection}: {white} of {} pixels white", object.len());
            let mean = object.iter().map(|p| p[..3].iter().map(|&c| f64::from(c)).sum::<f64>()).sum::<f64>();
            means.push((reflection, mean / (3.0 * object.len() as f64)));
        }
        // The same surface: every model's mean code within a sixth of Cook-Torrance's.
        let ct = means.iter().find(|m| m.0 == Reflection::CookTorrance).unwrap().1;
        for (reflection, mean) in &means {
            assert!((mean - ct).abs() < ct / 6.0, "{reflection}: mean code {mean:.1} against Cook-Torrance's {ct:.1}");
        }
    });
}

#[test]
fn a_ply_with_per_face_texture_coordinates_opens_with_the_texture_its_header_names() {
    // fuze.ply (trimesh, MIT; tests/data/content/README.md): `comment TextureFile fuze uv.jpg` and a `texcoord`
    // list per face, as MeshLab writes them.
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/data/content/fuze/fuze.ply");
    let scene = Scene::open(path).unwrap();
    let o = &scene.objects[0];
    let texture = o.texture.as_ref().expect("the texture the header names");
    assert!(texture.width > 64 && texture.height > 64);
    assert_eq!(o.mesh.vertices.len(), 3 * o.mesh.triangle_count(), "each face corner its own texture coordinates");
    let spread = |f: fn(&[f32; 2]) -> f32| {
        let values: Vec<f32> = o.mesh.vertices.iter().map(|v| f(&v.uv)).collect();
        values.iter().copied().fold(f32::MIN, f32::max) - values.iter().copied().fold(f32::MAX, f32::min)
    };
    assert!(spread(|uv| uv[0]) > 0.5 && spread(|uv| uv[1]) > 0.5, "the coordinates span the texture");
    with_gpu(|ctx| {
        let image = render(ctx, Path::new(path));
        // The label's reds: untextured, the bottle was grey.
        let coloured = image.pixels.chunks(4).filter(|p| i32::from(p[0]) - i32::from(p[2]) > 40).count();
        assert!(coloured > 300, "{coloured} red pixels");
    });
}

#[test]
fn a_gltf_requiring_an_extension_is_refused_naming_it_and_an_optional_one_is_noticed() {
    let dir = temp_dir("gltf-extensions");
    let mesh = Shape::Sphere.mesh(Some(8));
    let (json, bin) = gltf_json(&mesh, glam::Mat4::IDENTITY.to_cols_array(), [0.8, 0.2, 0.1, 1.0], 0.0);
    let with = |extensions: &str| json.replacen('{', &format!("{{{extensions},"), 1);
    let draco = with(
        r#""extensionsUsed": ["KHR_draco_mesh_compression"], "extensionsRequired": ["KHR_draco_mesh_compression"]"#,
    );
    std::fs::write(dir.join("draco.glb"), glb(&draco, &bin)).unwrap();
    let Err(e) = Scene::open(dir.join("draco.glb").to_str().unwrap()) else { panic!("a file requiring Draco opened") };
    let e = e.to_string();
    assert!(e.contains("requires the glTF extension KHR_draco_mesh_compression") && !e.contains("accessors"), "{e}");
    // Optional extensions shadelab does not implement are named once; those it implements are not named.
    let used = r#""extensionsUsed": ["KHR_materials_sheen", "KHR_texture_transform", "KHR_materials_clearcoat"]"#;
    std::fs::write(dir.join("optional.gltf"), gltf_embedded(&with(used), &bin)).unwrap();
    let loaded = shadelab::model::scene::model_file::load(&dir.join("optional.gltf"), None).unwrap();
    let notices: Vec<&String> = loaded.warnings.iter().filter(|w| w.contains("KHR_")).collect();
    assert_eq!(notices.len(), 1, "one notice: {:?}", loaded.warnings);
    assert!(
        notices[0].contains("KHR_materials_sheen, KHR_materials_clearcoat")
            && notices[0].contains("drawn without them"),
        "{}",
        notices[0]
    );
    // A file requiring only what shadelab implements opens.
    let required = with(r#""extensionsUsed": ["KHR_materials_ior"], "extensionsRequired": ["KHR_materials_ior"]"#);
    std::fs::write(dir.join("ior.gltf"), gltf_embedded(&required, &bin)).unwrap();
    let loaded = shadelab::model::scene::model_file::load(&dir.join("ior.gltf"), None).unwrap();
    assert!(loaded.warnings.iter().all(|w| !w.contains("KHR_")), "{:?}", loaded.warnings);
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn an_obj_written_on_windows_finds_its_material_library_and_textures_whatever_the_separators_and_case() {
    let dir = temp_dir("windows-paths");
    std::fs::create_dir_all(dir.join("textures")).unwrap();
    let red = Rgba8Image { width: 2, height: 2, pixels: [200, 20, 20, 255].repeat(4) };
    std::fs::write(dir.join("textures").join("brick.png"), red.encode_png().unwrap()).unwrap();
    std::fs::write(dir.join("box.mtl"), "newmtl brick\nKd 1 1 1\nmap_Kd .\\Textures\\Brick.PNG\n").unwrap();
    let mesh = Shape::Cube.mesh(Some(1));
    let obj = obj_export::to_obj(&mesh, "box", "test").replace("o box", "mtllib Box.MTL\no box\nusemtl brick");
    std::fs::write(dir.join("box.obj"), obj).unwrap();
    let loaded = shadelab::model::scene::model_file::load(&dir.join("box.obj"), None).unwrap();
    assert!(loaded.warnings.is_empty(), "{:?}", loaded.warnings);
    assert!(loaded.parts.iter().all(|p| p.texture.is_some()), "the texture found");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_gltf_declares_its_own_model_and_a_metal_shows_its_colour_under_ambient_light() {
    let dir = temp_dir("gltf-declared");
    let mesh = Shape::Sphere.mesh(Some(32));
    let gold = [1.0, 0.78, 0.34, 1.0];
    let (json, bin) = gltf_json(&mesh, glam::Mat4::IDENTITY.to_cols_array(), gold, 1.0);
    let path = dir.join("gold.gltf");
    std::fs::write(&path, gltf_embedded(&json, &bin)).unwrap();
    let scene = Scene::open(path.to_str().unwrap()).unwrap();
    let m = &scene.objects[0].material;
    assert_eq!(m.declared, Some(shadelab::model::shading::Reflection::Gltf));
    assert_eq!(scene.reflection(None), shadelab::model::shading::Reflection::Gltf, "opened under glTF's own model");
    let asked = Some(shadelab::model::shading::Reflection::Phong);
    assert_eq!(scene.reflection(asked), shadelab::model::shading::Reflection::Phong, "--reflect overrides it");
    // A metal has no diffuse term; its m_amb is its lobe's albedo under uniform light, gold's colour.
    assert_eq!(m.diffuse, glam::Vec3::ZERO);
    let a = m.ambient;
    assert!(a.x > a.y && a.y > a.z && a.z > 0.15 && a.x > 0.6, "{a}");
    with_gpu(|ctx| {
        let mut scene = scene.clone();
        scene.ambient = glam::Vec3::ONE;
        scene.lights.clear();
        let mut r = HeadlessRenderer::new(ctx, scene).unwrap();
        let lambert = Variant::new(shadelab::model::shading::Interpolation::Phong, Reflection::Lambert);
        let image = r.render_srgb8(&RenderRequest::new(lambert, 160, 120)).unwrap();
        let at = (60 * 160 + 80) * 4;
        let centre = &image.pixels[at..at + 3];
        assert!(centre[0] > centre[1] && centre[1] > centre[2] && centre[0] > 150, "gold under ambient: {centre:?}");
        // Opening it from the command line names the model in the file it writes.
        let o = std::process::Command::new(env!("CARGO_BIN_EXE_shadelab"))
            .current_dir(&dir)
            .args(["render", "--scene", "gold.gltf", "--size", "80x60"])
            .output()
            .unwrap();
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        assert!(dir.join("gold-phong-gltf.png").is_file(), "{}", String::from_utf8_lossy(&o.stdout));
    });
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_gltf_lights_the_scene_with_its_own_lights_and_offers_its_cameras() {
    let dir = temp_dir("gltf-lights");
    let mesh = Shape::Sphere.mesh(Some(16));
    let (json, bin) = gltf_json(&mesh, glam::Mat4::IDENTITY.to_cols_array(), [0.8, 0.8, 0.8, 1.0], 0.0);
    let mut doc: serde_json::Value = serde_json::from_str(&gltf_embedded(&json, &bin)).unwrap();
    doc["extensionsUsed"] = serde_json::json!(["KHR_lights_punctual"]);
    doc["extensionsRequired"] = serde_json::json!(["KHR_lights_punctual"]);
    doc["extensions"] = serde_json::json!({ "KHR_lights_punctual": { "lights": [
        { "type": "spot", "color": [1.0, 0.5, 0.25], "intensity": 9.0,
          "spot": { "innerConeAngle": 0.2, "outerConeAngle": 0.5 } },
        { "type": "directional", "intensity": 2.0 }] } });
    doc["cameras"] = serde_json::json!([{ "type": "perspective", "perspective": { "yfov": 0.5, "znear": 0.1 } }]);
    // The spot 3 units above, turned to shine down (−Z to −Y); the camera 4 units in front, looking at the ball.
    doc["nodes"].as_array_mut().unwrap().extend([
        serde_json::json!({ "extensions": { "KHR_lights_punctual": { "light": 0 } }, "translation": [0.0, 3.0, 0.0],
                            "rotation": [-std::f32::consts::FRAC_1_SQRT_2, 0.0, 0.0, std::f32::consts::FRAC_1_SQRT_2] }),
        serde_json::json!({ "extensions": { "KHR_lights_punctual": { "light": 1 } } }),
        serde_json::json!({ "camera": 0, "translation": [0.0, 0.0, 4.0] }),
    ]);
    doc["scenes"][0]["nodes"] = serde_json::json!([0, 1, 2, 3]);
    let path = dir.join("lit.gltf");
    std::fs::write(&path, doc.to_string()).unwrap();
    let scene = Scene::open(path.to_str().unwrap()).unwrap();
    use shadelab::model::scene::LightKind;
    assert_eq!(scene.lights.len(), 2, "the file's lights, not the default scene's");
    let spot = scene.lights.iter().find(|l| matches!(l.kind, LightKind::Spot { .. })).expect("the spot light");
    let LightKind::Spot { position, direction, inner, outer } = spot.kind else { unreachable!() };
    assert!((position - glam::Vec3::new(0.0, 3.0, 0.0)).length() < 1e-5 && direction.y < -0.999, "{:?}", spot.kind);
    assert!((inner - 0.2).abs() < 1e-5 && (outer - 0.5).abs() < 1e-5);
    // 9 cd at 3 units from the ball's centre: 1 lux, over π; its colour kept.
    assert!(
        (spot.diffuse.x - 1.0 / std::f32::consts::PI).abs() < 1e-4 && spot.diffuse.z < spot.diffuse.y,
        "{}",
        spot.diffuse
    );
    let summary = Scene::model_summary(&path).unwrap().to_string();
    assert!(summary.contains("lit by its 2 lights") && summary.contains("1 camera"), "{summary}");
    // --view camera:0 takes the file's camera; another index names how many there are.
    let run = |view: &str| {
        std::process::Command::new(env!("CARGO_BIN_EXE_shadelab"))
            .current_dir(&dir)
            .args(["render", "--scene", "lit.gltf", "--size", "80x60", "--view", view, "--save-scene", "made.toml"])
            .output()
            .unwrap()
    };
    let o = run("camera:3");
    assert!(!o.status.success());
    assert!(
        String::from_utf8_lossy(&o.stderr).contains("one perspective camera, camera:0"),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    with_gpu(|_| {
        let o = run("camera:0");
        let stderr = String::from_utf8_lossy(&o.stderr);
        assert!(o.status.success(), "{stderr}");
        // glTF is Y-up by its specification: no hint to turn it (and --save-scene: none to print the scene).
        assert!(stderr.lines().any(|l| l.starts_with("lit.gltf: ") && l.ends_with("; up +y")), "{stderr}");
        let made = Scene::open(dir.join("made.toml").to_str().unwrap()).unwrap();
        assert_eq!(made.camera.position, glam::Vec3::new(0.0, 0.0, 4.0));
        assert!((made.camera.fov_y_degrees - 0.5f32.to_degrees()).abs() < 1e-3);
    });
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn gltf_texture_transforms_ior_and_emissive_strength_are_read() {
    let dir = temp_dir("gltf-khr-materials");
    let mesh = Shape::Plane.mesh(Some(1));
    let mut doc = gltf_with_uvs(&mesh, [1.0; 4], 0.0);
    doc["images"] = serde_json::json!([{ "uri": png_uri(2, 2, [200, 100, 50]) }]);
    doc["textures"] = serde_json::json!([{ "source": 0 }]);
    let m = &mut doc["materials"][0];
    m["pbrMetallicRoughness"]["baseColorTexture"] = serde_json::json!({ "index": 0, "extensions": {
        "KHR_texture_transform": { "offset": [0.5, 0.25], "scale": [2.0, 3.0], "rotation": 0.0 } } });
    m["emissiveFactor"] = serde_json::json!([0.5, 0.25, 0.0]);
    m["extensions"] = serde_json::json!({ "KHR_materials_emissive_strength": { "emissiveStrength": 4.0 },
                                          "KHR_materials_ior": { "ior": 2.0 } });
    let path = dir.join("khr.gltf");
    std::fs::write(&path, doc.to_string()).unwrap();
    let scene = Scene::open(path.to_str().unwrap()).unwrap();
    let o = &scene.objects[0];
    assert_eq!(o.material.emission, glam::Vec3::new(2.0, 1.0, 0.0), "the emissive factor times its strength");
    assert_eq!(o.material.ior, 2.0);
    // The texture coordinates carry the transform: u' = 2 u + 0.5, v' = 3 v + 0.25.
    for read in &o.mesh.vertices {
        let back = [(read.uv[0] - 0.5) / 2.0, (read.uv[1] - 0.25) / 3.0];
        let found = mesh.vertices.iter().any(|m| (m.uv[0] - back[0]).abs() < 1e-6 && (m.uv[1] - back[1]).abs() < 1e-6);
        assert!(found, "{:?} is no written coordinate transformed", read.uv);
    }
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_gltf_metallic_roughness_texture_gives_metal_and_roughness_per_texel_as_the_reference_does() {
    use base64::Engine as _;
    let dir = temp_dir("gltf-metal-rough");
    let mesh = Shape::Sphere.mesh(Some(48));
    let mut doc = gltf_with_uvs(&mesh, [1.0, 0.78, 0.34, 1.0], 1.0);
    // Left half of the texture a smooth metal (B 255, G 80), right half a rough dielectric (B 0, G 230); R the
    // occlusion, darker on the right.
    let mut texels = image::RgbImage::new(64, 8);
    for (x, _, p) in texels.enumerate_pixels_mut() {
        *p = if x < 32 { image::Rgb([255, 80, 255]) } else { image::Rgb([128, 230, 0]) };
    }
    let mut png = Vec::new();
    texels.write_to(&mut std::io::Cursor::new(&mut png), image::ImageFormat::Png).unwrap();
    let uri = format!("data:image/png;base64,{}", base64::engine::general_purpose::STANDARD.encode(png));
    doc["images"] = serde_json::json!([{ "uri": uri }]);
    doc["textures"] = serde_json::json!([{ "source": 0 }]);
    let m = &mut doc["materials"][0];
    m["pbrMetallicRoughness"]["metallicRoughnessTexture"] = serde_json::json!({ "index": 0 });
    m["pbrMetallicRoughness"]["roughnessFactor"] = 1.0.into();
    m["occlusionTexture"] = serde_json::json!({ "index": 0 });
    let path = dir.join("mr.gltf");
    std::fs::write(&path, doc.to_string()).unwrap();
    let scene = Scene::open(path.to_str().unwrap()).unwrap();
    let o = &scene.objects[0];
    assert!(o.maps.metal_rough.is_some() && o.maps.ambient.is_some() && o.material.pbr.is_some());
    // Per texel the ambient map is what the point reflects of uniform light: the metal's gold, the dielectric's
    // base colour half occluded.
    let a = o.maps.ambient.as_ref().unwrap();
    let (metal, dielectric) = (a.linear(0), a.linear(63));
    assert!(metal[0] > metal[2] * 1.5 && metal[0] > 0.5, "{metal:?}");
    assert!((dielectric[0] - 0.5 * 1.0).abs() < 0.1, "{dielectric:?}");
    let run = |args: &[&str]| {
        let o =
            std::process::Command::new(env!("CARGO_BIN_EXE_shadelab")).current_dir(&dir).args(args).output().unwrap();
        assert!(o.status.success(), "{args:?}: {}", String::from_utf8_lossy(&o.stderr));
        String::from_utf8_lossy(&o.stdout).into_owned()
    };
    with_gpu(|_| {
        run(&["render", "--scene", "mr.gltf", "--size", "160x120", "--out", "r.png"]);
        run(&["reference", "--scene", "mr.gltf", "--size", "160x120", "--out", "t.png"]);
        // The rasteriser draws the map as the exact reference does, judged over the sphere's own pixels.
        let json = run(&["compare", "t.png", "r.png", "--scene", "mr.gltf", "--json"]);
        let v: serde_json::Value = serde_json::from_str(&json).unwrap();
        let flip = v["objects"][0]["all"]["flip"].as_f64().unwrap();
        assert!(flip < 0.05, "FLIP {flip} over the sphere's pixels");
        // Under Lambert the metal has no diffuse term: where the sphere shows both, dark and lit texels.
        run(&["render", "--scene", "mr.gltf", "--size", "160x120", "--reflect", "lambert", "--out", "l.png"]);
        let l = Rgba8Image::read_png(&dir.join("l.png")).unwrap();
        let background = l.pixels[..3].to_vec();
        let reds: Vec<u8> = l.pixels.chunks(4).filter(|p| p[..3] != background[..]).map(|p| p[0]).collect();
        let (lo, hi) = reds.iter().fold((255, 0), |(lo, hi), &r| (lo.min(r), hi.max(r)));
        assert!(reds.len() > 2000 && hi - lo > 60, "{} sphere pixels, red from {lo} to {hi}", reds.len());
    });
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn an_mtl_with_pbr_keys_is_read_as_gltf_reads_its_material() {
    let dir = temp_dir("mtl-pbr");
    let mesh = Shape::Sphere.mesh(Some(16));
    let obj = obj_export::to_obj(&mesh, "ball", "test").replacen("o ball", "mtllib ball.mtl\no ball\nusemtl gold", 1);
    std::fs::write(dir.join("ball.obj"), obj).unwrap();
    std::fs::write(
        dir.join("ball.mtl"),
        "newmtl gold\nKa 1 1 1\nKd 1.0 0.78 0.34\nKs 0.5 0.5 0.5\nNs 250\nNi 1.5\nPr 0.5\nPm 1.0\nPs 0.2\n",
    )
    .unwrap();
    let loaded = shadelab::model::scene::model_file::load(&dir.join("ball.obj"), None).unwrap();
    let m = &loaded.parts[0].material;
    assert!(m.physical && m.declared == Some(Reflection::Gltf), "{m:?}");
    assert!((m.roughness - 0.25).abs() < 1e-6, "Pr is perceptual: α = Pr²");
    assert_eq!(m.diffuse, glam::Vec3::ZERO, "a metal has no diffuse term");
    let conductor = m.conductor.expect("Pm 1 is a metal");
    assert!(conductor.n.x > conductor.n.z, "gold's F0 from Kd");
    assert!(m.ambient.x > m.ambient.z && m.ambient.x < 1.0, "m_amb its albedo, not Ka: {}", m.ambient);
    assert!(loaded.warnings.iter().any(|w| w.contains("Ps") && w.contains("not drawn")), "{:?}", loaded.warnings);
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn an_mtl_colour_maps_scale_and_offset_move_the_texture_and_other_options_are_named() {
    let dir = temp_dir("mtl-options");
    let mesh = Shape::Plane.mesh(Some(1));
    let obj = obj_export::to_obj(&mesh, "floor", "test").replacen("o floor", "mtllib f.mtl\no floor\nusemtl m", 1);
    std::fs::write(dir.join("f.obj"), obj).unwrap();
    image::RgbImage::from_pixel(2, 2, image::Rgb([200, 100, 50])).save(dir.join("t.png")).unwrap();
    std::fs::write(dir.join("f.mtl"), "newmtl m\nKd 1 1 1\nmap_Kd -s 2 2 1 -o 0.5 0 0 -clamp on t.png\n").unwrap();
    let loaded = shadelab::model::scene::model_file::load(&dir.join("f.obj"), None).unwrap();
    let part = &loaded.parts[0];
    assert!(part.texture.is_some());
    // OBJ's u' = 2u + 0.5, v' = 2v (v up); in the image's coordinates (v down) v' = 2v − 1.
    for read in &part.mesh.vertices {
        let back = [(read.uv[0] - 0.5) / 2.0, (read.uv[1] + 1.0) / 2.0];
        let found = mesh.vertices.iter().any(|m| (m.uv[0] - back[0]).abs() < 1e-5 && (m.uv[1] - back[1]).abs() < 1e-5);
        assert!(found, "{:?} is no written coordinate scaled and offset", read.uv);
    }
    let named: Vec<&String> = loaded.warnings.iter().filter(|w| w.contains("-clamp on")).collect();
    assert_eq!(named.len(), 1, "{:?}", loaded.warnings);
    assert!(!named[0].contains("-s 2"), "-s is applied, not ignored: {}", named[0]);
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn obj_vertex_colours_and_stl_facet_colours_become_vertex_colours() {
    let dir = temp_dir("file-colours");
    std::fs::write(dir.join("c.obj"), "v 0 0 0 1 0 0\nv 1 0 0 0 1 0\nv 0 1 0 0 0 0.5\nf 1 2 3\n").unwrap();
    let mesh = &shadelab::model::scene::model_file::load(&dir.join("c.obj"), None).unwrap().parts[0].mesh;
    assert!(mesh.coloured);
    let colours: Vec<[u8; 4]> = mesh.vertices.iter().map(|v| v.colour).collect();
    for want in [[255, 0, 0, 255], [0, 255, 0, 255], [0, 0, 128, 255]] {
        assert!(colours.contains(&want), "{colours:?}");
    }
    // A binary STL whose facet says red in VisCAM's convention (bit 15 set, red in bits 10-14).
    let mut stl = vec![0u8; 80];
    stl.extend(1u32.to_le_bytes());
    stl.extend([0u8; 12]);
    [0.0f32, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0].iter().for_each(|c| stl.extend(c.to_le_bytes()));
    stl.extend((0x8000u16 | (31 << 10)).to_le_bytes());
    std::fs::write(dir.join("c.stl"), stl).unwrap();
    let mesh = &shadelab::model::scene::model_file::load(&dir.join("c.stl"), None).unwrap().parts[0].mesh;
    assert!(mesh.coloured && mesh.vertices.iter().all(|v| v.colour == [255, 0, 0, 255]));
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn files_made_elsewhere_render_unsaturated_and_alike_under_every_model() {
    // NormalTangentTest (Cesium, CC BY 4.0; tests/data/content/README.md): metals and dielectrics side by side in
    // one packed occlusion-metallic-roughness texture, normal-mapped; BoxTextured: glTF's default roughness.
    let files = ["NormalTangentTest.glb", "BoxTextured/BoxTextured.gltf"];
    with_gpu(|ctx| {
        for file in files {
            let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/content").join(file);
            let scene = Scene::open(path.to_str().unwrap()).unwrap();
            let declared = scene.reflection(None);
            assert_eq!(declared, Reflection::Gltf, "{file}");
            let mut r = HeadlessRenderer::new(ctx, scene).unwrap();
            let mut means = Vec::new();
            for &reflection in Reflection::ALL {
                let variant = Variant::new(shadelab::model::shading::Interpolation::Phong, reflection);
                let image = r.render_srgb8(&RenderRequest::new(variant, 320, 240)).unwrap();
                let background = image.pixels[..3].to_vec();
                let object: Vec<&[u8]> = image.pixels.chunks(4).filter(|p| p[..3] != background[..]).collect();
                let white = object.iter().filter(|p| p[..3] == [255, 255, 255]).count();
                assert!(white * 100 < object.len(), "{file} {reflection}: {white} of {} pixels white", object.len());
                let mean = object.iter().map(|p| p[..3].iter().map(|&c| f64::from(c)).sum::<f64>()).sum::<f64>();
                means.push((reflection, mean / (3.0 * object.len() as f64)));
            }
            let own = means.iter().find(|m| m.0 == declared).unwrap().1;
            for (reflection, mean) in &means {
                assert!((mean - own).abs() < own / 4.0, "{file} {reflection}: mean code {mean:.1}, glTF's {own:.1}");
            }
        }
    });
}

#[test]
fn a_model_reads_nothing_outside_its_folder() {
    let dir = temp_dir("model-folder");
    let outside = temp_dir("model-folder-outside");
    let mesh = Shape::Plane.mesh(Some(1));
    let (json, bin) = gltf_json(&mesh, glam::Mat4::IDENTITY.to_cols_array(), [1.0; 4], 0.0);
    std::fs::write(outside.join("data.bin"), &bin).unwrap();
    let up = format!("../{}/data.bin", outside.file_name().unwrap().to_string_lossy());
    let escaped = up.replace("..", "%2E%2E");
    for uri in [outside.join("data.bin").display().to_string(), up, escaped] {
        let mut doc: serde_json::Value = serde_json::from_str(&json).unwrap();
        doc["buffers"][0]["uri"] = uri.clone().into();
        std::fs::write(dir.join("m.gltf"), doc.to_string()).unwrap();
        let Err(e) = Scene::open(dir.join("m.gltf").to_str().unwrap()) else { panic!("{uri}: read from outside") };
        assert!(e.to_string().contains("outside the model's folder"), "{uri}: {e}");
    }
    // An author's absolute path is the file of that name beside the model, where there is one.
    std::fs::write(dir.join("data.bin"), &bin).unwrap();
    let mut doc: serde_json::Value = serde_json::from_str(&json).unwrap();
    doc["buffers"][0]["uri"] = outside.join("data.bin").display().to_string().into();
    std::fs::write(dir.join("m.gltf"), doc.to_string()).unwrap();
    assert!(Scene::open(dir.join("m.gltf").to_str().unwrap()).is_ok());
    // An MTL's texture outside the folder is not read: a notice, the part drawn without it.
    image::RgbImage::from_pixel(2, 2, image::Rgb([9, 9, 9])).save(outside.join("t.png")).unwrap();
    let obj = obj_export::to_obj(&mesh, "f", "test").replacen("o f", "mtllib f.mtl\no f\nusemtl m", 1);
    std::fs::write(dir.join("f.obj"), obj).unwrap();
    std::fs::write(dir.join("f.mtl"), format!("newmtl m\nmap_Kd {}\n", outside.join("t.png").display())).unwrap();
    let loaded = shadelab::model::scene::model_file::load(&dir.join("f.obj"), None).unwrap();
    assert!(loaded.parts[0].texture.is_none());
    assert!(loaded.warnings.iter().any(|w| w.contains("outside the model's folder")), "{:?}", loaded.warnings);
    let _ = std::fs::remove_dir_all(&dir);
    let _ = std::fs::remove_dir_all(&outside);
}

#[test]
fn a_gltf_starting_with_a_byte_order_mark_opens() {
    let dir = temp_dir("gltf-bom");
    let mesh = Shape::Plane.mesh(Some(1));
    let (json, bin) = gltf_json(&mesh, glam::Mat4::IDENTITY.to_cols_array(), [1.0; 4], 0.0);
    std::fs::write(dir.join("bom.gltf"), format!("\u{feff}{}", gltf_embedded(&json, &bin))).unwrap();
    assert!(Scene::open(dir.join("bom.gltf").to_str().unwrap()).is_ok());
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn an_image_that_does_not_read_is_named_by_the_file_it_is() {
    let dir = temp_dir("gltf-image-names");
    let mesh = Shape::Plane.mesh(Some(1));
    let mut doc = gltf_with_uvs(&mesh, [1.0; 4], 0.0);
    std::fs::write(dir.join("broken.png"), b"not a png at all").unwrap();
    doc["images"] = serde_json::json!([{ "uri": "broken.png" }, { "uri": "data:image/png;base64,AAAA" }]);
    doc["textures"] = serde_json::json!([{ "source": 0 }, { "source": 1 }]);
    doc["materials"][0]["pbrMetallicRoughness"]["baseColorTexture"] = serde_json::json!({ "index": 0 });
    doc["materials"][0]["emissiveTexture"] = serde_json::json!({ "index": 1 });
    doc["materials"][0]["emissiveFactor"] = serde_json::json!([1.0, 1.0, 1.0]);
    let path = dir.join("named.gltf");
    std::fs::write(&path, doc.to_string()).unwrap();
    let loaded = shadelab::model::scene::model_file::load(&path, None).expect("loads without the textures");
    let said = loaded.warnings.join("\n");
    assert!(said.contains(&dir.join("broken.png").display().to_string()), "{said}");
    assert!(said.contains("image 1, a data: URI"), "{said}");
    assert!(!said.contains("#image"), "{said}");
    let _ = std::fs::remove_dir_all(&dir);
}
