//! The accuracy commands: `reference` (the exact CPU image of a scene) and `compare` (error metrics of two
//! image files, optionally per object and for interiors and silhouettes).

use std::path::PathBuf;

use anyhow::bail;

use crate::model::image::{ImageFile, ImageKind};
use crate::model::scene::Scene;
use crate::model::shading::{Reflection, Terms};
use crate::studies::chart::ChartOptions;
use crate::studies::harness::Harness;
use crate::studies::truth::{
    ColourModel, Comparison, Difference, Measure, Metric, Metrics, ReferenceRenderer, ReferenceRequest,
    quantisation_floor,
};
use crate::util::check_writable;

/// Options of `shadelab reference`.
#[derive(Debug, Clone)]
pub struct ReferenceOptions {
    /// Scene name or file.
    pub scene: String,
    /// Reflection model of objects without their own; `None` takes the scene's declared one.
    pub reflection: Option<Reflection>,
    /// Term mask.
    pub terms: Terms,
    /// Width and height.
    pub size: (u32, u32),
    /// Samples per pixel (a square number).
    pub samples: u32,
    /// RGB or spectral.
    pub colour: ColourModel,
    /// Output `.png` or `.exr`; `None` derives `<scene>-reference-<reflect>.png` (`-spectral.png`).
    pub out: Option<PathBuf>,
}

/// Renders the exact reference of a scene and returns the path written and the time it took.
pub fn reference(options: &ReferenceOptions) -> anyhow::Result<(PathBuf, std::time::Duration)> {
    let samples_per_side = ReferenceRequest::samples_per_side_of(options.samples).map_err(anyhow::Error::msg)?;
    let scene = Scene::open(&options.scene)?;
    let reflection = scene.reflection(options.reflection);
    let out = options.out.clone().unwrap_or_else(|| {
        let spectral = if options.colour == ColourModel::Spectral { "-spectral" } else { "" };
        PathBuf::from(format!("{}-reference-{reflection}{spectral}.png", crate::util::file_stem(&scene.name)))
    });
    check_writable(&out)?;
    ImageKind::of(&out)?;
    let start = std::time::Instant::now();
    let renderer = ReferenceRenderer::new(&scene);
    let request = ReferenceRequest {
        reflection,
        terms: options.terms,
        width: options.size.0,
        height: options.size.1,
        samples_per_side,
        colour: options.colour,
    };
    let size = (request.width, request.height);
    crate::util::memory::check_host_size("reference", size, ReferenceRenderer::memory(&request))
        .map_err(anyhow::Error::msg)?;
    // The cost up front, then rows as they finish with the time left (a thousand samples a pixel takes minutes).
    let rays = u64::from(options.size.0) * u64::from(options.size.1) * u64::from(samples_per_side).pow(2);
    let visible = std::io::IsTerminal::is_terminal(&std::io::stderr());
    if samples_per_side > 1 || visible {
        eprintln!(
            "ray casting {}x{} at {} samples a pixel: {:.1} million rays on {} threads, about {:.0} s",
            options.size.0,
            options.size.1,
            samples_per_side.pow(2),
            rays as f64 / 1e6,
            rayon::current_num_threads(),
            renderer.estimate_seconds(&request, 0.25).ceil()
        );
    }
    let bar = crate::util::progress_bar(u64::from(options.size.1), "rows", visible);
    let reference = renderer.render_reporting(&request, &|| bar.inc(1));
    bar.finish_and_clear();
    let took = start.elapsed();
    reference.image.write(&out)?;
    Ok((out, took))
}

/// Options of `shadelab compare`.
#[derive(Debug, Clone)]
pub struct CompareOptions {
    /// The reference image.
    pub reference: PathBuf,
    /// The image under test.
    pub test: PathBuf,
    /// Where to write the FLIP error map (PNG).
    pub map: Option<PathBuf>,
    /// A scene whose geometry says which object each pixel shows (its camera at the images' size).
    pub scene: Option<String>,
    /// Only these objects (by name) in the per-object rows.
    pub objects: Vec<String>,
    /// Fail when the whole image's FLIP mean is above this.
    pub max_flip: Option<f64>,
    /// Fail when the whole image's RMSE is above this.
    pub max_rmse: Option<f64>,
    /// The encoding measured (`None`: srgb8 when either file is a PNG, else float).
    pub measure: Option<Measure>,
    /// Print JSON instead of a table.
    pub json: bool,
    /// FLIP's viewing condition, pixels per degree.
    pub ppd: f64,
}

/// `compare`'s JSON: the comparison with the encoding it measured and the reference's 8-bit floor.
#[derive(serde::Serialize)]
struct CompareReport<'a> {
    measure: Measure,
    floor: Metrics,
    /// CIEDE2000 of the displayed colours over the whole image: mean and largest.
    delta_e: DeltaE,
    #[serde(flatten)]
    comparison: &'a Comparison,
}

/// CIEDE2000 over an image.
#[derive(serde::Serialize)]
struct DeltaE {
    mean: f64,
    max: f64,
}

/// What `compare` found.
#[derive(Debug, Clone)]
pub struct CompareOutcome {
    /// The report: a table, or JSON.
    pub text: String,
    /// When a `--max-*` bound is exceeded, which and by what.
    pub exceeded: Option<String>,
    /// What the user should know about how the images were compared (for standard error).
    pub warnings: Vec<String>,
}

/// Compares two image files. NaN or infinite pixels in either are an error: no bound can pass them.
pub fn compare(options: &CompareOptions) -> anyhow::Result<CompareOutcome> {
    for (name, bound) in [("--max-flip", options.max_flip), ("--max-rmse", options.max_rmse)] {
        if let Some(b) = bound.filter(|b| !b.is_finite() || *b < 0.0) {
            bail!("{name} {b} must be a finite number ≥ 0");
        }
    }
    // Both sizes from the headers first: a mismatch or a size past the limits is found before any pixel is decoded.
    let (reference, test) = (ImageFile::open(&options.reference)?, ImageFile::open(&options.test)?);
    let (a, b) = (reference.size, test.size);
    if a != b {
        bail!(
            "the images differ in size: {} is {}x{}, {} is {}x{} — render both at the same --size",
            options.reference.display(),
            a.0,
            a.1,
            options.test.display(),
            b.0,
            b.1
        );
    }
    // After the inputs were opened, so that a map onto one of them is refused here, before any work.
    if let Some(map) = &options.map {
        if ImageKind::of(map)? != ImageKind::Png {
            bail!("--map {} must end in .png", map.display());
        }
        check_writable(map)?;
    }
    let (reference, test) = (reference.decode()?, test.decode()?);
    for (path, image) in [(&options.reference, &reference), (&options.test, &test)] {
        if let Some((count, (x, y))) = image.non_finite() {
            bail!(
                "{} has {count} of {} pixels with a NaN or infinite channel (the first at x = {x}, y = {y}): \
                 no error bound can pass such an image — find what made them (`shadelab stability` sweeps the \
                 shaders' failure cases)",
                path.display(),
                image.pixels.len()
            );
        }
    }
    let mut warnings = Vec::new();
    let (reference_kind, test_kind) = (ImageKind::of(&options.reference)?, ImageKind::of(&options.test)?);
    let any_png = reference_kind == ImageKind::Png || test_kind == ImageKind::Png;
    let measure = options.measure.unwrap_or(if any_png { Measure::Srgb8 } else { Measure::Float });
    if reference_kind != test_kind {
        let (png, exr) = if reference_kind == ImageKind::Png {
            (&options.reference, &options.test)
        } else {
            (&options.test, &options.reference)
        };
        let how = match measure {
            Measure::Srgb8 => "the EXR is encoded to exact 8-bit sRGB first, so only what a display shows differs",
            Measure::Float => {
                "the PNG's codes are decoded to linear light, so its 8-bit rounding and its clipping at 1 count \
                 as error (the floor below)"
            }
        };
        warnings.push(format!(
            "comparing an 8-bit sRGB PNG ({}) with a linear float EXR ({}), measured {measure}: {how}",
            png.display(),
            exr.display()
        ));
    }
    let floor = quantisation_floor(&reference, None);
    if measure == Measure::Float && test_kind == ImageKind::Png {
        for (name, bound, least) in
            [("--max-flip", options.max_flip, floor.flip), ("--max-rmse", options.max_rmse, floor.rmse)]
        {
            if let Some(b) = bound.filter(|b| *b < least) {
                warnings.push(format!(
                    "{name} {b} is below the 8-bit floor {least:.6}: no 8-bit image can get that close to this float \
                     reference (measure srgb8, or compare against an EXR of the test)"
                ));
            }
        }
    }
    let (reference8, test8) = (measure.prepare(&reference), measure.prepare(&test));
    let difference = Difference::seen_at(&reference8, &test8, options.ppd)
        .map_err(|e| anyhow::anyhow!("{} vs {}: {e}", options.reference.display(), options.test.display()))?;
    let scene = options.scene.as_deref().map(Scene::open).transpose()?;
    let names: Vec<String> = scene.iter().flat_map(|s| s.objects.iter().map(|o| o.name.clone())).collect();
    for wanted in &options.objects {
        if scene.is_none() {
            bail!("--object needs --scene: the scene's geometry says which pixels show which object");
        }
        if !names.contains(wanted) {
            bail!("the scene has no object {wanted:?}; its objects: {}", names.join(", "));
        }
    }
    let map = scene.as_ref().map(|s| ReferenceRenderer::new(s).object_map(reference.width, reference.height));
    let keep = |o: usize| options.objects.is_empty() || options.objects.contains(&names[o]);
    let comparison = Comparison::new(&difference, map.as_ref().map(|m| (m, names.as_slice())), &keep);
    if let Some(path) = &options.map {
        difference.flip_map_png().write_png(path)?;
    }
    // Colour difference as seen: of the displayed colours, whatever the measure (a colour model's error shows here).
    let (mean, max) = crate::studies::truth::delta_e::image_delta_e(&reference, &test, &|_| true).unwrap_or_default();
    let delta_e = DeltaE { mean, max };
    let text = if options.json {
        serde_json::to_string_pretty(&CompareReport { measure, floor, delta_e, comparison: &comparison })? + "\n"
    } else {
        format!(
            "measured: {}\n{}8-bit floor (the reference against its own exact 8-bit encoding): RMSE {:.6}, FLIP {:.6}\n\
             colour difference (CIEDE2000 of the displayed colours, whole image): mean {mean:.3}, max {max:.3}\n",
            measure.describe(),
            comparison.table(),
            floor.rmse,
            floor.flip
        )
    };
    // The bounds hold for the whole image and, with --scene, for each object over its own pixels: the mean of a
    // view is diluted by the background, so a small object's fault would pass it.
    let regions = std::iter::once(("the image".to_string(), &comparison.all)).chain(
        comparison.objects.iter().filter(|o| o.all.pixels > 0).map(|o| (format!("object {:?}", o.name), &o.all)),
    );
    let mut exceeded = None;
    for (region, m) in regions {
        let over = match (options.max_flip, options.max_rmse) {
            (Some(b), _) if m.flip > b => Some(format!("FLIP mean {:.6} of {region} is above --max-flip {b}", m.flip)),
            (_, Some(b)) if m.rmse > b => Some(format!("RMSE {:.6} of {region} is above --max-rmse {b}", m.rmse)),
            _ => None,
        };
        if over.is_some() {
            exceeded = over;
            break;
        }
    }
    Ok(CompareOutcome { text, exceeded, warnings })
}

/// The chart command's choices, before they are checked.
pub struct ChartRequest<'a> {
    /// Scene name or file.
    pub scene: &'a str,
    /// `scene` or numbers.
    pub tessellations: &'a [String],
    /// Image size.
    pub size: (u32, u32),
    /// Reference samples per pixel.
    pub samples: u32,
    /// MSAA sample counts to sweep (`None`: 1 and 4 where offered).
    pub msaa: Option<Vec<crate::model::Samples>>,
    /// Timed frames.
    pub frames: u32,
    /// The y-axis metric.
    pub metric: Metric,
    /// The encoding measured.
    pub measure: Measure,
    /// The small sweep.
    pub quick: bool,
    /// RGB or spectral references.
    pub colour: ColourModel,
    /// FLIP's viewing condition, pixels per degree.
    pub ppd: f64,
}

/// Checks the chart choices and reads the scene.
pub fn chart_options(r: ChartRequest<'_>) -> anyhow::Result<ChartOptions> {
    let mut tessellations = super::tessellation::parse(r.tessellations)?;
    let mut samples_per_side = ReferenceRequest::samples_per_side_of(r.samples).map_err(anyhow::Error::msg)?;
    if r.frames == 0 {
        bail!("--frames must be at least 1");
    }
    let (mut size, mut frames, mut warmup) = (r.size, r.frames, 3);
    if r.quick {
        tessellations = vec![Some(8), Some(32), Some(128)];
        size = (320, 240);
        samples_per_side = samples_per_side.min(4);
        (frames, warmup) = (3, 1);
    }
    let scene = Scene::open(r.scene)?;
    super::tessellation::check(&scene, &tessellations)?;
    Ok(ChartOptions {
        scene,
        tessellations,
        msaa: r.msaa,
        size,
        samples_per_side,
        frames,
        warmup,
        metric: r.metric,
        measure: r.measure,
        colour: r.colour,
        ppd: r.ppd,
    })
}

/// The auto command's choices.
pub struct AutoRequest<'a> {
    /// Scene name or file.
    pub scene: &'a str,
    /// Largest error per object.
    pub tolerance: f64,
    /// Error measure.
    pub metric: Metric,
    /// The encoding measured.
    pub measure: Measure,
    /// How an object's error is averaged.
    pub weight: crate::studies::truth::bound::Weight,
    /// FLIP's viewing condition, pixels per degree.
    pub ppd: f64,
    /// Reflection model of objects that declare none; `None` takes the scene's declared one.
    pub reflection: Option<Reflection>,
    /// Image size.
    pub size: (u32, u32),
    /// Reference samples per pixel.
    pub samples: u32,
    /// MSAA sample counts to plan for (`None`: by the reference's sampling).
    pub msaa: Option<Vec<crate::model::Samples>>,
    /// Timed frames per candidate.
    pub frames: u32,
    /// Where to write the plan as a scene file.
    pub out: Option<PathBuf>,
    /// RGB or spectral reference.
    pub colour: ColourModel,
}

/// Plans a scene and writes the plan (when `out` names a file); returns the plan and the file written.
pub fn auto(harness: &Harness, r: AutoRequest<'_>) -> anyhow::Result<(crate::studies::auto::Plan, Option<PathBuf>)> {
    if !(r.tolerance.is_finite() && r.tolerance > 0.0) {
        bail!("--tolerance {} must be a number above 0 (e.g. 0.02 for FLIP, 0.01 for RMSE)", r.tolerance);
    }
    if r.frames == 0 {
        bail!("--frames must be at least 1");
    }
    let samples_per_side = ReferenceRequest::samples_per_side_of(r.samples).map_err(anyhow::Error::msg)?;
    if let Some(out) = &r.out {
        if out.extension().is_none_or(|e| e != "toml") {
            bail!("--out {} must end in .toml (the plan is a scene file)", out.display());
        }
        check_writable(out)?;
        check_writable(&out.with_extension("md"))?;
    }
    let (path, text) = Scene::source(r.scene)?;
    if let Some(out) = r.out.as_ref().filter(|out| crate::util::same_file(out, &path)) {
        bail!("--out {} is the scene being planned: give the plan another name", out.display());
    }
    let scene = Scene::open(r.scene)?;
    let reflection = scene.reflection(r.reflection);
    let options = crate::studies::auto::AutoOptions {
        scene,
        tolerance: r.tolerance,
        metric: r.metric,
        measure: r.measure,
        weight: r.weight,
        ppd: r.ppd,
        reflection,
        size: r.size,
        samples_per_side,
        msaa: r.msaa,
        frames: r.frames,
        colour: r.colour,
    };
    harness.run(|h| {
        let plan = crate::studies::auto::run(h, &options)?;
        let written = match &r.out {
            Some(out) => {
                let dir = path.parent().map(std::path::Path::to_path_buf).unwrap_or_default();
                let file = plan.apply_to_scene_file(&text, &dir)?;
                crate::util::write_atomic(out, file.as_bytes())
                    .map_err(|e| anyhow::anyhow!("cannot write {}: {e}", out.display()))?;
                let report = out.with_extension("md");
                crate::util::write_atomic(&report, plan.markdown().as_bytes())
                    .map_err(|e| anyhow::anyhow!("cannot write {}: {e}", report.display()))?;
                Some(out.clone())
            }
            None => None,
        };
        Ok((plan, written))
    })
}
