//! What "within the tolerance" means — in `auto`, the lab's live planning, `error-model` and the reports alike:
//! each object is judged over its own pixels, by the mean of its per-pixel FLIP **and** by a tail, the FLIP that
//! its worst [`TAIL_SHARE`] of pixels reach (the 99th percentile). The mean alone is blind to what a viewer sees
//! first: a lost highlight, the facets of a coarse silhouette, a texture gone flat or a light dropped can each be a
//! few per cent of an object's pixels at full error, which a mean spreads thin. The tail bound is tied to the
//! tolerance ([`TAIL_FACTOR`] times it, at most 1), chosen by measurement (docs/live/tail.md): it passes the
//! candidates that cannot be told from the truth and fails each of those four faults.
//!
//! The view-share meaning of older versions — an object's summed error over the whole view's pixels, so that a
//! small object may be as wrong as it likes — stays as an explicit choice, [`Weight::Image`], never the default.

/// The share of an object's pixels the tail statistic leaves out: it is their 99th percentile of FLIP.
pub const TAIL_SHARE: f64 = 0.01;

/// The tail bound as a multiple of the tolerance on the mean (and never above 1, FLIP's largest value).
pub const TAIL_FACTOR: f64 = 10.0;

/// FLIP's default viewing condition, pixels per degree of visual angle: a 0.7 m wide 4K display seen from 0.7 m.
pub const DEFAULT_PPD: f64 = 67.0;

/// An object's error over its own pixels.
#[derive(Debug, Clone, Copy, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct ObjectError {
    /// Mean FLIP over the pixels.
    pub mean: f64,
    /// The 99th percentile of the pixels' FLIP (the largest for fewer than 100 pixels).
    pub tail: f64,
}

impl ObjectError {
    /// No error.
    pub const ZERO: Self = Self { mean: 0.0, tail: 0.0 };

    /// The error of pixels whose FLIP values are `flip` (sorted here); zero for none.
    pub fn of(flip: &mut [f64]) -> Self {
        if flip.is_empty() {
            return Self::ZERO;
        }
        let mean = flip.iter().sum::<f64>() / flip.len() as f64;
        Self { mean, tail: percentile(flip, 1.0 - TAIL_SHARE) }
    }

    /// Each statistic the larger of the two.
    pub fn max(self, other: Self) -> Self {
        Self { mean: self.mean.max(other.mean), tail: self.tail.max(other.tail) }
    }

    /// Each statistic times its factor.
    pub fn scaled(self, mean: f64, tail: f64) -> Self {
        Self { mean: self.mean * mean, tail: (self.tail * tail).min(1.0) }
    }

    /// `mean / tail` as the lines print it.
    pub fn text(self) -> String {
        format!("{:.4} / {:.3}", self.mean, self.tail)
    }
}

/// How an object's error is averaged.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, clap::ValueEnum, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Weight {
    /// Over the object's own pixels, by its mean and its tail: how wrong the object looks, whatever its size.
    #[default]
    Object,
    /// The object's summed error over the whole image's pixel count: its share of the image's mean error. A small
    /// object may then be far worse than the number says; the tolerance bounds the image's mean only.
    Image,
}

impl std::fmt::Display for Weight {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            Self::Object => "object",
            Self::Image => "image",
        })
    }
}

/// The largest error an object may have: a mean and a tail.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Bound {
    /// The largest mean FLIP over its pixels.
    pub mean: f64,
    /// The largest 99th percentile of its pixels' FLIP (infinite: not bounded, the view-share meaning).
    pub tail: f64,
}

impl Bound {
    /// The bound of tolerance `t` over an object's own pixels: mean ≤ t, tail ≤ [`TAIL_FACTOR`] × t (≤ 1).
    pub fn object(t: f64) -> Self {
        Self { mean: t, tail: tail_bound(t) }
    }

    /// A bound on the mean alone (the view-share meaning, [`Weight::Image`]).
    pub fn mean_only(mean: f64) -> Self {
        Self { mean, tail: f64::INFINITY }
    }

    /// Whether `error` is within the bound.
    pub fn holds(&self, error: ObjectError) -> bool {
        self.excess(error) <= 1.0
    }

    /// How far `error` is into the bound: the larger of mean / bound and tail / bound (≤ 1 within it).
    pub fn excess(&self, error: ObjectError) -> f64 {
        // A NaN (a damaged prediction) is never within.
        let ratio = |e: f64, b: f64| match () {
            _ if b.is_infinite() => 0.0,
            _ if e.is_nan() || b.is_nan() => f64::INFINITY,
            _ => e / b.max(f64::MIN_POSITIVE),
        };
        ratio(error.mean, self.mean).max(ratio(error.tail, self.tail))
    }

    /// The bound with both statistics times `k` (a hysteresis margin).
    pub fn times(&self, k: f64) -> Self {
        Self { mean: self.mean * k, tail: self.tail * k }
    }

    /// `mean / tail` as the lines print it.
    pub fn text(&self) -> String {
        if self.tail.is_finite() {
            format!("{:.4} / {:.3}", self.mean, self.tail)
        } else {
            format!("{:.4} (mean only)", self.mean)
        }
    }
}

/// The `q` quantile (0..=1) by nearest rank; reorders `values`.
pub fn percentile(values: &mut [f64], q: f64) -> f64 {
    if values.is_empty() {
        return 0.0;
    }
    let rank = ((q * values.len() as f64).ceil() as usize).clamp(1, values.len());
    // The rank-th smallest, found in linear time (the values are left partly ordered).
    *values.select_nth_unstable_by(rank - 1, f64::total_cmp).1
}

/// The tail bound of tolerance `t`.
pub fn tail_bound(t: f64) -> f64 {
    (TAIL_FACTOR * t).min(1.0)
}

/// Checks a `--ppd` value: FLIP's pixels per degree, from a viewer very close (a few) to very far (hundreds).
pub fn parse_ppd(s: &str) -> Result<f64, String> {
    let ppd: f64 = s.trim().parse().map_err(|_| format!("invalid --ppd {s:?}: expected a number, e.g. 67"))?;
    if !(1.0..=1000.0).contains(&ppd) {
        return Err(format!(
            "--ppd {s} is outside 1 to 1000 pixels per degree (67, FLIP's default, is a 0.7 m wide 4K display at \
             0.7 m; a viewer twice as far sees twice as many)"
        ));
    }
    Ok(ppd)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_tail_is_the_99th_percentile_and_either_statistic_breaks_the_bound() {
        // 200 pixels: 197 at 0.01, three at 0.9 — the mean barely moves, the tail sees them.
        let mut flip: Vec<f64> = (0..200).map(|i| if i < 3 { 0.9 } else { 0.01 }).collect();
        let e = ObjectError::of(&mut flip);
        assert!((e.mean - (197.0 * 0.01 + 2.7) / 200.0).abs() < 1e-12);
        assert_eq!(e.tail, 0.9);
        let bound = Bound::object(0.05);
        assert!(e.mean <= bound.mean && !bound.holds(e), "{e:?} against {bound:?}");
        assert!(Bound::mean_only(0.05).holds(e), "the view-share meaning bounds the mean alone");
        assert!(!bound.holds(ObjectError { mean: 0.06, tail: 0.0 }));
        assert!(bound.holds(ObjectError { mean: 0.05, tail: 0.5 }), "on the bound is within");
        assert_eq!(Bound::object(0.5).tail, 1.0, "FLIP is at most 1");
        assert_eq!(ObjectError::of(&mut []), ObjectError::ZERO);
        assert!(
            !bound.holds(ObjectError { mean: f64::NAN, tail: 0.0 })
                && !bound.holds(ObjectError { mean: 0.0, tail: f64::NAN })
        );
    }

    #[test]
    fn percentile_is_nearest_rank() {
        let mut v: Vec<f64> = (1..=100).map(f64::from).collect();
        assert_eq!(percentile(&mut v, 0.99), 99.0);
        assert_eq!(percentile(&mut v, 1.0), 100.0);
        assert_eq!(percentile(&mut [5.0], 0.99), 5.0);
    }

    #[test]
    fn ppd_outside_its_range_is_refused_naming_the_default() {
        assert_eq!(parse_ppd("67"), Ok(67.0));
        assert!(parse_ppd("0").unwrap_err().contains("67"));
        assert!(parse_ppd("NaN").is_err() && parse_ppd("1e9").is_err() && parse_ppd("x").is_err());
    }
}
