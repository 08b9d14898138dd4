//! Screen-space against perspective-correct interpolation where they differ most: a large textured plane seen
//! at a grazing angle. Both are measured against the exact reference; the images go into the report.

use std::path::Path;
use std::sync::Arc;

use crate::gpu::capture::{HeadlessRenderer, RenderRequest};
use crate::gpu::vk::Context;
use crate::model::image::FloatImage;
use crate::model::scene::{Scene, parse_scene};
use crate::model::shading::{InterpSpace, Interpolation, Reflection, Terms, Variant};
use crate::studies::truth::{ColourModel, Difference, Metrics, ReferenceRenderer, ReferenceRequest};

/// A checkered plane of two triangles at a grazing angle (`assets/scenes/grazing-plane.toml`).
pub fn grazing_scene() -> Scene {
    let text = include_str!("../../../assets/scenes/grazing-plane.toml");
    parse_scene(text, Path::new("assets/scenes/grazing-plane.toml")).expect("the asset is valid")
}

/// One interpolation in one space against the exact image.
#[derive(Debug, Clone, serde::Serialize)]
pub struct SpaceRow {
    /// The interpolation.
    pub interpolation: Interpolation,
    /// Where it interpolated.
    pub space: InterpSpace,
    /// Against the exact reference.
    pub error: Metrics,
}

/// The comparison and the images it shows.
pub struct SpaceStudy {
    /// Every interpolation in both spaces.
    pub rows: Vec<SpaceRow>,
    /// Gouraud/Blinn-Phong perspective-correct, screen-space, and the exact reference.
    pub images: [FloatImage; 3],
    /// Mean FLIP between the two Gouraud images.
    pub flip_between: f64,
    /// FLIP map of screen space against perspective (Gouraud).
    pub map: crate::model::image::Rgba8Image,
}

/// Renders the grazing plane with each interpolation in both spaces.
pub fn study(ctx: &Arc<Context>, size: (u32, u32)) -> anyhow::Result<SpaceStudy> {
    let scene = grazing_scene();
    let reflection = Reflection::BlinnPhong;
    // 4 × 4 samples a pixel: the checker's far squares are smaller than a pixel, and the GPU's mipmaps average
    // them; a one-sample reference would alias where both interpolations are right.
    let request = ReferenceRequest {
        reflection,
        terms: Terms::ALL,
        width: size.0,
        height: size.1,
        samples_per_side: 4,
        colour: ColourModel::Rgb,
    };
    let exact = ReferenceRenderer::new(&scene).render(&request).image;
    let mut renderer = HeadlessRenderer::new(ctx, scene)?;
    let mut rows = Vec::new();
    let mut gouraud = Vec::new();
    for &interpolation in Interpolation::ALL {
        for &space in InterpSpace::ALL {
            let variant = Variant::new(interpolation, reflection);
            let image =
                renderer.render_float(&RenderRequest { space, ..RenderRequest::new(variant, size.0, size.1) })?;
            rows.push(SpaceRow { interpolation, space, error: Difference::new(&exact, &image)?.measure(None) });
            if interpolation == Interpolation::Gouraud {
                gouraud.push(image);
            }
        }
    }
    let screen = gouraud.pop().expect("two spaces");
    let perspective = gouraud.pop().expect("two spaces");
    let between = Difference::new(&perspective, &screen)?;
    let (flip_between, map) = (between.measure(None).flip, between.flip_map_png());
    Ok(SpaceStudy { rows, images: [perspective, screen, exact], flip_between, map })
}
