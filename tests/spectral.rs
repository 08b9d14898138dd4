//! The spectral reference: with input an RGB renderer loses nothing on (white light, colours upsampled without
//! loss, reflectance spectra under white light) it is the RGB reference to float precision; where light and
//! surface are both coloured it parts from it as physics says (a monochromatic lamp leaves every surface its own
//! colour); metals take their colour from their complex index; and spectra survive a scene's saving.

use std::path::Path;

use shadelab::model::scene::{Scene, parse_scene, save};
use shadelab::model::shading::{Reflection, Terms};
use shadelab::studies::truth::{ColourModel, ReferenceRenderer, ReferenceRequest};

const SIZE: (u32, u32) = (64, 48);

fn render(scene: &Scene, reflection: Reflection, colour: ColourModel) -> Vec<[f32; 4]> {
    let request =
        ReferenceRequest { reflection, terms: Terms::ALL, width: SIZE.0, height: SIZE.1, samples_per_side: 1, colour };
    ReferenceRenderer::new(scene).render(&request).image.pixels
}

/// The largest difference between two images, relative to the larger value where that exceeds 1.
fn largest_difference(a: &[[f32; 4]], b: &[[f32; 4]]) -> f32 {
    a.iter()
        .zip(b)
        .flat_map(|(p, q)| (0..3).map(move |c| (p[c] - q[c]).abs() / p[c].abs().max(q[c].abs()).max(1.0)))
        .fold(0.0, f32::max)
}

fn scene(text: &str) -> Scene {
    parse_scene(text, Path::new("spectral.toml")).expect("valid scene")
}

/// The default scene with its blue light made grey: every light white, every colour RGB.
fn white_lit_default() -> Scene {
    let mut scene = Scene::default_scene();
    for light in &mut scene.lights {
        light.diffuse = glam::Vec3::splat(light.diffuse.x);
        light.specular = glam::Vec3::splat(light.specular.x);
    }
    scene
}

#[test]
fn under_white_light_the_spectral_reference_is_the_rgb_one() {
    let white = white_lit_default();
    for reflection in Reflection::ALL {
        let rgb = render(&white, *reflection, ColourModel::Rgb);
        let spectral = render(&white, *reflection, ColourModel::Spectral);
        let d = largest_difference(&rgb, &spectral);
        assert!(d < 1e-6, "{reflection}: spectral and RGB differ by {d}");
    }
    // Reflectance spectra (ColorChecker patches) under white light are exactly the RGB they are reduced to.
    let patches = scene(
        r#"
        ambient = [0.1, 0.1, 0.1]
        [camera]
        position = [0.0, 0.0, 4.0]
        target = [0.0, 0.0, 0.0]
        [[light]]
        type = "point"
        position = [2.0, 2.0, 3.0]
        diffuse = "D65"
        [[object]]
        shape = "sphere"
        translate = [-0.6, 0.0, 0.0]
        scale = 0.5
        material.diffuse = "foliage"
        material.ambient = "ColorChecker 4"
        [[object]]
        shape = "cube"
        translate = [0.6, 0.0, 0.0]
        scale = 0.4
        material.diffuse = "orange yellow"
        material.specular = { spectrum = "neutral 8", scale = 0.5 }
        "#,
    );
    for reflection in [Reflection::Phong, Reflection::CookTorrance] {
        let d = largest_difference(
            &render(&patches, reflection, ColourModel::Rgb),
            &render(&patches, reflection, ColourModel::Spectral),
        );
        assert!(d < 1e-6, "{reflection}: {d}");
    }
}

#[test]
fn coloured_light_on_coloured_surfaces_parts_rgb_from_spectra() {
    // The default scene's blue light on the red sphere: a product of two colours, which RGB only approximates.
    let scene = Scene::default_scene();
    let d = largest_difference(
        &render(&scene, Reflection::BlinnPhong, ColourModel::Rgb),
        &render(&scene, Reflection::BlinnPhong, ColourModel::Spectral),
    );
    assert!(d > 1e-4 && d < 0.1, "{d}");
}

#[test]
fn a_sodium_lamp_leaves_every_surface_its_own_colour() {
    // Light of one wavelength can only come back as that wavelength: in the spectral truth every lit patch has the
    // lamp's chromaticity, whatever its colour; in RGB the patches keep their hues.
    let text = |patch: &str| {
        format!(
            r#"
            [camera]
            position = [0.0, 0.0, 3.0]
            target = [0.0, 0.0, 0.0]
            [[light]]
            type = "directional"
            direction = [0.0, 0.0, -1.0]
            diffuse = "sodium"
            specular = [0.0, 0.0, 0.0]
            [[object]]
            shape = "plane"
            rotate = [90.0, 0.0, 0.0]
            material.diffuse = "{patch}"
            "#
        )
    };
    let centre = (SIZE.1 / 2 * SIZE.0 + SIZE.0 / 2) as usize;
    let chromaticity = |p: [f32; 4]| [p[0] / (p[0] + p[1] + p[2]), p[1] / (p[0] + p[1] + p[2])];
    let mut spectral_hues = Vec::new();
    let mut rgb_hues = Vec::new();
    for patch in ["blue", "green", "red", "yellow", "white 9.5"] {
        let s = scene(&text(patch));
        spectral_hues.push(chromaticity(render(&s, Reflection::Lambert, ColourModel::Spectral)[centre]));
        rgb_hues.push(chromaticity(render(&s, Reflection::Lambert, ColourModel::Rgb)[centre]));
    }
    let spread = |hues: &[[f32; 2]]| {
        let (lo, hi) = hues.iter().fold((f32::MAX, f32::MIN), |(lo, hi), h| (lo.min(h[0]), hi.max(h[0])));
        hi - lo
    };
    // The lamp's two lines share one 5 nm bin, its ends weighted by the surface: a few thousandths at most.
    assert!(spread(&spectral_hues) < 0.01, "spectral: {spectral_hues:?}");
    assert!(spread(&rgb_hues) > 0.1, "RGB: {rgb_hues:?}");
}

#[test]
fn copper_is_coloured_by_its_index_of_refraction() {
    let copper = scene(
        r#"
        [camera]
        position = [0.0, 0.0, 3.0]
        target = [0.0, 0.0, 0.0]
        [[light]]
        type = "point"
        position = [0.0, 0.0, 3.0]
        diffuse = "D65"
        specular = { spectrum = "D65", scale = 3.0 }
        [[object]]
        shape = "sphere"
        material.metal = "copper"
        material.roughness = 0.3
        "#,
    );
    let m = &copper.objects[0].material;
    assert_eq!(m.diffuse, glam::Vec3::ZERO, "a metal has no diffuse term");
    // Its m_amb is what its lobe reflects of uniform light: copper's colour, not black.
    let a = m.ambient;
    assert!(a.x > a.y && a.y > a.z && a.z > 0.2 && a.x < 1.0, "{a}");
    let conductor = m.conductor.expect("a conductor");
    assert!(conductor.k.x > conductor.k.z && conductor.n.z > conductor.n.x, "{conductor:?}");
    let centre = (SIZE.1 / 2 * SIZE.0 + SIZE.0 / 2) as usize;
    for reflection in [Reflection::CookTorrance, Reflection::Schlick] {
        let spectral = render(&copper, reflection, ColourModel::Spectral)[centre];
        let rgb = render(&copper, reflection, ColourModel::Rgb)[centre];
        // Copper reflects red most and blue least, in both; RGB's n and k get it close, not exact.
        for p in [spectral, rgb] {
            assert!(p[0] > p[1] && p[1] > p[2] && p[2] > 0.0, "{reflection}: {p:?}");
        }
        let d = (0..3).map(|c| (spectral[c] - rgb[c]).abs() / spectral[c]).fold(0.0, f32::max);
        assert!(d > 1e-4 && d < 0.25, "{reflection}: {spectral:?} {rgb:?}");
    }
}

#[test]
fn spectra_survive_saving_while_their_colours_stand() {
    let dir = std::env::temp_dir().join(format!("shadelab-spectral-save-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(dir.join("lamp.csv"), "nm,power\n380,1\n780,2\n").unwrap();
    let text = r#"
        ambient = { spectrum = "A", scale = 0.1 }
        [camera]
        position = [0.0, 0.0, 3.0]
        target = [0.0, 0.0, 0.0]
        [[light]]
        type = "point"
        position = [1.0, 1.0, 3.0]
        diffuse = "lamp.csv"
        [[object]]
        shape = "sphere"
        material.metal = "gold"
        material.specular = "white 9.5"
        [[object]]
        shape = "cube"
        material.diffuse = "purple"
        "#;
    let path = dir.join("scene.toml");
    let loaded = parse_scene(text, &path).unwrap();
    let mut edited = loaded.clone();
    edited.objects[1].material.diffuse = glam::Vec3::new(0.2, 0.3, 0.4);
    let saved = save::edited_scene_text(text, &dir, &edited).unwrap();
    let again = parse_scene(&saved, &dir.join("saved.toml")).unwrap();
    assert!(saved.contains("spectrum = \"A\"") && saved.contains("metal = \"gold\""), "{saved}");
    assert!(saved.contains("lamp.csv") && saved.contains("\"white 9.5\""), "{saved}");
    assert!(!saved.contains("purple"), "an edited colour is saved as its RGB: {saved}");
    assert_eq!(again.objects[1].material.diffuse, glam::Vec3::new(0.2, 0.3, 0.4));
    let (a, b) = (&again.objects[0], &loaded.objects[0]);
    assert_eq!(a.material, b.material);
    let metal = |o: &shadelab::model::scene::Object| o.spectra.as_ref().unwrap().metal.as_ref().unwrap().n;
    assert_eq!(metal(a), metal(b));
    assert_eq!(again.lights[0].spectra, loaded.lights[0].spectra);
    std::fs::remove_dir_all(&dir).unwrap();
}
