//! Model files beyond OBJ: PLY (ASCII and binary, with and without normals) and STL (binary and ASCII) open as
//! the same model the OBJ of the same mesh is, framed and rendered alike; a scene file's `mesh =` takes them.

mod common;

use std::path::{Path, PathBuf};

use common::with_gpu;
use shadelab::gpu::capture::{HeadlessRenderer, RenderRequest};
use shadelab::model::image::Rgba8Image;
use shadelab::model::scene::{Mesh, Scene, Shape, obj_export};
use shadelab::model::shading::Variant;

fn temp_dir(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("shadelab-models-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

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
