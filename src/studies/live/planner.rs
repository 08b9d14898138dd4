//! The live planner's choice for one object at one projected size: the cheapest candidate (predicted GPU time)
//! whose predicted error — mean and tail both — is within the object's [`Bound`], with hysteresis both ways so a
//! choice does not flicker while the size hovers about a boundary or two timings are close: a candidate is
//! *taken* only when both are predicted within [`ENTER`] × their bounds, but *kept* while within the bounds
//! themselves; and a kept choice is left for a cheaper one only when that saves more than [`SAVING`] of its time.

use super::{Curve, ErrorModel};
use crate::studies::truth::bound::{Bound, ObjectError};

/// A candidate is taken only when predicted within this share of the tolerance.
pub const ENTER: f64 = 0.85;

/// A kept choice is left for a cheaper one only when that is predicted to save more than this share of its time.
pub const SAVING: f64 = 0.10;

/// Predicted times within this share of the cheapest tie, and the fewer triangles and simpler variant win.
pub const TIE: f64 = 0.05;

/// What the planner decided for one object.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Decision {
    /// Index into the model's curves.
    pub curve: usize,
    /// Its predicted error at the size (corrections applied).
    pub error: ObjectError,
    /// Its predicted GPU time, ms.
    pub gpu_ms: f64,
    /// Whether it is predicted within the tolerance (else nothing was: it is the most accurate).
    pub within: bool,
}

fn simplicity(c: &Curve) -> (Option<u32>, u32, u32) {
    use crate::model::shading::Reflection;
    let r = c.variant.reflection;
    (c.tessellation, c.variant.interpolation.value(), if r == Reflection::Lambert { 0 } else { 1 + r.value() })
}

/// The cheapest of `candidates` by predicted time at `size`, ties broken towards fewer triangles and simpler.
fn cheapest(model: &ErrorModel, candidates: &[usize], size: f64) -> Option<usize> {
    let ms = |i: usize| model.gpu_ms(&model.curves[i], size);
    let fastest = candidates.iter().map(|&i| ms(i)).fold(f64::INFINITY, f64::min);
    candidates
        .iter()
        .copied()
        .filter(|&i| ms(i) <= fastest * (1.0 + TIE) || !fastest.is_finite())
        .min_by_key(|&i| simplicity(&model.curves[i]))
}

/// The choice at projected diameter `size` within `bound`, given the `current` one (`None` at the start).
pub fn decide(model: &ErrorModel, size: f64, bound: Bound, current: Option<usize>) -> Option<Decision> {
    if model.curves.is_empty() {
        return None;
    }
    let error = |i: usize| model.error(&model.curves[i], size);
    // How far into the bound: at most 1 within it (a NaN, from a damaged model, is never within).
    let excess = |i: usize| {
        let e = bound.excess(error(i));
        if e.is_nan() { f64::INFINITY } else { e }
    };
    let decision = |curve: usize| Decision {
        curve,
        error: error(curve),
        gpu_ms: model.gpu_ms(&model.curves[curve], size),
        within: excess(curve) <= 1.0,
    };
    let all: Vec<usize> = (0..model.curves.len()).collect();
    let entering: Vec<usize> = all.iter().copied().filter(|&i| excess(i) <= ENTER).collect();
    let best = cheapest(model, &entering, size);
    if let Some(c) = current.filter(|&c| c < model.curves.len() && excess(c) <= 1.0) {
        // Kept while within the tolerance, unless a candidate well inside it saves enough.
        return Some(match best {
            Some(b) if model.gpu_ms(&model.curves[b], size) < model.gpu_ms(&model.curves[c], size) * (1.0 - SAVING) => {
                decision(b)
            }
            _ => decision(c),
        });
    }
    if let Some(b) = best {
        return Some(decision(b));
    }
    // None well inside: the cheapest within the bound at all, else the most accurate (the least past it).
    let within: Vec<usize> = all.iter().copied().filter(|&i| excess(i) <= 1.0).collect();
    if let Some(b) = cheapest(model, &within, size) {
        return Some(decision(b));
    }
    let least = all.iter().map(|&i| excess(i)).fold(f64::INFINITY, f64::min);
    let near: Vec<usize> = all.iter().copied().filter(|&i| excess(i) <= least * (1.0 + TIE)).collect();
    cheapest(model, &near, size).map(decision)
}

/// Timings of a plan against the all-finest choice it must beat, each taken in the same frame, that must be in
/// before the plan is judged by them.
pub const JUDGED_AFTER: usize = 5;

/// A plan is given up for the all-finest choice when, over the frames that timed both, its median time exceeds
/// the all-finest median by more than this share (the models' timings do not hold on this machine now: taken
/// while it was loaded, or on another device).
pub const SLOWER: f64 = 0.05;

/// The medians (plan, all-finest) of `timings` ((plan ms, all-finest ms) in the same frames) when the plan is
/// measured slower than the all-finest choice: at least [`JUDGED_AFTER`] of them, the plan's median above the
/// other's by more than [`SLOWER`].
pub fn measured_slower(timings: &[(f64, f64)]) -> Option<(f64, f64)> {
    if timings.len() < JUDGED_AFTER {
        return None;
    }
    let median = |pick: fn(&(f64, f64)) -> f64| {
        let mut v: Vec<f64> = timings.iter().map(pick).collect();
        v.sort_by(f64::total_cmp);
        v[v.len() / 2]
    };
    let (plan, finest) = (median(|t| t.0), median(|t| t.1));
    (plan > finest * (1.0 + SLOWER)).then_some((plan, finest))
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;
    use crate::model::shading::{Interpolation, Reflection, Variant};

    /// A Blinn-Phong candidate's curve at the three sizes of [`model_of`], its tail five times its mean.
    pub fn curve(interpolation: Interpolation, tessellation: u32, error: [f64; 3], gpu_ms: [f64; 3]) -> Curve {
        Curve {
            variant: Variant::new(interpolation, Reflection::BlinnPhong),
            tessellation: Some(tessellation),
            triangles: u64::from(tessellation * tessellation),
            error: error.to_vec(),
            tail: error.iter().map(|e| (5.0 * e).min(1.0)).collect(),
            gpu_ms: gpu_ms.to_vec(),
        }
    }

    /// A sphere's model of `curves`, fitted at 32, 128 and 512 pixels.
    pub fn model_of(curves: Vec<Curve>) -> ErrorModel {
        ErrorModel {
            schema: super::super::SCHEMA.into(),
            key: String::new(),
            object: "sphere".into(),
            declared: "blinn-phong".into(),
            device: String::new(),
            ppd: crate::studies::truth::bound::DEFAULT_PPD,
            sizes: vec![32.0, 128.0, 512.0],
            coverage: vec![0.6; 3],
            curves,
            measured_up_to: crate::studies::live::MEASURED_UP_TO,
            correction: 1.0,
            tail_correction: 1.0,
            seconds: 0.0,
        }
    }

    fn model() -> ErrorModel {
        use Interpolation::*;
        model_of(vec![
            // Coarse Gouraud: fine when small, wrong when large; cheapest.
            curve(Gouraud, 16, [0.005, 0.02, 0.06], [1.0, 1.5, 3.0]),
            // Fine Phong: right at every size, dearest.
            curve(Phong, 64, [0.002, 0.004, 0.008], [2.0, 3.0, 6.0]),
            // In between.
            curve(Phong, 16, [0.004, 0.008, 0.03], [1.2, 1.8, 4.0]),
        ])
    }

    #[test]
    fn the_choice_coarsens_as_the_object_shrinks_and_refines_as_it_grows() {
        let m = model();
        let at = |size, current| decide(&m, size, Bound::object(0.02), current).unwrap();
        assert_eq!(at(32.0, None).curve, 0, "small: coarse Gouraud");
        assert_eq!(at(128.0, None).curve, 2, "mid: Gouraud at 0.02 is not well inside, Phong 16 is");
        assert_eq!(at(512.0, None).curve, 1, "large: only fine Phong is within");
        assert!(at(512.0, None).within);
    }

    #[test]
    fn choices_do_not_flicker_about_a_boundary() {
        let m = model();
        let tolerance = Bound::object(0.02);
        // Coarse Gouraud reaches 0.85 of the tolerance at about 96 px and the tolerance at 128 px.
        let mut current = decide(&m, 90.0, tolerance, None).map(|d| d.curve);
        assert_eq!(current, Some(0));
        // Growing past the entering bound keeps it while within the tolerance...
        for size in [110.0, 120.0, 127.0, 120.0, 115.0] {
            current = decide(&m, size, tolerance, current).map(|d| d.curve);
            assert_eq!(current, Some(0), "at {size}");
        }
        // ...and leaves it past the tolerance; shrinking back a little does not take it again at once.
        current = decide(&m, 140.0, tolerance, current).map(|d| d.curve);
        assert_eq!(current, Some(2));
        current = decide(&m, 120.0, tolerance, current).map(|d| d.curve);
        assert_eq!(current, Some(2), "Gouraud 16 is within the tolerance but not well inside it: Phong 16 is kept");
        current = decide(&m, 40.0, tolerance, current).map(|d| d.curve);
        assert_eq!(current, Some(0), "well inside and cheaper by more than the saving margin");
    }

    #[test]
    fn nothing_within_tolerance_takes_the_most_accurate() {
        let d = decide(&model(), 512.0, Bound::object(0.001), None).unwrap();
        assert_eq!(d.curve, 1);
        assert!(!d.within);
        let mut m = model();
        m.correction = 10.0;
        let bound = Bound::object(0.02);
        assert_eq!(decide(&m, 32.0, bound, Some(0)).unwrap().curve, 1, "a correction raises every prediction");
        m.correction = 1.0;
        m.tail_correction = 10.0;
        assert_eq!(decide(&m, 32.0, bound, Some(0)).unwrap().curve, 1, "so does a tail's");
    }

    #[test]
    fn a_candidate_whose_tail_is_predicted_past_its_bound_is_not_taken_however_small_its_mean() {
        let mut m = model();
        // Coarse Gouraud loses the highlight: a small mean, its worst pixels at full error.
        m.curves[0].tail = vec![0.9; 3];
        let d = decide(&m, 32.0, Bound::object(0.02), None).unwrap();
        assert_eq!(d.curve, 2, "{d:?}");
        assert!(d.within);
        assert_eq!(decide(&m, 32.0, Bound::mean_only(0.02), None).unwrap().curve, 0, "the mean alone takes it");
        // A damaged prediction is never within.
        m.curves[0].error = vec![f64::NAN; 3];
        assert_ne!(decide(&m, 32.0, Bound::mean_only(0.02), None).unwrap().curve, 0);
    }

    #[test]
    fn a_candidate_the_fit_stopped_measuring_is_not_taken_where_it_was_not_measured() {
        let mut m = model();
        // Coarse Gouraud past MEASURED_UP_TO at 128 px: not measured (nor timed) at 512.
        m.curves[0].error = vec![0.005, 0.3, 1.0];
        m.curves[0].tail = vec![0.02, 0.9, 1.0];
        m.curves[0].gpu_ms[2] = f64::NAN;
        let loose = Bound::object(m.measured_up_to);
        assert_eq!(decide(&m, 32.0, loose, None).unwrap().curve, 0, "measured within there");
        for size in [300.0, 512.0, 2000.0] {
            let d = decide(&m, size, loose, Some(0)).unwrap();
            assert_ne!(d.curve, 0, "at {size}: {d:?}");
            assert!(d.gpu_ms.is_finite() && d.within, "{d:?}");
        }
    }

    #[test]
    fn a_plan_is_judged_slower_only_by_enough_frames_and_a_clear_margin() {
        let slow = [(12.0, 10.0); JUDGED_AFTER];
        assert_eq!(measured_slower(&slow[..JUDGED_AFTER - 1]), None, "too few frames to judge");
        assert_eq!(measured_slower(&slow), Some((12.0, 10.0)));
        assert_eq!(measured_slower(&[(10.4, 10.0); JUDGED_AFTER]), None, "within the margin");
        assert_eq!(measured_slower(&[(5.0, 10.0); JUDGED_AFTER]), None, "faster");
        // One frame's spike does not decide: medians, not means.
        let spiky = [(9.0, 10.0), (9.0, 10.0), (90.0, 10.0), (9.0, 10.0), (9.0, 10.0)];
        assert_eq!(measured_slower(&spiky), None);
    }
}
