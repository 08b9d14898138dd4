//! Live planning checked by measurement: when the views settle, each table's measured FLIP mean and 99th
//! percentile over its own pixels in view 0 beside what its model predicted and its bound, `OVER` where either
//! exceeds it, the model corrected where it predicted too little; and the lines the labels, a script's `settle` and
//! the exit summary print.

use super::{Planning, Verified, size_text};
use crate::app::demo::measure::GroupError;
use crate::studies::live::cache;
use crate::studies::truth::bound::{Bound, Weight};

/// Fewer pixels than this say too little of a tail to correct a model by (one pixel is the 99th percentile).
const TAIL_PIXELS: usize = 100;

impl Planning {
    /// What "within" means now, for the lines.
    fn bound_line(&self) -> String {
        match self.weight {
            Weight::Object => format!(
                "each object over its own pixels: FLIP mean <= {}, p99 <= {}",
                self.tolerance,
                Bound::object(self.tolerance).tail
            ),
            Weight::Image => format!("view FLIP <= {} (each object its share of the view's mean)", self.tolerance),
        }
    }

    /// Checks the plan against a measurement of view 0 (mean FLIP `flip`; `groups[k]` the error of table `k`'s
    /// objects over their own pixels): each table's measured mean and tail beside its prediction and its bound,
    /// `OVER` where either exceeds it; a model that predicted less than was measured is corrected and stored so in
    /// `folder`. Returns the lines a script's `settle` prints.
    pub fn verify(&mut self, flip: f64, groups: &[GroupError], folder: Option<&std::path::Path>) -> Vec<String> {
        let mut lines = vec![match self.weight {
            Weight::Object => format!("plan: view 0 FLIP {flip:.5}; {}", self.bound_line()),
            Weight::Image => {
                let within = if flip <= self.tolerance { "within" } else { "OVER" };
                format!("plan: view 0 FLIP {flip:.5}, {within} the tolerance {}", self.tolerance)
            }
        }];
        if let Some(line) = self.judge.line() {
            // What is drawn is not the plan: nothing of it to check.
            lines.push(format!("plan: {line}"));
            return lines;
        }
        for (u, group) in self.units.iter_mut().zip(groups) {
            let (Some(model), Some(d)) = (u.model.as_mut(), u.decision) else { continue };
            if group.pixels == 0 {
                u.verified = None;
                continue;
            }
            // Under the view-share weight the bound is the mean its share allows at its size (mean only).
            let (predicted, measured) = (d.error, group.error);
            let checked = Verified { predicted, measured, pixels: group.pixels, bound: u.bound };
            u.verified = Some(checked);
            let curve = &model.curves[d.curve];
            lines.push(format!(
                "plan: {} {}{} at {}: predicted {}, measured {} over its {} px (mean / p99): {} {}",
                u.name,
                curve.variant,
                curve.tessellation.map_or(String::new(), |t| format!(" {t}")),
                size_text(u.size),
                predicted.text(),
                measured.text(),
                group.pixels,
                checked.verdict(),
                u.bound.text()
            ));
            // Corrected only where the prediction was short by more than a tenth and by more than a twentieth of the
            // bound (less is 8-bit noise on an error that does not matter) — the tail only over enough pixels for a
            // 99th percentile to say something.
            let short = |p: f64, m: f64, bound: f64| m > p * 1.1 && m - p > 0.05 * bound && p > 0.0;
            let mut corrected = false;
            if short(predicted.mean, measured.mean, u.bound.mean) {
                model.correction = (model.correction * measured.mean / predicted.mean).min(100.0);
                corrected = true;
            }
            if group.pixels >= TAIL_PIXELS && short(predicted.tail, measured.tail, u.bound.tail.min(1.0)) {
                model.tail_correction = (model.tail_correction * measured.tail / predicted.tail).min(100.0);
                corrected = true;
            }
            if corrected {
                lines.push(format!(
                    "plan: {}'s model corrected by {:.2} (mean) and {:.2} (p99)",
                    u.name, model.correction, model.tail_correction
                ));
                if let Some(folder) = folder
                    && let Err(e) = cache::save(folder, model)
                {
                    log::warn!("{e:#}");
                }
            }
        }
        lines
    }

    /// The labels' lines: the bound, then per table its choice, its predicted mean / p99 and, once verified,
    /// what was measured against its bound.
    pub fn label_lines(&self) -> Vec<String> {
        if !self.on {
            return Vec::new();
        }
        let mut lines = vec![format!("live planning: {}", self.bound_line())];
        lines.extend(self.judge.line());
        for u in &self.units {
            let Some((model, d)) = u.model.as_ref().zip(u.decision) else { continue };
            let c = &model.curves[d.curve];
            let tess = c.tessellation.map_or(String::new(), |t| format!(" {t}"));
            let pin = if u.pinned { " (pinned)" } else { "" };
            let check = u.verified.map_or(String::new(), |v| format!(" · meas {} {}", v.measured.text(), v.verdict()));
            let dropped = u.dropped_lights;
            let lit = if dropped > 0 { format!(" · {dropped} light(s) dropped") } else { String::new() };
            lines.push(format!("{}: {}{tess}{pin}{lit} · pred {}{check}", u.name, c.variant, d.error.text()));
        }
        lines
    }

    /// What the exit summary prints.
    pub fn summary(&self) -> Vec<String> {
        self.units
            .iter()
            .map(|u| match (&u.model, u.decision, &u.failed) {
                (Some(model), Some(d), _) => {
                    let c = &model.curves[d.curve];
                    let check = u.verified.map_or("not verified".to_string(), |v| {
                        format!(
                            "predicted {}, measured {} over its {} px (mean / p99): {} {}",
                            v.predicted.text(),
                            v.measured.text(),
                            v.pixels,
                            v.verdict(),
                            v.bound.text()
                        )
                    });
                    format!(
                        "plan: {} ended at {}{} ({} choices made; {check})",
                        u.name,
                        c.variant,
                        c.tessellation.map_or(String::new(), |t| format!(" {t}")),
                        u.switches
                    )
                }
                (_, _, Some(e)) => format!("plan: {}: no error model ({e})", u.name),
                _ => format!("plan: {}: its error model was not ready", u.name),
            })
            .chain(self.judge.summary())
            .collect()
    }
}
