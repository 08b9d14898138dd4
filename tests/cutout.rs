//! Alpha-tested cut-outs: an MTL's `map_d` mask and `map_Kd`'s alpha, a scene's `alpha_cutoff`, glTF's MASK; the
//! rasteriser discards what the exact reference sees through, and opaque objects' pipelines carry no test.

use crate::common;

use common::temp_dir;

use std::path::{Path, PathBuf};

use common::{display_error, object_at, render, with_gpu};
use shadelab::gpu::capture::HeadlessRenderer;
use shadelab::gpu::render::DrawSettings;
use shadelab::model::scene::{Scene, load_scene};
use shadelab::model::shading::{Output, Terms, Variant};
use shadelab::studies::truth::ReferenceRenderer;

const SIZE: (u32, u32) = (200, 120);

/// Two cut-outs in front of a sphere: an OBJ quad whose MTL joins an opaque colour map with a grey `map_d`
/// mask of stripes, and a plane whose scene-file texture has a checker of holes in its alpha.
fn write_scene(dir: &Path) -> PathBuf {
    let holes = image::RgbaImage::from_fn(8, 8, |x, y| {
        image::Rgba([230, 140, 40, if (x / 2 + y / 2) % 2 == 0 { 255 } else { 0 }])
    });
    holes.save(dir.join("holes.png")).unwrap();
    let wood = image::RgbImage::from_fn(8, 8, |x, y| image::Rgb([120 + 10 * x as u8, 90 + 5 * y as u8, 60]));
    wood.save(dir.join("wood.png")).unwrap();
    let mask = image::GrayImage::from_fn(8, 8, |x, _| image::Luma([if (x / 2) % 2 == 0 { 255 } else { 0 }]));
    mask.save(dir.join("mask.png")).unwrap();
    let quad = "mtllib quad.mtl\nv -1 -1 0\nv 1 -1 0\nv 1 1 0\nv -1 1 0\nvt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\n\
                vn 0 0 1\nusemtl leaf\nf 1/1/1 2/2/1 3/3/1 4/4/1\n";
    std::fs::write(dir.join("quad.obj"), quad).unwrap();
    std::fs::write(dir.join("quad.mtl"), "newmtl leaf\nKd 0.8 0.8 0.8\nmap_Kd wood.png\nmap_d mask.png\n").unwrap();
    let scene = r#"
        ambient = [0.2, 0.2, 0.2]
        [camera]
        position = [0.0, 0.0, 4.0]
        target = [0.0, 0.0, 0.0]
        fov = 40.0
        [[light]]
        type = "directional"
        direction = [-0.3, -0.4, -1.0]
        [[object]]
        mesh = "quad.obj"
        translate = [-1.1, 0.0, 0.0]
        [[object]]
        shape = "plane"
        rotate = [90.0, 0.0, 0.0]
        translate = [1.1, 0.0, 0.0]
        texture = "holes.png"
        [object.material]
        alpha_cutoff = 0.5
        [[object]]
        shape = "sphere"
        scale = 2.0
        translate = [0.0, 0.0, -2.5]
    "#;
    std::fs::write(dir.join("s.toml"), scene).unwrap();
    dir.join("s.toml")
}

#[test]
fn a_mask_and_a_texture_alpha_make_cut_outs_and_opaque_objects_stay_opaque() {
    let dir = temp_dir("load");
    let scene = load_scene(&write_scene(&dir)).unwrap();
    let [quad, plane, sphere] = &scene.objects[..] else { panic!("three objects: {:?}", scene.objects.len()) };
    assert_eq!((quad.material.alpha_cutoff, quad.material.opacity), (0.5, 1.0), "map_d makes a cut-out");
    let texture = quad.texture.as_ref().expect("the colour map with the mask as its alpha");
    let (colour, alpha) = (&texture.pixels[..4], [texture.pixels[3], texture.pixels[4 * 2 + 3]]);
    assert_eq!(&colour[..3], &[120, 90, 60], "the colour map's texel");
    assert_eq!(alpha, [255, 0], "the mask's stripes");
    assert!(plane.material.is_cutout() && !sphere.material.is_cutout());
    assert!(quad.material.double_sided, "an MTL cut-out (a leaf, a fence) is seen from both sides");
    assert!(!plane.material.double_sided, "a scene's cut-out is double-sided only when it says so");
    // Only cut-outs get the test; a texture with alpha that the scene does not cut stays opaque.
    let settings = DrawSettings::shade(Variant::default(), Terms::ALL, shadelab::gpu::capture::LINEAR_FORMAT);
    let keys: Vec<bool> = scene.objects.iter().map(|o| settings.key_for(&scene, o).surface.cutout).collect();
    assert_eq!(keys, [true, true, false]);
    let mut opaque = scene.clone();
    opaque.objects[1].material.alpha_cutoff = 0.0;
    assert!(!settings.key_for(&opaque, &opaque.objects[1]).surface.cutout);
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn the_rasteriser_cuts_out_what_the_reference_sees_through() {
    let dir = temp_dir("render");
    let scene: Scene = load_scene(&write_scene(&dir)).unwrap();
    let reference = common::blinn_phong_reference(&ReferenceRenderer::new(&scene), Terms::ALL, SIZE);
    with_gpu(|ctx| {
        let mut r = HeadlessRenderer::new(ctx, scene.clone()).unwrap();
        let position = render(&mut r, Variant::default(), Output::Position, Terms::ALL, SIZE);
        let shade = render(&mut r, Variant::default(), Output::Shade, Terms::ALL, SIZE);
        let (mut seen, mut through, mut compared) = ([0usize; 3], 0, 0);
        for (i, p) in position.pixels.iter().enumerate() {
            let gpu = object_at(p[3]);
            let truth = reference.objects.object(i);
            if reference.objects.silhouette[i] {
                continue; // an edge, a cut edge included: the two may round either way
            }
            assert_eq!(
                gpu,
                truth,
                "pixel ({}, {}): the rasteriser and the reference see different objects",
                i % 200,
                i / 200
            );
            if let Some(o) = gpu {
                seen[o] += 1;
            }
            // The sphere seen where a cut-out's rectangle covers it: through a hole.
            let (x, y) = (i % SIZE.0 as usize, i / SIZE.0 as usize);
            let in_front = (30..170).contains(&x) && (25..95).contains(&y) && !(96..104).contains(&x);
            through += usize::from(in_front && gpu == Some(2));
            if gpu.is_some_and(|o| o < 2) {
                let [tr, tg, tb, _] = reference.image.pixels[i].map(f64::from);
                let err = display_error(shade.pixels[i], glam::DVec3::new(tr, tg, tb));
                assert!(err <= 2.0 / 255.0, "pixel ({x}, {y}): the cut-out's colour differs by {err}");
                compared += 1;
            }
        }
        assert!(seen.iter().all(|&n| n > 500), "every object is seen: {seen:?}");
        assert!(through > 2000, "the sphere shows through the holes at {through} pixels");
        assert!(compared > 2000, "{compared}");
    });
    let _ = std::fs::remove_dir_all(&dir);
}
