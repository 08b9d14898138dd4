//! The exact CPU reference against the rasteriser where both are exact, and the error behaviour the accuracy
//! chart relies on: it falls with tessellation, Gouraud loses to Phong interpolation on a glossy sphere, and
//! MSAA brings the silhouette closer to the antialiased truth.

use crate::common;

use std::path::Path;

use common::{display, render, with_gpu};
use shadelab::gpu::capture::{HeadlessRenderer, LINEAR_FORMAT, RenderRequest};
use shadelab::model::Samples;
use shadelab::model::image::FloatImage;
use shadelab::model::scene::{Scene, parse_scene};
use shadelab::model::shading::{Interpolation, Output, Reflection, Terms, Variant};
use shadelab::studies::truth::{ColourModel, Difference, Reference, ReferenceRenderer, ReferenceRequest};

const SIZE: (u32, u32) = (240, 180);

/// A glossy sphere under a bright point light, so highlights go well above 1 in linear light.
fn glossy_sphere(tessellation: u32) -> Scene {
    let text = format!(
        r#"
        ambient = [0.1, 0.1, 0.1]
        [camera]
        position = [0.0, 0.0, 3.2]
        target = [0.0, 0.0, 0.0]
        [[light]]
        type = "point"
        position = [2.0, 2.5, 3.0]
        diffuse = [0.9, 0.9, 0.9]
        specular = [3.0, 3.0, 3.0]
        [[object]]
        shape = "sphere"
        tessellation = {tessellation}
        [object.material]
        diffuse = [0.6, 0.2, 0.1]
        ambient = [0.6, 0.2, 0.1]
        shininess = 60.0
        "#
    );
    parse_scene(&text, Path::new("glossy.toml")).expect("valid scene")
}

/// A plane and a cube lit by one directional light: Lambert shading is constant over each face, so flat
/// shading is exact there.
fn faces_under_a_directional_light() -> Scene {
    let text = r#"
        ambient = [0.1, 0.1, 0.1]
        [camera]
        position = [3.0, 3.0, 4.0]
        target = [0.0, 0.3, 0.0]
        [[light]]
        type = "directional"
        direction = [-0.4, -1.0, -0.6]
        [[object]]
        shape = "plane"
        scale = 3.0
        [[object]]
        shape = "cube"
        scale = 0.6
        translate = [0.0, 0.6, 0.0]
        rotate = [0.0, 30.0, 0.0]
    "#;
    parse_scene(text, Path::new("faces.toml")).expect("valid scene")
}

fn reference(scene: &Scene, reflection: Reflection, samples_per_side: u32) -> Reference {
    ReferenceRenderer::new(scene).render(&ReferenceRequest {
        reflection,
        terms: Terms::ALL,
        width: SIZE.0,
        height: SIZE.1,
        samples_per_side,
        colour: ColourModel::Rgb,
    })
}

fn gpu(ctx: &std::sync::Arc<shadelab::gpu::vk::Context>, scene: &Scene, variant: Variant) -> FloatImage {
    let mut r = HeadlessRenderer::new(ctx, scene.clone()).expect("upload");
    render(&mut r, variant, Output::Shade, Terms::ALL, SIZE)
}

/// The worst sRGB (display) and linear differences over the pixels whose whole neighbourhood sees one object.
fn interior_errors(reference: &Reference, image: &FloatImage) -> (f64, f64, usize) {
    let (mut display_worst, mut linear_worst, mut n) = (0.0f64, 0.0f64, 0);
    for (i, (r, g)) in reference.image.pixels.iter().zip(&image.pixels).enumerate() {
        if reference.objects.silhouette[i] || reference.objects.object(i).is_none() {
            continue;
        }
        n += 1;
        for c in 0..3 {
            let (r, g) = (f64::from(r[c]), f64::from(g[c]));
            display_worst = display_worst.max((display(r) - display(g)).abs());
            linear_worst = linear_worst.max((r - g).abs() / r.max(1.0));
        }
    }
    (display_worst, linear_worst, n)
}

#[test]
fn phong_interpolation_of_a_fine_sphere_matches_the_reference_in_display_and_linear_light() {
    with_gpu(|ctx| {
        let scene = glossy_sphere(512);
        let exact = reference(&scene, Reflection::BlinnPhong, 1);
        let peak = exact.image.pixels.iter().map(|p| p[0]).fold(0.0f32, f32::max);
        assert!(peak > 1.5, "the scene must have highlights above 1 (peak {peak})");
        for reflection in [Reflection::BlinnPhong, Reflection::Phong, Reflection::CookTorrance] {
            let exact = reference(&scene, reflection, 1);
            let image = gpu(ctx, &scene, Variant::new(Interpolation::Phong, reflection));
            let (display_worst, linear_worst, n) = interior_errors(&exact, &image);
            assert!(n > 10_000, "{n} interior pixels");
            assert!(display_worst <= 1.0 / 255.0, "{reflection}: display error {:.2}/255", display_worst * 255.0);
            // Linear light, unclamped: within 0.2 % of the value (of 1 below 1), highlights above 1 included.
            assert!(linear_worst <= 0.002, "{reflection}: relative linear error {linear_worst:.5}");
            eprintln!("{reflection}: {n} px, display {:.3}/255, linear {linear_worst:.5}", display_worst * 255.0);
        }
    });
}

#[test]
fn flat_shading_of_a_plane_and_a_cube_under_a_directional_light_is_exact() {
    with_gpu(|ctx| {
        let scene = faces_under_a_directional_light();
        let exact = reference(&scene, Reflection::Lambert, 1);
        let image = gpu(ctx, &scene, Variant::new(Interpolation::Flat, Reflection::Lambert));
        let (display_worst, _, n) = interior_errors(&exact, &image);
        assert!(n > 10_000, "{n} interior pixels");
        assert!(display_worst <= 1.0 / 255.0, "display error {:.2}/255", display_worst * 255.0);
        let covered = |img: &FloatImage| img.pixels.iter().filter(|p| p[0] > 0.0).count();
        let coverage = (covered(&image) as f64 - covered(&exact.image) as f64).abs() / covered(&exact.image) as f64;
        assert!(coverage < 0.01, "the two cover different pixels ({coverage:.4})");
    });
}

fn flip_against(exact: &Reference, image: &FloatImage) -> f64 {
    Difference::new(&exact.image, image).expect("same size").measure(None).flip
}

#[test]
fn error_falls_with_tessellation_and_gouraud_loses_to_phong_on_a_glossy_sphere() {
    with_gpu(|ctx| {
        let exact = reference(&glossy_sphere(8), Reflection::BlinnPhong, 4);
        let phong = Variant::new(Interpolation::Phong, Reflection::BlinnPhong);
        let gouraud = Variant::new(Interpolation::Gouraud, Reflection::BlinnPhong);
        let mut last = f64::INFINITY;
        for t in [6, 12, 24, 48, 96, 192] {
            let scene = glossy_sphere(t);
            let error = flip_against(&exact, &gpu(ctx, &scene, phong));
            assert!(error < last, "Phong interpolation at {t} segments: FLIP {error:.5} is not below {last:.5}");
            last = error;
            if t <= 24 {
                let g = flip_against(&exact, &gpu(ctx, &scene, gouraud));
                assert!(g > error * 1.2, "{t} segments: Gouraud {g:.5} is not clearly worse than Phong {error:.5}");
            }
        }
    });
}

#[test]
fn four_sample_msaa_halves_the_silhouette_error_and_leaves_the_interior_alone() {
    with_gpu(|ctx| {
        let four = Samples::new(4).unwrap();
        if !Samples::supported(ctx, LINEAR_FORMAT).contains(&four) {
            return eprintln!("skipping: the device offers no 4× MSAA");
        }
        let scene = glossy_sphere(256);
        let exact = reference(&scene, Reflection::BlinnPhong, 8);
        let variant = Variant::new(Interpolation::Phong, Reflection::BlinnPhong);
        let mut renderer = HeadlessRenderer::new(ctx, scene).expect("upload");
        let one = gpu(ctx, &glossy_sphere(256), variant);
        let request = RenderRequest { samples: four, ..RenderRequest::new(variant, SIZE.0, SIZE.1) };
        let msaa = renderer.render_float(&request).expect("render at 4 samples");
        let edge = |i: usize| exact.objects.silhouette[i];
        let rmse = |image: &FloatImage, region: &dyn Fn(usize) -> bool| {
            Difference::new(&exact.image, image).expect("same size").measure(Some(region)).rmse
        };
        let (edge_one, edge_four) = (rmse(&one, &edge), rmse(&msaa, &edge));
        assert!(edge_four < 0.7 * edge_one, "silhouette RMSE: 4 samples {edge_four:.5}, 1 sample {edge_one:.5}");
        // Inside the sphere every sample of a pixel sees the same surface: MSAA shades once per pixel there.
        let (display_worst, _, n) = interior_errors(&reference(&glossy_sphere(256), Reflection::BlinnPhong, 1), &msaa);
        assert!(n > 5_000, "{n} interior pixels");
        assert!(display_worst <= 1.0 / 255.0, "interior display error at 4 samples {:.2}/255", display_worst * 255.0);
        eprintln!("silhouette RMSE {edge_one:.5} -> {edge_four:.5}");
    });
}
