//! `shadelab auto`: for each `[[object]]` of a scene, the cheapest variant — interpolation × reflection ×
//! tessellation for shapes — whose error against the exact reference of the object's declared material and
//! model, over the object's own pixels, stays within a tolerance (its FLIP mean and tail, [`Bound`]); and for the
//! frame, the cheapest MSAA sample count at which every object does.
//!
//! How: one reference of the scene as declared (pixel centres, or supersampled). At each sample count, every
//! candidate is rendered for the whole scene at once (an object's pixels depend only on its own variant), and
//! each object's error is measured over the pixels the reference says it covers. The candidates within
//! tolerance are then timed with the bench's round-robin runner on a scene holding only that object, and the
//! fastest wins. Those within [`RETIME_MARGIN`] of the fastest are timed again, [`RETIME_ROUNDS`] more rounds,
//! before anything but time decides; then only those within the fastest's own noise (the spread of its round
//! medians, at least [`TIE_MARGIN`], at most [`RETIME_MARGIN`]) of it tie, and among them the
//! fewest triangles win, then the simpler variant (flat before Gouraud before Phong interpolation, Lambert before
//! the specular models). A candidate measured slower than that is never preferred for being simpler. Samples
//! per pixel belong to the frame, not to an object, so the per-object plans at each count are timed whole, and
//! the fastest plan that meets the tolerance everywhere is kept (fewer samples on a tie). Finally the plan and the
//! most expensive choice (Phong interpolation of the declared model at the finest tessellation and the most
//! samples) are timed in alternation for the report, which warns when the plan is not the faster.
use anyhow::bail;

use super::bench::Runner;
use super::harness::Harness;
use super::truth::bound::{Bound, ObjectError, Weight};
use super::truth::metrics::{Difference, Measure, Metric, Metrics};
use super::truth::{ColourModel, ReferenceRenderer, ReferenceRequest};
use crate::gpu::capture::{HeadlessRenderer, LINEAR_FORMAT, RenderRequest};
use crate::gpu::render::{DrawSettings, sample_sweep};
use crate::model::Samples;
use crate::model::scene::{Scene, Shape};
use crate::model::shading::{Interpolation, Reflection, Terms, Variant, VariantOverride};

mod choice;
mod report;

use choice::choose;
pub use choice::{RETIME_MARGIN, RETIME_ROUNDS, TIE_MARGIN, TimedCandidate};

/// Where no candidate meets the tolerance, those within this fraction of the smallest error count as most
/// accurate, and the fastest of them is taken.
pub const NEAR_BEST: f64 = 0.05;

/// The tessellation of `shape` at level `level` of the ladder auto searches ([`Shape::LADDER`]).
pub fn level_tessellation(shape: Shape, level: usize) -> u32 {
    shape.ladder()[level]
}

/// What to plan.
#[derive(Debug, Clone)]
pub struct AutoOptions {
    /// The scene as declared.
    pub scene: Scene,
    /// The largest error allowed per object (its mean; the tail bound is tied to it, [`Bound::object`]).
    pub tolerance: f64,
    /// The error measure.
    pub metric: Metric,
    /// The encoding candidates and reference are measured in.
    pub measure: Measure,
    /// How an object's error is averaged.
    pub weight: Weight,
    /// FLIP's viewing condition, pixels per degree.
    pub ppd: f64,
    /// The reflection model of objects that declare none.
    pub reflection: Reflection,
    /// Image size.
    pub size: (u32, u32),
    /// Reference samples per pixel side.
    pub samples_per_side: u32,
    /// MSAA sample counts to plan for (`None`: 1 and 4 where offered against an antialiased reference, 1
    /// against pixel centres).
    pub msaa: Option<Vec<Samples>>,
    /// Timed frames per candidate.
    pub frames: u32,
    /// How the reference carries light: against the spectral truth the plan also says where no RGB rendering
    /// meets the tolerance.
    pub colour: ColourModel,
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
    /// Its error over its own pixels (the metric's mean).
    pub error: f64,
    /// The 99th percentile of its pixels' FLIP (bounded with FLIP over the object's own pixels).
    pub tail: f64,
    /// The 8-bit floor of the same measure over the same pixels: the reference against its own exact 8-bit
    /// encoding. A tolerance below it cannot be met by an 8-bit image measured as float.
    pub floor: f64,
    /// Whether the tolerance is met (if not, the fastest of the candidates within [`NEAR_BEST`] of the smallest
    /// error was taken).
    pub within_tolerance: bool,
    /// How many candidates were within the tolerance.
    pub feasible: usize,
    /// Every candidate timed (those within the tolerance, or the most accurate), with its lowest median.
    pub timed: Vec<TimedCandidate>,
    /// How many of the scene's lights the plan lights it with (those that cannot reach it enough to matter are
    /// dropped: studies::live::lights).
    pub lights: usize,
    /// Those lights as [`crate::model::scene::Object::raster_lights`].
    #[serde(skip)]
    pub raster_lights: u32,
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
    /// What the reference carried light as.
    pub colour: ColourModel,
    /// The metric.
    pub metric: Metric,
    /// The encoding measured.
    pub measure: Measure,
    /// How each object's error was averaged.
    pub weight: Weight,
    /// FLIP's viewing condition, pixels per degree.
    pub ppd: f64,
    /// Samples per pixel of the plan (a property of the frame, not of one object).
    pub samples: Samples,
    /// Per `[[object]]`, at `samples`.
    pub choices: Vec<Choice>,
    /// GPU time of the whole scene under the plan, ms.
    pub plan_ms: f64,
    /// GPU time with every object at the most expensive variant, ms.
    pub baseline_ms: f64,
    /// The sample count of that most expensive rendering (the most swept).
    pub baseline_samples: Samples,
    /// The best plan at each sample count swept.
    pub alternatives: Vec<Alternative>,
    /// The plan's errors over the whole image.
    pub plan_error: Metrics,
    /// The most expensive variant's errors over the whole image.
    pub baseline_error: Metrics,
    /// What the plan's user should know: that it measured no faster than the most expensive choice.
    pub warnings: Vec<String>,
}

/// The best plan at one sample count.
#[derive(Debug, Clone, serde::Serialize)]
pub struct Alternative {
    /// Samples per pixel.
    pub samples: Samples,
    /// GPU time of the whole scene under that plan, ms.
    pub plan_ms: f64,
    /// Whether every object met the tolerance.
    pub within_tolerance: bool,
    /// The largest object error as a share of its bound (the worse of mean and tail; at most 1 within).
    pub worst_error: f64,
}

struct Unit {
    entry: usize,
    objects: Vec<usize>,
    declared: Reflection,
    has_shape: bool,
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

/// Per `[[object]]`: every candidate's (variant, level, error) at one sample count.
type Errors = Vec<Vec<(Variant, usize, ObjectError)>>;

impl AutoOptions {
    /// What "within the tolerance" means for one object: FLIP over its own pixels bounds its mean and tail; a
    /// view-share weight or RMSE bounds the mean alone.
    pub fn bound(&self) -> Bound {
        match (self.weight, self.metric) {
            (Weight::Object, Metric::Flip) => Bound::object(self.tolerance),
            _ => Bound::mean_only(self.tolerance),
        }
    }
}

/// The per-object choices at one sample count.
struct SamplePlan {
    samples: Samples,
    choices: Vec<Choice>,
}

/// Plans the scene on a context from `harness`.
pub fn run(harness: &Harness, options: &AutoOptions) -> anyhow::Result<Plan> {
    if !(options.tolerance.is_finite() && options.tolerance > 0.0) {
        bail!("--tolerance {} must be a number above 0 (e.g. 0.02 for FLIP)", options.tolerance);
    }
    let ctx = harness.context()?;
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
    // Against pixel-centre truth MSAA can only add edge error, so it is a candidate only against an
    // antialiased reference unless asked for.
    let msaa = match &options.msaa {
        Some(wanted) => sample_sweep(&ctx, LINEAR_FORMAT, Some(wanted)),
        None if options.samples_per_side > 1 => sample_sweep(&ctx, LINEAR_FORMAT, None),
        None => Ok(vec![Samples::ONE]),
    }
    .map_err(anyhow::Error::msg)?;
    let levels = if units.iter().any(|u| u.has_shape) { Shape::LADDER } else { 1 };
    let bar = harness.progress_bar((msaa.len() * levels * Variant::all().count()) as u64, "");
    bar.set_message("ray casting the reference");
    let (w, h) = options.size;
    let reference = ReferenceRenderer::new(scene).render(&ReferenceRequest {
        reflection: options.reflection,
        terms: Terms::ALL,
        width: w,
        height: h,
        samples_per_side: options.samples_per_side,
        colour: options.colour,
    });
    let map = &reference.objects;
    let total = map.ids.len() as f64;
    let measured_reference = options.measure.prepare(&reference.image);
    let error_of = |difference: &Difference<'_>, unit: &Unit| {
        unit.objects
            .iter()
            .map(|&o| {
                let m = difference.measure(Some(&|i: usize| map.object(i) == Some(o)));
                let share = m.pixels as f64 / total;
                let mean = match (options.weight, options.metric) {
                    (Weight::Object, metric) => m.get(metric),
                    (Weight::Image, Metric::Flip) => m.flip * share,
                    (Weight::Image, Metric::Rmse) => m.rmse * share.sqrt(),
                };
                ObjectError { mean, tail: m.flip_tail }
            })
            .fold(ObjectError::ZERO, ObjectError::max)
    };
    // The scene at each tessellation level, built once: every sample count renders it, and the timing scenes
    // are cut from it.
    let level_scenes: Vec<Scene> = (0..levels).map(|l| configured(scene, |_| Some(l), |_| None)).collect();
    // errors[sample count][unit] = (variant, level, error)
    let mut errors: Vec<Errors> = vec![vec![Vec::new(); units.len()]; msaa.len()];
    bar.set_message("measuring the candidates' errors");
    for (level, at_level) in level_scenes.iter().enumerate() {
        let mut renderer = HeadlessRenderer::new(&ctx, at_level.clone())?;
        for (at_samples, &samples) in errors.iter_mut().zip(&msaa) {
            for variant in Variant::all() {
                let image = renderer.render_float(&RenderRequest { samples, ..RenderRequest::new(variant, w, h) })?;
                let image = options.measure.prepare(&image);
                let difference = Difference::seen_at(&measured_reference, &image, options.ppd)?;
                for (u, unit) in units.iter().enumerate() {
                    if unit.has_shape || level == 0 {
                        at_samples[u].push((variant, level, error_of(&difference, unit)));
                    }
                }
                bar.inc(1);
            }
        }
    }
    // Each unit's 8-bit floor: the reference against its own exact encoding, weighted as its errors are.
    let encoded = Measure::Srgb8.prepare(&reference.image);
    let quantised = Difference::seen_at(&reference.image, &encoded, options.ppd)?;
    let floors: Vec<f64> = units.iter().map(|unit| error_of(&quantised, unit).mean).collect();
    let mut runner = Runner::new(&ctx)?;
    let mut plans = Vec::new();
    for (at_samples, &samples) in errors.iter().zip(&msaa) {
        bar.set_message(format!("timing the candidates within tolerance at {samples} sample(s)"));
        let mut choices = Vec::new();
        for ((unit, candidates), &floor) in units.iter().zip(at_samples).zip(&floors) {
            choices.push(choose(&mut runner, options, unit, (candidates, floor), samples, &level_scenes)?);
        }
        plans.push(SamplePlan { samples, choices });
    }
    let unit_of = |o: usize| units.iter().position(|u| u.objects.contains(&o)).expect("every object has a unit");
    let mut plan_scenes: Vec<Scene> = plans
        .iter()
        .map(|p| configured(scene, |o| Some(p.choices[unit_of(o)].level), |o| Some(p.choices[unit_of(o)].chosen)))
        .collect();
    // Lights that cannot reach an object enough to matter are dropped from it (one set per [[object]] table, as
    // its scene file holds it), in the plan's timings and errors alike.
    for (plan, s) in plans.iter_mut().zip(&mut plan_scenes) {
        for (unit, choice) in units.iter().zip(&mut plan.choices) {
            let kept = unit.objects.iter().fold(0u32, |m, &o| {
                m | super::live::lights::mask(
                    &super::live::lights::bounds(&s.lights, &s.objects[o], options.reflection),
                    options.tolerance,
                )
            });
            unit.objects.iter().for_each(|&o| s.objects[o].raster_lights = kept & scene.objects[o].raster_lights);
            choice.raster_lights = kept & scene.objects[unit.objects[0]].raster_lights;
            choice.lights = (0..s.lights.len()).filter(|k| choice.raster_lights & (1 << k) != 0).count();
        }
    }
    let finest = levels - 1;
    let most = *msaa.last().expect("at least one sample count");
    let baseline_scene =
        configured(scene, |_| Some(finest), |o| Some(Variant::new(Interpolation::Phong, units[unit_of(o)].declared)));
    bar.set_message("timing the plans against the most expensive variant");
    let mut timed: Vec<(&Scene, Samples)> = plan_scenes.iter().zip(&plans).map(|(s, p)| (s, p.samples)).collect();
    timed.push((&baseline_scene, most));
    let mut times = vec![Vec::new(); timed.len()];
    for _round in 0..2 {
        for (k, &(s, samples)) in timed.iter().enumerate() {
            runner.load(s)?;
            let format = options.measure.target_format(samples);
            let settings = DrawSettings { samples, ..DrawSettings::shade(Variant::default(), Terms::ALL, format) };
            times[k].extend(runner.measure(s, &settings, options.size, 2, options.frames)?.gpu_ms);
        }
    }
    let median = |v: &[f64]| super::bench::report::median_p95(v).map_or(f64::NAN, |m| m.0);
    let alternatives: Vec<Alternative> = plans
        .iter()
        .zip(&times)
        .map(|(p, t)| Alternative {
            samples: p.samples,
            plan_ms: median(t),
            within_tolerance: p.choices.iter().all(|c| c.within_tolerance),
            worst_error: p
                .choices
                .iter()
                .map(|c| options.bound().excess(ObjectError { mean: c.error, tail: c.tail }))
                .fold(0.0, f64::max),
        })
        .collect();
    let pick = pick_sample_count(&alternatives);
    let whole = |s: &Scene, samples: Samples| -> anyhow::Result<Metrics> {
        let request = RenderRequest { samples, ..RenderRequest::new(Variant::default(), w, h) };
        let image = HeadlessRenderer::new(&ctx, s.clone())?.render_float(&request)?;
        let image = options.measure.prepare(&image);
        Ok(Difference::seen_at(&measured_reference, &image, options.ppd)?.measure(None))
    };
    let chosen = plans.swap_remove(pick);
    let (mut plan_ms, mut baseline_ms) = (alternatives[pick].plan_ms, median(times.last().expect("the baseline")));
    // A plan that is the most expensive choice itself (nothing cheaper met the tolerance, or a mesh has no
    // tessellation to choose) was timed twice: one configuration, one time, taken from both measurements.
    let is_baseline = chosen.samples == most
        && chosen.choices.iter().zip(&units).all(|(c, u)| {
            c.chosen == Variant::new(Interpolation::Phong, u.declared) && (c.level == finest || !u.has_shape)
        });
    if is_baseline {
        let both: Vec<f64> = times[pick].iter().chain(times.last().expect("the baseline")).copied().collect();
        (plan_ms, baseline_ms) = (median(&both), median(&both));
    }
    let mut warnings = Vec::new();
    if is_baseline {
        warnings.push(
            "the plan is the most expensive choice itself: no cheaper variant or tessellation meets the tolerance \
             in this scene"
                .to_string(),
        );
    } else if plan_ms.partial_cmp(&baseline_ms) != Some(std::cmp::Ordering::Less) {
        warnings.push(format!(
            "the plan measured {plan_ms:.3} ms, not below the {baseline_ms:.3} ms of the most expensive choice: on \
             this device the cheaper variants save no time in this scene (or the machine was busy: run again, with \
             more --frames)"
        ));
    }
    if options.colour == ColourModel::Spectral {
        for c in chosen.choices.iter().filter(|c| !c.within_tolerance) {
            warnings.push(format!(
                "{}: no RGB rendering meets the tolerance {} against the spectral truth (the most accurate is {:.5}): \
                 its colours need light carried per wavelength — RGB is not enough here",
                c.name, options.tolerance, c.error
            ));
        }
    }
    if options.measure == Measure::Float {
        for c in chosen.choices.iter().filter(|c| options.tolerance < c.floor) {
            warnings.push(format!(
                "{}: the tolerance {} is below its 8-bit floor {:.5} ({} of the reference against its own exact \
                 8-bit encoding): measured as float, no 8-bit image of it can meet the tolerance",
                c.name, options.tolerance, c.floor, options.metric
            ));
        }
    }
    let plan = Plan {
        tolerance: options.tolerance,
        colour: options.colour,
        metric: options.metric,
        measure: options.measure,
        weight: options.weight,
        ppd: options.ppd,
        samples: chosen.samples,
        plan_error: whole(&plan_scenes[pick], chosen.samples)?,
        baseline_error: whole(&baseline_scene, most)?,
        choices: chosen.choices,
        plan_ms,
        baseline_ms,
        baseline_samples: most,
        alternatives,
        warnings,
    };
    bar.finish_and_clear();
    Ok(plan)
}

/// The plan to keep: among the sample counts whose every object meets the tolerance, the fastest (times within
/// [`TIE_MARGIN`] tie, and the fewer samples win); if none does, the one with the smallest worst error.
fn pick_sample_count(alternatives: &[Alternative]) -> usize {
    let feasible: Vec<usize> = (0..alternatives.len()).filter(|&i| alternatives[i].within_tolerance).collect();
    if feasible.is_empty() {
        return (0..alternatives.len())
            .min_by(|&a, &b| alternatives[a].worst_error.total_cmp(&alternatives[b].worst_error))
            .expect("at least one sample count");
    }
    let fastest = feasible.iter().map(|&i| alternatives[i].plan_ms).fold(f64::INFINITY, f64::min);
    feasible
        .into_iter()
        .filter(|&i| alternatives[i].plan_ms <= fastest * (1.0 + TIE_MARGIN))
        .min_by_key(|&i| alternatives[i].samples)
        .expect("the fastest is within its own margin")
}

#[cfg(test)]
mod tests {
    use super::*;

    fn alt(samples: u32, plan_ms: f64, within_tolerance: bool, worst_error: f64) -> Alternative {
        Alternative { samples: Samples::new(samples).unwrap(), plan_ms, within_tolerance, worst_error }
    }

    #[test]
    fn the_fastest_plan_within_tolerance_wins_and_fewer_samples_break_ties() {
        assert_eq!(pick_sample_count(&[alt(1, 5.0, true, 0.01), alt(4, 12.0, true, 0.005)]), 0);
        assert_eq!(pick_sample_count(&[alt(1, 5.0, false, 0.03), alt(4, 12.0, true, 0.02)]), 1);
        // Within the tie margin the fewer samples win even when measured a little slower; past it, never.
        assert_eq!(pick_sample_count(&[alt(1, 5.2, true, 0.01), alt(4, 5.0, true, 0.01)]), 0);
        assert_eq!(pick_sample_count(&[alt(1, 5.5, true, 0.01), alt(4, 5.0, true, 0.01)]), 1);
        assert_eq!(pick_sample_count(&[alt(1, 9.0, true, 0.01), alt(4, 5.0, true, 0.01)]), 1);
        // Nothing meets the tolerance: the smallest worst error.
        assert_eq!(pick_sample_count(&[alt(1, 5.0, false, 0.03), alt(4, 12.0, false, 0.02)]), 1);
    }
}
