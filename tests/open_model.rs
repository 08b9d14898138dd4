//! `--scene model.obj`: a model opens as it is, framed by a camera made for its size — millimetres or
//! kilometres — neither clipped nor lost, and the scene made for it, saved, reproduces the render.

use crate::common;

use common::temp_dir;

use std::path::{Path, PathBuf};

use common::{object_at, with_gpu};
use glam::Vec3;
use shadelab::gpu::capture::{HeadlessRenderer, RenderRequest};
use shadelab::model::image::FloatImage;
use shadelab::model::scene::{Scene, Shape, load_scene, obj_export};
use shadelab::model::shading::{Output, Variant};

const SIZE: (u32, u32) = (160, 120);

/// A sphere of radius `scale` centred away from the origin, as an OBJ file.
fn sphere_obj(dir: &Path, scale: f32) -> PathBuf {
    let mut mesh = Shape::Sphere.mesh(Some(32));
    for v in &mut mesh.vertices {
        v.position = (Vec3::from(v.position) * scale + Vec3::new(5.0, -2.0, 3.0) * scale).into();
    }
    let path = dir.join(format!("sphere-{scale}.obj"));
    std::fs::write(&path, obj_export::to_obj(&mesh, "sphere", "test")).unwrap();
    path
}

fn coverage(ctx: &std::sync::Arc<shadelab::gpu::vk::Context>, scene: Scene) -> FloatImage {
    coverage_at(ctx, scene, SIZE)
}

fn coverage_at(ctx: &std::sync::Arc<shadelab::gpu::vk::Context>, scene: Scene, size: (u32, u32)) -> FloatImage {
    let mut r = HeadlessRenderer::new(ctx, scene).expect("upload");
    let request = RenderRequest { output: Output::Position, ..RenderRequest::new(Variant::default(), size.0, size.1) };
    r.render_float(&request).expect("render")
}

/// Whether a pixel on the image's edge shows an object.
fn touches_border(image: &FloatImage) -> bool {
    let (w, h) = (image.width as usize, image.height as usize);
    let at = |x: usize, y: usize| object_at(image.pixels[y * w + x][3]).is_some();
    (0..w).any(|x| at(x, 0) || at(x, h - 1)) || (0..h).any(|y| at(0, y) || at(w - 1, y))
}

fn covered(image: &FloatImage) -> usize {
    image.pixels.iter().filter(|p| object_at(p[3]).is_some()).count()
}

#[test]
fn models_at_any_scale_are_framed_whole() {
    let dir = temp_dir("scales");
    with_gpu(|ctx| {
        for scale in [1e-3f32, 1.0, 1e3] {
            let path = sphere_obj(&dir, scale);
            let scene = Scene::open(path.to_str().unwrap()).expect("an OBJ opens as a scene");
            let image = coverage(ctx, scene.clone());
            let share = covered(&image) as f64 / image.pixels.len() as f64;
            assert!(
                (0.2..=0.8).contains(&share),
                "scale {scale}: the model covers {:.0} % of the image",
                100.0 * share
            );
            assert!(!touches_border(&image), "scale {scale}: the model touches the image's edge");
            // Nothing is cut by the near or far plane: opening them wide changes no pixel's coverage.
            let mut wide = scene;
            wide.camera.near *= 1e-3;
            wide.camera.far *= 1e3;
            assert_eq!(covered(&coverage(ctx, wide)), covered(&image), "scale {scale}: near or far clips the model");
        }
    });
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_model_is_framed_whole_in_portrait_landscape_and_narrow_images_as_the_reference_sees_it() {
    let dir = temp_dir("aspects");
    let path = sphere_obj(&dir, 1.0);
    let scene = Scene::open(path.to_str().unwrap()).expect("an OBJ opens as a scene");
    with_gpu(|ctx| {
        for size in [(300, 800), (800, 300), (60, 480), (160, 120)] {
            let image = coverage_at(ctx, scene.clone(), size);
            assert!(!touches_border(&image), "{size:?}: the model touches the image's edge");
            // It still fills the shorter side: the field of view spans it, whichever it is.
            let rows = (0..size.1).filter(|&y| (0..size.0).any(|x| object_at(image.get(x, y)[3]).is_some())).count();
            let cols = (0..size.0).filter(|&x| (0..size.1).any(|y| object_at(image.get(x, y)[3]).is_some())).count();
            let shorter = size.0.min(size.1) as f64;
            assert!(rows.min(cols) as f64 > 0.5 * shorter, "{size:?}: the model spans {cols}x{rows} pixels");
            // The exact reference projects the same way: its object map covers the same pixels but at the edge.
            let map = shadelab::studies::truth::ReferenceRenderer::new(&scene).object_map(size.0, size.1);
            let differ = (0..size.0 * size.1)
                .filter(|&i| {
                    let (x, y) = (i % size.0, i / size.0);
                    object_at(image.get(x, y)[3]).is_some() != map.object(i as usize).is_some()
                })
                .count();
            assert!((differ as f64) < 0.01 * f64::from(size.0 * size.1), "{size:?}: {differ} pixels differ");
        }
    });
    let _ = std::fs::remove_dir_all(&dir);
}

/// A radius-1 sphere scaled by `scale` and moved by `offset`, as an OBJ file named `name`.
fn placed_sphere(dir: &Path, name: &str, scale: f32, offset: Vec3) -> PathBuf {
    let mut mesh = Shape::Sphere.mesh(Some(16));
    for v in &mut mesh.vertices {
        v.position = (Vec3::from(v.position) * scale + offset).into();
    }
    let path = dir.join(name);
    std::fs::write(&path, obj_export::to_obj(&mesh, "sphere", "test")).unwrap();
    path
}

#[test]
fn the_limits_on_a_models_extent_are_named_in_terms_of_the_mesh_and_within_them_it_renders_alike() {
    let dir = temp_dir("extents");
    // Outside the limits: each refused with its size, the range and the fix — not a camera that does not exist.
    for (scale, offset, says) in [
        (1e-9, Vec3::ZERO, "must be 2e-5 to 2e18 units across"),
        (1e19, Vec3::ZERO, "must be 2e-5 to 2e18 units across"),
        (1e21, Vec3::ZERO, "2.00e21 units across; a model opened as it is must be 2e-5 to 2e18"),
        (1e30, Vec3::ZERO, "must be 2e-5 to 2e18 units across"),
        (1e-30, Vec3::ZERO, "2.00e-30 units across; a model opened as it is must be 2e-5 to 2e18"),
        (1.0, Vec3::splat(1e6), "units from the origin"),
    ] {
        let path = placed_sphere(&dir, "out.obj", scale, offset);
        let e = Scene::open(path.to_str().unwrap()).expect_err("refused").to_string();
        assert!(e.contains(says) && e.contains("out.obj:") && !e.contains(".obj.toml"), "{scale} {offset}: {e}");
    }
    // Within them: the same picture at every scale (the equation has no length in it).
    with_gpu(|ctx| {
        let render = |scale: f32| {
            let path = placed_sphere(&dir, &format!("in-{scale}.obj"), scale, Vec3::ZERO);
            let scene = Scene::open(path.to_str().unwrap()).expect("within the limits");
            let mut r = HeadlessRenderer::new(ctx, scene).unwrap();
            r.render_float(&RenderRequest::new(Variant::default(), SIZE.0, SIZE.1)).unwrap()
        };
        let unit = render(1.0);
        for scale in [1e-5, 1e17] {
            let image = render(scale);
            let worst =
                unit.pixels.iter().zip(&image.pixels).flat_map(|(a, b)| (0..3).map(move |c| (a[c] - b[c]).abs()));
            let worst = worst.fold(0.0f32, f32::max);
            assert!(worst < 0.02, "scale {scale} renders {worst} away from scale 1");
        }
    });
    // A file name with a newline (or quotes) still makes a scene that parses.
    let odd = placed_sphere(&dir, "new\nline \"quoted\".obj", 1.0, Vec3::ZERO);
    let (_, text) = Scene::source(odd.to_str().unwrap()).unwrap();
    shadelab::model::scene::parse_scene(&text, &odd.with_extension("obj.toml"))
        .expect("the scene for an odd name parses");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn the_scene_made_for_a_model_saved_and_loaded_renders_the_same() {
    let dir = temp_dir("round-trip");
    let path = sphere_obj(&dir, 2.0);
    let (_, text) = Scene::source(path.to_str().unwrap()).unwrap();
    assert!(text.contains("[camera]") && text.contains("mesh = "), "{text}");
    let saved = dir.join("saved.toml");
    std::fs::write(&saved, &text).unwrap();
    let opened = Scene::open(path.to_str().unwrap()).unwrap();
    let loaded = load_scene(&saved).unwrap();
    with_gpu(|ctx| {
        let render = |scene: Scene| {
            let mut r = HeadlessRenderer::new(ctx, scene).expect("upload");
            r.render_float(&RenderRequest::new(Variant::default(), SIZE.0, SIZE.1)).expect("render").pixels
        };
        assert!(render(opened) == render(loaded), "the saved scene renders differently");
    });
    // The CLI writes the same text with --save-scene, and refuses the flag without a model.
    let run = |args: &[&str]| {
        std::process::Command::new(env!("CARGO_BIN_EXE_shadelab")).args(args).current_dir(&dir).output().unwrap()
    };
    let out = run(&["reference", "--size", "16x12", "--out", "d.png", "--save-scene", "d.toml"]);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(!out.status.success(), "--save-scene without a model as --scene is accepted");
    assert!(stderr.contains("--save-scene needs a model file"), "{stderr}");
    assert!(!dir.join("d.png").exists() && !dir.join("d.toml").exists(), "refused before anything is written");
    let out = run(&["export-mesh", "cube", "--out", "cube.obj", "--save-scene", "cube.toml"]);
    assert!(!out.status.success() && String::from_utf8_lossy(&out.stderr).contains("'--save-scene'"));
    let out = run(&[
        "reference",
        "--scene",
        path.to_str().unwrap(),
        "--size",
        "16x12",
        "--out",
        "r.png",
        "--save-scene",
        "s.toml",
    ]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    assert_eq!(std::fs::read_to_string(dir.join("s.toml")).unwrap(), text);
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn opening_a_model_says_what_it_holds_in_one_line_and_names_objects_by_the_files_stem() {
    let dir = temp_dir("summary");
    let path = sphere_obj(&dir, 1.0);
    let scene = Scene::open(path.to_str().unwrap()).unwrap();
    assert_eq!(scene.objects[0].name, "sphere-1", "named by the file's stem, not its path");
    let run = |extra: &[&str]| {
        let out = std::process::Command::new(env!("CARGO_BIN_EXE_shadelab"))
            .args(["render", "--scene", path.to_str().unwrap(), "--size", "64x48", "--out", "s.png"])
            .args(extra)
            .current_dir(&dir)
            .output()
            .expect("the binary runs");
        let stderr = String::from_utf8_lossy(&out.stderr).into_owned();
        if common::under_ci() {
            assert!(out.status.success(), "{stderr}");
        }
        stderr
    };
    let quiet = run(&[]);
    let line = quiet.lines().find(|l| l.contains("sphere-1.obj")).expect("a summary line");
    assert!(line.contains(" triangles in 1 part"), "{quiet}");
    assert!(!quiet.contains("[camera]"), "the scene is not dumped without -v: {quiet}");
    // An OBJ file has no up axis of its own: the line says which was taken and how to turn it.
    assert!(line.ends_with("up +y (-v prints the scene made for it; --up z if it lies on its side)"), "{quiet}");
    let turned = run(&["--up", "z"]);
    let line = turned.lines().find(|l| l.contains("sphere-1.obj")).expect("a summary line");
    assert!(line.ends_with("up +z (-v prints the scene made for it)"), "the axis given: {turned}");
    let verbose = run(&["-v"]);
    assert!(verbose.contains("[camera]") && verbose.contains("fov_axis = \"shorter\""), "{verbose}");
    let _ = std::fs::remove_dir_all(&dir);
}
