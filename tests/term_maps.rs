//! Maps of the terms constant over an object: an MTL's `map_Ka` scales the ambient term in place of the diffuse
//! texture and its `map_Ke` scales m_emi, under every interpolation, as the exact reference computes them.

use crate::common;

use common::temp_dir;

use std::path::{Path, PathBuf};

use common::{blinn_phong_reference, object_at, render, with_gpu, worst_display_error};
use shadelab::gpu::capture::HeadlessRenderer;
use shadelab::model::scene::{Scene, load_scene};
use shadelab::model::shading::{Interpolation, Output, Reflection, Terms, Variant};
use shadelab::studies::truth::ReferenceRenderer;

const SIZE: (u32, u32) = (96, 72);

/// A quad facing the camera whose MTL names a colour map, a different ambient map and an emission map (8² each,
/// so every texel spans several pixels), and `same.obj`, whose ambient map is its colour map.
fn write_scene(dir: &Path) -> PathBuf {
    let save = |name: &str, f: &dyn Fn(u32, u32) -> [u8; 3]| {
        image::RgbImage::from_fn(8, 8, |x, y| image::Rgb(f(x, y))).save(dir.join(name)).unwrap();
    };
    save("colour.png", &|x, y| if (x / 2 + y / 2) % 2 == 0 { [250, 250, 250] } else { [30, 30, 30] });
    save("ambient.png", &|x, _| [40 + 25 * x as u8, 200, 90]);
    save("emission.png", &|_, y| [20, 60 + 20 * y as u8, 240 - 25 * y as u8]);
    let quad = |mtl: &str| {
        format!(
            "mtllib {mtl}\nv -1 -1 0\nv 1 -1 0\nv 1 1 0\nv -1 1 0\nvt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\nvn 0 0 1\n\
             usemtl m\nf 1/1/1 2/2/1 3/3/1 4/4/1\n"
        )
    };
    std::fs::write(dir.join("quad.obj"), quad("quad.mtl")).unwrap();
    std::fs::write(
        dir.join("quad.mtl"),
        "newmtl m\nKa 1 1 1\nKd 0.6 0.6 0.6\nKe 0.4 0.3 0.2\nmap_Kd colour.png\nmap_Ka ambient.png\nmap_Ke emission.png\n",
    )
    .unwrap();
    std::fs::write(dir.join("same.obj"), quad("same.mtl")).unwrap();
    std::fs::write(dir.join("same.mtl"), "newmtl m\nKd 0.6 0.6 0.6\nmap_Kd colour.png\nmap_Ka colour.png\n").unwrap();
    let scene = r#"
        ambient = [0.5, 0.5, 0.5]
        [camera]
        position = [0.0, 0.0, 2.6]
        target = [0.0, 0.0, 0.0]
        fov = 50.0
        [[light]]
        type = "directional"
        direction = [-0.2, -0.3, -1.0]
        [[object]]
        mesh = "quad.obj"
    "#;
    std::fs::write(dir.join("s.toml"), scene).unwrap();
    dir.join("s.toml")
}

#[test]
fn mtl_ambient_and_emission_maps_load_and_a_repeated_colour_map_is_no_map() {
    let dir = temp_dir("load");
    let scene = load_scene(&write_scene(&dir)).unwrap();
    let maps = &scene.objects[0].maps;
    assert!(maps.ambient.is_some() && maps.emission.is_some(), "map_Ka and map_Ke: {maps:?}");
    assert!(scene.objects[0].texture.is_some());
    let same = Scene::open(dir.join("same.obj").to_str().unwrap()).unwrap();
    assert!(same.objects[0].maps.ambient.is_none(), "map_Ka = map_Kd: the colour map scales ambient already");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn maps_scale_their_terms_per_pixel_under_every_interpolation_as_the_reference_does() {
    let dir = temp_dir("render");
    let scene = load_scene(&write_scene(&dir)).unwrap();
    let reference = ReferenceRenderer::new(&scene);
    let truth = |terms: Terms| blinn_phong_reference(&reference, terms, SIZE);
    let constant = Terms::AMBIENT.with(Terms::EMISSION);
    let (ambient_only, constant_only, all) = (truth(Terms::AMBIENT), truth(constant), truth(Terms::ALL));
    with_gpu(|ctx| {
        let mut r = HeadlessRenderer::new(ctx, scene.clone()).unwrap();
        let ids = render(&mut r, Variant::default(), Output::Position, Terms::ALL, SIZE);
        // The ambient term follows the ambient map, not the colour map's checker.
        let ambient = render(&mut r, Variant::default(), Output::Shade, Terms::AMBIENT, SIZE);
        let texel = |i: usize| ambient.pixels[i];
        let inside: Vec<usize> = (0..ids.pixels.len())
            .filter(|&i| object_at(ids.pixels[i][3]).is_some() && !ambient_only.objects.silhouette[i])
            .collect();
        assert!(inside.len() > 2000, "{}", inside.len());
        // The map's green is 200 everywhere (0.578 linear, times S_amb 0.5); the checker's dark squares are 30.
        let least = inside.iter().map(|&i| texel(i)[1]).fold(1.0f32, f32::min);
        assert!((least - 0.289).abs() < 0.01, "the ambient map's green, not the checker's dark grey: {least}");
        let compare =
            |image: &shadelab::model::image::FloatImage, truth: &shadelab::studies::truth::Reference, what: &str| {
                let worst = worst_display_error(image, truth, &inside);
                assert!(worst <= 2.0 / 255.0, "{what}: {worst}");
            };
        compare(&ambient, &ambient_only, "ambient");
        // Ambient and emission are sampled per pixel in every interpolation: flat and Gouraud agree too.
        for &interpolation in Interpolation::ALL {
            let variant = Variant::new(interpolation, Reflection::BlinnPhong);
            let image = render(&mut r, variant, Output::Shade, constant, SIZE);
            compare(&image, &constant_only, &format!("{interpolation}, ambient and emission"));
        }
        let image = render(&mut r, Variant::default(), Output::Shade, Terms::ALL, SIZE);
        compare(&image, &all, "phong, every term");
    });
    let _ = std::fs::remove_dir_all(&dir);
}
