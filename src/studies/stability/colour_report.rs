//! The report's "When is RGB enough" section: the table of every case, the ΔE₀₀ chart, the copper vase and
//! what the spectral reference costs (the numbers come from [`super::colour`]).

use std::path::{Path, PathBuf};

use plotters::style::RGBColor;

use super::report::{Stability, write};
use crate::report::bars::BarChart;
use crate::report::csv_line;
use crate::report::document::Document;

impl Stability {
    /// How many times the RGB reference's time the spectral one took, over every case.
    pub fn spectral_cost(&self) -> f64 {
        let (rgb, spectral) =
            self.colour.rows.iter().fold((0.0, 0.0), |(r, s), row| (r + row.rgb_seconds, s + row.spectral_seconds));
        spectral / rgb
    }

    /// The finding of the colour section: where RGB is enough and where it is not.
    pub(super) fn colour_finding(&self) -> String {
        let rows = &self.colour.rows;
        let enough: Vec<&str> = rows.iter().filter(|r| r.delta_e < 1.0).map(|r| r.case.as_str()).collect();
        let worst = rows.iter().max_by(|a, b| a.delta_e.total_cmp(&b.delta_e));
        let worst = worst.map_or(String::new(), |w| {
            format!("; worst {} (mean ΔE₀₀ {:.1}, max {:.1})", w.what, w.delta_e, w.delta_e_max)
        });
        format!(
            "**When is RGB enough:** against the spectral truth, RGB stays below a mean ΔE₀₀ of 1 in {} of {} scenes \
             ({}){worst}. The spectral reference costs {:.1}× the RGB one.",
            enough.len(),
            rows.len(),
            if enough.is_empty() { "none".to_string() } else { enough.join(", ") },
            self.spectral_cost()
        )
    }

    pub(super) fn colour_section(&self, dir: &Path, doc: &mut Document) -> anyhow::Result<Vec<PathBuf>> {
        doc.heading(2, "When is RGB enough");
        doc.paragraph(
            "Every real-time renderer, shadelab's rasteriser too, multiplies light by surface in three RGB numbers; \
             light is a spectrum, and the product of two spectra is not the product of their colours. Each scene is \
             ray cast twice by the exact reference — light carried as RGB, and per wavelength (81 samples, 5 nm \
             apart over 380-780 nm, reduced through the CIE 1931 observer) — and rendered by the rasteriser (Phong \
             interpolation). The colour model's own error is the RGB reference against the spectral one; the \
             render's adds the rasteriser's own (meshes, interpolation). ΔE₀₀ is CIEDE2000 of the displayed colours \
             (clamped to [0, 1]), over the objects' pixels: about 1 is the smallest difference seen side by side, \
             above 2-3 plainly visible. Spectra are the scene's (ColorChecker patches measured by N. Ohta, the \
             CIE's illuminants, McPeak et al.'s n and k); RGB colours were upsampled by Mallett and Yuksel's \
             method, the RGB side took every spectrum's RGB under D65.",
        );
        let mut rows = Vec::new();
        let mut csv = csv_line(&[
            "case",
            "flip",
            "delta_e",
            "delta_e_max",
            "render_flip",
            "render_delta_e",
            "rgb_seconds",
            "spectral_seconds",
        ]);
        for r in &self.colour.rows {
            rows.push(vec![
                r.what.clone(),
                format!("{:.4}", r.flip),
                format!("{:.2}", r.delta_e),
                format!("{:.2}", r.delta_e_max),
                format!("{:.4}", r.render_flip),
                format!("{:.2}", r.render_delta_e),
                format!("{:.1}×", r.spectral_seconds / r.rgb_seconds),
            ]);
            let numbers =
                [r.flip, r.delta_e, r.delta_e_max, r.render_flip, r.render_delta_e, r.rgb_seconds, r.spectral_seconds];
            let mut line = vec![r.case.clone()];
            line.extend(numbers.iter().map(f64::to_string));
            csv += &csv_line(&line.iter().map(String::as_str).collect::<Vec<_>>());
        }
        doc.table(
            &[
                "scene",
                "FLIP (RGB ref.)",
                "mean ΔE₀₀",
                "max ΔE₀₀",
                "FLIP (render)",
                "mean ΔE₀₀ (render)",
                "spectral time",
            ],
            rows,
        );
        let mut written = vec![write(&dir.join("colour.csv"), csv.as_bytes())?];
        // The finding alone, which docs/studies.md's spectral section includes as it is.
        let mut finding = Document::default();
        finding.list(vec![self.colour_finding()]);
        written.push(write(&dir.join("colour-finding.md"), finding.markdown().as_bytes())?);
        let chart = BarChart {
            title: "RGB against the spectral truth".into(),
            x_label: "mean CIEDE2000 over the objects".into(),
            categories: self.colour.rows.iter().map(|r| r.case.clone()).collect(),
            series: vec![
                ("RGB reference".into(), RGBColor(31, 119, 180), self.colour.rows.iter().map(|r| r.delta_e).collect()),
                (
                    "rasteriser".into(),
                    RGBColor(230, 120, 20),
                    self.colour.rows.iter().map(|r| r.render_delta_e).collect(),
                ),
            ],
            marks: vec![(1.0, "ΔE₀₀ = 1, just noticeable".into())],
        };
        written.extend(crate::report::plot::write(&chart, &dir.join("colour"), (900, 520))?);
        let [rgb, spectral] = &self.colour.vase;
        let files = ["vase-rgb.png", "vase-spectral.png"];
        rgb.to_srgb8().write_png(&dir.join(files[0]))?;
        spectral.to_srgb8().write_png(&dir.join(files[1]))?;
        written.extend(files.iter().map(|f| dir.join(f)));
        doc.images(vec![
            ("colour.svg".into(), "mean ΔE₀₀ of RGB against the spectral truth, per scene".into()),
            (files[0].into(), "Cook and Torrance's copper vase, RGB (the rasteriser, n and k per channel)".into()),
            (files[1].into(), "the same vase, spectral truth (n and k per wavelength)".into()),
        ]);
        doc.paragraph(format!(
            "The spectral reference took {:.1}× the RGB reference's time over these scenes (the same rays; each \
             shading step on 81 numbers instead of 3).",
            self.spectral_cost()
        ));
        Ok(written)
    }
}
