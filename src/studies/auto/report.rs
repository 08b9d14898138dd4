//! The plan as the user reads it: a table, the Markdown report written beside the plan, and the scene file with
//! each object's choice set.

use anyhow::bail;

use super::Plan;
use crate::studies::truth::Metric;
use crate::studies::truth::bound::Weight;

impl Plan {
    /// What "within" meant: the metric's mean per object and, for FLIP over each object's pixels, its tail.
    pub fn bound_text(&self) -> String {
        match (self.weight, self.metric) {
            (Weight::Object, Metric::Flip) => format!(
                "each object's FLIP mean <= {} and its 99th percentile <= {}",
                self.tolerance,
                crate::studies::truth::bound::tail_bound(self.tolerance)
            ),
            (Weight::Object, metric) => format!("each object's {metric} <= {}", self.tolerance),
            (Weight::Image, metric) => format!("each object's share of the image's {metric} <= {}", self.tolerance),
        }
    }

    /// The plan as a table with the saving.
    pub fn table(&self) -> String {
        let mut out = format!(
            "measured: {} against the {} reference; within: {}\n",
            self.measure.describe(),
            self.colour,
            self.bound_text()
        );
        out += &format!(
            "{:<24} {:<14} {:<28} {:>6} {:>9} {:>6} {:>8} {:>10} {:>9} {:>10}\n",
            "object",
            "declared",
            "chosen",
            "tess",
            "triangles",
            "lights",
            "GPU ms",
            self.metric,
            "FLIP p99",
            "8-bit floor"
        );
        for c in &self.choices {
            let tess = c.tessellation.map_or("-".into(), |t| t.to_string());
            let note = if c.within_tolerance { "" } else { "  (tolerance not met: the fastest of the most accurate)" };
            out += &format!(
                "{:<24} {:<14} {:<28} {tess:>6} {:>9} {:>6} {:>8.3} {:>10.5} {:>9.3} {:>10.5}{note}\n",
                c.name, c.declared, c.variant, c.triangles, c.lights, c.gpu_ms, c.error, c.tail, c.floor
            );
        }
        if self.alternatives.len() > 1 {
            out += "\nsample counts (MSAA is a property of the frame; each row is the best plan at that count):\n";
            for a in &self.alternatives {
                let mark = if a.samples == self.samples { "  <- chosen" } else { "" };
                let met = if a.within_tolerance { "every object within tolerance" } else { "tolerance not met" };
                out += &format!(
                    "  {}x: {:.3} ms, worst object at {:.2} of its bound, {met}{mark}\n",
                    a.samples, a.plan_ms, a.worst_error
                );
            }
        }
        for w in &self.warnings {
            out += &format!("\nwarning: {w}\n");
        }
        out += &format!(
            "\nwhole scene: plan at {}x {:.3} ms ({} {:.5}), every object at Phong interpolation of its model, the \
             finest tessellation and {}x {:.3} ms ({} {:.5}): plan / most expensive = {:.3}\n",
            self.samples,
            self.plan_ms,
            self.metric,
            self.plan_error.get(self.metric),
            self.baseline_samples,
            self.baseline_ms,
            self.metric,
            self.baseline_error.get(self.metric),
            self.plan_ms / self.baseline_ms
        );
        out
    }

    /// The plan as Markdown, the file written beside the plan (`PLAN.md`), which docs/studies.md includes as it is.
    pub fn markdown(&self) -> String {
        let mut out = format!(
            "`shadelab auto`, within {} ({} weight, {} pixels per degree), measured {}, revision {}:\n\n",
            self.bound_text(),
            self.weight,
            self.ppd,
            self.measure.describe(),
            env!("SHADELAB_GIT_REVISION")
        );
        out += &format!(
            "| object | chosen | tessellation | lights | GPU ms alone | {} | FLIP p99 | 8-bit floor |\n\
             |---|---|---|---|---|---|---|---|\n",
            self.metric
        );
        for c in &self.choices {
            let tess = c.tessellation.map_or("–".into(), |t| t.to_string());
            let met = if c.within_tolerance { "" } else { " (tolerance not met)" };
            out += &format!(
                "| {} | {}{met} | {tess} | {} | {:.2} | {:.4} | {:.3} | {:.4} |\n",
                c.name, c.variant, c.lights, c.gpu_ms, c.error, c.tail, c.floor
            );
        }
        out += &format!(
            "\nThe whole scene takes **{:.2} ms** at {}× under the plan against **{:.2} ms** for the most expensive \
             choice (every object at Phong interpolation of its model, the finest tessellation, {}×): {:.3}×, at a \
             whole-image {} of {:.4} against {:.4}.\n",
            self.plan_ms,
            self.samples,
            self.baseline_ms,
            self.baseline_samples,
            self.plan_ms / self.baseline_ms,
            self.metric,
            self.plan_error.get(self.metric),
            self.baseline_error.get(self.metric)
        );
        for w in &self.warnings {
            out += &format!("\nWarning: {w}\n");
        }
        out
    }

    /// The scene file `text` with each `[[object]]` given its chosen `interp`, `reflect`, `tessellation` and
    /// `lights`; relative paths inside are rewritten against `dir` (the scene file's folder) so the plan works
    /// anywhere.
    pub fn apply_to_scene_file(&self, text: &str, dir: &std::path::Path) -> anyhow::Result<String> {
        let mut doc: toml::Table = text.parse().map_err(|e| anyhow::anyhow!("the scene file does not parse: {e}"))?;
        let lights = doc.get("light").and_then(|l| l.as_array()).map_or(0, Vec::len);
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
            match crate::model::scene::save::light_numbers(lights, c.raster_lights) {
                Some(numbers) => table.insert("lights".into(), toml::Value::Array(numbers)),
                None => table.remove("lights"),
            };
            crate::model::scene::save::absolute_paths(table, dir);
        }
        if self.samples.is_multisampled() {
            doc.insert("msaa".into(), i64::from(self.samples.count()).into());
        } else {
            doc.remove("msaa");
        }
        let mut header = format!(
            "# shadelab auto plan: each object's cheapest variant within {} (per {}, measured {}) of the exact \
             reference.\n",
            self.bound_text(),
            self.weight,
            self.measure
        );
        header += &format!(
            "# Measured: {:.3} ms at {}x against {:.3} ms for Phong interpolation at the finest tessellation and {}x.\n",
            self.plan_ms, self.samples, self.baseline_ms, self.baseline_samples
        );
        Ok(header + &toml::to_string(&doc)?)
    }
}
