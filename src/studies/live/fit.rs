//! Fitting an object's [`ErrorModel`]: the object alone, under the scene's lights, framed so that its bounding
//! sphere spans a fixed share of a square image, rendered at a ladder of image sizes — so its projected size
//! grows while the framing stays — from a few view directions about the scene camera's. At each size every
//! candidate (15 variants × the shape's tessellation ladder) is measured against the exact reference of the
//! object's declared model over the object's own pixels (FLIP's mean and 99th percentile at the viewing condition
//! asked for, each the largest over the directions) and timed
//! with the bench's round-robin runner. What the lab measures is what this measures: the 8-bit frame's FLIP
//! against the float reference, sampled as the window samples.

use std::sync::Arc;

use glam::{Quat, Vec3};

use super::{Curve, ErrorModel, SCHEMA, bounding_sphere};
use crate::gpu::capture::{HeadlessRenderer, RenderRequest};
use crate::gpu::render::DrawSettings;
use crate::gpu::vk::Context;
use crate::model::Samples;
use crate::model::scene::{Camera, FovAxis, Scene};
use crate::model::shading::{Reflection, Terms, Variant, VariantOverride};
use crate::studies::bench::Runner;
use crate::studies::truth::bound::ObjectError;
use crate::studies::truth::metrics::{Difference, Measure};
use crate::studies::truth::{ColourModel, ReferenceRenderer, ReferenceRequest};

/// The share of the image's height the object's bounding sphere spans in the fit's images.
pub const FILL: f64 = 0.8;

/// A view direction about the scene camera's, degrees: turned about the camera's up, then raised towards it.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Direction {
    /// Turn about the up axis.
    pub azimuth: f32,
    /// Raise towards the up axis.
    pub elevation: f32,
}

/// How to fit.
#[derive(Debug, Clone)]
pub struct FitOptions {
    /// Projected diameters to measure at, pixels, ascending.
    pub sizes: Vec<u32>,
    /// View directions; an error is the largest over them.
    pub directions: Vec<Direction>,
    /// The reflection model of objects that declare none.
    pub reflection: Reflection,
    /// Samples per pixel the frames are drawn with (the reference then takes 2 × 2 a pixel, as the lab's does).
    pub samples: Samples,
    /// Timed frames per candidate and size.
    pub frames: u32,
    /// FLIP's viewing condition, pixels per degree.
    pub ppd: f64,
}

impl FitOptions {
    /// The fit the lab uses: five sizes from 32 to 512 pixels, two directions (the scene camera's and the
    /// opposite side).
    pub fn standard(reflection: Reflection, samples: Samples) -> Self {
        Self {
            sizes: vec![32, 64, 128, 256, 512],
            directions: vec![Direction { azimuth: 0.0, elevation: 0.0 }, Direction { azimuth: 180.0, elevation: 0.0 }],
            reflection,
            samples,
            frames: 5,
            ppd: crate::studies::truth::bound::DEFAULT_PPD,
        }
    }

    /// A small fit for tests: three sizes, one direction, three timed frames.
    pub fn quick(reflection: Reflection, samples: Samples) -> Self {
        Self {
            sizes: vec![32, 128, 384],
            directions: vec![Direction { azimuth: 0.0, elevation: 0.0 }],
            frames: 3,
            ..Self::standard(reflection, samples)
        }
    }
}

/// The objects of `[[object]]` table `entry`, alone in `scene` (its lights, ambient and background kept).
pub fn alone(scene: &Scene, entry: usize) -> Scene {
    let mut alone = scene.clone();
    alone.objects.retain(|o| o.entry == entry);
    alone
}

/// The camera that sees `sphere` from `direction` (about `scene`'s camera) spanning [`FILL`] of a square image.
pub fn framing_camera(scene: &Scene, (centre, radius): (Vec3, f32), direction: Direction) -> Camera {
    let base = scene.camera;
    let up = base.up.normalize_or(Vec3::Y);
    let mut towards = (base.position - centre).normalize_or(Vec3::Z);
    towards = Quat::from_axis_angle(up, direction.azimuth.to_radians()) * towards;
    let side = up.cross(towards).normalize_or(Vec3::X);
    towards = Quat::from_axis_angle(side, -direction.elevation.to_radians()) * towards;
    let tan_half = (0.5 * f64::from(base.fov_y_degrees).to_radians()).tan();
    let distance = (f64::from(radius) / (FILL * tan_half).atan().sin()) as f32;
    let up = if towards.cross(up).length() < 1e-3 { side.cross(towards) } else { up };
    Camera {
        position: centre + towards * distance,
        target: centre,
        up,
        fov_y_degrees: base.fov_y_degrees,
        fov_axis: FovAxis::Vertical,
        near: ((distance - radius) * 0.5).max(distance * 1e-3),
        far: (distance + radius) * 1.5,
    }
}

/// The image side at which the fit's framing gives a projected diameter of `size` pixels.
pub fn image_side(size: u32) -> u32 {
    (f64::from(size) / FILL).ceil() as u32
}

/// The reflection model an object of `scene`'s `[[object]]` table `entry` is measured against.
pub fn declared(scene: &Scene, entry: usize, fallback: Reflection) -> Reflection {
    scene.objects.iter().find(|o| o.entry == entry).and_then(|o| o.variant.reflection).unwrap_or(fallback)
}

/// The variants worth fitting for the objects of `alone`: every variant, except that objects without a specular
/// colour (m_spec = 0, so i_spec = 0 under every reflection model, which all share the Lambert diffuse term) look
/// the same under all five models — only their Lambert variants, one per interpolation, are fitted: the same
/// candidates' pixels at a fifth of the work, and none of them dearer than its Lambert twin.
pub fn candidates(alone: &Scene) -> Vec<Variant> {
    let matte = alone.objects.iter().all(|o| o.material.specular.max_element() <= 0.0);
    Variant::all().filter(|v| !matte || v.reflection == Reflection::Lambert).collect()
}

/// One measured point: the object's FLIP seen from `camera` at `side` × `side` pixels, for every candidate.
pub struct Measured {
    /// Per level (index into the ladder, one for meshes), per variant: the error.
    pub errors: Vec<Vec<ObjectError>>,
    /// How many pixels the object covers (in the reference).
    pub pixels: usize,
}

/// What the fit measures for each candidate at one camera and image side: the errors, level-major.
pub fn measure_errors(
    ctx: &Arc<Context>,
    levels: &[Scene],
    camera: Camera,
    side: u32,
    options: &FitOptions,
    renderer: &mut Option<HeadlessRenderer>,
) -> anyhow::Result<Measured> {
    let mut reference_scene = levels.last().expect("at least one level").clone();
    reference_scene.camera = camera;
    let declared = reference_scene.objects[0].variant.reflection.unwrap_or(options.reflection);
    let reference = ReferenceRenderer::new(&reference_scene).render(&ReferenceRequest {
        reflection: declared,
        terms: Terms::ALL,
        width: side,
        height: side,
        samples_per_side: if options.samples.is_multisampled() { 2 } else { 1 },
        colour: ColourModel::Rgb,
    });
    let mask = |i: usize| reference.objects.object(i).is_some();
    let pixels = (0..reference.objects.ids.len()).filter(|&i| mask(i)).count();
    let mut errors = Vec::new();
    for level in levels {
        let mut scene = level.clone();
        scene.camera = camera;
        for o in &mut scene.objects {
            o.variant = VariantOverride::default();
        }
        match renderer.as_mut() {
            Some(r) => r.replace_scene(scene)?,
            None => *renderer = Some(HeadlessRenderer::new(ctx, scene)?),
        }
        let r = renderer.as_mut().expect("made above");
        let mut at_level = Vec::new();
        for variant in candidates(level) {
            let request = RenderRequest { samples: options.samples, ..RenderRequest::new(variant, side, side) };
            let image = Measure::Srgb8.prepare(&r.render_float(&request)?).into_owned();
            let difference = Difference::seen_at(&reference.image, &image, options.ppd)?;
            at_level.push(difference.measure(Some(&mask)).object_error());
        }
        errors.push(at_level);
    }
    Ok(Measured { errors, pixels })
}

/// The object's scene at each tessellation of its ladder (one level, as it is, for a mesh from a file).
pub fn level_scenes(alone: &Scene) -> Vec<Scene> {
    match alone.objects.iter().find_map(|o| o.shape) {
        Some((shape, _)) => super::tessellations(shape)
            .into_iter()
            .map(|t| {
                let mut s = alone.clone();
                s.objects.iter_mut().for_each(|o| {
                    o.retessellate(t);
                });
                s
            })
            .collect(),
        None => vec![alone.clone()],
    }
}

/// Fits the error model of `scene`'s `[[object]]` table `entry` on `ctx`; `progress(done, total)` is called
/// after each step.
pub fn fit(
    ctx: &Arc<Context>,
    scene: &Scene,
    entry: usize,
    options: &FitOptions,
    progress: &dyn Fn(usize, usize),
) -> anyhow::Result<ErrorModel> {
    let start = std::time::Instant::now();
    let alone = alone(scene, entry);
    anyhow::ensure!(!alone.objects.is_empty(), "the scene has no [[object]] table {entry}");
    let declared = declared(scene, entry, options.reflection);
    let objects: Vec<&_> = alone.objects.iter().collect();
    let sphere = bounding_sphere(&objects);
    let levels = level_scenes(&alone);
    let total = options.sizes.len() * (options.directions.len() + 1);
    let mut done = 0;
    let variants = candidates(&alone);
    // error[level][variant][size]
    let mut error = vec![vec![vec![ObjectError::ZERO; options.sizes.len()]; variants.len()]; levels.len()];
    let mut coverage = vec![0.0f64; options.sizes.len()];
    let mut renderer = None;
    for &direction in &options.directions {
        let camera = framing_camera(scene, sphere, direction);
        for (k, &size) in options.sizes.iter().enumerate() {
            let measured = measure_errors(ctx, &levels, camera, image_side(size), options, &mut renderer)?;
            coverage[k] = coverage[k].max(measured.pixels as f64 / f64::from(size).powi(2));
            for (l, at_level) in measured.errors.iter().enumerate() {
                for (v, &e) in at_level.iter().enumerate() {
                    error[l][v][k] = error[l][v][k].max(e);
                }
            }
            done += 1;
            progress(done, total);
        }
    }
    drop(renderer);
    // Timing: the first direction, every candidate of a level round-robin at each size.
    let camera = framing_camera(scene, sphere, options.directions[0]);
    let mut gpu_ms = vec![vec![vec![f64::NAN; options.sizes.len()]; variants.len()]; levels.len()];
    let mut runner = Runner::new(ctx)?;
    let settings: Vec<DrawSettings> = variants
        .iter()
        .map(|&v| DrawSettings {
            samples: options.samples,
            ..DrawSettings::shade(v, Terms::ALL, Measure::Srgb8.target_format(options.samples))
        })
        .collect();
    for (k, &size) in options.sizes.iter().enumerate() {
        let side = image_side(size);
        for (l, level) in levels.iter().enumerate() {
            let mut scene = level.clone();
            scene.camera = camera;
            for o in &mut scene.objects {
                o.variant = VariantOverride::default();
            }
            runner.load(&scene)?;
            let timed = runner.measure_many(&scene, &settings, (side, side), 1, options.frames)?;
            for (v, t) in timed.iter().enumerate() {
                gpu_ms[l][v][k] = crate::studies::bench::report::median_p95(&t.gpu_ms).map_or(f64::NAN, |m| m.0);
            }
        }
        done += 1;
        progress(done, total);
    }
    let mut curves = Vec::new();
    for (l, level) in levels.iter().enumerate() {
        let tessellation = level.objects.iter().find_map(|o| o.shape.map(|s| s.1));
        let triangles = level.objects.iter().map(|o| o.mesh.triangle_count() as u64).sum();
        for (v, &variant) in variants.iter().enumerate() {
            curves.push(Curve {
                variant,
                tessellation,
                triangles,
                error: error[l][v].iter().map(|e| e.mean).collect(),
                tail: error[l][v].iter().map(|e| e.tail).collect(),
                gpu_ms: gpu_ms[l][v].clone(),
            });
        }
    }
    Ok(ErrorModel {
        schema: SCHEMA.into(),
        // Named by the cache, which knows what the numbers depend on (cache::load_or_fit).
        key: String::new(),
        object: alone.objects[0].name.clone(),
        declared: declared.to_string(),
        device: ctx.info.name.clone(),
        ppd: options.ppd,
        sizes: options.sizes.iter().map(|&s| f64::from(s)).collect(),
        coverage,
        curves,
        correction: 1.0,
        tail_correction: 1.0,
        seconds: start.elapsed().as_secs_f64(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_matte_object_is_fitted_with_its_lambert_variants_alone() {
        let scene = Scene::default_scene();
        assert_eq!(candidates(&alone(&scene, 0)).len(), Variant::all().count(), "the glossy sphere: every variant");
        let mut matte = alone(&scene, 1);
        matte.objects.iter_mut().for_each(|o| o.material.specular = glam::Vec3::ZERO);
        let kept = candidates(&matte);
        assert_eq!(kept.len(), 3, "{kept:?}");
        assert!(kept.iter().all(|v| v.reflection == Reflection::Lambert));
    }
}
