//! `shadelab chart`: every interpolation × reflection × tessellation × MSAA sample count timed with the bench's round-robin runner
//! and measured against the supersampled exact reference of its own reflection model; the Pareto frontier of
//! time against error; and the model error of each cheaper model against Cook-Torrance, with and without the
//! matched parameters of [`matching`].

use std::path::{Path, PathBuf};

use anyhow::Context as _;

use super::bench::Runner;
use super::harness::Harness;
use super::truth::matching;
use super::truth::metrics::{Difference, Measure, Metric, Metrics, quantisation_floor};
use super::truth::{ColourModel, Reference, ReferenceRenderer, ReferenceRequest};
use crate::gpu::capture::{HeadlessRenderer, RenderRequest};
use crate::gpu::render::DrawSettings;
use crate::model::Samples;
use crate::model::image::FloatImage;
use crate::model::scene::Scene;
use crate::model::shading::{Reflection, Terms, Variant};
use crate::report::plot::{self, PlotPoint, PlotSpec};

/// What to sweep.
#[derive(Debug, Clone)]
pub struct ChartOptions {
    /// The scene.
    pub scene: Scene,
    /// Tessellations of its shapes (`None`: the scene's own).
    pub tessellations: Vec<Option<u32>>,
    /// Samples per pixel to sweep (MSAA); `None`: 1 and, where the device offers it, 4.
    pub msaa: Option<Vec<Samples>>,
    /// Image size of renders and references.
    pub size: (u32, u32),
    /// Reference samples per pixel side.
    pub samples_per_side: u32,
    /// Timed frames per configuration (after `warmup`).
    pub frames: u32,
    /// Untimed frames first.
    pub warmup: u32,
    /// The metric on the charts' y axis.
    pub metric: Metric,
    /// The encoding renders and references are measured in.
    pub measure: Measure,
    /// How the references carry light: RGB, as the rasteriser, or spectra (then the chart shows what the RGB
    /// renderer's colour model costs besides its geometry and shading).
    pub colour: ColourModel,
    /// FLIP's viewing condition, pixels per degree.
    pub ppd: f64,
}

/// One configuration: how fast, how far from the truth.
#[derive(Debug, Clone, serde::Serialize)]
pub struct ChartPoint {
    /// `interpolation/reflection`.
    pub variant: String,
    /// The shapes' tessellation (`scene` for the scene's own).
    pub tessellation: String,
    /// Triangles drawn.
    pub triangles: u64,
    /// Samples per pixel (MSAA).
    pub samples: Samples,
    /// Median GPU time, ms.
    pub gpu_ms: f64,
    /// Errors against the reference of its own model.
    pub error: Metrics,
    /// Whether no other configuration is both faster and more accurate.
    pub frontier: bool,
    #[serde(skip)]
    variant_value: Variant,
}

/// A cheaper model against Cook-Torrance, both rendered exactly.
#[derive(Debug, Clone, serde::Serialize)]
pub struct ModelError {
    /// The cheaper model.
    pub reflection: String,
    /// With the scene's material as written.
    pub unmatched: Metrics,
    /// With the parameters matched to Cook-Torrance's.
    pub matched: Metrics,
}

/// A reference's 8-bit floor: its error against its own exact 8-bit encoding.
#[derive(Debug, Clone, serde::Serialize)]
pub struct Floor {
    /// The reflection model of the reference.
    pub reflection: String,
    /// [`quantisation_floor`] over the whole image.
    pub floor: Metrics,
}

/// The whole chart.
#[derive(Debug, Clone, serde::Serialize)]
pub struct ChartReport {
    /// `shadelab-chart/3` (2 added `samples`, 3 `measure`, `floors`, `revision` and `seconds`).
    pub schema: &'static str,
    /// The git revision shadelab was built from.
    pub revision: String,
    /// How long the sweep took, seconds.
    pub seconds: f64,
    /// The scene's name.
    pub scene: String,
    /// The device.
    pub device: String,
    /// Its driver.
    pub driver: String,
    /// Image size.
    pub size: (u32, u32),
    /// Reference samples per pixel.
    pub reference_samples: u32,
    /// How the references carried light.
    pub colour: ColourModel,
    /// Timed frames per configuration.
    pub frames: u32,
    /// The y-axis metric.
    pub metric: Metric,
    /// The encoding measured.
    pub measure: Measure,
    /// Each reference's 8-bit floor.
    pub floors: Vec<Floor>,
    /// Every configuration.
    pub points: Vec<ChartPoint>,
    /// Model error against Cook-Torrance.
    pub model_error: Vec<ModelError>,
}

/// The exact references of every reflection model of a scene, shared by `chart` and `auto`.
pub fn references(
    scene: &Scene,
    size: (u32, u32),
    samples_per_side: u32,
    colour: ColourModel,
) -> Vec<(Reflection, Reference)> {
    let renderer = ReferenceRenderer::new(scene);
    Reflection::ALL
        .iter()
        .map(|&reflection| {
            let request = ReferenceRequest {
                reflection,
                terms: Terms::ALL,
                width: size.0,
                height: size.1,
                samples_per_side,
                colour,
            };
            (reflection, renderer.render(&request))
        })
        .collect()
}

/// Runs the sweep on a context from `harness`.
pub fn run(harness: &Harness, options: &ChartOptions) -> anyhow::Result<ChartReport> {
    let start = std::time::Instant::now();
    let ctx = harness.context()?;
    let msaa = crate::gpu::render::sample_sweep(&ctx, crate::gpu::capture::LINEAR_FORMAT, options.msaa.as_deref())
        .map_err(anyhow::Error::msg)?;
    let total = options.tessellations.len() * msaa.len() * Variant::all().count();
    let bar = harness.progress_bar(total as u64, "configurations");
    bar.set_message("ray casting the references");
    let references = references(&options.scene, options.size, options.samples_per_side, options.colour);
    let measured: Vec<(Reflection, FloatImage)> =
        references.iter().map(|(r, reference)| (*r, options.measure.prepare(&reference.image).into_owned())).collect();
    let mut runner = Runner::new(&ctx)?;
    let mut points = Vec::new();
    for &t in &options.tessellations {
        let scene = options.scene.retessellated(t);
        let tessellation = t.map_or("scene".to_string(), |t| t.to_string());
        bar.set_message(format!("tessellation {tessellation}"));
        let triangles = scene.objects.iter().map(|o| o.mesh.triangle_count() as u64).sum();
        // Every variant at every sample count of this tessellation, timed round-robin.
        let configs: Vec<(Variant, Samples)> = msaa.iter().flat_map(|&s| Variant::all().map(move |v| (v, s))).collect();
        let settings: Vec<DrawSettings> = configs
            .iter()
            .map(|&(v, samples)| DrawSettings {
                samples,
                ..DrawSettings::shade(v, Terms::ALL, options.measure.target_format(samples))
            })
            .collect();
        runner.load(&scene)?;
        let timings = runner.measure_many(&scene, &settings, options.size, options.warmup, options.frames)?;
        let mut renderer = HeadlessRenderer::new(&ctx, scene.clone())?;
        for (&(variant, samples), timing) in configs.iter().zip(timings) {
            let request = RenderRequest { samples, ..RenderRequest::new(variant, options.size.0, options.size.1) };
            let image = renderer.render_float(&request)?;
            let reference = &measured.iter().find(|(r, _)| *r == variant.reflection).expect("every model").1;
            let error = Difference::seen_at(reference, &options.measure.prepare(&image), options.ppd)?.measure(None);
            let gpu_ms = super::bench::median_p95(&timing.gpu_ms).map_or(f64::NAN, |m| m.0);
            points.push(ChartPoint {
                variant: variant.to_string(),
                tessellation: tessellation.clone(),
                triangles,
                samples,
                gpu_ms,
                error,
                frontier: false,
                variant_value: variant,
            });
            bar.inc(1);
        }
    }
    bar.finish_and_clear();
    mark_frontier(&mut points, options.metric);
    let sweep = (options.size, options.samples_per_side, options.colour);
    let model_error = model_error(&options.scene, sweep, &references)?;
    let report = ChartReport {
        schema: "shadelab-chart/3",
        revision: env!("SHADELAB_GIT_REVISION").into(),
        seconds: start.elapsed().as_secs_f64(),
        scene: options.scene.name.clone(),
        device: ctx.info.name.clone(),
        driver: ctx.info.driver.clone(),
        size: options.size,
        reference_samples: options.samples_per_side * options.samples_per_side,
        colour: options.colour,
        frames: options.frames,
        metric: options.metric,
        measure: options.measure,
        floors: references
            .iter()
            .map(|(r, reference)| Floor {
                reflection: r.to_string(),
                floor: quantisation_floor(&reference.image, None),
            })
            .collect(),
        points,
        model_error,
    };
    Ok(report)
}

/// Marks the points no other point beats in both time and error.
fn mark_frontier(points: &mut [ChartPoint], metric: Metric) {
    let mut order: Vec<usize> = (0..points.len()).collect();
    order.sort_by(|&a, &b| {
        points[a]
            .gpu_ms
            .total_cmp(&points[b].gpu_ms)
            .then(points[a].error.get(metric).total_cmp(&points[b].error.get(metric)))
    });
    let mut best = f64::INFINITY;
    for i in order {
        let e = points[i].error.get(metric);
        if e < best {
            points[i].frontier = true;
            best = e;
        }
    }
}

/// Each cheaper model against Cook-Torrance, all rendered exactly: with the scene's own materials, and with
/// the materials matched to Cook-Torrance's roughness and Fresnel.
fn model_error(
    scene: &Scene,
    (size, samples_per_side, colour): ((u32, u32), u32, ColourModel),
    references: &[(Reflection, Reference)],
) -> anyhow::Result<Vec<ModelError>> {
    let truth = &references.iter().find(|(r, _)| *r == Reflection::CookTorrance).expect("every model").1;
    let mut out = Vec::new();
    for &(reflection, ref unmatched) in references.iter().filter(|(r, _)| *r != Reflection::CookTorrance) {
        let mut matched_scene = scene.clone();
        for o in &mut matched_scene.objects {
            o.material = matching::matched(reflection, &o.material);
        }
        let request =
            ReferenceRequest { reflection, terms: Terms::ALL, width: size.0, height: size.1, samples_per_side, colour };
        let matched = ReferenceRenderer::new(&matched_scene).render(&request);
        out.push(ModelError {
            reflection: reflection.to_string(),
            unmatched: Difference::new(&truth.image, &unmatched.image)?.measure(None),
            matched: Difference::new(&truth.image, &matched.image)?.measure(None),
        });
    }
    Ok(out)
}

impl ChartReport {
    /// The points as CSV.
    pub fn csv(&self) -> String {
        let mut out = String::from(
            "variant,tessellation,triangles,samples,gpu_ms,rmse,psnr,max_abs,p99,flip,flip_p99,frontier\n",
        );
        for p in &self.points {
            let e = &p.error;
            out += &format!(
                "{},{},{},{},{:.4},{:.6},{:.3},{:.6},{:.6},{:.6},{:.6},{}\n",
                p.variant,
                p.tessellation,
                p.triangles,
                p.samples,
                p.gpu_ms,
                e.rmse,
                e.psnr,
                e.max_abs,
                e.p99,
                e.flip,
                e.flip_tail,
                p.frontier
            );
        }
        out
    }

    /// The frontier and the model error as text.
    pub fn summary(&self) -> String {
        let mut out = format!(
            "Pareto frontier ({} of {} configurations; {} against the {}-sample {} reference of each model, \
             measured {}):\n",
            self.points.iter().filter(|p| p.frontier).count(),
            self.points.len(),
            self.metric,
            self.reference_samples,
            self.colour,
            self.measure.describe()
        );
        let mut frontier: Vec<&ChartPoint> = self.points.iter().filter(|p| p.frontier).collect();
        frontier.sort_by(|a, b| a.gpu_ms.total_cmp(&b.gpu_ms));
        out += &format!(
            "{:<28} {:>6} {:>10} {:>7} {:>9} {:>10} {:>10}\n",
            "variant", "tess", "triangles", "samples", "GPU ms", "FLIP", "RMSE"
        );
        for p in frontier {
            out += &format!(
                "{:<28} {:>6} {:>10} {:>7} {:>9.3} {:>10.5} {:>10.5}\n",
                p.variant, p.tessellation, p.triangles, p.samples, p.gpu_ms, p.error.flip, p.error.rmse
            );
        }
        out += "\n8-bit floor of each reference (against its own exact 8-bit encoding):";
        for f in &self.floors {
            out += &format!(" {} RMSE {:.5} FLIP {:.5};", f.reflection, f.floor.rmse, f.floor.flip);
        }
        out += "\n\nModel error against Cook-Torrance (both exact, float), scene material vs matched parameters:\n";
        out += &format!(
            "{:<14} {:>12} {:>12} {:>12} {:>12}\n",
            "model", "FLIP as is", "FLIP matched", "RMSE as is", "RMSE matched"
        );
        for m in &self.model_error {
            out += &format!(
                "{:<14} {:>12.5} {:>12.5} {:>12.5} {:>12.5}\n",
                m.reflection, m.unmatched.flip, m.matched.flip, m.unmatched.rmse, m.matched.rmse
            );
        }
        out
    }

    /// The run, the frontier, the floors and the model error as Markdown: `summary.md`, which docs/studies.md
    /// includes as it is (a test holds the two together).
    pub fn markdown(&self) -> String {
        let mut out = format!(
            "`shadelab chart` on the {} scene, {} × {}, {} on {}, revision {}, {} configurations in {:.0} s; \
             errors measured {} against the {}-sample reference of each model.\n\n",
            self.scene,
            self.size.0,
            self.size.1,
            self.device,
            self.driver,
            self.revision,
            self.points.len(),
            self.seconds,
            self.measure.describe(),
            self.reference_samples
        );
        out += "The Pareto frontier (no configuration is both faster and more accurate):\n\n";
        out +=
            "| variant | tessellation | triangles | samples | GPU ms | FLIP | RMSE |\n|---|---|---|---|---|---|---|\n";
        let mut frontier: Vec<&ChartPoint> = self.points.iter().filter(|p| p.frontier).collect();
        frontier.sort_by(|a, b| a.gpu_ms.total_cmp(&b.gpu_ms));
        for p in frontier {
            out += &format!(
                "| {} | {} | {} | {} | {:.2} | {:.4} | {:.4} |\n",
                p.variant, p.tessellation, p.triangles, p.samples, p.gpu_ms, p.error.flip, p.error.rmse
            );
        }
        out += "\nThe 8-bit floor of each reference (its float values against their own exact 8-bit encoding):\n\n";
        out += "| reference | RMSE | FLIP |\n|---|---|---|\n";
        for f in &self.floors {
            out += &format!("| {} | {:.5} | {:.4} |\n", f.reflection, f.floor.rmse, f.floor.flip);
        }
        out += "\nEach cheaper model against Cook-Torrance, both exact (float), with the scene's materials and with \
                parameters matched to Cook-Torrance's:\n\n";
        out += "| model | FLIP as written | FLIP matched | RMSE as written | RMSE matched |\n|---|---|---|---|---|\n";
        for m in &self.model_error {
            out += &format!(
                "| {} | {:.4} | {:.4} | {:.4} | {:.4} |\n",
                m.reflection, m.unmatched.flip, m.matched.flip, m.unmatched.rmse, m.matched.rmse
            );
        }
        out
    }

    /// Writes chart.json, chart.csv, summary.md, chart.svg/png (error vs time) and triangles.svg/png (error vs
    /// triangles).
    pub fn write(&self, dir: &Path) -> anyhow::Result<Vec<PathBuf>> {
        std::fs::create_dir_all(dir).with_context(|| format!("cannot create {}", dir.display()))?;
        let summary = dir.join("summary.md");
        crate::util::write_atomic(&summary, self.markdown().as_bytes())
            .with_context(|| format!("cannot write {}", summary.display()))?;
        let json = dir.join("chart.json");
        crate::util::write_atomic(&json, (serde_json::to_string_pretty(self)? + "\n").as_bytes())
            .with_context(|| format!("cannot write {}", json.display()))?;
        let csv = dir.join("chart.csv");
        crate::util::write_atomic(&csv, self.csv().as_bytes())
            .with_context(|| format!("cannot write {}", csv.display()))?;
        let y_label = format!("{} against the exact reference", self.metric);
        let plot_points = |x: &dyn Fn(&ChartPoint) -> f64| -> Vec<PlotPoint> {
            self.points
                .iter()
                .map(|p| PlotPoint {
                    x: x(p),
                    y: p.error.get(self.metric),
                    interpolation: p.variant_value.interpolation,
                    reflection: p.variant_value.reflection,
                    label: if p.samples.is_multisampled() {
                        format!("{} {} {}x", p.variant, p.tessellation, p.samples)
                    } else {
                        format!("{} {}", p.variant, p.tessellation)
                    },
                    frontier: p.frontier,
                    multisampled: p.samples.is_multisampled(),
                })
                .collect()
        };
        let time_points = plot_points(&|p| p.gpu_ms);
        let title = format!("{}: error vs GPU time ({}, {}x{})", self.scene, self.device, self.size.0, self.size.1);
        let spec = PlotSpec {
            title: &title,
            x_label: "GPU time per frame, ms (log)",
            y_label: &y_label,
            points: &time_points,
        };
        let mut written = vec![json, csv, summary];
        written.extend(plot::write(&spec, &dir.join("chart"), (1200, 800))?);
        let mut triangle_points = plot_points(&|p| p.triangles as f64);
        triangle_points.iter_mut().for_each(|p| p.frontier = false);
        let title = format!("{}: error vs triangle count", self.scene);
        let spec = PlotSpec { title: &title, x_label: "triangles (log)", y_label: &y_label, points: &triangle_points };
        written.extend(plot::write(&spec, &dir.join("triangles"), (1200, 800))?);
        Ok(written)
    }
}
