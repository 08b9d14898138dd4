//! `--interp-space`: the GPU's screen-space varyings equal the lecture's scanline formulas, its default ones
//! the perspective-correct interpolation, and on a plane seen at a grazing angle the two differ.

use crate::common;

use common::{object_at, with_gpu};
use glam::{DVec2, DVec3, Vec3};
use shadelab::gpu::capture::{HeadlessRenderer, RenderRequest};
use shadelab::model::image::FloatImage;
use shadelab::model::scene::{Scene, parse_scene};
use shadelab::model::shading::scanline::ScreenTriangle;
use shadelab::model::shading::{InterpSpace, Interpolation, Output, Reflection, Variant};

const SIZE: (u32, u32) = (160, 120);

/// A plane 40 units across, wholly in front of the camera and seen from just above it: its far part covers few
/// pixels and much of its surface. A point light close to it gives its corners different colours.
fn grazing_plane() -> Scene {
    let text = r#"
        name = "grazing"
        [camera]
        position = [0.0, 1.2, 6.0]
        target = [0.0, 0.0, -6.0]
        [[light]]
        type = "point"
        position = [6.0, 2.0, -2.0]
        [[object]]
        shape = "plane"
        tessellation = 1
        scale = 20.0
        translate = [0.0, 0.0, -20.0]
    "#;
    parse_scene(text, std::path::Path::new("grazing.toml")).expect("the test scene parses")
}

fn render(r: &mut HeadlessRenderer, output: Output, space: InterpSpace) -> FloatImage {
    let variant = Variant::new(Interpolation::Phong, Reflection::BlinnPhong);
    let request = RenderRequest { output, space, ..RenderRequest::new(variant, SIZE.0, SIZE.1) };
    r.render_float(&request).expect("render")
}

/// Triangle `t` of the scene's only object as the camera projects it to pixels.
fn projected(scene: &Scene, t: usize) -> (ScreenTriangle, [DVec3; 3]) {
    let object = &scene.objects[0];
    let view_proj = scene.camera.view_projection(SIZE.0 as f32 / SIZE.1 as f32).as_dmat4();
    let model = object.transform.as_dmat4();
    let mut points = [DVec2::ZERO; 3];
    let mut w = [0.0; 3];
    let mut uvs = [DVec3::ZERO; 3];
    for k in 0..3 {
        let v = &object.mesh.vertices[object.mesh.indices[3 * t + k] as usize];
        let clip = view_proj * model * Vec3::from(v.position).as_dvec3().extend(1.0);
        let ndc = clip.truncate() / clip.w;
        points[k] = DVec2::new((ndc.x + 1.0) / 2.0 * f64::from(SIZE.0), (ndc.y + 1.0) / 2.0 * f64::from(SIZE.1));
        w[k] = clip.w;
        uvs[k] = DVec3::new(v.uv[0].into(), v.uv[1].into(), 0.0);
    }
    (ScreenTriangle { points, w }, uvs)
}

#[test]
fn screen_space_varyings_follow_the_scanline_formulas_and_perspective_ones_the_surface() {
    with_gpu(|ctx| {
        let scene = grazing_plane();
        let mut r = HeadlessRenderer::new(ctx, scene.clone()).expect("upload");
        let primitive = render(&mut r, Output::Primitive, InterpSpace::Perspective);
        let screen = render(&mut r, Output::Uv, InterpSpace::Screen);
        let perspective = render(&mut r, Output::Uv, InterpSpace::Perspective);
        let (mut checked, mut worst_screen, mut worst_perspective, mut apart) = (0, 0.0f64, 0.0f64, 0.0f64);
        for (i, p) in primitive.pixels.iter().enumerate() {
            if object_at(p[1]).is_none() {
                continue;
            }
            let centre = DVec2::new((i % SIZE.0 as usize) as f64 + 0.5, (i / SIZE.0 as usize) as f64 + 0.5);
            let (tri, uvs) = projected(&scene, p[0] as usize);
            let Some(expected_screen) = tri.scanline(uvs, centre) else { continue };
            let expected_perspective = tri.perspective(uvs, centre).expect("inside");
            let got = |img: &FloatImage| DVec3::new(img.pixels[i][0].into(), img.pixels[i][1].into(), 0.0);
            worst_screen = worst_screen.max((got(&screen) - expected_screen).abs().max_element());
            worst_perspective = worst_perspective.max((got(&perspective) - expected_perspective).abs().max_element());
            apart = apart.max((got(&screen) - got(&perspective)).abs().max_element());
            checked += 1;
        }
        assert!(checked > 3000, "only {checked} pixels checked");
        assert!(worst_screen < 1e-4, "screen space is {worst_screen} from the scanline formulas");
        assert!(worst_perspective < 1e-4, "perspective is {worst_perspective} from the exact interpolation");
        assert!(apart > 0.1, "the two spaces differ by only {apart} in UV on a grazing plane");
        eprintln!(
            "{checked} pixels: screen within {worst_screen:.1e}, perspective within {worst_perspective:.1e}, apart {apart:.3}"
        );
    });
}

#[test]
fn screen_space_changes_gouraud_and_phong_images_but_not_flat_untextured_ones() {
    with_gpu(|ctx| {
        let mut r = HeadlessRenderer::new(ctx, grazing_plane()).expect("upload");
        for interpolation in Interpolation::ALL {
            let variant = Variant::new(*interpolation, Reflection::BlinnPhong);
            let shade = |r: &mut HeadlessRenderer, space| {
                let request = RenderRequest { space, ..RenderRequest::new(variant, SIZE.0, SIZE.1) };
                r.render_float(&request).expect("render")
            };
            let (a, b) = (shade(&mut r, InterpSpace::Perspective), shade(&mut r, InterpSpace::Screen));
            let screen = RenderRequest { space: InterpSpace::Screen, ..RenderRequest::new(variant, SIZE.0, SIZE.1) };
            common::assert_exact_8bit(&mut r, &screen, &format!("{variant} in screen space"));
            let differ = a.pixels.iter().zip(&b.pixels).filter(|(x, y)| (x[0] - y[0]).abs() > 1e-3).count();
            assert!(b.pixels.iter().flatten().all(|v| v.is_finite()), "{interpolation}: non-finite pixels");
            if *interpolation == Interpolation::Flat {
                assert_eq!(differ, 0, "flat has one colour per face in either space");
            } else {
                assert!(differ > 100, "{interpolation}: only {differ} pixels changed");
            }
        }
    });
}

#[test]
fn under_msaa_screen_space_reads_every_input_at_the_centroid_with_the_centroids_w() {
    // One colour at every vertex (ambient only) and the same background: every pixel, inside, on the plane's
    // edges and beyond, must be exactly that colour. Screen space multiplies the colour by the clip w and
    // divides it again; under MSAA an edge pixel's colour is read at the centroid, so the w divided by must be
    // the centroid's too, not the pixel centre's (gl_FragCoord.w), or edge pixels are scaled by the ratio.
    let mut scene = grazing_plane();
    scene.ambient = Vec3::splat(0.5);
    scene.objects[0].material.ambient = Vec3::splat(0.8);
    scene.background = Vec3::splat(0.4);
    let samples = shadelab::model::Samples::new(4).unwrap();
    with_gpu(|ctx| {
        let mut r = HeadlessRenderer::new(ctx, scene).expect("renderer");
        for interpolation in [Interpolation::Gouraud, Interpolation::Phong] {
            let variant = Variant::new(interpolation, Reflection::Lambert);
            let request = RenderRequest {
                terms: shadelab::model::shading::Terms::AMBIENT,
                space: InterpSpace::Screen,
                samples,
                ..RenderRequest::new(variant, SIZE.0, SIZE.1)
            };
            let image = r.render_float(&request).expect("render");
            let worst = image.pixels.iter().map(|p| (p[0] - 0.4).abs()).fold(0.0f32, f32::max);
            assert!(worst < 1e-5, "{interpolation}: a pixel is {worst} away from the one colour");
        }
    });
}
