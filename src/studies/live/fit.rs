//! Fitting an object's [`ErrorModel`]: the object alone, under the scene's lights, framed so that its bounding
//! sphere spans a fixed share of a square image, rendered at a ladder of image sizes — so its projected size
//! grows while the framing stays — from a few view directions about the scene camera's. At each size every
//! candidate (the variants × the shape's tessellation ladder, less those that can only draw what another draws
//! at no less cost: [`candidates`]) is measured against the exact reference of the object's declared model over
//! the object's own pixels (FLIP's mean and 99th percentile at the viewing condition asked for, each the largest
//! over the directions) and timed with the bench's round-robin runner. What the lab measures is what this
//! measures: the 8-bit frame's FLIP against the float reference, sampled as the window samples.
//!
//! The work is FLIP's: each candidate's 8-bit frame is cropped to the object's box (a margin of FLIP's filters
//! about it, so its pixels' values are the whole image's) and the crops are measured in parallel, one to a core.
//! Each size is timed first, so that a candidate that costs no less than one at least as faithful by
//! construction ([`dominated`]) is not measured there. A
//! candidate measured past [`MEASURED_UP_TO`] is measured no further — not at larger sizes, where faults show
//! larger, nor from the other directions — and kept as [`NOT_MEASURED`]: past every bound the lab plans to.

use std::sync::Arc;

use glam::{Quat, Vec3};
use rayon::prelude::*;

use super::planner::TIE;
use super::{Curve, ErrorModel, SCHEMA, bounding_sphere};
use crate::gpu::capture::{HeadlessRenderer, RenderRequest};
use crate::gpu::render::DrawSettings;
use crate::gpu::vk::Context;
use crate::model::Samples;
use crate::model::image::Rgba8Image;
use crate::model::scene::{Camera, FovAxis, Mesh, Scene, Shape};
use crate::model::shading::{Interpolation, Reflection, Terms, Variant, VariantOverride};
use crate::studies::bench::Runner;
use crate::studies::truth::bound::ObjectError;
use crate::studies::truth::flip_tiles;
use crate::studies::truth::metrics::Measure;
use crate::studies::truth::{ColourModel, ReferenceRenderer, ReferenceRequest};

/// The share of the image's height the object's bounding sphere spans in the fit's images.
pub const FILL: f64 = 0.8;

/// The largest mean FLIP the fit measures a candidate to: past it at one size, the candidate is not measured at
/// larger sizes nor from the fit's other directions at that size. An object's pixels that far off are plainly
/// wrong (a glossy sphere drawn as an 8-segment matte polyhedron measures 0.39), and the lab plans to no
/// tolerance above it (`demo --auto`, `plan.tolerance`).
pub const MEASURED_UP_TO: f64 = 0.25;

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

/// One candidate the fit measures: a level of the object's tessellation ladder ([`level_scenes`]) drawn with a
/// variant.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Candidate {
    /// Index into the ladder.
    pub level: usize,
    /// The variant.
    pub variant: Variant,
}

/// The candidates worth fitting for the ladder `levels` of an object measured against `declared`, level-major.
/// Every variant at every level, less those that can only draw what another draws at no less cost:
/// - an object without a specular colour (m_spec = 0, so i_spec = 0 under every reflection model, which all share
///   the Lambert diffuse term), or one declared Lambert (a specular candidate adds a highlight its truth lacks,
///   at more cost), is fitted with its Lambert variants only, one per interpolation;
/// - a ladder that only cuts flat faces into more (a plane's or a cube's, its vertex normals its faces') draws
///   the same pixels under Phong interpolation at every level — the interpolated normal, position and texture
///   coordinates at a pixel do not depend on how the face is cut — so Phong interpolation is fitted at the
///   coarsest level, and at the finest only as the all-finest baseline the lab times plans against.
pub fn candidates(levels: &[Scene], declared: Reflection) -> Vec<Candidate> {
    let Some(first) = levels.first() else { return Vec::new() };
    let matte =
        declared == Reflection::Lambert || first.objects.iter().all(|o| o.material.specular.max_element() <= 0.0);
    let flat = refines_flat_faces(levels);
    let top = levels.len() - 1;
    let finest = if matte { Reflection::Lambert } else { declared };
    (0..levels.len())
        .flat_map(|level| Variant::all().map(move |variant| Candidate { level, variant }))
        .filter(|c| !matte || c.variant.reflection == Reflection::Lambert)
        .filter(|c| {
            let phong = c.variant.interpolation == Interpolation::Phong;
            !flat || !phong || c.level == 0 || (c.level == top && c.variant.reflection == finest)
        })
        .collect()
}

/// Whether every level of `levels` is a plane or cube whose vertex normals are its faces' ([`candidates`]).
fn refines_flat_faces(levels: &[Scene]) -> bool {
    levels.len() > 1
        && levels.iter().all(|level| {
            level
                .objects
                .iter()
                .all(|o| matches!(o.shape, Some((Shape::Plane | Shape::Cube, _))) && flat_faced(&o.mesh))
        })
}

/// Whether each vertex normal of each of `mesh`'s triangles lies along the triangle's normal.
fn flat_faced(mesh: &Mesh) -> bool {
    (0..mesh.triangle_count()).all(|t| {
        let corners = mesh.triangle(t);
        let [a, b, c] = corners.map(|v| Vec3::from(v.position));
        let face = (b - a).cross(c - a).normalize_or_zero();
        face == Vec3::ZERO
            || corners.iter().all(|v| Vec3::from(v.normal).normalize_or_zero().dot(face).abs() > 1.0 - 1e-5)
    })
}

/// The candidate drawn without planning, of `candidates`: Phong interpolation of the declared model (of Lambert
/// where only Lambert is fitted) at the finest level ([`ErrorModel::finest`]).
pub fn finest(candidates: &[Candidate], declared: Reflection) -> Option<usize> {
    let phong = |c: &Candidate| c.variant.interpolation == Interpolation::Phong;
    let fitted = candidates.iter().any(|c| phong(c) && c.variant.reflection == declared);
    (0..candidates.len())
        .filter(|&i| phong(&candidates[i]) && (!fitted || candidates[i].variant.reflection == declared))
        .max_by_key(|&i| candidates[i].level)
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

/// Whether candidate `b` draws the object at least as faithfully as `a` by construction: at the same level, with
/// an interpolation that evaluates the equation at least as finely (flat: each face the mean of its vertices'
/// colours; Gouraud: the colours interpolated; Phong: the equation solved per pixel), and `a`'s own reflection
/// model or the declared one (the truth's equation).
fn at_least_as_faithful(b: Candidate, a: Candidate, declared: Reflection) -> bool {
    b != a
        && b.level == a.level
        && b.variant.interpolation.value() >= a.variant.interpolation.value()
        && (b.variant.reflection == a.variant.reflection || b.variant.reflection == declared)
}

/// Per candidate, whether it is not worth measuring at a size where it takes `gpu_ms(candidate)`: another
/// candidate at least as faithful by construction ([`at_least_as_faithful`]) costs no more there — it is not
/// clearly cheaper than that one, by more than the planner's [`TIE`] — so the planner would never need it.
/// Measured on the default scene: another model's highlight on a Blinn-Phong truth is about ten times as far off
/// as the truth's own at the same interpolation, and flat shading about twice Gouraud's.
pub fn dominated(candidates: &[Candidate], declared: Reflection, gpu_ms: impl Fn(usize) -> f64) -> Vec<bool> {
    (0..candidates.len())
        .map(|a| {
            (0..candidates.len()).any(|b| {
                at_least_as_faithful(candidates[b], candidates[a], declared) && gpu_ms(a) >= gpu_ms(b) * (1.0 - TIE)
            })
        })
        .collect()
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
                gpu_ms[c][k] = crate::studies::bench::report::median_p95(&t.gpu_ms).map_or(f64::NAN, |m| m.0);
            }
        }
        done += 1;
        progress(done, total);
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
            progress(done, total);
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
    fn a_matte_object_is_fitted_with_its_lambert_variants_alone() {
        let scene = Scene::default_scene();
        let sphere = level_scenes(&alone(&scene, 0));
        let all = candidates(&sphere, Reflection::BlinnPhong);
        assert_eq!(all.len(), Variant::all().count() * sphere.len(), "the glossy sphere: every variant, every level");
        let lambert = candidates(&sphere, Reflection::Lambert);
        assert_eq!(lambert.len(), 3 * sphere.len(), "declared Lambert: its Lambert variants");
        let mut matte = alone(&scene, 0);
        matte.objects.iter_mut().for_each(|o| o.material.specular = glam::Vec3::ZERO);
        let kept = candidates(&level_scenes(&matte), Reflection::BlinnPhong);
        assert_eq!(kept.len(), 3 * sphere.len(), "{kept:?}");
        assert!(kept.iter().all(|c| c.variant.reflection == Reflection::Lambert));
        let f = finest(&kept, Reflection::BlinnPhong).expect("a baseline");
        assert_eq!(
            kept[f],
            Candidate { level: sphere.len() - 1, variant: "phong/lambert".parse().expect("a variant") }
        );
    }

    #[test]
    fn a_flat_ladder_is_fitted_under_phong_interpolation_at_its_coarsest_level_and_its_baseline() {
        let scene = Scene::default_scene();
        let floor = level_scenes(&alone(&scene, 1));
        assert!(refines_flat_faces(&floor), "the floor is a plane");
        let kept = candidates(&floor, Reflection::BlinnPhong);
        let phong: Vec<_> = kept.iter().filter(|c| c.variant.interpolation == Interpolation::Phong).collect();
        assert_eq!(phong.len(), Variant::all().count() / 3 + 1, "{phong:?}");
        assert!(phong.iter().all(|c| c.level == 0 || c.variant.reflection == Reflection::BlinnPhong));
        let f = finest(&kept, Reflection::BlinnPhong).expect("a baseline");
        assert_eq!(kept[f].level, floor.len() - 1, "the baseline at the top of the ladder");
        // Smoothed normals bend a cube's faces: every level draws its own pixels.
        let mut smooth = alone(&scene, 1);
        smooth.objects.iter_mut().for_each(|o| {
            o.shape = Some((Shape::Cube, 3));
            o.normals = Some(crate::model::scene::geometry::NormalMode::Smooth { crease_degrees: 180.0 });
        });
        let smooth = level_scenes(&smooth);
        assert!(!refines_flat_faces(&smooth));
        assert!(!refines_flat_faces(&level_scenes(&alone(&scene, 0))), "a sphere's facets change with its level");
    }

    #[test]
    fn a_candidate_no_cheaper_than_a_more_faithful_one_is_not_measured() {
        let at = |level, text: &str| Candidate { level, variant: text.parse().expect("a variant") };
        let candidates = [
            at(0, "phong/blinn-phong"),
            at(0, "gouraud/blinn-phong"),
            at(0, "flat/blinn-phong"),
            at(0, "phong/cook-torrance"),
            at(0, "phong/lambert"),
            at(0, "gouraud/cook-torrance"),
            at(1, "flat/cook-torrance"),
        ];
        let ms = [2.0, 1.0, 1.0, 2.2, 1.5, 0.97, 0.1];
        let dominated = dominated(&candidates, Reflection::BlinnPhong, |c| ms[c]);
        assert_eq!(
            dominated,
            [
                false, // the truth's own model per pixel: nothing is more faithful
                false, // clearly cheaper than Phong interpolation
                true,  // flat no cheaper than Gouraud
                true,  // another model per pixel, no cheaper than the truth's
                false, // Lambert per pixel, clearly cheaper than Blinn-Phong per pixel
                true,  // within the tie of Gouraud Blinn-Phong
                false, // nothing at its level
            ]
        );
        let untimed = super::dominated(&candidates, Reflection::BlinnPhong, |c| if c == 1 { f64::NAN } else { ms[c] });
        assert!(!untimed[2], "nothing is dominated by a candidate not timed");
    }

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
