//! What "within the tolerance" means, shown on the faults a viewer sees first: each of a lost highlight, the
//! facets of a coarse silhouette, a texture gone and a light dropped that lit the object breaks the default
//! bound of 0.02 (each object's FLIP mean over its own pixels and its 99th percentile), where the candidate a
//! viewer cannot tell from the truth holds it; and a sharper highlight lost, within the tolerance by its mean
//! alone, breaks it by its tail. The faults are made on the GPU and measured against the exact reference of the
//! declared scene, the object alone, as live planning's fit measures it.

use crate::common;

use std::sync::Arc;

use shadelab::gpu::capture::{HeadlessRenderer, RenderRequest};
use shadelab::gpu::vk::Context;
use shadelab::model::scene::Scene;
use shadelab::model::shading::{Interpolation, Reflection, Terms, Variant, VariantOverride};
use shadelab::studies::live::bounding_sphere;
use shadelab::studies::live::fit::{Direction, alone, framing_camera, image_side};
use shadelab::studies::truth::bound::{Bound, ObjectError};
use shadelab::studies::truth::{ColourModel, Difference, Measure, ReferenceRenderer, ReferenceRequest};

/// The projected diameter the faults are measured at, pixels.
const SIZE: u32 = 256;

/// The error of `drawn` (a change of `declared`'s only object, drawn as `variant`) against the exact reference of
/// `declared` under `reflection`, over the object's own pixels, framed as the fit frames it at [`SIZE`].
fn error(ctx: &Arc<Context>, declared: &Scene, drawn: &Scene, variant: Variant) -> ObjectError {
    let objects: Vec<&_> = declared.objects.iter().collect();
    let camera = framing_camera(declared, bounding_sphere(&objects), Direction { azimuth: 0.0, elevation: 0.0 });
    let side = image_side(SIZE);
    let mut truth = declared.clone();
    truth.camera = camera;
    let reference = ReferenceRenderer::new(&truth).render(&ReferenceRequest {
        reflection: Reflection::BlinnPhong,
        terms: Terms::ALL,
        width: side,
        height: side,
        samples_per_side: 1,
        colour: ColourModel::Rgb,
    });
    let mut drawn = drawn.clone();
    drawn.camera = camera;
    drawn.objects.iter_mut().for_each(|o| o.variant = VariantOverride::default());
    let image = HeadlessRenderer::new(ctx, drawn)
        .expect("a renderer")
        .render_float(&RenderRequest::new(variant, side, side))
        .expect("a render");
    let image = Measure::Srgb8.prepare(&image).into_owned();
    let mask = |i: usize| reference.objects.object(i).is_some();
    Difference::new(&reference.image, &image).expect("one size").measure(Some(&mask)).object_error()
}

/// The default scene's glossy sphere alone, at `tessellation`.
fn sphere(tessellation: u32) -> Scene {
    let mut s = alone(&Scene::default_scene(), 0);
    assert_eq!(s.objects.len(), 1, "the sphere is the default scene's first object");
    s.objects[0].retessellate(tessellation);
    s
}

#[test]
fn each_fault_a_viewer_sees_first_breaks_the_default_bound_where_the_truth_like_candidate_holds_it() {
    common::with_gpu(|ctx| {
        let bound = Bound::object(0.02);
        let phong = Variant::new(Interpolation::Phong, Reflection::BlinnPhong);
        let declared = sphere(256);
        let truthful = error(ctx, &declared, &declared, phong);
        assert!(bound.holds(truthful), "the finest Phong-interpolated sphere: {truthful:?} within {bound:?}");
        let mut faults = Vec::new();
        // A lost highlight: the glossy sphere drawn matte.
        let matte = Variant::new(Interpolation::Phong, Reflection::Lambert);
        faults.push(("a lost highlight", error(ctx, &declared, &declared, matte)));
        // Visible facets on the silhouette: eight segments around.
        faults.push(("a faceted silhouette", error(ctx, &declared, &sphere(8), phong)));
        // A light dropped that lit it: the dim blue directional light (the white point light stays).
        let mut unlit = declared.clone();
        unlit.objects[0].raster_lights = 0b01;
        faults.push(("a dropped light", error(ctx, &declared, &unlit, phong)));
        // A texture gone: the checker sphere of the textured scene drawn without its texture.
        let textured = Scene::open("assets/scenes/textured.toml").expect("the textured scene");
        let entry = textured.objects.iter().find(|o| o.name == "checker sphere").expect("its checker sphere").entry;
        let mut checker = alone(&textured, entry);
        checker.objects[0].retessellate(256);
        let mut plain = checker.clone();
        plain.objects[0].texture = None;
        let held = error(ctx, &checker, &checker, phong);
        assert!(bound.holds(held), "the textured sphere as declared: {held:?} within {bound:?}");
        faults.push(("a lost texture", error(ctx, &checker, &plain, phong)));
        for (fault, e) in &faults {
            eprintln!(
                "{fault}: FLIP mean {:.4}, p99 {:.3} (truthful: {:.4}, {:.3})",
                e.mean, e.tail, truthful.mean, truthful.tail
            );
            assert!(!bound.holds(*e), "{fault} breaks the bound: {e:?} against {bound:?}");
        }
        // The tail catches what a mean spreads thin: a sharper highlight (m_shi 400) lost is within the tolerance
        // by its mean alone, far past the tail bound.
        let mut sharp = declared.clone();
        sharp.objects[0].material.shininess = 400.0;
        let e = error(ctx, &sharp, &sharp, matte);
        eprintln!("a sharp highlight lost: FLIP mean {:.4}, p99 {:.3}", e.mean, e.tail);
        assert!(Bound::mean_only(0.02).holds(e) && e.tail > 2.0 * bound.tail, "{e:?}");
    });
}
