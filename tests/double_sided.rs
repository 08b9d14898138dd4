//! Double-sided materials: a back face is drawn lit with the normal turned towards the viewer, in every
//! interpolation, where the exact reference sees it too; a single-sided one stays culled.

use crate::common;

use std::path::Path;

use common::{blinn_phong_reference, object_at, render, with_gpu, worst_display_error};
use shadelab::gpu::capture::HeadlessRenderer;
use shadelab::model::scene::parse_scene;
use shadelab::model::shading::{Interpolation, Output, Reflection, Terms, Variant};
use shadelab::studies::truth::ReferenceRenderer;

const SIZE: (u32, u32) = (120, 72);

/// Two planes (their fronts face +Y) seen from below, lit from below: the left one single-sided, the right one
/// double-sided.
const SCENE: &str = r#"
    ambient = [0.1, 0.1, 0.1]
    [camera]
    position = [0.0, -3.0, 1.5]
    target = [0.0, 0.0, 0.0]
    fov = 50.0
    [[light]]
    type = "directional"
    direction = [0.2, 1.0, -0.3]
    [[object]]
    shape = "plane"
    translate = [-1.1, 0.0, 0.0]
    [[object]]
    shape = "plane"
    translate = [1.1, 0.0, 0.0]
    [object.material]
    double_sided = true
    diffuse = [0.2, 0.5, 0.8]
    ambient = [0.2, 0.5, 0.8]
"#;

#[test]
fn a_double_sided_back_face_is_lit_as_the_side_the_viewer_sees() {
    let scene = parse_scene(SCENE, Path::new("two-planes.toml")).unwrap();
    let reference = ReferenceRenderer::new(&scene);
    let truth = |terms| blinn_phong_reference(&reference, terms, SIZE);
    // A directional light on a plane: ambient + diffuse is constant over it, exact in every interpolation.
    let matte = Terms::AMBIENT.with(Terms::DIFFUSE);
    let (matte_truth, all_truth) = (truth(matte), truth(Terms::ALL));
    with_gpu(|ctx| {
        let mut r = HeadlessRenderer::new(ctx, scene.clone()).unwrap();
        let ids = render(&mut r, Variant::default(), Output::Position, Terms::ALL, SIZE);
        let mut seen = [0usize; 2];
        for (i, p) in ids.pixels.iter().enumerate() {
            let gpu = object_at(p[3]);
            if !matte_truth.objects.silhouette[i] {
                assert_eq!(gpu, matte_truth.objects.object(i), "pixel {i}");
            }
            if let Some(o) = gpu {
                seen[o] += 1;
            }
        }
        assert_eq!(seen[0], 0, "the single-sided plane's back stays culled");
        assert!(seen[1] > 1500, "the double-sided plane's back is drawn: {seen:?}");
        let inside: Vec<usize> = (0..ids.pixels.len())
            .filter(|&i| object_at(ids.pixels[i][3]) == Some(1) && !matte_truth.objects.silhouette[i])
            .collect();
        let compare = |image: &shadelab::model::image::FloatImage, truth: &shadelab::studies::truth::Reference| {
            worst_display_error(image, truth, &inside)
        };
        for &interpolation in Interpolation::ALL {
            let image = render(&mut r, Variant::new(interpolation, Reflection::BlinnPhong), Output::Shade, matte, SIZE);
            let worst = compare(&image, &matte_truth);
            assert!(worst <= 2.0 / 255.0, "{interpolation}: {worst}");
            // Lit by the light below, not by the ambient term alone (the normal was turned towards it).
            let blue = image.pixels[inside[inside.len() / 2]][2];
            assert!(blue > 0.3, "{interpolation}: the back face is lit: {blue}");
        }
        let image = render(&mut r, Variant::default(), Output::Shade, Terms::ALL, SIZE);
        let worst = compare(&image, &all_truth);
        assert!(worst <= 2.0 / 255.0, "phong, every term: {worst}");
    });
}
