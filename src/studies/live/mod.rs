//! Live planning: "model no more than the scene needs" answered every frame while the camera moves. Each object
//! gets an [`ErrorModel`] — how its error against its exact reference grows with its size on screen (its FLIP
//! mean and tail over its own pixels, [`crate::studies::truth::bound`]), per candidate variant and tessellation,
//! with what each candidate costs — fitted once by measuring the object alone
//! at a ladder of sizes ([`fit`], measuring the [`candidates`] it can need) and cached on disk by everything that can change it ([`cache`]); the
//! [`planner`] then takes the cheapest candidate predicted within the tolerance at the object's current projected
//! size, with hysteresis; [`lights`] drops the lights that cannot reach an object.

pub mod cache;
pub mod cache_entry;
pub mod candidates;
pub mod check;
pub mod fit;
pub mod lights;
pub mod planner;

use glam::Vec3;

use crate::model::scene::{Camera, Object, Shape};
use crate::model::shading::Variant;
use crate::studies::truth::bound::ObjectError;

/// The largest mean FLIP the fit measures a candidate to: past it at one size, the candidate is not measured at
/// larger sizes nor from the fit's other directions at that size. An object's pixels that far off are plainly
/// wrong (a glossy sphere drawn as an 8-segment matte polyhedron measures 0.39), and the lab plans to no
/// tolerance above it (`demo --auto`, `plan.tolerance`).
pub const MEASURED_UP_TO: f64 = 0.25;

/// The schema of a stored error model; a file of another is fitted again.
pub const SCHEMA: &str = "shadelab-error-model/4";

/// Checks a live planning tolerance: above 0 and at most what error models are measured to.
pub fn check_tolerance(t: f64) -> Result<(), String> {
    if t.is_finite() && t > 0.0 && t <= MEASURED_UP_TO {
        return Ok(());
    }
    Err(format!(
        "{t} must be above 0 and at most {}: the largest mean FLIP of an object over its own pixels, e.g. 0.02 (past \
         {0} an object is plainly wrong, and error models are measured no further)",
        MEASURED_UP_TO
    ))
}

/// The error and cost of one candidate across the sizes of its [`ErrorModel`].
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Curve {
    /// The variant, `interpolation/reflection`.
    #[serde(with = "variant_text")]
    pub variant: Variant,
    /// The shape's tessellation (`None`: a mesh from a file, drawn as it is).
    pub tessellation: Option<u32>,
    /// Triangles drawn.
    pub triangles: u64,
    /// Per size: the mean FLIP over the object's pixels, the largest over the fitted view directions.
    pub error: Vec<f64>,
    /// Per size: the 99th percentile of the object's pixels' FLIP, the largest over the fitted view directions.
    pub tail: Vec<f64>,
    /// Per size: the median GPU time of the object alone, ms (NaN, written `null`, where it was not timed).
    #[serde(with = "nan_as_null")]
    pub gpu_ms: Vec<f64>,
}

/// How one object's error and cost depend on its projected size, per candidate.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct ErrorModel {
    /// [`SCHEMA`].
    pub schema: String,
    /// What it was fitted for ([`cache::key`]).
    pub key: String,
    /// The object's name, for reports.
    pub object: String,
    /// The reflection model of the reference the error is measured against.
    pub declared: String,
    /// The device that timed it.
    pub device: String,
    /// FLIP's viewing condition it was measured at, pixels per degree.
    pub ppd: f64,
    /// Projected diameters of the object's bounding sphere the curves are measured at, pixels, ascending.
    pub sizes: Vec<f64>,
    /// Per size: the object's pixels over the size squared (the largest over the fitted directions), so that
    /// `coverage × size²` is how many pixels it covers.
    pub coverage: Vec<f64>,
    /// Every candidate.
    pub curves: Vec<Curve>,
    /// The largest mean FLIP candidates were measured to ([`MEASURED_UP_TO`]): a curve holds 1 (mean and
    /// tail) at a size where it was not measured, having measured past this at a smaller size or from another
    /// direction, and no time there. (Defaulted so that a model of an earlier schema reads, and is refitted.)
    #[serde(default)]
    pub measured_up_to: f64,
    /// Measured over predicted mean, from the lab's verifications (1 until one measured more than predicted).
    pub correction: f64,
    /// Measured over predicted tail, likewise.
    pub tail_correction: f64,
    /// Seconds the fit took.
    pub seconds: f64,
}

impl ErrorModel {
    /// `values` (one per size) at projected diameter `size`: linear in log size between the fitted sizes; below
    /// the smallest, the smallest's value; above the largest, the last segment's log-log trend where it rises (a
    /// larger object shows its faults larger), else the largest's value.
    pub fn at(&self, values: &[f64], size: f64) -> f64 {
        interpolate(&self.sizes, values, size)
    }

    /// The predicted error of `curve` at `size`, mean and tail, with the corrections applied.
    pub fn error(&self, curve: &Curve, size: f64) -> ObjectError {
        ObjectError { mean: self.at(&curve.error, size), tail: self.at(&curve.tail, size) }
            .scaled(self.correction, self.tail_correction)
    }

    /// The predicted GPU time of `curve` at `size`, ms.
    pub fn gpu_ms(&self, curve: &Curve, size: f64) -> f64 {
        self.at(&curve.gpu_ms, size)
    }

    /// How many pixels the object covers at projected diameter `size` (at most `view`, the view's pixels).
    pub fn pixels(&self, size: f64, view: f64) -> f64 {
        if !size.is_finite() {
            return view;
        }
        (self.at(&self.coverage, size) * size * size).min(view)
    }

    /// The object-mean error that makes the object's share of a view's mean error `budget`, at `size` in a view
    /// of `view` pixels: the view's mean FLIP is the sum over objects of their mean FLIP times the share of the
    /// view they cover.
    pub fn mean_allowed(&self, budget: f64, size: f64, view: f64) -> f64 {
        budget * view / self.pixels(size, view).max(1.0)
    }

    /// The candidate drawn without planning: Phong interpolation of the declared model at the finest tessellation
    /// (of Lambert for a matte object, whose other models were not fitted: they draw the same pixels).
    pub fn finest(&self) -> Option<&Curve> {
        let declared = |c: &&Curve| c.variant.reflection.to_string() == self.declared;
        let fitted = self.curves.iter().any(|c| declared(&c));
        self.curves
            .iter()
            .filter(|c| c.variant.interpolation == crate::model::shading::Interpolation::Phong)
            .filter(|c| !fitted || declared(c))
            .max_by_key(|c| c.tessellation)
    }
}

/// Piecewise linear interpolation in log size ([`ErrorModel::at`]).
fn interpolate(sizes: &[f64], values: &[f64], size: f64) -> f64 {
    let n = sizes.len().min(values.len());
    if n == 0 {
        return f64::NAN;
    }
    let size = if size.is_nan() { sizes[0] } else { size.max(1e-9) };
    if n == 1 || size <= sizes[0] {
        return values[0];
    }
    if size >= sizes[n - 1] {
        let (a, b) = (values[n - 2], values[n - 1]);
        if a > 0.0 && b > a && size.is_finite() {
            let slope = (b / a).ln() / (sizes[n - 1] / sizes[n - 2]).ln();
            return b * (size / sizes[n - 1]).powf(slope);
        }
        return if size.is_finite() { b } else { b.max(a) };
    }
    let i = sizes.partition_point(|&s| s <= size).clamp(1, n - 1);
    let t = (size / sizes[i - 1]).ln() / (sizes[i] / sizes[i - 1]).ln();
    values[i - 1] + t * (values[i] - values[i - 1])
}

/// The sphere about an object's box centre that holds every vertex, in world space.
pub fn bounding_sphere(objects: &[&Object]) -> (Vec3, f32) {
    let points =
        || objects.iter().flat_map(|o| o.mesh.vertices.iter().map(|v| o.transform.transform_point3(v.position.into())));
    let (lo, hi) = points()
        .fold((Vec3::splat(f32::INFINITY), Vec3::splat(f32::NEG_INFINITY)), |(lo, hi), p| (lo.min(p), hi.max(p)));
    let centre = (lo + hi) / 2.0;
    let radius = points().map(|p| (p - centre).length()).fold(0.0f32, f32::max);
    (centre, radius)
}

/// The diameter in pixels of a sphere's projection seen by `camera` in a view `height` pixels high and of aspect
/// `aspect`: infinite when the eye is inside it.
pub fn projected_diameter(camera: &Camera, (centre, radius): (Vec3, f32), height: u32, aspect: f64) -> f64 {
    let distance = f64::from((centre - camera.position).length());
    let radius = f64::from(radius);
    if distance <= radius {
        return f64::INFINITY;
    }
    let focal = f64::from(height) / 2.0 / camera.tan_half_height(aspect);
    2.0 * focal * (radius / distance).asin().tan()
}

/// The shape ladder the live planner chooses tessellations from (`auto`'s).
pub fn tessellations(shape: Shape) -> Vec<u32> {
    shape.ladder().to_vec()
}

/// Numbers that may be NaN, which JSON cannot hold: written `null` and read back as NaN.
mod nan_as_null {
    pub fn serialize<S: serde::Serializer>(values: &[f64], s: S) -> Result<S::Ok, S::Error> {
        s.collect_seq(values.iter().map(|v| (!v.is_nan()).then_some(*v)))
    }

    pub fn deserialize<'de, D: serde::Deserializer<'de>>(d: D) -> Result<Vec<f64>, D::Error> {
        let values: Vec<Option<f64>> = serde::Deserialize::deserialize(d)?;
        Ok(values.into_iter().map(|v| v.unwrap_or(f64::NAN)).collect())
    }
}

mod variant_text {
    use crate::model::shading::Variant;

    pub fn serialize<S: serde::Serializer>(v: &Variant, s: S) -> Result<S::Ok, S::Error> {
        s.collect_str(v)
    }

    pub fn deserialize<'de, D: serde::Deserializer<'de>>(d: D) -> Result<Variant, D::Error> {
        let text: String = serde::Deserialize::deserialize(d)?;
        text.parse().map_err(serde::de::Error::custom)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn interpolation_is_linear_in_log_size_and_extrapolates_a_rise() {
        let sizes = [32.0, 64.0, 128.0];
        let values = [0.01, 0.02, 0.04];
        assert_eq!(interpolate(&sizes, &values, 16.0), 0.01, "below: the smallest size's");
        assert!((interpolate(&sizes, &values, 45.254834) - 0.015).abs() < 1e-6, "half way in log size");
        assert!((interpolate(&sizes, &values, 256.0) - 0.08).abs() < 1e-9, "the last segment's power law");
        assert_eq!(interpolate(&sizes, &[0.03, 0.02, 0.01], 512.0), 0.01, "a falling trend is not extrapolated");
        assert_eq!(interpolate(&sizes, &values, f64::INFINITY), 0.04, "inside the sphere: the largest size's");
    }

    #[test]
    fn a_curve_not_timed_at_a_size_reads_back_as_it_was_written() {
        let curve = super::planner::tests::curve(
            crate::model::shading::Interpolation::Flat,
            8,
            [0.1, 0.3, 1.0],
            [0.5, 0.9, f64::NAN],
        );
        let text = serde_json::to_string(&curve).expect("written");
        assert!(text.contains("null"), "{text}");
        let back: Curve = serde_json::from_str(&text).expect("read");
        assert_eq!(back.gpu_ms[..2], curve.gpu_ms[..2]);
        assert!(back.gpu_ms[2].is_nan());
    }

    #[test]
    fn a_sphere_twice_as_far_is_about_half_as_wide() {
        let mut camera = crate::model::scene::Scene::default_scene().camera;
        camera.position = Vec3::new(0.0, 0.0, 10.0);
        let sphere = (Vec3::ZERO, 1.0);
        let near = projected_diameter(&camera, sphere, 768, 4.0 / 3.0);
        camera.position.z = 20.0;
        let far = projected_diameter(&camera, sphere, 768, 4.0 / 3.0);
        assert!((near / far - 2.0).abs() < 0.01, "{near} / {far}");
        // 45° vertical field of view, 768 rows: focal 927 px; asin(1/10) -> 2 * 927 * tan = 186 px.
        assert!((near - 186.3).abs() < 0.5, "{near}");
        camera.position.z = 0.5;
        assert!(projected_diameter(&camera, sphere, 768, 1.0).is_infinite());
    }
}
