//! Fitting an object's [`ErrorModel`]: the object alone, under the scene's lights, framed so that its bounding
//! sphere spans a fixed share of a square image, rendered at a ladder of image sizes — so its projected size
//! grows while the framing stays — from a few view directions about the scene camera's. At each size every
//! candidate (the variants × the shape's tessellation ladder, less those that can only draw what another draws
//! at no less cost: [`super::candidates`]) is measured against the exact reference of the object's declared model over
//! the object's own pixels (FLIP's mean and 99th percentile at the viewing condition asked for, each the largest
//! over the directions) and timed with the bench's round-robin runner. What the lab measures is what this
//! measures: the 8-bit frame's FLIP against the float reference, sampled as the window samples.
//!
//! The work is FLIP's: each candidate's 8-bit frame is cropped to the object's box (a margin of FLIP's filters
//! about it, so its pixels' values are the whole image's) and the crops are measured in parallel, one to a core.
//! Each size is timed first, so that a candidate that costs no less than one at least as faithful by
//! construction ([`dominated`]) is not measured there. A candidate measured past [`MEASURED_UP_TO`] is measured
//! no further — not at larger sizes, where faults show larger, nor from the other directions — and kept as
//! [`NOT_MEASURED`]: past every bound the lab plans to.

use std::sync::Arc;

use glam::{Quat, Vec3};
use rayon::prelude::*;

use super::candidates::{Candidate, candidates, dominated, finest};
use super::{Curve, ErrorModel, MEASURED_UP_TO, SCHEMA, bounding_sphere};
use crate::gpu::capture::{HeadlessRenderer, RenderRequest};
use crate::gpu::render::DrawSettings;
use crate::gpu::vk::Context;
use crate::model::Samples;
use crate::model::image::Rgba8Image;
use crate::model::scene::{Camera, FovAxis, Scene};
use crate::model::shading::{Reflection, Terms, Variant, VariantOverride};
use crate::studies::bench::Runner;
use crate::studies::truth::bound::ObjectError;
use crate::studies::truth::flip_tiles;
use crate::studies::truth::metrics::Measure;
use crate::studies::truth::{ColourModel, ReferenceRenderer, ReferenceRequest};

/// The share of the image's height the object's bounding sphere spans in the fit's images.
pub const FILL: f64 = 0.8;

/// What a model holds where a candidate was not measured: FLIP's largest, past every bound.
pub const NOT_MEASURED: ObjectError = ObjectError { mean: 1.0, tail: 1.0 };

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
            frames: 3,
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

/// One measured point: the object's FLIP seen from `camera` at `side` × `side` pixels, for the candidates asked.
pub struct Measured {
    /// Per candidate: the error, or `None` where it was not asked for.
    pub errors: Vec<Option<ObjectError>>,
    /// How many pixels the object covers (in the reference).
    pub pixels: usize,
}

/// What the fit measures for each of `candidates` that `wanted` asks for, at one camera and image side.
pub fn measure_errors(
    ctx: &Arc<Context>,
    (levels, candidates): (&[Scene], &[Candidate]),
    wanted: &dyn Fn(usize) -> bool,
    (camera, side): (Camera, u32),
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
    let inside: Vec<bool> = (0..reference.objects.ids.len()).map(|i| reference.objects.object(i).is_some()).collect();
    let pixels = inside.iter().filter(|&&i| i).count();
    let area = object_box(side, &inside, flip_tiles::margin(options.ppd));
    let (truth, inside) = (reference.image.crop(area).to_srgb8(), crop_mask(&inside, side, area));
    // Every asked candidate drawn (its 8-bit frame, cropped), then all measured in parallel.
    let mut frames: Vec<(usize, Rgba8Image)> = Vec::new();
    for (l, level) in levels.iter().enumerate() {
        let asked: Vec<usize> = (0..candidates.len()).filter(|&c| candidates[c].level == l && wanted(c)).collect();
        if asked.is_empty() {
            continue;
        }
        let scene = level_at(level, camera);
        match renderer.as_mut() {
            Some(r) => r.replace_scene(scene)?,
            None => *renderer = Some(HeadlessRenderer::new(ctx, scene)?),
        }
        let r = renderer.as_mut().expect("made above");
        for c in asked {
            let request =
                RenderRequest { samples: options.samples, ..RenderRequest::new(candidates[c].variant, side, side) };
            frames.push((c, r.render_float(&request)?.to_srgb8().crop(area)));
        }
    }
    let mut errors = vec![None; candidates.len()];
    let measured: Vec<(usize, ObjectError)> = frames
        .par_iter()
        .map(|(c, frame)| {
            let flip = flip_tiles::flip_map_untiled(&truth, frame, options.ppd);
            let mut own: Vec<f64> = (0..flip.len()).filter(|&i| inside[i]).map(|i| f64::from(flip[i])).collect();
            (*c, ObjectError::of(&mut own))
        })
        .collect();
    for (c, e) in measured {
        errors[c] = Some(e);
    }
    Ok(Measured { errors, pixels })
}

/// The box (x, y, width, height) of the pixels `inside` marks in a `side` × `side` image, grown by `margin` and
/// kept inside the image (the whole image where none is marked).
fn object_box(side: u32, inside: &[bool], margin: u32) -> [u32; 4] {
    let marked = || (0..inside.len()).filter(|&i| inside[i]).map(|i| (i as u32 % side, i as u32 / side));
    let (Some(x0), Some(x1)) = (marked().map(|p| p.0).min(), marked().map(|p| p.0).max()) else {
        return [0, 0, side, side];
    };
    let (y0, y1) = (marked().map(|p| p.1).min().unwrap_or(0), marked().map(|p| p.1).max().unwrap_or(0));
    let (x0, y0) = (x0.saturating_sub(margin), y0.saturating_sub(margin));
    let (x1, y1) = ((x1 + margin + 1).min(side), (y1 + margin + 1).min(side));
    [x0, y0, x1 - x0, y1 - y0]
}

/// The part of a `side`-wide mask in `area`.
fn crop_mask(mask: &[bool], side: u32, [x, y, w, h]: [u32; 4]) -> Vec<bool> {
    (y..y + h).flat_map(|row| (x..x + w).map(move |col| mask[(row * side + col) as usize])).collect()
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

/// `level` seen from `camera`, every object drawn as a candidate asks (no override of its own).
fn level_at(level: &Scene, camera: Camera) -> Scene {
    let mut scene = level.clone();
    scene.camera = camera;
    for o in &mut scene.objects {
        o.variant = VariantOverride::default();
    }
    scene
}

/// How the fit draws `variant`: into the 8-bit target the window draws into, at the fit's sampling.
fn draw_settings(variant: Variant, options: &FitOptions) -> DrawSettings {
    DrawSettings {
        samples: options.samples,
        ..DrawSettings::shade(variant, Terms::ALL, Measure::Srgb8.target_format(options.samples))
    }
}

/// Fits the error model of `scene`'s `[[object]]` table `entry` on `ctx`; `progress(done, total)` is called
/// after each step, and the fit stops (an error) where it returns false.
pub fn fit(
    ctx: &Arc<Context>,
    scene: &Scene,
    entry: usize,
    options: &FitOptions,
    progress: &dyn Fn(usize, usize) -> bool,
) -> anyhow::Result<ErrorModel> {
    let start = std::time::Instant::now();
    let alone = alone(scene, entry);
    anyhow::ensure!(!alone.objects.is_empty(), "the scene has no [[object]] table {entry}");
    let declared = declared(scene, entry, options.reflection);
    let objects: Vec<&_> = alone.objects.iter().collect();
    let sphere = bounding_sphere(&objects);
    let levels = level_scenes(&alone);
    let candidates = candidates(&levels, declared);
    let finest = finest(&candidates, declared);
    let sizes = options.sizes.len();
    let total = sizes * (options.directions.len() + 1);
    let mut done = 0;
    // error[candidate][size]; past: measured past MEASURED_UP_TO (the baseline is always measured).
    let mut error = vec![vec![ObjectError::ZERO; sizes]; candidates.len()];
    let mut past = vec![false; candidates.len()];
    let mut coverage = vec![0.0f64; sizes];
    let mut renderer = None;
    let mut runner = Runner::new(ctx)?;
    let mut gpu_ms = vec![vec![f64::NAN; sizes]; candidates.len()];
    for (k, &size) in options.sizes.iter().enumerate() {
        // Timed first, from the first direction, each level's candidates round-robin.
        let camera = framing_camera(scene, sphere, options.directions[0]);
        for (l, level) in levels.iter().enumerate() {
            let timed: Vec<usize> = (0..candidates.len()).filter(|&c| candidates[c].level == l && !past[c]).collect();
            if timed.is_empty() {
                continue;
            }
            let at = level_at(level, camera);
            runner.load(&at)?;
            let drawn: Vec<DrawSettings> =
                timed.iter().map(|&c| draw_settings(candidates[c].variant, options)).collect();
            // No warmup round: the median of the timed frames passes over one slow first frame.
            let samples = runner.measure_many(&at, &drawn, (image_side(size), image_side(size)), 0, options.frames)?;
            for (&c, t) in timed.iter().zip(&samples) {
                gpu_ms[c][k] = crate::studies::bench::median_p95(&t.gpu_ms).map_or(f64::NAN, |m| m.0);
            }
        }
        done += 1;
        if !progress(done, total) {
            anyhow::bail!("stopped");
        }
        let dominated = dominated(&candidates, declared, |c| gpu_ms[c][k]);
        let mut skipped = vec![false; candidates.len()];
        for &direction in &options.directions {
            let camera = framing_camera(scene, sphere, direction);
            let wanted: Vec<bool> = (0..candidates.len()).map(|c| !past[c] && !dominated[c]).collect();
            let measured = measure_errors(
                ctx,
                (&levels, &candidates),
                &|c| wanted[c],
                (camera, image_side(size)),
                options,
                &mut renderer,
            )?;
            coverage[k] = coverage[k].max(measured.pixels as f64 / f64::from(size).powi(2));
            for (c, e) in measured.errors.into_iter().enumerate() {
                match e {
                    Some(e) => {
                        error[c][k] = error[c][k].max(e);
                        past[c] |= e.mean > MEASURED_UP_TO && Some(c) != finest;
                    }
                    None => skipped[c] = true,
                }
            }
            done += 1;
            if !progress(done, total) {
                anyhow::bail!("stopped");
            }
        }
        for c in (0..candidates.len()).filter(|&c| skipped[c]) {
            error[c][k] = NOT_MEASURED;
        }
    }
    let curves = candidates
        .iter()
        .enumerate()
        .map(|(c, candidate)| {
            let level = &levels[candidate.level];
            Curve {
                variant: candidate.variant,
                tessellation: level.objects.iter().find_map(|o| o.shape.map(|s| s.1)),
                triangles: level.objects.iter().map(|o| o.mesh.triangle_count() as u64).sum(),
                error: error[c].iter().map(|e| e.mean).collect(),
                tail: error[c].iter().map(|e| e.tail).collect(),
                gpu_ms: gpu_ms[c].clone(),
            }
        })
        .collect();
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
        measured_up_to: MEASURED_UP_TO,
        correction: 1.0,
        tail_correction: 1.0,
        seconds: start.elapsed().as_secs_f64(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn an_object_box_holds_its_pixels_and_a_margin() {
        let side = 10;
        let mut inside = vec![false; 100];
        inside[3 * 10 + 4] = true;
        inside[5 * 10 + 6] = true;
        assert_eq!(object_box(side, &inside, 2), [2, 1, 7, 7]);
        assert_eq!(object_box(side, &inside, 9), [0, 0, 10, 10], "kept inside the image");
        assert_eq!(object_box(side, &[false; 100], 2), [0, 0, 10, 10], "none marked: the whole image");
        let mask = crop_mask(&inside, side, [2, 1, 7, 7]);
        assert_eq!(mask.iter().filter(|&&m| m).count(), 2);
        assert!(mask[(3 - 1) * 7 + (4 - 2)] && mask[(5 - 1) * 7 + (6 - 2)]);
    }
}
