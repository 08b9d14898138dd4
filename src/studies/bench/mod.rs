//! `shadelab bench`: GPU timing of the forward pass over variants, build ways, tessellations and sizes, with
//! pipeline statistics, pipeline-creation and capture costs, written as a table, CSV and JSON.
//!
//! On lavapipe timestamps are CPU wall-clock time (the "GPU" is the CPU), a timestamp anywhere but
//! TOP_OF_PIPE flushes the work recorded before it (the end timestamp is written last, so it only ends the
//! frame), and fragment-shader invocations are counted per 4 × 4 block rather than per pixel.

pub mod load;
pub mod report;
mod runner;
mod stats;

use std::path::{Path, PathBuf};
use std::time::{Instant, SystemTime};

use anyhow::Context as _;

use super::harness::Harness;
use crate::gpu::capture::{HeadlessRenderer, RenderRequest};
use crate::gpu::render::DrawSettings;
use crate::gpu::vk::Context;
use crate::model::scene::Scene;
use crate::model::shading::{Build, Encode, Output, Terms, Variant};
use report::{CaptureRow, Creation, Meta, Report, Row, SCHEMA, ratios};
pub use runner::{Runner, Sample};
pub use stats::median_p95;

/// What to sweep.
#[derive(Debug, Clone)]
pub struct BenchOptions {
    /// The scene (its procedural shapes are re-tessellated per `tessellations`).
    pub scene: Scene,
    /// Variants to time.
    pub variants: Vec<Variant>,
    /// Build ways to time; the floor is timed once per tessellation and size when listed.
    pub builds: Vec<Build>,
    /// `None` = the scene's own tessellation, `Some(t)` = every shape at t.
    pub tessellations: Vec<Option<u32>>,
    /// Image sizes.
    pub sizes: Vec<(u32, u32)>,
    /// Frames measured per configuration.
    pub frames: u32,
    /// Frames rendered first, unmeasured.
    pub warmup: u32,
    /// Run the timed sweep of draws.
    pub draw: bool,
    /// Measure pipeline creation (cold and warm cache).
    pub creation: bool,
    /// Sizes for the capture-cost measurement (empty: skip).
    pub capture_sizes: Vec<(u32, u32)>,
    /// What the draws are timed into: the 8-bit target a PNG is drawn into, or the float target.
    pub target: crate::gpu::capture::TargetKind,
    /// Who makes the 8-bit target's codes, each timed (round-robin with the rest): exactly, or the driver's
    /// sRGB attachment. The float target takes no encode (one).
    pub encodes: Vec<Encode>,
    /// The model file whose opening is timed (`--only load`), and how many times.
    pub load: Option<(PathBuf, u32)>,
}

/// The parts of a bench run (`--only`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum Section {
    /// The timed sweep of draws.
    Draw,
    /// Pipeline creation with a cold and a warm cache.
    Creation,
    /// Frames per second with readback and PNG encoding.
    Capture,
    /// Opening a model file (`--scene model`) against parsing it with its format's crate.
    Load,
}

fn triangles(scene: &Scene) -> u64 {
    scene.objects.iter().map(|o| o.mesh.triangle_count() as u64).sum()
}

/// Runs the sweep and returns the report; each section opens its own context from `harness`.
pub fn run(harness: &Harness, options: &BenchOptions) -> anyhow::Result<Report> {
    let ctx = harness.context()?;
    let started = Instant::now();
    let mut runner = Runner::new(&ctx)?;
    let meta = meta(&ctx, options, runner.has_timestamps());
    let total = if options.draw { options.tessellations.len() * options.sizes.len() } else { 0 };
    let bar = harness.progress_bar(total as u64, "places");
    let mut rows = Vec::new();
    for &t in options.tessellations.iter().filter(|_| options.draw) {
        let scene = options.scene.retessellated(t);
        runner.load(&scene)?;
        let tess = t.map_or("scene".to_string(), |t| t.to_string());
        for &size in &options.sizes {
            // Every configuration of this place, measured round-robin.
            let mut configs: Vec<(String, Build, Variant, Encode)> = Vec::new();
            for &encode in &options.encodes {
                if options.builds.contains(&Build::Floor) {
                    configs.push(("-".into(), Build::Floor, Variant::default(), encode));
                }
                for &variant in &options.variants {
                    for &build in options.builds.iter().filter(|b| **b != Build::Floor) {
                        if runs(&ctx, build, variant) {
                            configs.push((variant.to_string(), build, variant, encode));
                        }
                    }
                }
            }
            let settings: Vec<DrawSettings> = configs
                .iter()
                .map(|&(_, build, variant, encode)| {
                    let format = options.target.format(crate::model::Samples::ONE, encode);
                    DrawSettings { build, encode, ..DrawSettings::shade(variant, Terms::ALL, format) }
                })
                .collect();
            bar.set_message(format!("tess {tess} {}x{}", size.0, size.1));
            let samples = runner.measure_many(&scene, &settings, size, options.warmup, options.frames)?;
            for ((label, build, _, encode), sample) in configs.into_iter().zip(&samples) {
                rows.push(row(sample, (label, build, encode), &tess, size, triangles(&scene)));
            }
            bar.inc(1);
        }
    }
    bar.finish_and_clear();
    drop(runner);
    drop(ctx);
    let creation = if options.creation { Some(creation(harness, options)?) } else { None };
    let capture = capture(harness, options)?;
    let load = match &options.load {
        Some((path, repeats)) => Some(load::measure(harness, path, (800, 600), *repeats)?),
        None => None,
    };
    log::info!("bench took {:.1} s", started.elapsed().as_secs_f64());
    let ratios = ratios(&rows);
    let report = Report { schema: SCHEMA.into(), meta, rows, ratios, creation, capture, load };
    Ok(report)
}

/// Whether `build` of `variant` is a configuration of its own on this device: `pulled` differs from `spec`
/// only for flat interpolation; a device without geometry shaders has no uber pipeline and no separate flat
/// modules (both have a geometry stage), and its `spec` flat is the pulled path.
fn runs(ctx: &crate::gpu::vk::Context, build: Build, variant: Variant) -> bool {
    let flat = variant.interpolation == crate::model::shading::Interpolation::Flat;
    match build {
        Build::Pulled => flat && ctx.geometry_shader,
        Build::Uber => ctx.geometry_shader,
        Build::Separate => ctx.geometry_shader || !flat,
        Build::Spec | Build::Floor => true,
    }
}

fn row(
    sample: &Sample,
    (variant, build, encode): (String, Build, Encode),
    tess: &str,
    size: (u32, u32),
    triangles: u64,
) -> Row {
    let times = if sample.gpu_ms.is_empty() { &sample.wall_ms } else { &sample.gpu_ms };
    let (gpu_median_ms, gpu_p95_ms) = median_p95(times).unwrap_or((f64::NAN, f64::NAN));
    let (cpu_median_ms, cpu_p95_ms) = median_p95(&sample.cpu_ms).unwrap_or((f64::NAN, f64::NAN));
    Row {
        variant,
        build: build.name().into(),
        encode,
        tessellation: tess.into(),
        width: size.0,
        height: size.1,
        triangles,
        gpu_median_ms,
        gpu_p95_ms,
        cpu_median_ms,
        cpu_p95_ms,
        stats: sample.stats,
    }
}

fn meta(ctx: &Context, options: &BenchOptions, timestamps: bool) -> Meta {
    let v = ctx.properties.api_version;
    let cpu = std::fs::read_to_string("/proc/cpuinfo")
        .ok()
        .and_then(|t| {
            t.lines()
                .find(|l| l.starts_with("model name"))
                .and_then(|l| l.split_once(':'))
                .map(|(_, m)| m.trim().to_string())
        })
        .unwrap_or_else(|| std::env::consts::ARCH.to_string());
    Meta {
        shadelab: env!("CARGO_PKG_VERSION").into(),
        git_revision: env!("SHADELAB_GIT_REVISION").into(),
        device: ctx.info.name.clone(),
        driver: ctx.info.driver.clone(),
        vulkan: format!(
            "{}.{}.{}",
            ash::vk::api_version_major(v),
            ash::vk::api_version_minor(v),
            ash::vk::api_version_patch(v)
        ),
        cpu,
        lp_num_threads: std::env::var("LP_NUM_THREADS").ok(),
        scene: options.scene.name.clone(),
        frames: options.frames,
        warmup: options.warmup,
        timestamps,
        started_unix: SystemTime::now().duration_since(SystemTime::UNIX_EPOCH).map_or(0, |d| d.as_secs()),
        target: Some(options.target),
        encodes: options.encodes.clone(),
    }
}

/// Builds every variant's spec pipeline with an empty cache, saves the cache, then builds them again in a new
/// context that loads it.
fn creation(harness: &Harness, options: &BenchOptions) -> anyhow::Result<Creation> {
    let path = std::env::temp_dir().join(format!("shadelab-bench-cache-{}.bin", std::process::id()));
    let _ = std::fs::remove_file(&path);
    let build = |path: &Path| -> anyhow::Result<(f64, usize)> {
        let ctx = harness.context_with_cache(Some(path.to_path_buf()))?;
        let mut pass = crate::gpu::render::ForwardPass::new(&ctx)?;
        let format = options.target.format(crate::model::Samples::ONE, Encode::Exact);
        pass.prepare_all(&options.scene, &DrawSettings::shade(Variant::default(), Terms::ALL, format))?;
        let (ms, pipelines) = (pass.creation_time().as_secs_f64() * 1e3, pass.pipeline_count());
        drop(pass);
        drop(ctx);
        Ok((ms, pipelines))
    };
    let (cold_ms, pipelines) = build(&path)?;
    let cache_bytes = std::fs::metadata(&path).map_or(0, |m| m.len());
    let (warm_ms, _) = build(&path)?;
    let _ = std::fs::remove_file(&path);
    let creation = Creation { pipelines, cold_ms, warm_ms, warm_over_cold: warm_ms / cold_ms, cache_bytes };
    Ok(creation)
}

/// Frames per second of rendering alone, with readback, and with PNG encoding too.
fn capture(harness: &Harness, options: &BenchOptions) -> anyhow::Result<Vec<CaptureRow>> {
    if options.capture_sizes.is_empty() {
        return Ok(Vec::new());
    }
    let ctx = harness.context()?;
    let mut runner = Runner::new(&ctx)?;
    runner.load(&options.scene)?;
    let mut renderer = HeadlessRenderer::new(&ctx, options.scene.clone())?;
    let frames = options.frames.max(1);
    let mut rows = Vec::new();
    for &size in &options.capture_sizes {
        let settings = DrawSettings::shade(Variant::default(), Terms::ALL, crate::gpu::capture::SRGB8_FORMAT);
        let render = runner.measure(&options.scene, &settings, size, options.warmup, frames)?;
        let render_ms = median_p95(&render.wall_ms).map_or(f64::NAN, |m| m.0);
        let request = RenderRequest { output: Output::Shade, ..RenderRequest::new(Variant::default(), size.0, size.1) };
        renderer.render_srgb8(&request)?;
        let (mut readback, mut png) = (Vec::new(), Vec::new());
        for _ in 0..frames {
            let start = Instant::now();
            let image = renderer.render_srgb8(&request)?;
            readback.push(start.elapsed().as_secs_f64() * 1e3);
            image.encode_png().context("PNG encoding failed")?;
            png.push(start.elapsed().as_secs_f64() * 1e3);
        }
        let readback_ms = median_p95(&readback).map_or(f64::NAN, |m| m.0);
        let png_ms = median_p95(&png).map_or(f64::NAN, |m| m.0);
        rows.push(CaptureRow {
            width: size.0,
            height: size.1,
            render_fps: 1e3 / render_ms,
            readback_fps: 1e3 / readback_ms,
            png_fps: 1e3 / png_ms,
            readback_share: ((readback_ms - render_ms) / readback_ms).max(0.0),
        });
    }
    Ok(rows)
}

/// The names of the files [`write`] writes into its folder: the report as JSON, CSV and Markdown.
pub const FILES: [&str; 3] = ["bench.json", "bench.csv", "bench.md"];

/// Writes [`FILES`] into `dir` (atomically) and returns their paths.
pub fn write(report: &Report, dir: &Path) -> anyhow::Result<[PathBuf; 3]> {
    std::fs::create_dir_all(dir).with_context(|| format!("cannot create {}", dir.display()))?;
    let [json, csv, markdown] = FILES.map(|name| dir.join(name));
    let text = serde_json::to_string_pretty(report).context("cannot serialise the report")?;
    crate::util::write_atomic(&json, text.as_bytes()).with_context(|| format!("cannot write {}", json.display()))?;
    crate::util::write_atomic(&csv, report.csv().as_bytes())
        .with_context(|| format!("cannot write {}", csv.display()))?;
    crate::util::write_atomic(&markdown, report.markdown().as_bytes())
        .with_context(|| format!("cannot write {}", markdown.display()))?;
    Ok([json, csv, markdown])
}

/// Reads a report written by an earlier run.
pub fn read(path: &Path) -> anyhow::Result<Report> {
    let text = crate::util::read_text_limited(path, crate::util::limits::BENCH_REPORT, "bench report")
        .with_context(|| format!("cannot read baseline {}", path.display()))?;
    let report: Report =
        serde_json::from_str(&text).with_context(|| format!("{} is not a shadelab bench report", path.display()))?;
    if report.schema != SCHEMA {
        anyhow::bail!("{} has schema {:?}; this shadelab reads {SCHEMA:?}", path.display(), report.schema);
    }
    // A ratio against a time that is not a positive number would print as inf, NaN or a negative factor.
    if let Some(r) = report.rows.iter().find(|r| !(r.gpu_median_ms.is_finite() && r.gpu_median_ms > 0.0)) {
        anyhow::bail!(
            "{}: the row {} {} at {}x{} has median GPU time {} ms; a baseline's times must be positive numbers              (was the file edited? run the baseline again)",
            path.display(),
            r.variant,
            r.build,
            r.width,
            r.height,
            r.gpu_median_ms
        );
    }
    Ok(report)
}
