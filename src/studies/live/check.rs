//! How well an [`ErrorModel`] predicts: the object measured again from view directions and at sizes the fit did
//! not use (held back), every candidate's measured error — FLIP mean and tail over the object's pixels — set
//! beside its prediction, and for a few tolerances whether the candidate the planner would choose there is within
//! the bound as measured, both statistics. A candidate predicted past what the fit measured to
//! ([`ErrorModel::measured_up_to`]) holds no prediction to check, and is not measured (unless the planner chose it).

use std::sync::Arc;

use super::candidates::Candidate;
use super::fit::{Direction, FitOptions, alone, framing_camera, image_side, level_scenes, measure_errors};
use super::{ErrorModel, bounding_sphere, planner};
use crate::gpu::vk::Context;
use crate::model::scene::Scene;
use crate::studies::truth::bound::{Bound, ObjectError};

/// The held-back views.
#[derive(Debug, Clone)]
pub struct Holdout {
    /// Directions the fit did not use.
    pub directions: Vec<Direction>,
    /// Projected diameters, pixels (between and beyond the fitted ones).
    pub sizes: Vec<u32>,
    /// Tolerances at which the planner's choices are checked.
    pub tolerances: Vec<f64>,
}

impl Holdout {
    /// Two directions off the fitted plane, four sizes half way (in log) between the standard fit's and one past
    /// its largest.
    pub fn standard() -> Self {
        Self {
            directions: vec![
                Direction { azimuth: 90.0, elevation: 25.0 },
                Direction { azimuth: 250.0, elevation: 40.0 },
            ],
            sizes: vec![45, 91, 181, 362, 724],
            tolerances: vec![0.01, 0.02, 0.05],
        }
    }
}

/// One candidate at one held-back view.
#[derive(Debug, Clone, serde::Serialize)]
pub struct Point {
    /// The candidate, `interpolation/reflection`.
    pub variant: String,
    /// Its tessellation.
    pub tessellation: Option<u32>,
    /// The view direction.
    pub direction: Direction,
    /// Projected diameter, pixels.
    pub size: u32,
    /// The model's prediction.
    pub predicted: ObjectError,
    /// What was measured.
    pub measured: ObjectError,
}

/// The planner's choice at one held-back view and tolerance.
#[derive(Debug, Clone, serde::Serialize)]
pub struct Planned {
    /// The tolerance.
    pub tolerance: f64,
    /// The view direction.
    pub direction: Direction,
    /// Projected diameter, pixels.
    pub size: u32,
    /// The chosen candidate.
    pub variant: String,
    /// Its tessellation.
    pub tessellation: Option<u32>,
    /// Its predicted error.
    pub predicted: ObjectError,
    /// Its measured error.
    pub measured: ObjectError,
    /// Whether that is within the bound of the tolerance.
    pub within: bool,
}

/// How far predictions were from measurements for one object, of each statistic.
#[derive(Debug, Clone, serde::Serialize)]
pub struct Spreads {
    /// Candidates × held-back views measured.
    pub points: usize,
    /// Candidates × held-back views not measured: predicted past what the fit measured to.
    pub unmeasured: usize,
    /// Of the mean.
    pub mean: Spread,
    /// Of the tail.
    pub tail: Spread,
    /// Planner choices checked.
    pub choices: usize,
    /// Of those, within their bound as measured (mean and tail).
    pub choices_within: usize,
}

/// How far predictions of one statistic were from measurements.
#[derive(Debug, Clone, serde::Serialize)]
pub struct Spread {
    /// Median of |measured − predicted|.
    pub median_abs: f64,
    /// 90th percentile of |measured − predicted|.
    pub p90_abs: f64,
    /// Median of measured / predicted (candidates predicted above 0.001).
    pub median_ratio: f64,
    /// 10th and 90th percentiles of that ratio.
    pub ratio_p10_p90: (f64, f64),
}

impl Spread {
    /// The spread of `pairs` (predicted, measured); ratios of predictions above `least`.
    fn of(pairs: &[(f64, f64)], least: f64) -> Self {
        let abs: Vec<f64> = pairs.iter().map(|(p, m)| (m - p).abs()).collect();
        let ratios: Vec<f64> = pairs.iter().filter(|(p, _)| *p > least).map(|(p, m)| m / p).collect();
        Self {
            median_abs: percentile(&abs, 0.5),
            p90_abs: percentile(&abs, 0.9),
            median_ratio: percentile(&ratios, 0.5),
            ratio_p10_p90: (percentile(&ratios, 0.1), percentile(&ratios, 0.9)),
        }
    }
}

/// The check of one object's model.
#[derive(Debug, Clone, serde::Serialize)]
pub struct ObjectCheck {
    /// The object.
    pub object: String,
    /// Its declared model.
    pub declared: String,
    /// The fitted sizes.
    pub fitted_sizes: Vec<f64>,
    /// The summary.
    pub spread: Spreads,
    /// Every point.
    pub points: Vec<Point>,
    /// Every planner choice checked.
    pub planned: Vec<Planned>,
}

fn percentile(values: &[f64], q: f64) -> f64 {
    let mut v = values.to_vec();
    crate::studies::truth::bound::percentile(&mut v, q)
}

/// Measures `model` (of `scene`'s table `entry`, fitted with `options`) at the `holdout` views.
pub fn check(
    ctx: &Arc<Context>,
    scene: &Scene,
    entry: usize,
    model: &ErrorModel,
    options: &FitOptions,
    holdout: &Holdout,
    progress: &dyn Fn(usize, usize) -> bool,
) -> anyhow::Result<ObjectCheck> {
    let alone = alone(scene, entry);
    let objects: Vec<&_> = alone.objects.iter().collect();
    let sphere = bounding_sphere(&objects);
    let levels = level_scenes(&alone);
    // The model's curves as the fit's candidates: each at the level of its tessellation.
    let candidates: Vec<Candidate> = model
        .curves
        .iter()
        .map(|c| Candidate {
            level: levels
                .iter()
                .position(|l| l.objects.iter().find_map(|o| o.shape.map(|s| s.1)) == c.tessellation)
                .unwrap_or(0),
            variant: c.variant,
        })
        .collect();
    let mut points = Vec::new();
    let mut planned = Vec::new();
    let mut unmeasured = 0;
    let mut renderer = None;
    let total = holdout.directions.len() * holdout.sizes.len();
    for (d, &direction) in holdout.directions.iter().enumerate() {
        let camera = framing_camera(scene, sphere, direction);
        for (k, &size) in holdout.sizes.iter().enumerate() {
            let at = f64::from(size);
            let choices: Vec<(f64, planner::Decision)> = holdout
                .tolerances
                .iter()
                .filter_map(|&t| planner::decide(model, at, Bound::object(t), None).map(|c| (t, c)))
                .collect();
            let predicted = |c: usize| model.error(&model.curves[c], at);
            let wanted = |c: usize| {
                predicted(c).mean <= model.measured_up_to || choices.iter().any(|(_, choice)| choice.curve == c)
            };
            let measured = measure_errors(
                ctx,
                (&levels, &candidates),
                &wanted,
                (camera, image_side(size)),
                options,
                &mut renderer,
            )?;
            for (c, curve) in model.curves.iter().enumerate() {
                let Some(m) = measured.errors[c] else {
                    unmeasured += 1;
                    continue;
                };
                points.push(Point {
                    variant: curve.variant.to_string(),
                    tessellation: curve.tessellation,
                    direction,
                    size,
                    predicted: predicted(c),
                    measured: m,
                });
            }
            for (tolerance, choice) in choices {
                let curve = &model.curves[choice.curve];
                let m = measured.errors[choice.curve].expect("a choice is measured");
                planned.push(Planned {
                    tolerance,
                    direction,
                    size,
                    variant: curve.variant.to_string(),
                    tessellation: curve.tessellation,
                    predicted: choice.error,
                    measured: m,
                    within: Bound::object(tolerance).holds(m),
                });
            }
            if !progress(d * holdout.sizes.len() + k + 1, total) {
                anyhow::bail!("stopped");
            }
        }
    }
    let pairs = |pick: fn(ObjectError) -> f64| -> Vec<(f64, f64)> {
        points.iter().map(|p| (pick(p.predicted), pick(p.measured))).collect()
    };
    let spread = Spreads {
        points: points.len(),
        unmeasured,
        mean: Spread::of(&pairs(|e| e.mean), 1e-3),
        tail: Spread::of(&pairs(|e| e.tail), 1e-2),
        choices: planned.len(),
        choices_within: planned.iter().filter(|p| p.within).count(),
    };
    Ok(ObjectCheck {
        object: model.object.clone(),
        declared: model.declared.clone(),
        fitted_sizes: model.sizes.clone(),
        spread,
        points,
        planned,
    })
}
