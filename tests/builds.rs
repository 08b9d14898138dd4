//! The benchmark's three ways to build a variant — specialization constants, the uber shader, separate
//! modules — render the same image from the same source; the floor draws the same coverage unshaded.

use crate::common;

use common::{assert_exact_8bit, default_renderer, object_at, with_gpu};
use shadelab::gpu::capture::RenderRequest;
use shadelab::model::Samples;
use shadelab::model::shading::{Build, Output, Variant};

#[test]
fn spec_uber_and_separate_builds_render_the_same_image() {
    with_gpu(|ctx| {
        let mut r = default_renderer(ctx);
        for variant in Variant::all() {
            let request = |build| RenderRequest { build, ..RenderRequest::new(variant, 120, 90) };
            let spec = r.render_float(&request(Build::Spec)).unwrap();
            let spec8 = assert_exact_8bit(&mut r, &request(Build::Spec), &format!("{variant} spec"));
            for build in [Build::Uber, Build::Separate] {
                let other = r.render_float(&request(build)).unwrap();
                let worst = spec
                    .pixels
                    .iter()
                    .zip(&other.pixels)
                    .flat_map(|(a, b)| (0..4).map(move |c| (a[c] - b[c]).abs()))
                    .fold(0.0, f32::max);
                assert!(worst <= 1e-5, "{variant}: {build} differs from spec by {worst}");
                // Float results agree to 1e-5; a value on an 8-bit rounding edge may still land one level apart.
                let other8 = assert_exact_8bit(&mut r, &request(build), &format!("{variant} {build}"));
                let levels = spec8.pixels.iter().zip(&other8.pixels).map(|(a, b)| a.abs_diff(*b)).max().unwrap();
                assert!(levels <= 1, "{variant}: {build} 8-bit output differs by {levels} levels");
            }
        }
        // One uber pipeline serves every variant; separate builds one per variant; each into the float target
        // and the 8-bit one whose codes the pass's last step writes.
        let variants = Variant::all().count();
        assert_eq!(r.pass().pipeline_count(), 2 * (variants + 1 + variants));
    });
}

#[test]
fn the_floor_covers_the_same_pixels_unshaded() {
    with_gpu(|ctx| {
        let mut r = default_renderer(ctx);
        let ids = r
            .render_float(&RenderRequest {
                output: Output::Position,
                ..RenderRequest::new(Variant::default(), 120, 90)
            })
            .unwrap();
        let floor = r
            .render_float(&RenderRequest { build: Build::Floor, ..RenderRequest::new(Variant::default(), 120, 90) })
            .unwrap();
        for (id, p) in ids.pixels.iter().zip(&floor.pixels) {
            if object_at(id[3]).is_some() {
                assert_eq!(p, &[0.5, 0.5, 0.5, 1.0]);
            } else {
                assert_ne!(p, &[0.5, 0.5, 0.5, 1.0]);
            }
        }
        // Into an 8-bit target the floor encodes a colour that changes per pixel and channel (so the encoding is
        // paid, not folded away or shared), over the same coverage; the background is the clear colour's code.
        let request = RenderRequest { build: Build::Floor, ..RenderRequest::new(Variant::default(), 120, 90) };
        let codes = r.render_srgb8(&request).unwrap();
        let background = r.scene().background.extend(1.0).to_array().map(shadelab::model::image::encode_srgb);
        let mut greys = std::collections::BTreeSet::new();
        for (id, p) in ids.pixels.iter().zip(codes.pixels.chunks_exact(4)) {
            if object_at(id[3]).is_some() {
                assert_eq!(p[3], 255, "{p:?}");
                greys.insert(p[0]);
            } else {
                assert_eq!(p[..3], background[..3]);
            }
        }
        assert!(greys.len() > 100, "the floor's colours span the codes: {}", greys.len());
    });
}

#[test]
fn every_output_renders_8_bit_as_the_exact_encoding_of_its_floats() {
    with_gpu(|ctx| {
        let mut r = default_renderer(ctx);
        // The AOVs (values outside [0, 1] clip; alpha holds the object index) and the background's clear.
        for output in [Output::Position, Output::Normal, Output::Tangent, Output::Uv, Output::Primitive] {
            let request = RenderRequest { output, ..RenderRequest::new(Variant::default(), 120, 90) };
            assert_exact_8bit(&mut r, &request, &format!("{output:?}"));
        }
        // Multisampled: the resolved floats, encoded after.
        let four = Samples::new(4).unwrap();
        if !Samples::supported(ctx, shadelab::gpu::capture::LINEAR_FORMAT).contains(&four) {
            return eprintln!("no 4x MSAA on this device");
        }
        let request = RenderRequest { samples: four, ..RenderRequest::new(Variant::default(), 120, 90) };
        assert_exact_8bit(&mut r, &request, "4x MSAA");
    });
}
