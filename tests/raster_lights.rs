//! Lights dropped from an object: the rasteriser lights it with only the lights its mask keeps (`lights = [...]`
//! in a scene file, or what live planning and `auto` decide), in order, with their kinds — and a light that cannot
//! reach it changes nothing when dropped, bit for bit, while one that does shows. Scene files name the lights by
//! number and are refused with a clear message when a number is no light, or given twice; a saved scene keeps them.

use crate::common;

use glam::Vec3;
use shadelab::gpu::capture::{HeadlessRenderer, RenderRequest};
use shadelab::model::scene::{ALL_LIGHTS, Light, LightKind, Scene, parse_scene};
use shadelab::model::shading::{Reflection, Variant};
use shadelab::studies::live::lights;

/// The default scene with a bright point light under the floor (light 2), which lights the sphere from below.
fn lit_from_below() -> Scene {
    let mut scene = Scene::default_scene();
    scene.lights.push(Light {
        kind: LightKind::Point { position: Vec3::new(0.5, -3.0, 0.5) },
        diffuse: Vec3::splat(0.9),
        specular: Vec3::ONE,
        spectra: None,
    });
    scene
}

fn render(ctx: &std::sync::Arc<shadelab::gpu::vk::Context>, scene: &Scene) -> shadelab::model::image::Rgba8Image {
    let mut r = HeadlessRenderer::new(ctx, scene.clone()).unwrap();
    r.render_srgb8(&RenderRequest::new(Variant::default(), 160, 120)).unwrap()
}

#[test]
fn a_light_that_cannot_reach_an_object_is_dropped_without_changing_a_pixel() {
    common::with_each_device(|ctx| {
        let scene = lit_from_below();
        let floor = scene.objects.iter().position(|o| o.name == "floor").unwrap();
        let sphere = scene.objects.iter().position(|o| o.name == "sphere").unwrap();
        // The bounds say so: the floor faces away from light 2; the sphere faces every light.
        let bounds = |i: usize| lights::bounds(&scene.lights, &scene.objects[i], Reflection::BlinnPhong);
        assert_eq!(lights::mask(&bounds(floor), 0.02), 0b011, "the floor keeps lights 0 and 1");
        assert_eq!(lights::mask(&bounds(sphere), 0.02), 0b111, "the sphere keeps all three");
        let all = render(ctx, &scene);
        let mut dropped = scene.clone();
        dropped.objects[floor].raster_lights = 0b011;
        assert_eq!(render(ctx, &dropped).pixels, all.pixels, "dropping what cannot reach changes no pixel");
        // Dropping a light that does reach it shows; and the remaining lights keep their kinds in order (the
        // directional light 1 is the floor's first light now).
        let mut wrong = scene.clone();
        wrong.objects[floor].raster_lights = 0b110;
        assert_eq!(wrong.light_constants(&wrong.objects[floor]), (2, 0b01));
        assert_ne!(render(ctx, &wrong).pixels, all.pixels, "the point light above the floor is missed");
        // The sphere dropping its light from below darkens only its underside.
        let mut under = scene.clone();
        under.objects[sphere].raster_lights = 0b011;
        assert_ne!(render(ctx, &under).pixels, all.pixels);
    });
}

#[test]
fn scene_files_name_an_objects_lights_by_number_and_keep_them_when_saved() {
    let text = |lights: &str| {
        format!(
            "[camera]\nposition = [0, 1, 4]\ntarget = [0, 0, 0]\n[[light]]\ntype = \"point\"\nposition = [0, 3, 0]\n\
             [[light]]\ntype = \"directional\"\ndirection = [0, -1, 0]\n[[object]]\nshape = \"sphere\"\n{lights}\n"
        )
    };
    let path = std::path::Path::new("lights.toml");
    let scene = parse_scene(&text("lights = [1]"), path).unwrap();
    assert_eq!(scene.objects[0].raster_lights, 0b10);
    assert_eq!(scene.light_constants(&scene.objects[0]), (1, 0b1), "one light, directional");
    assert_eq!(parse_scene(&text(""), path).unwrap().objects[0].raster_lights, ALL_LIGHTS);
    let e = parse_scene(&text("lights = [0, 2]"), path).unwrap_err().to_string();
    assert!(e.contains("lights.toml:") && e.contains("object 1") && e.contains("2 is no light"), "{e}");
    assert!(e.contains("counted from 0") && e.contains("has 2"), "{e}");
    let e = parse_scene(&text("lights = [1, 1]"), path).unwrap_err().to_string();
    assert!(e.contains("names light 1 twice"), "{e}");
    let e = parse_scene(&text("lights = [-1]"), path).unwrap_err().to_string();
    assert!(e.contains("-1 is no light"), "{e}");
    let saved =
        shadelab::model::scene::save::edited_scene_text(&text("lights = [1]"), std::path::Path::new("."), &scene)
            .unwrap();
    let again = parse_scene(&saved, path).unwrap();
    assert_eq!(again.objects[0].raster_lights, 0b10, "{saved}");
    let mut all = scene.clone();
    all.objects[0].raster_lights = ALL_LIGHTS;
    let saved = shadelab::model::scene::save::edited_scene_text(&text("lights = [1]"), std::path::Path::new("."), &all)
        .unwrap();
    assert!(!saved.contains("lights ="), "every light: no key: {saved}");
}
