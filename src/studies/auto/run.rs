//! `auto`'s run: the reference, every candidate measured at each sample count, the per-object choices, the lights
//! each object keeps, and the plan timed against the most expensive choice (the module's doc says why each step).

use anyhow::bail;

use super::super::bench::Runner;
use super::super::harness::Harness;
use super::super::truth::bound::{ObjectError, Weight};
use super::super::truth::metrics::{Difference, Measure, Metric, Metrics};
use super::super::truth::{ColourModel, ReferenceRenderer, ReferenceRequest};
use crate::gpu::capture::{HeadlessRenderer, LINEAR_FORMAT, RenderRequest};
use crate::gpu::render::{DrawSettings, sample_sweep};
use crate::model::Samples;
use crate::model::scene::{Scene, Shape};
use crate::model::shading::{Interpolation, Terms, Variant, VariantOverride};

use super::choice::choose;
use super::{Alternative, AutoOptions, Choice, Plan, TIE_MARGIN, Unit, level_tessellation};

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
    let units = units_of(scene, options);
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
    bar.set_message("measuring the candidates' errors");
    let candidates =
        Candidates { level_scenes: &level_scenes, msaa: &msaa, units: &units, reference: &measured_reference };
    let errors = measure_candidates(&ctx, options, &candidates, &error_of, &bar)?;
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
    for (plan, s) in plans.iter_mut().zip(&mut plan_scenes) {
        keep_reaching_lights(plan, s, &units, scene, options);
    }
    let finest = levels - 1;
    let most = *msaa.last().expect("at least one sample count");
    let baseline_scene =
        configured(scene, |_| Some(finest), |o| Some(Variant::new(Interpolation::Phong, units[unit_of(o)].declared)));
    bar.set_message("timing the plans against the most expensive variant");
    let mut timed: Vec<(&Scene, Samples)> = plan_scenes.iter().zip(&plans).map(|(s, p)| (s, p.samples)).collect();
    timed.push((&baseline_scene, most));
    let times = time_alternately(&mut runner, &timed, options)?;
    let median = |v: &[f64]| crate::studies::bench::median_p95(v).map_or(f64::NAN, |m| m.0);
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
    let warnings = warnings(options, &chosen, is_baseline, (plan_ms, baseline_ms));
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

/// Each `[[object]]` table of `scene` as one unit: its objects, its declared reflection model, whether it has a
/// shape to tessellate.
fn units_of(scene: &Scene, options: &AutoOptions) -> Vec<Unit> {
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
    units
}

/// What the candidates are measured on: the scene at each tessellation level, the sample counts, the units and
/// the reference as measured.
struct Candidates<'a> {
    level_scenes: &'a [Scene],
    msaa: &'a [Samples],
    units: &'a [Unit],
    reference: &'a crate::model::image::FloatImage,
}

/// Every candidate's error, `[sample count][unit] = (variant, level, error)`: each variant rendered for the whole
/// scene at each level and sample count (an object's pixels depend only on its own variant), each unit's error
/// over its own pixels (`error_of`).
fn measure_candidates(
    ctx: &std::sync::Arc<crate::gpu::vk::Context>,
    options: &AutoOptions,
    on: &Candidates<'_>,
    error_of: &dyn Fn(&Difference<'_>, &Unit) -> ObjectError,
    bar: &indicatif::ProgressBar,
) -> anyhow::Result<Vec<Errors>> {
    let (w, h) = options.size;
    let (level_scenes, msaa, units, measured_reference) = (on.level_scenes, on.msaa, on.units, on.reference);
    // errors[sample count][unit] = (variant, level, error)
    let mut errors: Vec<Errors> = vec![vec![Vec::new(); units.len()]; msaa.len()];
    for (level, at_level) in level_scenes.iter().enumerate() {
        let mut renderer = HeadlessRenderer::new(ctx, at_level.clone())?;
        for (at_samples, &samples) in errors.iter_mut().zip(msaa) {
            for variant in Variant::all() {
                let image = renderer.render_float(&RenderRequest { samples, ..RenderRequest::new(variant, w, h) })?;
                let image = options.measure.prepare(&image);
                let difference = Difference::seen_at(measured_reference, &image, options.ppd)?;
                for (u, unit) in units.iter().enumerate() {
                    if unit.has_shape || level == 0 {
                        at_samples[u].push((variant, level, error_of(&difference, unit)));
                    }
                }
                bar.inc(1);
            }
        }
    }
    Ok(errors)
}

/// Drops from each object of `plan` (and of its scene `s`) the lights that cannot reach it enough to matter
/// (one set per `[[object]]` table, as its scene file holds it), in the plan's timings and errors alike.
fn keep_reaching_lights(plan: &mut SamplePlan, s: &mut Scene, units: &[Unit], scene: &Scene, options: &AutoOptions) {
    for (unit, choice) in units.iter().zip(&mut plan.choices) {
        let kept = unit.objects.iter().fold(0u32, |m, &o| {
            m | crate::studies::live::lights::mask(
                &crate::studies::live::lights::bounds(&s.lights, &s.objects[o], options.reflection),
                options.tolerance,
            )
        });
        unit.objects.iter().for_each(|&o| s.objects[o].raster_lights = kept & scene.objects[o].raster_lights);
        choice.raster_lights = kept & scene.objects[unit.objects[0]].raster_lights;
        choice.lights = (0..s.lights.len()).filter(|k| choice.raster_lights & (1 << k) != 0).count();
    }
}

/// The GPU times of each `(scene, samples)` of `timed`, in two rounds that alternate between them.
fn time_alternately(
    runner: &mut Runner,
    timed: &[(&Scene, Samples)],
    options: &AutoOptions,
) -> anyhow::Result<Vec<Vec<f64>>> {
    let mut times = vec![Vec::new(); timed.len()];
    for _round in 0..2 {
        for (k, &(s, samples)) in timed.iter().enumerate() {
            runner.load(s)?;
            let format = options.measure.target_format(samples);
            let settings = DrawSettings { samples, ..DrawSettings::shade(Variant::default(), Terms::ALL, format) };
            times[k].extend(runner.measure(s, &settings, options.size, 2, options.frames)?.gpu_ms);
        }
    }
    Ok(times)
}

/// What the report warns of: a plan that is the most expensive choice itself, or no faster than it; objects no
/// RGB rendering meets against the spectral truth; a tolerance below an object's 8-bit floor.
fn warnings(
    options: &AutoOptions,
    chosen: &SamplePlan,
    is_baseline: bool,
    (plan_ms, baseline_ms): (f64, f64),
) -> Vec<String> {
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
    warnings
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
