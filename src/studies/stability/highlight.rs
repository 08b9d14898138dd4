//! Highlight loss and crawl: how much of the specular peak each interpolation keeps as the tessellation falls,
//! and how much the highlight moves from frame to frame while the object turns in small steps — Gouraud's
//! lost and crawling highlights, measured against the exact reference (which needs no tessellation).

use std::path::Path;
use std::sync::Arc;

use glam::{Mat4, Vec3};

use crate::gpu::capture::{HeadlessRenderer, RenderRequest};
use crate::gpu::vk::Context;
use crate::model::image::FloatImage;
use crate::model::scene::{Scene, parse_scene};
use crate::model::shading::{Interpolation, Reflection, Terms, Variant};
use crate::studies::truth::{ColourModel, ReferenceRenderer, ReferenceRequest};

/// The model the highlight studies use: the lecture's Blinn-Phong.
pub const REFLECTION: Reflection = Reflection::BlinnPhong;

/// The glossy sphere of the lecture's figures (`assets/scenes/glossy-sphere.toml`) with m_shi = 64.
pub fn glossy_sphere() -> Scene {
    let text = include_str!("../../../assets/scenes/glossy-sphere.toml");
    let mut scene = parse_scene(text, Path::new("assets/scenes/glossy-sphere.toml")).expect("the asset is valid");
    scene.objects.iter_mut().for_each(|o| o.material.shininess = 64.0);
    scene
}

/// A floor of two triangles under a light whose mirror point falls far from every vertex
/// (`assets/scenes/gouraud-highlight-loss.toml`).
pub fn two_triangle_floor() -> Scene {
    let text = include_str!("../../../assets/scenes/gouraud-highlight-loss.toml");
    parse_scene(text, Path::new("assets/scenes/gouraud-highlight-loss.toml")).expect("the asset is valid")
}

/// The two surfaces — label, scene, and the tessellations swept (each doubling the last, so vertices nest).
pub fn surfaces(quick: bool) -> Vec<(&'static str, Scene, Vec<u32>)> {
    let (sphere, floor): (Vec<u32>, Vec<u32>) = if quick {
        (vec![8, 32, 128], vec![1, 4, 16])
    } else {
        (vec![8, 16, 32, 64, 128, 256], vec![1, 2, 4, 8, 16, 32, 64])
    };
    vec![("glossy sphere", glossy_sphere(), sphere), ("two-triangle floor", two_triangle_floor(), floor)]
}

/// The largest channel of any pixel.
fn peak(image: &FloatImage) -> f64 {
    image.pixels.iter().flat_map(|p| &p[..3]).map(|&c| f64::from(c)).fold(0.0, f64::max)
}

fn specular(variant: Variant, size: (u32, u32)) -> RenderRequest {
    RenderRequest { terms: Terms::SPECULAR, ..RenderRequest::new(variant, size.0, size.1) }
}

fn exact_specular(scene: &Scene, reflection: Reflection, size: (u32, u32)) -> FloatImage {
    let request = ReferenceRequest {
        reflection,
        terms: Terms::SPECULAR,
        width: size.0,
        height: size.1,
        samples_per_side: 1,
        colour: ColourModel::Rgb,
    };
    ReferenceRenderer::new(scene).render(&request).image
}

/// The specular peak one interpolation keeps at one tessellation.
#[derive(Debug, Clone, serde::Serialize)]
pub struct PeakPoint {
    /// The surface's scene name.
    pub surface: String,
    /// The interpolation.
    pub interpolation: Interpolation,
    /// The shape's tessellation.
    pub tessellation: u32,
    /// Triangles drawn.
    pub triangles: usize,
    /// The rendered specular image's largest value.
    pub rendered: f64,
    /// The exact reference's, at the same pixel centres.
    pub exact: f64,
    /// rendered ÷ exact.
    pub ratio: f64,
}

/// Renders the specular term alone of every surface at every tessellation with each interpolation.
pub fn peaks(
    ctx: &Arc<Context>,
    quick: bool,
    size: (u32, u32),
    mut progress: impl FnMut(),
) -> anyhow::Result<Vec<PeakPoint>> {
    let mut points = Vec::new();
    for (surface, scene, tessellations) in surfaces(quick) {
        let exact = peak(&exact_specular(&scene, REFLECTION, size));
        let mut renderer = HeadlessRenderer::new(ctx, scene.clone())?;
        for &t in &tessellations {
            let scene_t = scene.retessellated(Some(t));
            let triangles = scene_t.objects.iter().map(|o| o.mesh.triangle_count()).sum();
            renderer.replace_scene(scene_t)?;
            for &interpolation in Interpolation::ALL {
                let image = renderer.render_float(&specular(Variant::new(interpolation, REFLECTION), size))?;
                let rendered = peak(&image);
                points.push(PeakPoint {
                    surface: surface.to_string(),
                    interpolation,
                    tessellation: t,
                    triangles,
                    rendered,
                    exact,
                    ratio: rendered / exact,
                });
                progress();
            }
        }
    }
    Ok(points)
}

/// How much the highlight moves between frames for one variant and tessellation.
#[derive(Debug, Clone, serde::Serialize)]
pub struct CrawlPoint {
    /// The reflection model.
    pub reflection: Reflection,
    /// The interpolation, or `None` for the exact reference.
    pub interpolation: Option<Interpolation>,
    /// The sphere's tessellation (0 for the reference).
    pub tessellation: u32,
    /// Mean over frame pairs of the mean |change| in the highlight region, ÷ the exact peak.
    pub change: f64,
    /// (largest − smallest) ÷ mean of the per-frame peak: how much the highlight's brightness pulses.
    pub peak_pulse: f64,
}

/// The turn between frames, degrees.
pub const STEP_DEGREES: f32 = 0.25;

/// The models whose highlights are followed: every one with a specular term.
pub const CRAWL_MODELS: [Reflection; 5] =
    [Reflection::Phong, Reflection::BlinnPhong, Reflection::CookTorrance, Reflection::Schlick, Reflection::Gltf];

/// The tessellations the crawl study follows.
pub fn crawl_tessellations(quick: bool) -> &'static [u32] {
    if quick { &[8, 32] } else { &[8, 16, 32, 64, 128] }
}

/// Turns the glossy sphere about the vertical axis by [`STEP_DEGREES`] a frame and measures the highlight's
/// frame-to-frame change for every model of [`CRAWL_MODELS`], interpolation and tessellation, and the exact
/// reference's own.
pub fn crawl(
    ctx: &Arc<Context>,
    quick: bool,
    size: (u32, u32),
    mut progress: impl FnMut(),
) -> anyhow::Result<Vec<CrawlPoint>> {
    let frames = if quick { 24 } else { 120 };
    let base = glossy_sphere();
    let turned = |scene: &Scene, frame: u32| {
        let mut scene = scene.clone();
        let turn = Mat4::from_axis_angle(Vec3::Y, (STEP_DEGREES * frame as f32).to_radians());
        scene.objects.iter_mut().for_each(|o| o.transform = turn * o.transform);
        scene
    };
    let mut renderer = HeadlessRenderer::new(ctx, base.clone())?;
    let mut points = Vec::new();
    for reflection in CRAWL_MODELS {
        let exact: Vec<FloatImage> = (0..frames).map(|f| exact_specular(&turned(&base, f), reflection, size)).collect();
        let exact_peak = exact.iter().map(peak).fold(0.0, f64::max);
        // The highlight region: where the exact highlight reaches a tenth of its peak in the first frame.
        let region: Vec<usize> = exact[0]
            .pixels
            .iter()
            .enumerate()
            .filter(|(_, p)| f64::from(p[0]) >= 0.1 * exact_peak)
            .map(|(i, _)| i)
            .collect();
        let measure = |images: &[FloatImage]| {
            let pairs = images.windows(2);
            let change = pairs
                .map(|w| region.iter().map(|&i| f64::from((w[1].pixels[i][0] - w[0].pixels[i][0]).abs())).sum::<f64>())
                .sum::<f64>()
                / ((images.len() - 1) as f64 * region.len().max(1) as f64 * exact_peak);
            let peaks: Vec<f64> = images.iter().map(peak).collect();
            let (lo, hi) = peaks.iter().fold((f64::INFINITY, 0.0f64), |(lo, hi), &p| (lo.min(p), hi.max(p)));
            let mean = peaks.iter().sum::<f64>() / peaks.len() as f64;
            (change, if mean > 0.0 { (hi - lo) / mean } else { 0.0 })
        };
        let (change, peak_pulse) = measure(&exact);
        points.push(CrawlPoint { reflection, interpolation: None, tessellation: 0, change, peak_pulse });
        for &t in crawl_tessellations(quick) {
            let scene_t = base.retessellated(Some(t));
            for &interpolation in Interpolation::ALL {
                let variant = Variant::new(interpolation, reflection);
                let mut images = Vec::with_capacity(frames as usize);
                for f in 0..frames {
                    renderer.replace_scene(turned(&scene_t, f))?;
                    images.push(renderer.render_float(&specular(variant, size))?);
                }
                let (change, peak_pulse) = measure(&images);
                points.push(CrawlPoint {
                    reflection,
                    interpolation: Some(interpolation),
                    tessellation: t,
                    change,
                    peak_pulse,
                });
                progress();
            }
        }
    }
    Ok(points)
}
