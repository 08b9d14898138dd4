//! Flat interpolation's two paths — the geometry stage that averages the three lit vertices, and the vertex
//! stage that reads all three corners itself (for devices without geometry shaders) — draw the same image.

use crate::common;

use common::with_gpu;
use shadelab::gpu::capture::{HeadlessRenderer, RenderRequest};
use shadelab::gpu::render::FlatPath;
use shadelab::model::Samples;
use shadelab::model::scene::{Scene, load_scene};
use shadelab::model::shading::{InterpSpace, Interpolation, Reflection, Variant};

const SIZE: (u32, u32) = (96, 72);

/// The largest difference of two 8-bit images, in codes, and the share of their pixels that differ.
fn difference(a: &[u8], b: &[u8]) -> (u8, f64) {
    let worst = a.iter().zip(b).map(|(x, y)| x.abs_diff(*y)).max().unwrap_or(0);
    let differing = a.chunks_exact(4).zip(b.chunks_exact(4)).filter(|(x, y)| x != y).count();
    (worst, differing as f64 / (a.len() / 4) as f64)
}

fn scenes() -> Vec<(&'static str, Scene)> {
    let assets = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("assets/scenes");
    vec![
        ("default", Scene::default_scene()),
        ("textured", load_scene(&assets.join("textured.toml")).unwrap()),
        ("multi-light", load_scene(&assets.join("multi-light.toml")).unwrap()),
    ]
}

#[test]
fn flat_by_vertex_pulling_draws_what_the_geometry_stage_draws() {
    with_gpu(|ctx| {
        if !ctx.geometry_shader {
            eprintln!("the device has no geometry shaders: only the pulled path exists (tests/device_mask.rs)");
            return;
        }
        for (name, scene) in scenes() {
            let mut r = HeadlessRenderer::new(ctx, scene).unwrap();
            for &reflection in Reflection::ALL {
                for (samples, space) in [
                    (Samples::ONE, InterpSpace::Perspective),
                    (Samples::new(4).unwrap(), InterpSpace::Perspective),
                    (Samples::ONE, InterpSpace::Screen),
                ] {
                    let request = RenderRequest {
                        samples,
                        space,
                        ..RenderRequest::new(Variant::new(Interpolation::Flat, reflection), SIZE.0, SIZE.1)
                    };
                    let mut images = Vec::new();
                    for path in FlatPath::ALL {
                        r.set_flat_path(path).unwrap();
                        images.push(r.render_srgb8(&request).unwrap().pixels);
                    }
                    let (worst, share) = difference(&images[0], &images[1]);
                    assert!(worst <= 1, "{name} {reflection} {samples}x {space:?}: {worst} codes apart");
                    assert!(share < 0.01, "{name} {reflection}: {:.1} % of the pixels differ", share * 100.0);
                    // Not the same image by accident: flat shows facets.
                    assert!(images[1].chunks_exact(4).any(|p| p != &images[1][..4]), "{name}: a blank image");
                }
            }
        }
    });
}
