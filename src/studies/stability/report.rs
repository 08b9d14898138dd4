//! `shadelab stability`: runs the numeric sweep, the highlight studies, the energy checks and the
//! interpolation-space study, and writes them as `report.md`, `index.html`, CSV files and charts in one folder.

use std::path::{Path, PathBuf};

use anyhow::Context as _;

use super::cases;
use super::colour::{self, ColourStudy};
use super::energy::{self, Lobe};
use super::highlight::{self, CrawlPoint, PeakPoint};
use super::space::{self, SpaceStudy};
use super::sweep::{self, SweepResult};
use crate::model::shading::albedo::Estimate;
use crate::model::shading::{Interpolation, Reflection};
use crate::report::csv_line;
use crate::report::document::Document;
use crate::report::lines::{LineChart, Series};
use crate::report::plot::{self, colour};
use crate::studies::harness::Harness;

/// The view angles (degrees from the normal) the albedo is integrated at.
pub const VIEW_ANGLES: [f64; 5] = [0.0, 30.0, 60.0, 80.0, 89.0];

/// Everything measured.
pub struct Stability {
    /// The device that rendered.
    pub device: String,
    /// Whether this was a quick run.
    pub quick: bool,
    /// Every case × variant of the numeric sweep.
    pub sweep: Vec<SweepResult>,
    /// The captured specular peaks.
    pub peaks: Vec<PeakPoint>,
    /// The highlight's frame-to-frame change.
    pub crawl: Vec<CrawlPoint>,
    /// Each lobe's albedo at [`VIEW_ANGLES`].
    pub albedo: Vec<(Lobe, Vec<Estimate>)>,
    /// The albedo chart's lobes at every 5° (and 89°).
    pub albedo_curves: Vec<(Lobe, Vec<(f64, f64)>)>,
    /// Each lobe's largest relative reciprocity error.
    pub reciprocity: Vec<(Lobe, f64)>,
    /// ∫ D (n·h) dω for Beckmann roughness values.
    pub beckmann: Vec<(f64, Estimate)>,
    /// Screen space against perspective.
    pub space: SpaceStudy,
    /// RGB against spectra.
    pub colour: ColourStudy,
}

/// Runs every study on a context from `harness`; `quick` takes fewer cases, levels and frames at smaller sizes
/// (a check that everything runs, in seconds).
pub fn run(harness: &Harness, quick: bool) -> anyhow::Result<Stability> {
    let ctx = harness.context()?;
    let cases = cases::cases(quick);
    let surfaces: usize = highlight::surfaces(quick).iter().map(|(_, _, t)| t.len() * 3).sum();
    let crawl_steps = highlight::crawl_tessellations(quick).len() * 3 * highlight::CRAWL_MODELS.len();
    // The float target at 1 sample and, where the device offers it, 4: MSAA reads inputs off the pixel centre.
    let samples =
        crate::gpu::render::sample_sweep(&ctx, crate::gpu::capture::LINEAR_FORMAT, None).map_err(anyhow::Error::msg)?;
    let total = cases.len() * sweep::IMAGES_PER_CASE_AND_SAMPLES * samples.len()
        + surfaces
        + crawl_steps
        + colour::cases().len();
    let bar = harness.progress_bar(total as u64, "");
    let sizes = if quick {
        [(48, 36), (160, 120), (96, 72), (240, 180)]
    } else {
        [(96, 72), (320, 240), (160, 120), (480, 360)]
    };
    bar.set_message("numeric sweep");
    let sweep = sweep::run(&ctx, &cases, sizes[0], &samples, || bar.inc(1))?;
    bar.set_message("highlight peaks");
    let peaks = highlight::peaks(&ctx, quick, sizes[1], || bar.inc(1))?;
    bar.set_message("highlight crawl");
    let crawl = highlight::crawl(&ctx, quick, sizes[2], || bar.inc(1))?;
    bar.set_message("energy");
    let rows = if quick { 96 } else { 384 };
    let lobes = energy::lobes();
    let albedo = lobes
        .iter()
        .map(|l| {
            let values = VIEW_ANGLES.iter().map(|d| l.albedo(d.to_radians(), rows));
            (l.clone(), values.collect())
        })
        .collect();
    let reciprocity =
        lobes.iter().map(|l| (l.clone(), l.reciprocity_error(if quick { 2_000 } else { 20_000 }))).collect();
    let albedo_curves = energy::chart_lobes()
        .into_iter()
        .map(|l| {
            let angles = (0..18).map(|k| f64::from(k) * 5.0).chain([89.0]);
            let curve = angles.map(|a| (a, l.albedo(a.to_radians(), rows).value));
            (l.clone(), curve.collect())
        })
        .collect();
    let beckmann =
        [0.01, 0.05, 0.1, 0.3, 0.6, 1.0].iter().map(|&m| (m, energy::beckmann_integral(m, 2 * rows))).collect();
    bar.set_message("interpolation space");
    let space = space::study(&ctx, sizes[3])?;
    bar.set_message("RGB against spectra");
    let colour = colour::study(&ctx, sizes[1], || bar.inc(1))?;
    bar.finish_and_clear();
    let device = format!("{} ({})", ctx.info.name, ctx.info.driver);
    Ok(Stability { device, quick, sweep, peaks, crawl, albedo, albedo_curves, reciprocity, beckmann, space, colour })
}

pub(super) fn write(path: &Path, bytes: &[u8]) -> anyhow::Result<PathBuf> {
    crate::util::write_atomic(path, bytes).with_context(|| format!("cannot write {}", path.display()))?;
    Ok(path.to_path_buf())
}

fn interpolation_colour(i: Interpolation) -> plotters::style::RGBColor {
    match i {
        Interpolation::Flat => plotters::style::RGBColor(230, 120, 20),
        Interpolation::Gouraud => plotters::style::RGBColor(31, 119, 180),
        Interpolation::Phong => plotters::style::RGBColor(44, 160, 44),
    }
}

fn fixed(v: f64, digits: usize) -> String {
    format!("{v:.digits$}")
}

impl Stability {
    /// Writes the report into `dir`; returns the files written.
    pub fn write(&self, dir: &Path) -> anyhow::Result<Vec<PathBuf>> {
        std::fs::create_dir_all(dir).with_context(|| format!("cannot create {}", dir.display()))?;
        let mut written = Vec::new();
        let mut doc = Document::default();
        doc.heading(1, "Where each method fails: shadelab stability report");
        let mode =
            if self.quick { "a quick run (fewer cases, levels and frames, smaller images)" } else { "a full run" };
        doc.paragraph(format!(
            "Rendered on {}, {mode}. Each section's numbers are in a CSV file beside this report; `shadelab \
             stability` regenerates all of it.",
            self.device
        ));
        doc.heading(2, "What fails where");
        doc.list(self.findings());
        // The findings alone, which docs/studies.md includes as they are.
        let mut findings = Document::default();
        findings.list(self.findings());
        written.push(write(&dir.join("findings.md"), findings.markdown().as_bytes())?);
        written.extend(self.sweep_section(dir, &mut doc)?);
        written.extend(self.highlight_section(dir, &mut doc)?);
        written.extend(self.crawl_section(dir, &mut doc)?);
        written.extend(self.energy_section(dir, &mut doc)?);
        written.extend(self.space_section(dir, &mut doc)?);
        written.extend(self.colour_section(dir, &mut doc)?);
        written.push(write(&dir.join("report.md"), doc.markdown().as_bytes())?);
        written.push(write(&dir.join("index.html"), doc.html().as_bytes())?);
        Ok(written)
    }

    fn peak(&self, surface: &str, interpolation: Interpolation) -> Vec<&PeakPoint> {
        self.peaks.iter().filter(|p| p.surface == surface && p.interpolation == interpolation).collect()
    }

    /// The largest albedo of `reflection`'s lobes, normalised or not, with the diffuse term or without.
    fn albedo_of(&self, reflection: Reflection, normalized: bool, with_diffuse: bool) -> f64 {
        self.albedo
            .iter()
            .filter(|(l, _)| l.reflection == reflection && l.normalized == normalized && l.with_diffuse == with_diffuse)
            .flat_map(|(_, a)| a.iter().map(|e| e.value))
            .fold(0.0, f64::max)
    }

    /// The short reading at the top of the report, from the numbers.
    pub fn findings(&self) -> Vec<String> {
        let mut out = Vec::new();
        let faults: Vec<&SweepResult> = self.sweep.iter().filter(|r| !r.clean()).collect();
        let mut counts: Vec<u32> = self.sweep.iter().map(|r| r.samples).collect();
        counts.sort_unstable();
        counts.dedup();
        let cases = self.sweep.len() / (sweep::IMAGES_PER_CASE_AND_SAMPLES * counts.len().max(1));
        let counts: Vec<String> = counts.iter().map(ToString::to_string).collect();
        out.push(if faults.is_empty() {
            format!(
                "**Numeric sweep:** {cases} hostile inputs × {} variants × both interpolation spaces, at {} \
                 per pixel: no non-finite pixel, no negative value, no value above what the equation allows. The \
                 guards hold, and MSAA extrapolates no input past its triangle.",
                crate::model::shading::Variant::all().count(),
                if counts == ["1"] { "1 sample".to_string() } else { format!("{} samples", counts.join(" and ")) }
            )
        } else {
            format!("**Numeric sweep:** {} of {} images have faults (table below).", faults.len(), self.sweep.len())
        });
        for surface in ["glossy sphere", "two-triangle floor"] {
            let text: Vec<String> = Interpolation::ALL
                .iter()
                .map(|&i| {
                    let p = self.peak(surface, i);
                    let (first, last) = (p.first().expect("levels"), p.last().expect("levels"));
                    format!(
                        "{i} {:.0} % at {} → {:.0} % at {}",
                        100.0 * first.ratio,
                        first.tessellation,
                        100.0 * last.ratio,
                        last.tessellation
                    )
                })
                .collect();
            out.push(format!("**Highlight kept** on the {surface} (of the exact peak): {}.", text.join("; ")));
        }
        let crawl = |i: Interpolation| {
            self.crawl
                .iter()
                .filter(|c| c.interpolation == Some(i) && c.reflection == highlight::REFLECTION)
                .collect::<Vec<_>>()
        };
        let worst = crawl(Interpolation::Gouraud).into_iter().max_by(|a, b| a.change.total_cmp(&b.change));
        let phong_at = |t| crawl(Interpolation::Phong).into_iter().find(|c| c.tessellation == t);
        if let Some((g, p)) = worst.and_then(|g| Some((g, phong_at(g.tessellation)?))) {
            out.push(format!(
                "**Crawl:** turning the sphere {}° a frame, Gouraud's {} highlight moves most at {} segments: {:.1}× \
                 Phong interpolation's change per frame, its peak pulsing by {:.0} % (Phong {:.2} %).",
                highlight::STEP_DEGREES,
                highlight::REFLECTION,
                g.tessellation,
                g.change / p.change.max(1e-12),
                100.0 * g.peak_pulse,
                100.0 * p.peak_pulse
            ));
        }
        out.push(format!(
            "**Energy:** the lecture's Phong and Blinn-Phong reflect up to {:.2}× and {:.2}× the light they receive \
             (at m_shi ≤ 1); normalised, at most {:.3}× and {:.3}× (1 at normal incidence). Cook-Torrance stays at or \
             below {:.3}; Schlick's model exceeds 1 at grazing views (up to {:.2}). glTF's specular lobe stays at \
             or below {:.3}; with its diffuse term weighted by 1 − F(v·h) a smooth dielectric reflects up to {:.2} \
             at grazing views (the weight is not 1 minus the lobe's albedo).",
            self.albedo_of(Reflection::Phong, false, false),
            self.albedo_of(Reflection::BlinnPhong, false, false),
            self.albedo_of(Reflection::Phong, true, false),
            self.albedo_of(Reflection::BlinnPhong, true, false),
            self.albedo_of(Reflection::CookTorrance, false, false),
            self.albedo_of(Reflection::Schlick, false, false),
            self.albedo_of(Reflection::Gltf, false, false),
            self.albedo_of(Reflection::Gltf, false, true)
        ));
        let row = |i, s| self.space.rows.iter().find(|r| r.interpolation == i && r.space == s).map(|r| r.error.flip);
        if let (Some(p), Some(s)) = (
            row(Interpolation::Phong, crate::model::shading::InterpSpace::Perspective),
            row(Interpolation::Phong, crate::model::shading::InterpSpace::Screen),
        ) {
            out.push(format!(
                "**Interpolation space:** on a textured plane of two triangles at a grazing angle, Phong \
                 interpolation in screen space (the lecture's scanline formulas) is {s:.3} FLIP from the exact image, \
                 perspective-correct {p:.3}; Gouraud's two images differ by {:.3} FLIP.",
                self.space.flip_between
            ));
        }
        out.push(self.colour_finding());
        out
    }

    fn sweep_section(&self, dir: &Path, doc: &mut Document) -> anyhow::Result<Vec<PathBuf>> {
        doc.heading(2, "Numeric sweep");
        doc.paragraph(
            "Every variant renders every case into the RGBA32F target, in both interpolation spaces, at one sample \
             per pixel and with 4× MSAA where the device offers it. A fault is a pixel with a NaN or infinite \
             channel, a negative channel, or a channel above the largest value the equation can give for that scene \
             (S_amb m_amb + Σ (S_diff m_diff + S_spec m_spec × the model's largest factor under the shader's guards; \
             `src/studies/stability/sweep.rs`). The last column is the largest value any variant wrote ÷ that bound.",
        );
        let mut rows = Vec::new();
        let mut csv = csv_line(&[
            "group",
            "case",
            "variant",
            "samples",
            "pixels",
            "non_finite",
            "negative",
            "above_bound",
            "max_value",
            "bound",
        ]);
        let mut start = 0;
        while start < self.sweep.len() {
            let case = &self.sweep[start].case;
            let end = start + self.sweep[start..].iter().take_while(|r| &r.case == case).count();
            let results = &self.sweep[start..end];
            let sum = |f: fn(&SweepResult) -> usize| results.iter().map(f).sum::<usize>().to_string();
            let ratio =
                results.iter().map(|r| if r.bound > 0.0 { r.max_value / r.bound } else { 0.0 }).fold(0.0, f64::max);
            let largest = results.iter().map(|r| r.max_value).fold(0.0, f64::max);
            rows.push(vec![
                results[0].group.to_string(),
                case.clone(),
                sum(|r| r.non_finite),
                sum(|r| r.negative),
                sum(|r| r.above_bound),
                format!("{largest:.3e}"),
                format!("{ratio:.2e}"),
            ]);
            for r in results {
                csv += &csv_line(&[
                    r.group,
                    &r.case,
                    &r.variant,
                    &r.samples.to_string(),
                    &r.pixels.to_string(),
                    &r.non_finite.to_string(),
                    &r.negative.to_string(),
                    &r.above_bound.to_string(),
                    &r.max_value.to_string(),
                    &r.bound.to_string(),
                ]);
            }
            start = end;
        }
        doc.table(
            &["group", "case", "non-finite", "negative", "above bound", "largest value", "largest ÷ bound"],
            rows,
        );
        doc.paragraph("Per variant: `sweep.csv`.");
        Ok(vec![write(&dir.join("sweep.csv"), csv.as_bytes())?])
    }

    fn highlight_section(&self, dir: &Path, doc: &mut Document) -> anyhow::Result<Vec<PathBuf>> {
        doc.heading(2, "Highlight loss");
        doc.paragraph(format!(
            "The specular term alone ({}, m_shi = 64), its largest rendered value ÷ the exact reference's at the same \
             pixel centres, as the tessellation doubles (so each level's vertices include the last's). Gouraud and \
             flat light only the vertices: a highlight between them is lost until a vertex falls inside it. Phong \
             interpolation lights every pixel and keeps the peak at every level.",
            highlight::REFLECTION
        ));
        let mut series = Vec::new();
        let mut csv =
            csv_line(&["surface", "interpolation", "tessellation", "triangles", "rendered", "exact", "ratio"]);
        for (surface, dashed) in [("glossy sphere", false), ("two-triangle floor", true)] {
            for &i in Interpolation::ALL {
                let points = self.peak(surface, i);
                series.push(Series {
                    label: format!("{i}, {surface}"),
                    colour: interpolation_colour(i),
                    dashed,
                    points: points.iter().map(|p| (f64::from(p.tessellation).log2(), p.ratio)).collect(),
                });
            }
            let levels: Vec<u32> = self.peak(surface, Interpolation::Phong).iter().map(|p| p.tessellation).collect();
            let rows = levels
                .iter()
                .map(|&t| {
                    let mut row = vec![t.to_string()];
                    for &i in Interpolation::ALL {
                        let p = self.peak(surface, i).into_iter().find(|p| p.tessellation == t).expect("measured");
                        row.push(fixed(p.ratio, 3));
                    }
                    row
                })
                .collect();
            doc.heading(3, surface);
            doc.table(&["tessellation", "flat", "gouraud", "phong"], rows);
        }
        for p in &self.peaks {
            csv += &csv_line(&[
                &p.surface,
                p.interpolation.name(),
                &p.tessellation.to_string(),
                &p.triangles.to_string(),
                &p.rendered.to_string(),
                &p.exact.to_string(),
                &p.ratio.to_string(),
            ]);
        }
        let chart = LineChart {
            title: "Specular peak kept vs tessellation (solid: sphere, dashed: two-triangle floor)".into(),
            x_label: "tessellation (segments around / subdivisions per side)".into(),
            y_label: "rendered peak ÷ exact peak".into(),
            series,
            powers_of_two: true,
            y_range: Some((0.0, 1.1)),
            equal_aspect: false,
            legend: plotters::chart::SeriesLabelPosition::LowerRight,
        };
        let mut written = vec![write(&dir.join("highlight.csv"), csv.as_bytes())?];
        written.extend(plot::write(&chart, &dir.join("highlight"), (1000, 600))?);
        doc.images(vec![("highlight.svg".into(), "specular peak kept vs tessellation".into())]);
        Ok(written)
    }

    fn crawl_section(&self, dir: &Path, doc: &mut Document) -> anyhow::Result<Vec<PathBuf>> {
        doc.heading(2, "Crawling highlights");
        doc.paragraph(format!(
            "The glossy sphere turns about its vertical axis by {}° a frame. Change: the mean |difference| of the \
             specular term between consecutive frames over the exact highlight (where it reaches a tenth of its \
             peak), ÷ the exact peak. Pulse: (largest − smallest) ÷ mean of each frame's peak. The exact sphere is \
             round, so its highlight does not move (the `exact` rows); what a tessellated one shows is artefact.",
            highlight::STEP_DEGREES
        ));
        let find = |r: Reflection, i: Option<Interpolation>, t: u32| {
            self.crawl.iter().find(|c| c.reflection == r && c.interpolation == i && c.tessellation == t)
        };
        let mut rows = Vec::new();
        let mut series = Vec::new();
        let mut csv = csv_line(&["reflection", "interpolation", "tessellation", "change", "peak_pulse"]);
        for c in &self.crawl {
            let name = c.interpolation.map_or("exact", |i| i.name());
            let t = c.tessellation.to_string();
            csv += &csv_line(&[c.reflection.name(), name, &t, &c.change.to_string(), &c.peak_pulse.to_string()]);
        }
        for reflection in highlight::CRAWL_MODELS {
            if let Some(e) = find(reflection, None, 0) {
                let exact = format!("{:.1e}", e.change);
                let pulse = format!("{:.2} %", 100.0 * e.peak_pulse);
                rows.push(vec![
                    reflection.to_string(),
                    "exact".into(),
                    exact.clone(),
                    exact.clone(),
                    exact,
                    pulse.clone(),
                    pulse,
                ]);
            }
            let tessellations: Vec<u32> = self
                .crawl
                .iter()
                .filter(|c| c.reflection == reflection && c.interpolation == Some(Interpolation::Phong))
                .map(|c| c.tessellation)
                .collect();
            for &t in &tessellations {
                let at = |i| find(reflection, Some(i), t);
                let change = |i| at(i).map_or("—".into(), |c| format!("{:.2e}", c.change));
                let pulse = |i| at(i).map_or("—".into(), |c| format!("{:.1} %", 100.0 * c.peak_pulse));
                rows.push(vec![
                    reflection.to_string(),
                    t.to_string(),
                    change(Interpolation::Flat),
                    change(Interpolation::Gouraud),
                    change(Interpolation::Phong),
                    pulse(Interpolation::Gouraud),
                    pulse(Interpolation::Phong),
                ]);
            }
            for (interpolation, dashed) in [(Interpolation::Gouraud, false), (Interpolation::Phong, true)] {
                let points = tessellations.iter().filter_map(|&t| find(reflection, Some(interpolation), t));
                series.push(Series {
                    label: format!("{reflection}, {interpolation}"),
                    colour: colour(reflection),
                    dashed,
                    points: points.map(|c| (f64::from(c.tessellation).log2(), c.change)).collect(),
                });
            }
        }
        doc.table(
            &["model", "tessellation", "flat change", "Gouraud change", "Phong change", "Gouraud pulse", "Phong pulse"],
            rows,
        );
        let chart = LineChart {
            title: format!(
                "Frame-to-frame change of the highlight, sphere turning {}° a frame (solid Gouraud, dashed Phong)",
                highlight::STEP_DEGREES
            ),
            x_label: "segments around".into(),
            y_label: "mean |change| ÷ exact peak".into(),
            series,
            powers_of_two: true,
            y_range: None,
            equal_aspect: false,
            legend: plotters::chart::SeriesLabelPosition::UpperRight,
        };
        let mut written = vec![write(&dir.join("crawl.csv"), csv.as_bytes())?];
        written.extend(plot::write(&chart, &dir.join("crawl"), (1000, 600))?);
        doc.images(vec![("crawl.svg".into(), "frame-to-frame change of the highlight".into())]);
        Ok(written)
    }

    fn space_section(&self, dir: &Path, doc: &mut Document) -> anyhow::Result<Vec<PathBuf>> {
        doc.heading(2, "Screen-space against perspective-correct interpolation");
        doc.paragraph(
            "The lecture interpolates along scanlines: C_A = α C3 + (1 − α) C2, C_B = β C1 + (1 − β) C2, C = φ C_A + \
             (1 − φ) C_B, linear on the screen (`--interp-space screen`). The GPU interpolates linearly on the \
             surface (`perspective`, the default). On a checkered plane of two triangles seen at a grazing angle the \
             texture coordinates, and Gouraud's colours, are pulled towards the near vertices in screen space.",
        );
        let rows = self
            .space
            .rows
            .iter()
            .map(|r| {
                vec![
                    r.interpolation.to_string(),
                    r.space.to_string(),
                    format!("{:.4}", r.error.flip),
                    format!("{:.4}", r.error.rmse),
                    format!("{:.3}", r.error.max_abs),
                ]
            })
            .collect();
        doc.table(&["interpolation", "space", "FLIP vs exact", "RMSE", "max |error|"], rows);
        let [perspective, screen, exact] = &self.space.images;
        let files = ["space-perspective.png", "space-screen.png", "space-exact.png", "space-difference.png"];
        perspective.to_srgb8().write_png(&dir.join(files[0]))?;
        screen.to_srgb8().write_png(&dir.join(files[1]))?;
        exact.to_srgb8().write_png(&dir.join(files[2]))?;
        self.space.map.write_png(&dir.join(files[3]))?;
        doc.images(vec![
            (files[0].into(), "Gouraud, perspective-correct".into()),
            (files[1].into(), "Gouraud, screen space (the lecture's scanline)".into()),
            (files[2].into(), "exact reference".into()),
            (files[3].into(), format!("FLIP between the two Gouraud images (mean {:.3})", self.space.flip_between)),
        ]);
        Ok(files.iter().map(|f| dir.join(f)).collect())
    }
}
