//! When RGB is enough: each scene rendered twice by the exact reference, light carried as RGB (what every
//! real-time renderer, shadelab's rasteriser included, computes) and per wavelength (the truth), and by the
//! rasteriser, with FLIP and CIEDE2000 between them. White light on any surface loses nothing; coloured and
//! fluorescent light on coloured surfaces, narrow-band lamps and metals do.

use std::path::Path;
use std::sync::Arc;
use std::time::Instant;

use crate::gpu::capture::{HeadlessRenderer, RenderRequest};
use crate::gpu::vk::Context;
use crate::model::image::FloatImage;
use crate::model::scene::{Scene, parse_scene, primitives};
use crate::model::shading::{Interpolation, Reflection, Terms, Variant};
use crate::studies::truth::delta_e::image_delta_e;
use crate::studies::truth::{ColourModel, Difference, ReferenceRenderer, ReferenceRequest};

/// One scene of the study.
pub struct ColourCase {
    /// Short name (the table's row, the CSV's key).
    pub name: &'static str,
    /// What it shows.
    pub what: &'static str,
    /// The scene.
    pub scene: Scene,
    /// The reflection model it is rendered with.
    pub reflection: Reflection,
}

/// One case measured.
#[derive(Debug, Clone, serde::Serialize)]
pub struct ColourRow {
    /// The case's name.
    pub case: String,
    /// What it shows.
    pub what: String,
    /// Mean FLIP of the RGB reference against the spectral one, over the objects' pixels: the colour model's
    /// error alone.
    pub flip: f64,
    /// Mean ΔE₀₀ over the objects' pixels, RGB reference against spectral.
    pub delta_e: f64,
    /// The largest ΔE₀₀ there.
    pub delta_e_max: f64,
    /// Mean ΔE₀₀ of the rasteriser's render against the spectral reference: what a user of an RGB renderer sees.
    pub render_delta_e: f64,
    /// Mean FLIP of the render against the spectral reference.
    pub render_flip: f64,
    /// Seconds the RGB reference took.
    pub rgb_seconds: f64,
    /// Seconds the spectral reference took.
    pub spectral_seconds: f64,
}

/// The study: every case, and the copper vase's images.
pub struct ColourStudy {
    /// Every case.
    pub rows: Vec<ColourRow>,
    /// The copper vase: the rasteriser's RGB render and the spectral truth.
    pub vase: [FloatImage; 2],
}

/// The 24 ColorChecker patches as a 6 × 4 chart facing the camera, lit head-on by `light` (a scene file's
/// colour: a name, a file or `[r, g, b]`).
pub fn chart_under(light: &str) -> Scene {
    let mut text = format!(
        "[camera]\nposition = [0.0, 0.0, 4.2]\ntarget = [0.0, 0.0, 0.0]\n\
         [[light]]\ntype = \"directional\"\ndirection = [0.0, 0.0, -1.0]\ndiffuse = {light}\nspecular = [0.0, 0.0, 0.0]\n"
    );
    for (i, name) in crate::model::spectrum::colorchecker::NAMES.iter().enumerate() {
        let (col, row) = ((i % 6) as f32, (i / 6) as f32);
        text += &format!(
            "[[object]]\nname = \"{name}\"\nshape = \"plane\"\nscale = 0.22\nrotate = [90.0, 0.0, 0.0]\n\
             translate = [{:.2}, {:.2}, 0.0]\nmaterial.diffuse = \"{name}\"\nmaterial.ambient = [0.0, 0.0, 0.0]\n",
            (col - 2.5) * 0.5,
            (1.5 - row) * 0.5
        );
    }
    parse_scene(&text, Path::new("colorchecker.toml")).expect("the chart is a valid scene")
}

/// Copper and gold spheres side by side under a point light of `light` (Cook-Torrance, roughness 0.25).
pub fn metals_under(light: &str) -> Scene {
    let mut text = format!(
        "[camera]\nposition = [0.0, 0.0, 4.0]\ntarget = [0.0, 0.0, 0.0]\n\
         [[light]]\ntype = \"point\"\nposition = [2.0, 2.5, 4.0]\ndiffuse = {light}\nspecular = {light}\n\
         [[light]]\ntype = \"point\"\nposition = [-3.0, 1.0, 2.0]\ndiffuse = {light}\nspecular = {light}\n"
    );
    for (metal, x) in [("copper", -0.75), ("gold", 0.75)] {
        text += &format!(
            "[[object]]\nshape = \"sphere\"\ntessellation = 128\nscale = 0.7\ntranslate = [{x}, 0.0, 0.0]\n\
             material.metal = \"{metal}\"\nmaterial.roughness = 0.25\n"
        );
    }
    parse_scene(&text, Path::new("metals.toml")).expect("the metals are a valid scene")
}

/// Cook and Torrance's copper vase (their 1982 paper's figure): a vase turned on a lathe, copper of measured n
/// and k, Cook-Torrance at roughness 0.3, under a white point light and a dimmer warm one (illuminant A).
pub fn copper_vase() -> Scene {
    let text = r#"
        ambient = { spectrum = "D65", scale = 0.06 }
        [camera]
        position = [0.0, 0.45, 4.0]
        target = [0.0, 0.0, 0.0]
        fov = 34.0
        [[light]]
        type = "point"
        position = [2.5, 2.0, 5.0]
        diffuse = { spectrum = "D65", scale = 1.2 }
        specular = { spectrum = "D65", scale = 1.2 }
        [[light]]
        type = "point"
        position = [-4.0, 0.5, 3.0]
        diffuse = { spectrum = "A", scale = 0.5 }
        specular = { spectrum = "A", scale = 0.5 }
        [[object]]
        name = "vase"
        shape = "sphere"
        material.metal = "copper"
        material.roughness = 0.3
        "#;
    let mut scene = parse_scene(text, Path::new("copper-vase.toml")).expect("the vase is a valid scene");
    // The profile: a round body, a narrow neck and a flared lip.
    let profile = |v: f32| {
        let foot = 0.1 * (-(v / 0.05).powi(2)).exp();
        let body = 0.46 * (-((v - 0.34) / 0.27).powi(2)).exp();
        let lip = 0.14 * (-((v - 1.0) / 0.1).powi(2)).exp();
        (0.15 + foot + body + lip, 1.8 * v - 0.9)
    };
    let vase = &mut scene.objects[0];
    vase.mesh = Arc::new(crate::model::scene::mesh_order::optimize_vertex_order(primitives::lathe(192, 192, profile)));
    vase.shape = None;
    vase.material.double_sided = true;
    scene
}

/// Every case: the chart under white, warm, fluorescent, LED, sodium and saturated light, the metals under
/// white and warm light.
pub fn cases() -> Vec<ColourCase> {
    let chart =
        |name, what, light: &str| ColourCase { name, what, scene: chart_under(light), reflection: Reflection::Lambert };
    let metals = |name, what, light: &str| ColourCase {
        name,
        what,
        scene: metals_under(light),
        reflection: Reflection::CookTorrance,
    };
    vec![
        chart("chart-d65", "ColorChecker under D65 (white: RGB's own white)", "\"D65\""),
        chart("chart-a", "ColorChecker under illuminant A (tungsten, 2856 K)", "\"A\""),
        chart("chart-f2", "ColorChecker under F2 (cool white fluorescent)", "\"F2\""),
        chart("chart-f11", "ColorChecker under F11 (narrow three-band fluorescent)", "\"F11\""),
        chart("chart-led", "ColorChecker under LED-B3 (blue LED and phosphor)", "\"LED-B3\""),
        chart("chart-sodium", "ColorChecker under a low-pressure sodium lamp", "\"sodium\""),
        chart("chart-blue", "ColorChecker under saturated RGB light [0.25, 0.5, 1]", "[0.25, 0.5, 1.0]"),
        metals("metals-d65", "copper and gold under D65", "\"D65\""),
        metals("metals-a", "copper and gold under illuminant A", "\"A\""),
    ]
}

fn reference(
    scene: &Scene,
    reflection: Reflection,
    size: (u32, u32),
    colour: ColourModel,
) -> (crate::studies::truth::Reference, f64) {
    let request =
        ReferenceRequest { reflection, terms: Terms::ALL, width: size.0, height: size.1, samples_per_side: 1, colour };
    let start = Instant::now();
    let reference = ReferenceRenderer::new(scene).render(&request);
    (reference, start.elapsed().as_secs_f64())
}

/// Renders and measures every case at `size`, calling `done` after each.
pub fn study(ctx: &Arc<Context>, size: (u32, u32), done: impl Fn()) -> anyhow::Result<ColourStudy> {
    let mut rows = Vec::new();
    for case in cases() {
        let (rgb, rgb_seconds) = reference(&case.scene, case.reflection, size, ColourModel::Rgb);
        let (spectral, spectral_seconds) = reference(&case.scene, case.reflection, size, ColourModel::Spectral);
        let mut renderer = HeadlessRenderer::new(ctx, case.scene.clone())?;
        let variant = Variant::new(Interpolation::Phong, case.reflection);
        let render = renderer.render_float(&RenderRequest::new(variant, size.0, size.1))?;
        let map = &spectral.objects;
        let on_object = |i: usize| map.object(i).is_some();
        let (delta_e, delta_e_max) = image_delta_e(&rgb.image, &spectral.image, &on_object).unwrap_or_default();
        let (render_delta_e, _) = image_delta_e(&render, &spectral.image, &on_object).unwrap_or_default();
        let flip = Difference::new(&spectral.image, &rgb.image)?.measure(Some(&on_object)).flip;
        let render_flip = Difference::new(&spectral.image, &render)?.measure(Some(&on_object)).flip;
        rows.push(ColourRow {
            case: case.name.into(),
            what: case.what.into(),
            flip,
            delta_e,
            delta_e_max,
            render_delta_e,
            render_flip,
            rgb_seconds,
            spectral_seconds,
        });
        done();
    }
    let vase = copper_vase();
    let mut renderer = HeadlessRenderer::new(ctx, vase.clone())?;
    let variant = Variant::new(Interpolation::Phong, Reflection::CookTorrance);
    let vase_size = (size.0 * 3 / 4, size.1);
    let rgb = renderer.render_float(&RenderRequest::new(variant, vase_size.0, vase_size.1))?;
    let (spectral, _) = reference(&vase, Reflection::CookTorrance, vase_size, ColourModel::Spectral);
    Ok(ColourStudy { rows, vase: [rgb, spectral.image] })
}
