//! One object's choice: its candidates timed alone, those close to the fastest timed again, and the ties broken
//! towards fewer triangles and simpler variants — never in favour of a candidate measured slower than the noise.

use super::{AutoOptions, Choice, NEAR_BEST, TimedCandidate, Unit, level_tessellation};
use crate::gpu::render::DrawSettings;
use crate::model::Samples;
use crate::model::scene::Scene;
use crate::model::shading::{Reflection, Terms, Variant};
use crate::studies::bench::Runner;
use crate::studies::truth::bound::ObjectError;

/// Candidates timed within this fraction of the fastest are timed again before anything but time decides: on
/// a shared machine, repeated timings of one pipeline drift by about 15 %.
pub const RETIME_MARGIN: f64 = 0.15;

/// How many more rounds the candidates within [`RETIME_MARGIN`] are timed (each keeps its lowest round median:
/// noise only ever adds time).
pub const RETIME_ROUNDS: usize = 3;

/// After timing again, candidates within this fraction of the fastest, or within the spread of the fastest's
/// round medians up to [`RETIME_MARGIN`], tie, and the fewer triangles and the simpler variant win among them;
/// the plans at each sample count tie within this fraction.
pub const TIE_MARGIN: f64 = 0.05;

/// The candidates within [`RETIME_MARGIN`] of the fastest, by index: those to time again when more than one.
fn close_to_fastest(timed: &[TimedCandidate]) -> Vec<usize> {
    let fastest = timed.iter().map(|c| c.gpu_ms).fold(f64::INFINITY, f64::min);
    (0..timed.len()).filter(|&i| timed[i].gpu_ms <= fastest * (1.0 + RETIME_MARGIN)).collect()
}

/// The choice among timed candidates: the fastest, unless others within its noise (its spread, at least
/// [`TIE_MARGIN`], at most [`RETIME_MARGIN`]) have fewer triangles or are simpler. Nothing measured slower than
/// that is taken, however noisy it was itself.
fn pick_candidate(timed: &[TimedCandidate]) -> usize {
    let fastest = (0..timed.len()).min_by(|&a, &b| timed[a].gpu_ms.total_cmp(&timed[b].gpu_ms)).expect("candidates");
    let margin = timed[fastest].spread.clamp(TIE_MARGIN, RETIME_MARGIN);
    let fastest = timed[fastest].gpu_ms;
    (0..timed.len())
        .filter(|&i| timed[i].gpu_ms <= fastest * (1.0 + margin))
        .min_by_key(|&i| (timed[i].level, simplicity(timed[i].variant)))
        .expect("the fastest ties with itself")
}

fn simplicity(v: Variant) -> (u32, u32) {
    (v.interpolation.value(), if v.reflection == Reflection::Lambert { 0 } else { 1 + v.reflection.value() })
}

/// One object's choice at `samples`: its candidates within tolerance (or its most accurate ones) timed alone, the
/// fastest kept with ties broken towards fewer triangles and simpler variants. `floor` is the unit's 8-bit floor.
pub(super) fn choose(
    runner: &mut Runner,
    options: &AutoOptions,
    unit: &Unit,
    (candidates, floor): (&[(Variant, usize, ObjectError)], f64),
    samples: Samples,
    level_scenes: &[Scene],
) -> anyhow::Result<Choice> {
    let levels = level_scenes.len();
    let scene = &options.scene;
    let bound = options.bound();
    let mut feasible: Vec<(Variant, usize, ObjectError)> =
        candidates.iter().copied().filter(|c| bound.holds(c.2)).collect();
    let within = !feasible.is_empty();
    if !within {
        // Nothing meets the tolerance: the candidates within NEAR_BEST of the smallest error (how far past the
        // bound, the worse of mean and tail) compete on time, so a hair's breadth of accuracy is not bought with
        // the finest tessellation.
        let best = candidates.iter().map(|c| bound.excess(c.2)).fold(f64::INFINITY, f64::min);
        feasible = candidates.iter().copied().filter(|c| bound.excess(c.2) <= best * (1.0 + NEAR_BEST)).collect();
    }
    // Two passes over the levels, the second in reverse, keeping each candidate's lowest median: drift between
    // the per-level batches then falls on every level alike. The candidates close to the fastest are timed again.
    let mut timed: Vec<TimedCandidate> = feasible
        .iter()
        .map(|&(variant, level, error)| TimedCandidate {
            variant,
            level,
            error: error.mean,
            tail: error.tail,
            gpu_ms: f64::INFINITY,
            spread: 0.0,
            rounds: 0,
        })
        .collect();
    let mut round_ms: Vec<Vec<f64>> = vec![Vec::new(); timed.len()];
    let all: Vec<usize> = (0..timed.len()).collect();
    let alone = |level: usize| {
        let at_level = &level_scenes[level];
        let mut alone = at_level.clone();
        alone.objects = unit.objects.iter().map(|&o| at_level.objects[o].clone()).collect();
        alone
    };
    let mut time_round = |timed: &mut [TimedCandidate], which: &[usize], reverse: bool| -> anyhow::Result<()> {
        let mut order: Vec<usize> = (0..levels).collect();
        if reverse {
            order.reverse();
        }
        for level in order {
            let at: Vec<usize> = which.iter().copied().filter(|&i| timed[i].level == level).collect();
            if at.is_empty() {
                continue;
            }
            let scene = alone(level);
            runner.load(&scene)?;
            let settings: Vec<DrawSettings> = at
                .iter()
                .map(|&i| DrawSettings {
                    samples,
                    ..DrawSettings::shade(timed[i].variant, Terms::ALL, options.measure.target_format(samples))
                })
                .collect();
            let measured = runner.measure_many(&scene, &settings, options.size, 2, options.frames)?;
            for (&i, s) in at.iter().zip(measured) {
                let median = crate::studies::bench::median_p95(&s.gpu_ms).map_or(f64::INFINITY, |m| m.0);
                round_ms[i].push(median);
                let rounds = &round_ms[i];
                let (low, high) = rounds.iter().fold((f64::INFINITY, 0.0f64), |(l, h), &m| (l.min(m), h.max(m)));
                (timed[i].gpu_ms, timed[i].spread, timed[i].rounds) = (low, (high - low) / low, rounds.len());
            }
        }
        Ok(())
    };
    time_round(&mut timed, &all, false)?;
    time_round(&mut timed, &all, true)?;
    let close = close_to_fastest(&timed);
    if close.len() > 1 {
        for round in 0..RETIME_ROUNDS {
            time_round(&mut timed, &close, round % 2 == 0)?;
        }
    }
    let first = &scene.objects[unit.objects[0]];
    for c in &timed {
        log::info!(
            "{} at {samples}x: {} level {} error {:.5} (tail {:.3}) {:.3} ms ({} rounds)",
            first.name,
            c.variant,
            c.level,
            c.error,
            c.tail,
            c.gpu_ms,
            c.rounds
        );
    }
    let pick = timed[pick_candidate(&timed)];
    Ok(Choice {
        entry: unit.entry,
        name: first.name.clone(),
        declared: unit.declared.to_string(),
        variant: pick.variant.to_string(),
        tessellation: first.shape.map(|(shape, _)| level_tessellation(shape, pick.level)),
        triangles: unit.objects.iter().map(|&o| level_scenes[pick.level].objects[o].mesh.triangle_count() as u64).sum(),
        gpu_ms: pick.gpu_ms,
        error: pick.error,
        tail: pick.tail,
        floor,
        within_tolerance: within,
        feasible: if within { feasible.len() } else { 0 },
        timed,
        lights: scene.lights.len(),
        raster_lights: crate::model::scene::ALL_LIGHTS,
        chosen: pick.variant,
        level: pick.level,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::shading::{Interpolation, Reflection};

    fn timed(interpolation: Interpolation, level: usize, gpu_ms: f64) -> TimedCandidate {
        TimedCandidate {
            variant: Variant::new(interpolation, Reflection::BlinnPhong),
            level,
            error: 0.0,
            tail: 0.0,
            gpu_ms,
            spread: 0.01,
            rounds: 2,
        }
    }

    #[test]
    fn a_slower_candidate_is_never_chosen_for_being_simpler() {
        use Interpolation::*;
        // The 2.25 M-triangle sphere on lavapipe: flat shading, the simplest, is the slowest by far.
        let sphere = [timed(Flat, 0, 526.0), timed(Gouraud, 0, 269.0), timed(Phong, 0, 388.0)];
        assert_eq!(pick_candidate(&sphere), 1);
        assert_eq!(close_to_fastest(&sphere), vec![1], "nothing else is close enough to time again");
        // Within the tie margin the simpler variant and the fewer triangles win; past it the faster one does.
        assert_eq!(pick_candidate(&[timed(Phong, 0, 1.00), timed(Gouraud, 0, 1.04)]), 1);
        assert_eq!(pick_candidate(&[timed(Phong, 0, 1.00), timed(Gouraud, 0, 1.06)]), 0);
        assert_eq!(pick_candidate(&[timed(Gouraud, 3, 1.00), timed(Phong, 1, 1.03)]), 1);
        // A noisy fastest widens the tie up to the re-timing margin; a noisy slow candidate widens nothing.
        let noisy = |c: TimedCandidate, spread| TimedCandidate { spread, ..c };
        let wide = [noisy(timed(Phong, 0, 1.0), 0.12), timed(Gouraud, 0, 1.10)];
        assert_eq!(pick_candidate(&wide), 1);
        let wider = [noisy(timed(Phong, 0, 1.0), 0.9), timed(Gouraud, 0, 1.16)];
        assert_eq!(pick_candidate(&wider), 0, "never past the re-timing margin");
        let slow = [timed(Phong, 0, 1.0), noisy(timed(Gouraud, 0, 1.10), 0.9)];
        assert_eq!(pick_candidate(&slow), 0);
        // Candidates within the re-timing margin are timed again, the rest not.
        let close = [timed(Flat, 0, 1.14), timed(Gouraud, 0, 1.0), timed(Phong, 0, 1.2)];
        assert_eq!(close_to_fastest(&close), vec![0, 1]);
    }
}
