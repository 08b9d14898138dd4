//! `shadelab auto`: for each `[[object]]` of a scene, the cheapest variant — interpolation × reflection ×
//! tessellation for shapes — whose error against the exact reference of the object's declared material and
//! model, over the object's own pixels, stays within a tolerance.
//!
//! How: one supersampled reference of the scene as declared. Every candidate is rendered for the whole scene at
//! once (an object's pixels depend only on its own variant), and each object's error is measured over the
//! pixels the reference says it covers. The candidates within tolerance are then timed with the bench's
//! round-robin runner on a scene holding only that object, and the fastest wins; times within
//! [`TIME_MARGIN`] of the fastest, or within its own p95 − median spread, count as equal (timing noise), and among those the fewest
//! triangles win, then the simpler variant (flat before Gouraud before Phong interpolation, Lambert before the
//! specular models). Finally the plan and the most expensive choice (Phong interpolation of the declared
//! model at the finest tessellation) are rendered and timed in alternation for the report.

use anyhow::bail;
use indicatif::{ProgressBar, ProgressStyle};

use super::metrics::{Difference, Metric, Metrics};
use super::{ReferenceRenderer, ReferenceRequest};
use crate::bench::Runner;
use crate::capture::{HeadlessRenderer, RenderRequest, TargetFormat};
use crate::render::DrawSettings;
use crate::scene::{Scene, Shape};
use crate::shading::{Interpolation, Reflection, Terms, Variant, VariantOverride};
use crate::vk::{Context, ContextOptions, DeviceSelector};

/// Times within this fraction of the fastest candidate's, or within its own frame-to-frame spread (p95 − median)
/// where that is larger, are treated as a tie.
pub const TIME_MARGIN: f64 = 0.08;

/// Tessellation levels of round shapes (segments around).
const ROUND_LEVELS: [u32; 6] = [8, 16, 32, 64, 128, 256];
/// Tessellation levels of plane and cube (subdivisions per side).
const FLAT_LEVELS: [u32; 6] = [1, 2, 4, 8, 16, 32];

/// The tessellation of `shape` at level `level` of the ladder auto searches.
pub fn level_tessellation(shape: Shape, level: usize) -> u32 {
    match shape {
        Shape::Plane | Shape::Cube => FLAT_LEVELS[level],
        Shape::Sphere | Shape::Torus | Shape::Cylinder => ROUND_LEVELS[level],
    }
}

/// What to plan.
#[derive(Debug, Clone)]
pub struct AutoOptions {
    /// The scene as declared.
    pub scene: Scene,
    /// The largest error allowed per object.
    pub tolerance: f64,
    /// The error measure.
    pub metric: Metric,
    /// How an object's error is averaged.
    pub weight: Weight,
    /// The reflection model of objects that declare none.
    pub reflection: Reflection,
    /// Image size.
    pub size: (u32, u32),
    /// Reference samples per pixel side.
    pub samples_per_side: u32,
    /// Timed frames per candidate.
    pub frames: u32,
    /// Device.
    pub device: DeviceSelector,
    /// Validation layer.
    pub validation: bool,
    /// Progress bar.
    pub progress: bool,
}

/// How an object's error is averaged.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Weight {
    /// The mean over the object's own pixels: how wrong the object looks, whatever its size. A coarse silhouette
    /// then costs the same share of a small object as of a large one, so the tessellation needed hardly
    /// depends on size.
    Object,
    /// The object's summed error over the whole image's pixel count: its share of the image's mean error. A small
    /// object can then be coarser; the tolerance bounds the image's error by (objects × tolerance).
    Image,
}

/// The choice for one `[[object]]` table.
#[derive(Debug, Clone, serde::Serialize)]
pub struct Choice {
    /// Index of the `[[object]]` table.
    pub entry: usize,
    /// The object's name (the first part's, for OBJ files with several).
    pub name: String,
    /// Its declared reflection model.
    pub declared: String,
    /// The chosen variant.
    pub variant: String,
    /// The chosen tessellation (shapes only).
    pub tessellation: Option<u32>,
    /// Triangles drawn.
    pub triangles: u64,
    /// Measured GPU time of the object alone, ms.
    pub gpu_ms: f64,
    /// Its error over its own pixels.
    pub error: f64,
    /// Whether the tolerance is met (if not, the most accurate candidate was taken).
    pub within_tolerance: bool,
    /// How many candidates were within the tolerance.
    pub feasible: usize,
    #[serde(skip)]
    chosen: Variant,
    #[serde(skip)]
    level: usize,
}

/// The plan and what it saves.
#[derive(Debug, Clone, serde::Serialize)]
pub struct Plan {
    /// The tolerance.
    pub tolerance: f64,
    /// The metric.
    pub metric: Metric,
    /// How each object's error was averaged.
    pub weight: Weight,
    /// Per `[[object]]`.
    pub choices: Vec<Choice>,
    /// GPU time of the whole scene under the plan, ms.
    pub plan_ms: f64,
    /// GPU time with every object at the most expensive variant, ms.
    pub baseline_ms: f64,
    /// The plan's errors over the whole image.
    pub plan_error: Metrics,
    /// The most expensive variant's errors over the whole image.
    pub baseline_error: Metrics,
}

struct Unit {
    entry: usize,
    objects: Vec<usize>,
    declared: Reflection,
    has_shape: bool,
}

fn simplicity(v: Variant) -> (u32, u32) {
    (v.interpolation.value(), if v.reflection == Reflection::Lambert { 0 } else { 1 + v.reflection.value() })
}

/// `scene` with each object's shape at the tessellation level `level` gives it (none: as it is) and its variant
/// fixed to what `variant` gives (none: the render's).
fn configured(
    scene: &Scene,
    level: impl Fn(usize) -> Option<usize>,
    variant: impl Fn(usize) -> Option<Variant>,
) -> Scene {
    let mut scene = scene.clone();
    for (i, o) in scene.objects.iter_mut().enumerate() {
        if let (Some((shape, _)), Some(l)) = (o.shape, level(i)) {
            o.retessellate(level_tessellation(shape, l));
        }
        o.variant = variant(i).map_or(VariantOverride::default(), VariantOverride::from);
    }
    scene
}

/// Plans the scene.
pub fn run(options: &AutoOptions) -> anyhow::Result<(Plan, u32)> {
    if !(options.tolerance.is_finite() && options.tolerance > 0.0) {
        bail!("--tolerance {} must be a number above 0 (e.g. 0.02 for FLIP)", options.tolerance);
    }
    let ctx = Context::new(&ContextOptions::headless(options.validation, options.device.clone()))?;
    let messages = ctx.message_counts();
    let scene = &options.scene;
    let mut units: Vec<Unit> = Vec::new();
    for (i, o) in scene.objects.iter().enumerate() {
        match units.iter_mut().find(|u| u.entry == o.entry) {
            Some(u) => u.objects.push(i),
            None => units.push(Unit {
                entry: o.entry,
                objects: vec![i],
                declared: o.variant.reflection.unwrap_or(options.reflection),
                has_shape: o.shape.is_some(),
            }),
        }
    }
    let levels = if units.iter().any(|u| u.has_shape) { ROUND_LEVELS.len() } else { 1 };
    let variants: Vec<Variant> = Variant::all().collect();
    let bar = if options.progress { ProgressBar::new((levels * variants.len()) as u64) } else { ProgressBar::hidden() };
    bar.set_style(ProgressStyle::with_template("{bar:40} {pos}/{len} {msg} ({elapsed})").expect("a valid template"));
    bar.set_message("ray casting the reference");
    let (w, h) = options.size;
    let reference = ReferenceRenderer::new(scene).render(&ReferenceRequest {
        reflection: options.reflection,
        terms: Terms::ALL,
        width: w,
        height: h,
        samples_per_side: options.samples_per_side,
    });
    let map = &reference.objects;
    let total = map.ids.len() as f64;
    let error_of = |difference: &Difference<'_>, unit: &Unit| {
        unit.objects
            .iter()
            .map(|&o| {
                let m = difference.measure(Some(&|i: usize| map.object(i) == Some(o)));
                let share = m.pixels as f64 / total;
                match (options.weight, options.metric) {
                    (Weight::Object, metric) => m.get(metric),
                    (Weight::Image, Metric::Flip) => m.flip * share,
                    (Weight::Image, Metric::Rmse) => m.rmse * share.sqrt(),
                }
            })
            .fold(0.0f64, f64::max)
    };
    // errors[unit] = (variant, level, error)
    let mut errors: Vec<Vec<(Variant, usize, f64)>> = vec![Vec::new(); units.len()];
    // triangles[level][object]
    let mut triangles: Vec<Vec<u64>> = Vec::new();
    bar.set_message("measuring the candidates' errors");
    for level in 0..levels {
        let at_level = configured(scene, |_| Some(level), |_| None);
        triangles.push(at_level.objects.iter().map(|o| o.mesh.triangle_count() as u64).collect());
        let mut renderer = HeadlessRenderer::new(&ctx, at_level)?;
        for &variant in &variants {
            let image = renderer.render_float(&RenderRequest::new(variant, w, h))?;
            let difference = Difference::new(&reference.image, &image)?;
            for (u, unit) in units.iter().enumerate() {
                if unit.has_shape || level == 0 {
                    errors[u].push((variant, level, error_of(&difference, unit)));
                }
            }
            bar.inc(1);
        }
    }
    bar.set_message("timing the candidates within tolerance");
    let mut runner = Runner::new(&ctx)?;
    let mut choices = Vec::new();
    for (u, unit) in units.iter().enumerate() {
        let mut feasible: Vec<(Variant, usize, f64)> =
            errors[u].iter().copied().filter(|c| c.2 <= options.tolerance).collect();
        let within = !feasible.is_empty();
        if !within {
            let best = errors[u].iter().copied().min_by(|a, b| a.2.total_cmp(&b.2)).expect("candidates");
            feasible.push(best);
        }
        // Two passes over the levels, the second in reverse, keeping each candidate's lower median: drift
        // between the per-level batches then falls on every level alike.
        let mut timed: Vec<(Variant, usize, f64, f64, f64)> = Vec::new();
        let order: Vec<usize> = (0..levels).chain((0..levels).rev()).collect();
        for level in order {
            let at: Vec<&(Variant, usize, f64)> = feasible.iter().filter(|c| c.1 == level).collect();
            if at.is_empty() {
                continue;
            }
            let mut alone = configured(scene, |_| Some(level), |_| None);
            alone.objects = unit.objects.iter().map(|&o| alone.objects[o].clone()).collect();
            runner.load(&alone)?;
            let settings: Vec<DrawSettings> =
                at.iter().map(|c| DrawSettings::shade(c.0, Terms::ALL, TargetFormat::Srgb8.vk())).collect();
            let samples = runner.measure_many(&alone, &settings, options.size, 2, options.frames)?;
            for (c, s) in at.iter().zip(samples) {
                let (median, p95) =
                    crate::bench::report::median_p95(&s.gpu_ms).unwrap_or((f64::INFINITY, f64::INFINITY));
                match timed.iter_mut().find(|t| t.0 == c.0 && t.1 == c.1) {
                    Some(t) if median < t.3 => (t.3, t.4) = (median, p95),
                    Some(_) => {}
                    None => timed.push((c.0, c.1, c.2, median, p95)),
                }
            }
        }
        for c in &timed {
            log::info!("{}: {} level {} error {:.5} {:.3} ms", scene.objects[unit.objects[0]].name, c.0, c.1, c.2, c.3);
        }
        let fastest = timed.iter().min_by(|a, b| a.3.total_cmp(&b.3)).expect("at least one candidate");
        let tie = fastest.3 + (fastest.3 * TIME_MARGIN).max(fastest.4 - fastest.3);
        let pick = timed
            .iter()
            .filter(|c| c.3 <= tie)
            .min_by_key(|c| (c.1, simplicity(c.0)))
            .copied()
            .expect("at least one candidate");
        let first = &scene.objects[unit.objects[0]];
        let tessellation = first.shape.map(|(shape, _)| level_tessellation(shape, pick.1));
        let triangles = unit.objects.iter().map(|&o| triangles[pick.1][o]).sum();
        choices.push(Choice {
            entry: unit.entry,
            name: first.name.clone(),
            declared: unit.declared.to_string(),
            variant: pick.0.to_string(),
            tessellation,
            triangles,
            gpu_ms: pick.3,
            error: pick.2,
            within_tolerance: within,
            feasible: if within { feasible.len() } else { 0 },
            chosen: pick.0,
            level: pick.1,
        });
    }
    let unit_of = |o: usize| units.iter().position(|u| u.objects.contains(&o)).expect("every object has a unit");
    let plan_scene = configured(scene, |o| Some(choices[unit_of(o)].level), |o| Some(choices[unit_of(o)].chosen));
    let finest = levels - 1;
    let baseline_scene =
        configured(scene, |_| Some(finest), |o| Some(Variant::new(Interpolation::Phong, units[unit_of(o)].declared)));
    bar.set_message("timing the plan against the most expensive variant");
    let mut times = [Vec::new(), Vec::new()];
    let settings = DrawSettings::shade(Variant::default(), Terms::ALL, TargetFormat::Srgb8.vk());
    for _round in 0..2 {
        for (k, s) in [&plan_scene, &baseline_scene].into_iter().enumerate() {
            runner.load(s)?;
            times[k].extend(runner.measure(s, &settings, options.size, 2, options.frames)?.gpu_ms);
        }
    }
    let median = |v: &[f64]| crate::bench::report::median_p95(v).map_or(f64::NAN, |m| m.0);
    let whole = |s: &Scene| -> anyhow::Result<Metrics> {
        let image =
            HeadlessRenderer::new(&ctx, s.clone())?.render_float(&RenderRequest::new(Variant::default(), w, h))?;
        Ok(Difference::new(&reference.image, &image)?.measure(None))
    };
    let plan = Plan {
        tolerance: options.tolerance,
        metric: options.metric,
        weight: options.weight,
        plan_error: whole(&plan_scene)?,
        baseline_error: whole(&baseline_scene)?,
        choices,
        plan_ms: median(&times[0]),
        baseline_ms: median(&times[1]),
    };
    bar.finish_and_clear();
    drop(runner);
    drop(ctx);
    Ok((plan, messages.map_or(0, |m| m.total())))
}

impl Plan {
    /// The plan as a table with the saving.
    pub fn table(&self) -> String {
        let mut out = format!(
            "{:<24} {:<14} {:<28} {:>6} {:>9} {:>8} {:>10}\n",
            "object", "declared", "chosen", "tess", "triangles", "GPU ms", self.metric
        );
        for c in &self.choices {
            let tess = c.tessellation.map_or("-".into(), |t| t.to_string());
            let note = if c.within_tolerance { "" } else { "  (tolerance not met: most accurate)" };
            out += &format!(
                "{:<24} {:<14} {:<28} {tess:>6} {:>9} {:>8.3} {:>10.5}{note}\n",
                c.name, c.declared, c.variant, c.triangles, c.gpu_ms, c.error
            );
        }
        out += &format!(
            "\nwhole scene: plan {:.3} ms ({} {:.5}), every object at Phong interpolation of its model and the finest \
             tessellation {:.3} ms ({} {:.5}): plan / most expensive = {:.3}\n",
            self.plan_ms,
            self.metric,
            self.plan_error.get(self.metric),
            self.baseline_ms,
            self.metric,
            self.baseline_error.get(self.metric),
            self.plan_ms / self.baseline_ms
        );
        out
    }

    /// The scene file `text` with each `[[object]]` given its chosen `interp`, `reflect` and `tessellation`;
    /// relative paths inside are rewritten against `dir` (the scene file's folder) so the plan works anywhere.
    pub fn apply_to_scene_file(&self, text: &str, dir: &std::path::Path) -> anyhow::Result<String> {
        let mut doc: toml::Table = text.parse().map_err(|e| anyhow::anyhow!("the scene file does not parse: {e}"))?;
        let objects = doc.get_mut("object").and_then(|o| o.as_array_mut());
        let Some(objects) = objects else { bail!("the scene file has no [[object]] tables") };
        for c in &self.choices {
            let table = objects.get_mut(c.entry).and_then(|t| t.as_table_mut());
            let Some(table) = table else { bail!("the scene file has no [[object]] number {}", c.entry + 1) };
            table.insert("interp".into(), c.chosen.interpolation.name().into());
            table.insert("reflect".into(), c.chosen.reflection.name().into());
            if let Some(t) = c.tessellation {
                table.insert("tessellation".into(), i64::from(t).into());
            }
            for key in ["obj", "texture"] {
                if let Some(toml::Value::String(p)) = table.get(key)
                    && !(key == "texture" && p == "checker")
                    && std::path::Path::new(p).is_relative()
                {
                    let joined = dir.join(p);
                    let absolute = std::fs::canonicalize(&joined).unwrap_or(joined);
                    table.insert(key.into(), absolute.display().to_string().into());
                }
            }
        }
        let mut header = format!(
            "# shadelab auto plan: each object's cheapest variant within {} {} (per {:?}) of the exact reference.\n",
            self.metric, self.tolerance, self.weight
        );
        header += &format!(
            "# Measured: {:.3} ms against {:.3} ms for Phong interpolation at the finest tessellation.\n",
            self.plan_ms, self.baseline_ms
        );
        Ok(header + &toml::to_string(&doc)?)
    }
}
