//! Screen-space against perspective-correct interpolation where they differ most: a large textured plane seen
//! at a grazing angle. Both are measured against the exact reference; the images go into the report.

use std::path::Path;
use std::sync::Arc;

use crate::accuracy::{Difference, Metrics, ReferenceRenderer, ReferenceRequest};
use crate::capture::{FloatImage, HeadlessRenderer, RenderRequest};
use crate::scene::{Scene, parse_scene};
use crate::shading::{InterpSpace, Interpolation, Reflection, Terms, Variant};
use crate::vk::Context;

/// A checkered plane 12 units long seen from low above its near edge: its far corners are several times as deep
/// as its near ones, which is what bends screen-space interpolation.
const GRAZING: &str = r#"
name = "grazing plane"
ambient = [0.25, 0.25, 0.25]
[camera]
position = [0.0, 1.3, 5.0]
target = [0.0, -0.4, -2.0]
[[light]]
type = "point"
position = [1.0, 2.0, 1.0]
[[object]]
name = "plane"
shape = "plane"
tessellation = 1
scale = 6.0
translate = [0.0, 0.0, -3.5]
texture = "checker"
[object.material]
ambient = [1.0, 1.0, 1.0]
diffuse = [0.9, 0.9, 0.9]
specular = [0.6, 0.6, 0.6]
shininess = 24.0
"#;

/// The grazing plane scene.
pub fn grazing_scene() -> Scene {
    parse_scene(GRAZING, Path::new("grazing.toml")).expect("the embedded grazing scene is valid")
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
    pub map: crate::capture::Rgba8Image,
}

/// Renders the grazing plane with each interpolation in both spaces.
pub fn study(ctx: &Arc<Context>, size: (u32, u32)) -> anyhow::Result<SpaceStudy> {
    let scene = grazing_scene();
    let reflection = Reflection::BlinnPhong;
    // 4 × 4 samples a pixel: the checker's far squares are smaller than a pixel, and the GPU's mipmaps average
    // them; a one-sample reference would alias where both interpolations are right.
    let request =
        ReferenceRequest { reflection, terms: Terms::ALL, width: size.0, height: size.1, samples_per_side: 4 };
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
