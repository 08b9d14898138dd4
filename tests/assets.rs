//! Every scene in assets/scenes renders in every variant with zero validation messages and finite pixels, and
//! the lecture's setups show what the lecture says they show.

use crate::common;

use std::path::{Path, PathBuf};

use common::{object_at, render, with_gpu};
use shadelab::gpu::capture::HeadlessRenderer;
use shadelab::model::scene::{Scene, load_scene};
use shadelab::model::shading::{Interpolation, Output, Reflection, Terms, Variant};

fn scenes() -> Vec<PathBuf> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("assets/scenes");
    let mut files: Vec<_> = std::fs::read_dir(dir).unwrap().map(|e| e.unwrap().path()).collect();
    files.retain(|p| p.extension().is_some_and(|e| e == "toml"));
    files.sort();
    files
}

fn open(name: &str) -> Scene {
    load_scene(&Path::new(env!("CARGO_MANIFEST_DIR")).join("assets/scenes").join(name)).unwrap()
}

#[test]
fn every_asset_scene_renders_in_every_variant() {
    let scenes = scenes();
    assert!(scenes.len() >= 7, "assets/scenes has {} scenes", scenes.len());
    with_gpu(|ctx| {
        for path in &scenes {
            let scene = load_scene(path).unwrap_or_else(|e| panic!("{e}"));
            let mut r = HeadlessRenderer::new(ctx, scene).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
            for variant in Variant::all() {
                let img = render(&mut r, variant, Output::Shade, Terms::ALL, (96, 72));
                assert!(img.all_finite(), "{}: {variant} has non-finite pixels", path.display());
            }
        }
    });
}

/// The brightest pixel of an object under a variant.
fn peak(r: &mut HeadlessRenderer, variant: Variant, object: usize) -> f32 {
    let size = (240, 160);
    let ids = render(r, variant, Output::Position, Terms::ALL, size);
    let img = render(r, variant, Output::Shade, Terms::ALL, size);
    img.pixels
        .iter()
        .zip(&ids.pixels)
        .filter(|(_, id)| object_at(id[3]) == Some(object))
        .map(|(p, _)| p[0] + p[1] + p[2])
        .fold(0.0, f32::max)
}

#[test]
fn gouraud_loses_the_highlight_that_phong_interpolation_shows() {
    with_gpu(|ctx| {
        let mut r = HeadlessRenderer::new(ctx, open("gouraud-highlight-loss.toml")).unwrap();
        for reflection in [Reflection::Phong, Reflection::BlinnPhong] {
            let phong = peak(&mut r, Variant::new(Interpolation::Phong, reflection), 0);
            let gouraud = peak(&mut r, Variant::new(Interpolation::Gouraud, reflection), 0);
            assert!(phong > 2.5, "{reflection}: no highlight under Phong interpolation (peak {phong})");
            assert!(gouraud < 0.25 * phong, "{reflection}: Gouraud kept the highlight ({gouraud} vs {phong})");
        }
    });
}

#[test]
fn the_highlight_narrows_as_shininess_grows() {
    with_gpu(|ctx| {
        let scene = open("shininess-series.toml");
        let shininess: Vec<f32> = scene.objects.iter().map(|o| o.material.shininess).collect();
        assert!(shininess.windows(2).all(|w| w[0] < w[1]));
        let mut r = HeadlessRenderer::new(ctx, scene).unwrap();
        let spec = render(
            &mut r,
            Variant::new(Interpolation::Phong, Reflection::Phong),
            Output::Shade,
            Terms::SPECULAR,
            (400, 100),
        );
        let ids = render(&mut r, Variant::default(), Output::Position, Terms::ALL, (400, 100));
        let lit: Vec<usize> = (0..shininess.len())
            .map(|o| {
                spec.pixels.iter().zip(&ids.pixels).filter(|(p, id)| object_at(id[3]) == Some(o) && p[0] > 0.1).count()
            })
            .collect();
        assert!(lit.windows(2).all(|w| w[0] > w[1]), "highlight areas {lit:?} do not shrink with m_shi {shininess:?}");
    });
}
