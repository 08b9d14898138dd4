//! Tangent-space normal maps: an MTL's `norm` (with `-bm`) bends the normal per pixel under Phong interpolation
//! as the exact reference bends it, +y pointing up the image (OpenGL's convention, glTF's); a grey `map_Bump` is
//! a height map, refused with a warning.

use crate::common;

use std::path::{Path, PathBuf};

use common::{display_error, object_at, render, temp_dir, with_gpu};
use glam::DVec3;
use shadelab::gpu::capture::HeadlessRenderer;
use shadelab::model::scene::{Scene, load_scene, obj};
use shadelab::model::shading::{Output, Terms, Variant};
use shadelab::studies::truth::ReferenceRenderer;

const SIZE: (u32, u32) = (96, 72);

/// A normal map's code for the unit vector along `v`.
fn code(v: [f32; 3]) -> [u8; 3] {
    let len = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
    v.map(|c| ((c / len * 0.5 + 0.5) * 255.0).round() as u8)
}

/// A quad facing the camera (its texture's top edge up) whose MTL's `norm` names `map`, 8² texels, and a point
/// light above it.
fn write_scene(dir: &Path, map: &dyn Fn(u32, u32) -> [u8; 3]) -> PathBuf {
    image::RgbImage::from_fn(8, 8, |x, y| image::Rgb(map(x, y))).save(dir.join("bumps.png")).unwrap();
    let quad = "mtllib quad.mtl\nv -1 -1 0\nv 1 -1 0\nv 1 1 0\nv -1 1 0\nvt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\nvn 0 0 1\n\
                usemtl m\nf 1/1/1 2/2/1 3/3/1 4/4/1\n";
    std::fs::write(dir.join("quad.obj"), quad).unwrap();
    std::fs::write(dir.join("quad.mtl"), "newmtl m\nKd 0.7 0.7 0.7\nKs 0.5 0.5 0.5\nNs 20\nnorm -bm 0.8 bumps.png\n")
        .unwrap();
    let scene = r#"
        ambient = [0.05, 0.05, 0.05]
        [camera]
        position = [0.0, 0.0, 2.6]
        target = [0.0, 0.0, 0.0]
        fov = 50.0
        [[light]]
        type = "point"
        position = [0.3, 2.5, 1.0]
        [[object]]
        mesh = "quad.obj"
    "#;
    std::fs::write(dir.join("s.toml"), scene).unwrap();
    dir.join("s.toml")
}

fn reference(scene: &Scene) -> shadelab::studies::truth::Reference {
    common::blinn_phong_reference(&ReferenceRenderer::new(scene), Terms::ALL, SIZE)
}

#[test]
fn a_normal_map_bends_the_normal_as_the_reference_does_and_up_the_image_is_up() {
    let dir = temp_dir("bend");
    // Left half tilted right, right half tilted up the image, a band along the bottom tilted left and down.
    let map = |x: u32, y: u32| match (x, y) {
        (_, 6..) => code([-0.4, -0.3, 1.0]),
        (0..4, _) => code([0.5, 0.0, 1.0]),
        _ => code([0.0, 0.6, 1.0]),
    };
    let scene = load_scene(&write_scene(&dir, &map)).unwrap();
    assert!(scene.objects[0].maps.normal.is_some());
    assert_eq!(scene.objects[0].material.normal_scale, 0.8, "-bm scales the bend");
    let mut flat = scene.clone();
    flat.objects[0].maps.normal = None;
    let truth = reference(&scene);
    with_gpu(|ctx| {
        let mut r = HeadlessRenderer::new(ctx, scene.clone()).unwrap();
        let ids = render(&mut r, Variant::default(), Output::Position, Terms::ALL, SIZE);
        let image = render(&mut r, Variant::default(), Output::Shade, Terms::ALL, SIZE);
        let plain = render(
            &mut HeadlessRenderer::new(ctx, flat.clone()).unwrap(),
            Variant::default(),
            Output::Shade,
            Terms::ALL,
            SIZE,
        );
        let (mut worst, mut inside) = (0.0f64, 0);
        for i in 0..ids.pixels.len() {
            if object_at(ids.pixels[i][3]).is_none() || truth.objects.silhouette[i] {
                continue;
            }
            let [r, g, b, _] = truth.image.pixels[i].map(f64::from);
            worst = worst.max(display_error(image.pixels[i], DVec3::new(r, g, b)));
            inside += 1;
        }
        assert!(inside > 2000, "{inside}");
        assert!(worst <= 2.0 / 255.0, "the bent normals differ from the reference's by {worst}");
        // The light is above: the right half, tilted up the image, faces it more than the unbent quad does.
        let at = |img: &shadelab::model::image::FloatImage, fx: f32, fy: f32| {
            img.get((fx * SIZE.0 as f32) as u32, (fy * SIZE.1 as f32) as u32)[1]
        };
        let (bent, unbent) = (at(&image, 0.62, 0.35), at(&plain, 0.62, 0.35));
        assert!(bent > unbent * 1.2, "tilted up towards the light: {bent} against {unbent}");
    });
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_grey_map_bump_is_a_height_map_and_is_refused_with_a_warning() {
    let dir = temp_dir("height");
    write_scene(&dir, &|x, _| [x as u8 * 30; 3]);
    let mtl = std::fs::read_to_string(dir.join("quad.mtl")).unwrap().replace("norm -bm 0.8", "map_Bump");
    std::fs::write(dir.join("quad.mtl"), mtl).unwrap();
    let loaded = obj::load_obj(&dir.join("quad.obj"), None).unwrap();
    assert!(loaded.parts[0].maps.normal.is_none());
    let warning = loaded.warnings.iter().find(|w| w.contains("grey height map")).expect("a warning");
    assert!(warning.contains("quad.mtl:5"), "it names the line: {warning}");
    let _ = std::fs::remove_dir_all(&dir);
}
