//! The command line: its schema ([`args`]), what each command does with it ([`commands`]), and the library calls
//! behind them. `main.rs` only sets up logging, parses and runs.

mod accuracy;
pub mod args;
mod commands;
mod stability;

pub use args::Cli;
pub use commands::run;

pub use accuracy::{
    AutoRequest, ChartRequest, CompareOptions, CompareOutcome, ReferenceOptions, auto, chart_options, compare,
    reference,
};

pub use stability::{gallery, stability};

use std::path::PathBuf;

use anyhow::Context as _;

use crate::bench::BenchOptions;
use crate::capture::{HeadlessRenderer, RenderRequest};
use crate::demo::DemoOptions;
use crate::image::ImageKind;
use crate::scene::{Scene, Shape, obj_export};
use crate::shading::{Build, InterpSpace, Interpolation, Output, Reflection, Terms, Variant};
use crate::util::check_writable;
use crate::vk::{Context, ContextOptions, DeviceSelector, Instance, PresentMode, kind_name};

/// Exit code for "no Vulkan device / loader": the user must install a driver.
pub const EXIT_NO_DEVICE: i32 = 2;

/// Options of `shadelab render`.
#[derive(Debug, Clone)]
pub struct RenderOptions {
    /// A built-in scene name.
    pub scene: String,
    /// Interpolation.
    pub interpolation: Interpolation,
    /// Reflection model.
    pub reflection: Reflection,
    /// Term mask.
    pub terms: Terms,
    /// Where varyings are interpolated linearly.
    pub space: InterpSpace,
    /// Width and height.
    pub size: (u32, u32),
    /// Samples per pixel; `None` takes the scene's `msaa` (1 unless it names one).
    pub msaa: Option<crate::vk::Samples>,
    /// Output `.png` (8-bit sRGB) or `.exr` (linear float); `None` derives `<scene>-<interp>-<reflect>.png`.
    pub out: Option<PathBuf>,
    /// Ordered dithering of the 8-bit output instead of exact rounding (PNG only).
    pub dither: bool,
    /// Device choice.
    pub device: DeviceSelector,
    /// Validation layer on or off.
    pub validation: bool,
}

/// The rule every command that uses Vulkan ends with: a message from the validation layer fails the run (exit 1),
/// whatever was written.
pub fn fail_on_validation_messages(messages: u32) -> anyhow::Result<()> {
    if messages > 0 {
        anyhow::bail!("the validation layer reported {messages} messages (see the log above)");
    }
    Ok(())
}

/// Parses `WIDTHxHEIGHT` with each side in 1..=16384.
pub fn parse_size(s: &str) -> Result<(u32, u32), String> {
    let bad = || format!("invalid size {s:?}: expected WIDTHxHEIGHT with each side from 1 to 16384, e.g. 800x600");
    let (w, h) = s.split_once(['x', 'X']).ok_or_else(bad)?;
    let w: u32 = w.trim().parse().map_err(|_| bad())?;
    let h: u32 = h.trim().parse().map_err(|_| bad())?;
    if !(1..=16384).contains(&w) || !(1..=16384).contains(&h) {
        return Err(bad());
    }
    Ok((w, h))
}

/// Where the pipeline cache lives: `$XDG_CACHE_HOME/shadelab` or `~/.cache/shadelab`.
pub fn default_pipeline_cache() -> Option<PathBuf> {
    let base = std::env::var_os("XDG_CACHE_HOME")
        .map(PathBuf::from)
        .or_else(|| std::env::var_os("HOME").map(|h| PathBuf::from(h).join(".cache")))?;
    Some(base.join("shadelab").join("pipeline-cache.bin"))
}

/// Renders a scene to a PNG or OpenEXR file and returns the path written.
pub fn render(options: &RenderOptions) -> anyhow::Result<PathBuf> {
    let scene = Scene::open(&options.scene)?;
    let variant = Variant::new(options.interpolation, options.reflection);
    let out = options.out.clone().unwrap_or_else(|| {
        let stem = crate::util::file_stem(&scene.name);
        PathBuf::from(format!("{stem}-{}-{}.png", options.interpolation, options.reflection))
    });
    check_writable(&out)?;
    let kind = ImageKind::of(&out)?;
    if options.dither && kind != ImageKind::Png {
        anyhow::bail!("--dither applies to 8-bit output: give --out a .png name, or drop --dither for an EXR");
    }
    let ctx = Context::new(&ContextOptions {
        validation: options.validation,
        device: options.device.clone(),
        pipeline_cache: default_pipeline_cache(),
        window: None,
    })?;
    let samples = options.msaa.unwrap_or(scene.msaa);
    let mut renderer = HeadlessRenderer::new(&ctx, scene)?;
    let request = RenderRequest {
        variant,
        terms: options.terms,
        output: Output::Shade,
        width: options.size.0,
        height: options.size.1,
        build: Build::Spec,
        samples,
        space: options.space,
    };
    match kind {
        ImageKind::Png if options.dither => renderer.render_float(&request)?.to_srgb8_dithered().write_png(&out)?,
        ImageKind::Png => renderer.render_srgb8(&request)?.write_png(&out)?,
        ImageKind::Exr => renderer.render_float(&request)?.write(&out)?,
    }
    let counts = ctx.message_counts();
    drop(renderer);
    drop(ctx);
    fail_on_validation_messages(counts.map_or(0, |c| c.total()))?;
    Ok(out)
}

/// With an OBJ model as `scene`, the scene made for it: printed on stderr when `save` is `None` (so the user can
/// edit from there), else checked as an output — writable, not one of the run's inputs (the model itself) and
/// none of `outputs`, the files the command itself writes — and returned, for [`save_scene`] to write once the
/// command succeeded: a run that fails writes nothing. `--save-scene` without an OBJ scene is an error.
pub fn scene_for_model(
    scene: Option<&str>,
    save: Option<&std::path::Path>,
    outputs: &[PathBuf],
) -> anyhow::Result<Option<(PathBuf, String)>> {
    let obj = scene.filter(|s| crate::scene::is_obj(std::path::Path::new(s)));
    match (obj, save) {
        (None, None) => Ok(None),
        (None, Some(_)) => anyhow::bail!("--save-scene needs an .obj model as --scene (a scene file is already one)"),
        (Some(obj), None) => {
            eprintln!("{}", Scene::source(obj)?.1);
            Ok(None)
        }
        (Some(obj), Some(path)) => {
            if path.extension().is_none_or(|e| !e.eq_ignore_ascii_case("toml")) {
                anyhow::bail!(
                    "--save-scene {} must end in .toml: it is a scene file (e.g. {})",
                    path.display(),
                    std::path::Path::new(obj).with_extension("toml").display()
                );
            }
            let (_, text) = Scene::source(obj)?;
            check_writable(path).with_context(|| format!("--save-scene {}", path.display()))?;
            if let Some(out) = outputs.iter().find(|o| crate::util::same_file(o, path)) {
                anyhow::bail!(
                    "--save-scene {} is also where this command writes {}: give the scene its own name (e.g. {})",
                    path.display(),
                    out.display(),
                    std::path::Path::new(obj).with_extension("toml").display()
                );
            }
            Ok(Some((path.to_path_buf(), text)))
        }
    }
}

/// Writes the scene [`scene_for_model`] returned.
pub fn save_scene((path, text): &(PathBuf, String)) -> anyhow::Result<()> {
    crate::util::write_atomic(path, text.as_bytes()).with_context(|| format!("cannot write {}", path.display()))?;
    eprintln!("wrote the scene to {}", path.display());
    Ok(())
}

/// Writes a procedural shape as an OBJ file and returns a one-line summary.
pub fn export_mesh(shape: Shape, tessellation: Option<u32>, out: &std::path::Path) -> anyhow::Result<String> {
    if let Some(t) = tessellation.filter(|&t| t == 0 || t > crate::scene::MAX_TESSELLATION) {
        anyhow::bail!("tessellation {t} must be 1 to {}", crate::scene::MAX_TESSELLATION);
    }
    check_writable(out)?;
    let t = tessellation.unwrap_or(shape.default_tessellation());
    shape.check_budget(t).map_err(anyhow::Error::msg)?;
    let mesh = shape.mesh(Some(t));
    let text = obj_export::to_obj(&mesh, shape.name(), &format!("shadelab {} tessellation {t}", shape.name()));
    crate::util::write_atomic(out, text.as_bytes()).with_context(|| format!("cannot write {}", out.display()))?;
    Ok(format!("{}: {} vertices, {} triangles", out.display(), mesh.vertices.len(), mesh.triangle_count()))
}

/// The demo's command-line choices, before files are read.
pub struct DemoRequest<'a> {
    /// Scene name or file.
    pub scene: &'a str,
    /// First view's variant.
    pub variant: Variant,
    /// Where the views interpolate at the start.
    pub space: InterpSpace,
    /// Split views.
    pub compare: Vec<Variant>,
    /// Presentation mode.
    pub present_mode: PresentMode,
    /// Window size.
    pub size: (u32, u32),
    /// Frames before exit.
    pub frames: Option<u64>,
    /// Last-frame screenshot.
    pub screenshot: Option<PathBuf>,
    /// Samples per pixel (`None`: the scene's `msaa`).
    pub msaa: Option<crate::vk::Samples>,
    /// Script file.
    pub script: Option<&'a std::path::Path>,
    /// Device choice.
    pub device: DeviceSelector,
    /// Validation layer.
    pub validation: bool,
    /// Per-view labels at the start.
    pub labels: bool,
    /// Lab panel at the start.
    pub panel: bool,
    /// Ordered dithering of the window's codes.
    pub dither: bool,
}

/// Reads the scene and script and checks the choices, so the window opens only for a valid request.
pub fn demo_options(r: DemoRequest<'_>) -> anyhow::Result<DemoOptions> {
    if r.compare.len() == 1 || r.compare.len() > 4 {
        anyhow::bail!("--compare takes 2 to 4 variants, got {}", r.compare.len());
    }
    if let Some(path) = &r.screenshot {
        check_writable(path)?;
    }
    let script = match r.script {
        Some(path) => {
            let text = crate::util::read_text_limited(path, crate::util::limits::SCRIPT, "demo script")
                .with_context(|| format!("cannot read script {}", path.display()))?;
            crate::demo::script::parse(path, &text).map_err(anyhow::Error::msg)?
        }
        None => Vec::new(),
    };
    let source = Scene::source(r.scene)?;
    let scene = crate::scene::parse_scene(&source.1, &source.0)?;
    Ok(DemoOptions {
        msaa: r.msaa.unwrap_or(scene.msaa),
        scene,
        source,
        variant: r.variant,
        space: r.space,
        compare: r.compare,
        present_mode: r.present_mode,
        size: [r.size.0, r.size.1],
        frames: r.frames,
        screenshot: r.screenshot,
        script,
        validation: r.validation,
        device: r.device,
        pipeline_cache: default_pipeline_cache(),
        labels: r.labels,
        panel: r.panel,
        dither: r.dither,
    })
}

/// The bench command's choices, before they are checked.
pub struct BenchRequest<'a> {
    /// Scene name or file.
    pub scene: &'a str,
    /// `all` or comma-separated variants.
    pub variants: &'a str,
    /// Build ways.
    pub builds: Vec<Build>,
    /// `scene` or numbers.
    pub tessellations: &'a [String],
    /// Image sizes.
    pub sizes: Vec<(u32, u32)>,
    /// Measured frames.
    pub frames: u32,
    /// Warm-up frames.
    pub warmup: u32,
    /// The small sweep.
    pub quick: bool,
    /// Which sections run.
    pub sections: Vec<crate::bench::Section>,
    /// Device choice.
    pub device: DeviceSelector,
    /// Validation layer.
    pub validation: bool,
    /// What the draws are timed into.
    pub target: crate::capture::TargetKind,
}

/// Checks the bench choices and reads the scene.
pub fn bench_options(r: BenchRequest<'_>) -> anyhow::Result<BenchOptions> {
    let mut variants = if r.variants == "all" {
        Variant::all().collect()
    } else {
        r.variants
            .split(',')
            .map(|v| v.trim().parse::<Variant>())
            .collect::<Result<Vec<_>, _>>()
            .map_err(anyhow::Error::msg)?
    };
    let tessellations = parse_tessellations(r.tessellations)?;
    if r.frames == 0 {
        anyhow::bail!("--frames must be at least 1");
    }
    if r.builds.is_empty() {
        anyhow::bail!("--builds names no build way; valid: spec, uber, separate, floor");
    }
    let (mut sizes, mut frames, mut warmup) = (r.sizes, r.frames, r.warmup);
    let mut capture_sizes = vec![(320, 240), (800, 600), (1920, 1080)];
    if r.quick {
        if r.variants == "all" {
            variants = vec![Variant::default(), Variant::new(Interpolation::Flat, Reflection::Lambert)];
        }
        sizes = vec![(160, 120)];
        (frames, warmup) = (3, 1);
        capture_sizes = vec![(160, 120)];
    }
    use crate::bench::Section;
    if r.sections.is_empty() {
        anyhow::bail!("--only names no section; valid: draw, creation, capture");
    }
    if !r.sections.contains(&Section::Capture) {
        capture_sizes.clear();
    }
    let draw = r.sections.contains(&Section::Draw);
    let scene = Scene::open(r.scene)?;
    check_tessellations(&scene, &tessellations)?;
    Ok(BenchOptions {
        scene,
        variants,
        builds: r.builds,
        tessellations,
        sizes,
        frames,
        warmup,
        creation: r.sections.contains(&Section::Creation),
        draw,
        capture_sizes,
        device: r.device,
        validation: r.validation,
        progress: std::io::IsTerminal::is_terminal(&std::io::stderr()),
        target: r.target,
    })
}

/// Fails, before any mesh is built, when a `--tess` value would make one of the scene's shapes larger than a mesh
/// may be ([`crate::scene::MAX_MESH_BYTES`]).
pub(crate) fn check_tessellations(scene: &Scene, tessellations: &[Option<u32>]) -> anyhow::Result<()> {
    for t in tessellations.iter().flatten() {
        for o in &scene.objects {
            if let Some((shape, _)) = o.shape {
                shape.check_budget(*t).map_err(|e| anyhow::anyhow!("--tess {t}: object {:?}: {e}", o.name))?;
            }
        }
    }
    Ok(())
}

/// Parses `--tess` values: `scene` (the scene's own) or a tessellation in 1..=MAX_TESSELLATION.
pub(crate) fn parse_tessellations(values: &[String]) -> anyhow::Result<Vec<Option<u32>>> {
    let max = crate::scene::MAX_TESSELLATION;
    values
        .iter()
        .map(|t| match t.trim() {
            "scene" => Ok(None),
            n => n
                .parse::<u32>()
                .ok()
                .filter(|t| (1..=max).contains(t))
                .map(Some)
                .ok_or_else(|| anyhow::anyhow!("tessellation {n:?} must be `scene` or 1 to {max}")),
        })
        .collect()
}

/// Lists the Vulkan devices, marking the one `auto` would choose.
pub fn devices() -> anyhow::Result<String> {
    let instance = Instance::new(false, &[])?;
    let devices = instance.physical_devices()?;
    if devices.is_empty() {
        return Err(crate::vk::Error::NoDevice.into());
    }
    let best =
        devices.iter().min_by_key(|(_, d)| (crate::vk::instance_kind_rank(d.kind), d.index)).map(|(_, d)| d.index);
    let mut text = String::new();
    for (_, d) in &devices {
        let mark = if Some(d.index) == best { " (default)" } else { "" };
        let (major, minor, patch) = (
            ash::vk::api_version_major(d.api_version),
            ash::vk::api_version_minor(d.api_version),
            ash::vk::api_version_patch(d.api_version),
        );
        text += &format!(
            "{}: {} [{}] Vulkan {major}.{minor}.{patch}, {}{mark}\n",
            d.index,
            d.name,
            kind_name(d.kind),
            d.driver
        );
    }
    Ok(text)
}

/// Whether an error means "no Vulkan available" (exit code [`EXIT_NO_DEVICE`]).
pub fn is_no_device(error: &anyhow::Error) -> bool {
    matches!(error.downcast_ref::<crate::vk::Error>(), Some(crate::vk::Error::NoDevice | crate::vk::Error::Loader(_)))
}
