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

use super::truth::ColourModel;
use super::truth::bound::{Bound, Weight};
use super::truth::metrics::{Measure, Metric, Metrics};
use crate::model::Samples;
use crate::model::scene::{Scene, Shape};
use crate::model::shading::{Reflection, Variant};

mod choice;
mod report;
mod run;

pub use choice::{RETIME_MARGIN, RETIME_ROUNDS, TIE_MARGIN};
pub use run::run;

/// One candidate as `auto` timed it.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct TimedCandidate {
    /// The variant.
    #[serde(serialize_with = "variant_name")]
    pub variant: Variant,
    /// The tessellation level (index into the ladder).
    pub level: usize,
    /// Its error (the metric's mean over the object's pixels).
    pub error: f64,
    /// The 99th percentile of its pixels' FLIP.
    pub tail: f64,
    /// Its lowest median GPU time over the rounds, ms.
    pub gpu_ms: f64,
    /// The spread of its round medians, (highest − lowest) / lowest: how far timing noise moved it.
    pub spread: f64,
    /// How many rounds timed it.
    pub rounds: usize,
}

fn variant_name<S: serde::Serializer>(v: &Variant, s: S) -> Result<S::Ok, S::Error> {
    s.collect_str(v)
}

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
