//! The `shadelab` command line: argument parsing only; the work is in `shadelab::cli`.

use std::path::PathBuf;
use std::process::ExitCode;

use clap::{Args, Parser, Subcommand};
use shadelab::cli::{self, RenderOptions};
use shadelab::scene::Shape;
use shadelab::shading::{Build, InterpSpace, Interpolation, Reflection, Terms, Variant};
use shadelab::vk::{DeviceSelector, PresentMode};

/// See and measure the classic illumination models side by side.
#[derive(Parser)]
#[command(version, about, args_conflicts_with_subcommands = true)]
struct Cli {
    #[command(subcommand)]
    command: Option<Command>,
    /// Without a command, `shadelab` renders: `shadelab --reflect phong` is `shadelab render --reflect phong`.
    #[command(flatten)]
    render: RenderArgs,
    /// Vulkan device: an index or part of a name from `shadelab devices` (default: the best by type).
    #[arg(long, global = true, default_value = "auto")]
    device: DeviceSelector,
    /// Turn the Khronos validation layer on (default in debug builds) or off.
    #[arg(long, global = true, value_name = "on|off")]
    validation: Option<OnOff>,
    /// With an .obj as --scene: write the scene made for it to FILE (else it is printed on stderr).
    #[arg(long, global = true, value_name = "FILE")]
    save_scene: Option<PathBuf>,
}

#[derive(Subcommand)]
enum Command {
    /// Render a scene headlessly to a PNG (the default command).
    Render(RenderArgs),
    /// Open a window: switch models live, compare variants side by side (keys: see --help-keys).
    Demo(DemoArgs),
    /// Time the variants, build ways, tessellations and sizes; write a table, CSV and JSON.
    Bench(BenchArgs),
    /// Render the exact reference of a scene on the CPU (ray cast, f64 equations) to a PNG or OpenEXR file.
    Reference(ReferenceArgs),
    /// Error metrics of two images (RMSE, PSNR, max, p99, FLIP), per object with --scene.
    Compare(CompareArgs),
    /// Chart speed against accuracy: every variant and tessellation timed and measured against the exact reference.
    Chart(ChartArgs),
    /// Where each method fails: NaN sweep, highlight loss and crawl, energy, screen-space interpolation (a report).
    Stability(StabilityArgs),
    /// Regenerate every figure of the lecture as PNGs with an index.html.
    Gallery {
        /// Folder for the PNGs, index.html and README.md.
        #[arg(long, default_value = "gallery")]
        out: PathBuf,
    },
    /// Pick each object's cheapest variant whose error stays within a tolerance; write the plan as a scene file.
    Auto(AutoArgs),
    /// List the Vulkan devices.
    Devices,
    /// Write a procedural shape as an OBJ file (how assets/meshes is made).
    ExportMesh {
        /// sphere, plane, cube, torus or cylinder.
        #[arg(value_parser = parse::<Shape>)]
        shape: Shape,
        /// Segments around (sphere, torus, cylinder) or subdivisions per side (plane, cube).
        #[arg(long)]
        tessellation: Option<u32>,
        /// The OBJ file to write.
        #[arg(long)]
        out: PathBuf,
    },
}

/// What to look at: shared by `render` and `demo`.
#[derive(Args)]
struct ViewArgs {
    /// A built-in scene (default), the path of a .toml scene file, or an .obj model (framed automatically).
    #[arg(long, default_value = "default")]
    scene: String,
    /// Interpolation: flat, gouraud or phong.
    #[arg(long, default_value = "phong", value_parser = parse::<Interpolation>)]
    interp: Interpolation,
    /// Reflection model: lambert, phong, blinn-phong, cook-torrance or schlick.
    #[arg(long, default_value = "blinn-phong", value_parser = parse::<Reflection>)]
    reflect: Reflection,
    /// Where Gouraud's colours and Phong's normals are interpolated: perspective (correct, the GPU's way) or
    /// screen (linear on the screen, the lecture's scanline formulas).
    #[arg(long, default_value = "perspective", value_parser = parse::<InterpSpace>)]
    interp_space: InterpSpace,
}

#[derive(Args)]
struct RenderArgs {
    #[command(flatten)]
    view: ViewArgs,
    /// Terms of the equation, comma-separated: ambient,diffuse,specular (or all).
    #[arg(long, default_value = "all", value_parser = parse::<Terms>)]
    terms: Terms,
    /// Image size, WIDTHxHEIGHT.
    #[arg(long, default_value = "800x600", value_parser = cli::parse_size)]
    size: (u32, u32),
    /// Samples per pixel (MSAA, averaged): 1 = off, or a count the device offers (lavapipe: 4). Default: the
    /// scene's `msaa`, else 1.
    #[arg(long, value_parser = parse::<shadelab::render::Samples>)]
    msaa: Option<shadelab::render::Samples>,
    /// Output .png (8-bit sRGB, exactly rounded) or .exr (linear float) (default: <scene>-<interp>-<reflect>.png
    /// here).
    #[arg(long)]
    out: Option<PathBuf>,
    /// Ordered (8x8 Bayer) dithering of the PNG instead of exact rounding: no banding in smooth gradients.
    #[arg(long)]
    dither: bool,
}

#[derive(Args)]
struct ReferenceArgs {
    /// A built-in scene (default), the path of a .toml scene file, or an .obj model (framed automatically).
    #[arg(long, default_value = "default")]
    scene: String,
    /// Reflection model of objects without their own: lambert, phong, blinn-phong, cook-torrance or schlick.
    #[arg(long, default_value = "blinn-phong", value_parser = parse::<Reflection>)]
    reflect: Reflection,
    /// Terms of the equation, comma-separated: ambient,diffuse,specular (or all).
    #[arg(long, default_value = "all", value_parser = parse::<Terms>)]
    terms: Terms,
    /// Image size, WIDTHxHEIGHT.
    #[arg(long, default_value = "800x600", value_parser = cli::parse_size)]
    size: (u32, u32),
    /// Samples per pixel, a square number: 1 = the pixel centre (what the rasteriser computes), 64 = a stratified
    /// 8×8 grid (the antialiased truth).
    #[arg(long, default_value_t = 1)]
    samples: u32,
    /// Output .png (8-bit sRGB) or .exr (linear float) (default: <scene>-reference-<reflect>.png here).
    #[arg(long)]
    out: Option<PathBuf>,
}

#[derive(Args)]
struct CompareArgs {
    /// The reference image (.png or .exr).
    reference: PathBuf,
    /// The image under test (.png or .exr), the same size.
    test: PathBuf,
    /// Write the FLIP error map here (.png, magma colours).
    #[arg(long)]
    map: Option<PathBuf>,
    /// A scene whose geometry says which object each pixel shows: adds interior, silhouette and per-object rows.
    #[arg(long)]
    scene: Option<String>,
    /// With --scene: only these objects' rows (comma-separated names).
    #[arg(long = "object", value_delimiter = ',')]
    objects: Vec<String>,
    /// Exit with status 1 when the whole image's FLIP mean is above this (a golden-image test).
    #[arg(long)]
    max_flip: Option<f64>,
    /// Exit with status 1 when the whole image's linear RMSE is above this.
    #[arg(long)]
    max_rmse: Option<f64>,
    /// Measure the float images as they are, or both as exact 8-bit sRGB (default: srgb8 when either file is
    /// a PNG, float for two EXRs).
    #[arg(long, value_enum)]
    measure: Option<shadelab::accuracy::Measure>,
    /// Print JSON instead of a table.
    #[arg(long)]
    json: bool,
}

#[derive(Args)]
struct ChartArgs {
    /// A built-in scene (default), the path of a .toml scene file, or an .obj model (framed automatically).
    #[arg(long, default_value = "default")]
    scene: String,
    /// Tessellations of the scene's shapes, comma-separated; `scene` keeps the scene's own.
    #[arg(long, value_delimiter = ',', default_value = "8,16,32,64,128,256,512")]
    tess: Vec<String>,
    /// Image size, WIDTHxHEIGHT.
    #[arg(long, default_value = "800x600", value_parser = cli::parse_size)]
    size: (u32, u32),
    /// Samples per pixel of the reference (a square number).
    #[arg(long, default_value_t = 64)]
    samples: u32,
    /// MSAA sample counts to sweep, comma-separated (default: 1 and, where the device offers it, 4).
    #[arg(long, value_delimiter = ',', value_parser = parse::<shadelab::render::Samples>)]
    msaa: Option<Vec<shadelab::render::Samples>>,
    /// Timed frames per configuration.
    #[arg(long, default_value_t = 20)]
    frames: u32,
    /// The error on the y axis and the frontier: flip or rmse.
    #[arg(long, value_enum, default_value = "flip")]
    metric: shadelab::accuracy::Metric,
    /// Measure renders and references as exact 8-bit sRGB, as PNGs and windows show them, or as floats.
    #[arg(long, value_enum, default_value = "srgb8")]
    measure: shadelab::accuracy::Measure,
    /// Folder for chart.json, chart.csv, chart.svg/png and triangles.svg/png.
    #[arg(long, default_value = "chart-results")]
    out: PathBuf,
    /// A small sweep (tessellations 8,32,128 at 320x240, 16-sample reference, 3 frames) to check the command.
    #[arg(long, conflicts_with_all = ["tess", "size", "frames"])]
    quick: bool,
}

#[derive(Args)]
struct StabilityArgs {
    /// Folder for report.md, index.html, the CSV files and charts.
    #[arg(long, default_value = "stability-report")]
    out: PathBuf,
    /// Fewer cases, tessellations and frames at smaller sizes (seconds): a check that everything runs.
    #[arg(long)]
    quick: bool,
}

#[derive(Args)]
struct AutoArgs {
    /// A built-in scene (default), the path of a .toml scene file, or an .obj model (framed automatically).
    #[arg(long, default_value = "default")]
    scene: String,
    /// The largest error allowed over each object's pixels (FLIP mean in [0, 1], or linear RMSE).
    #[arg(long)]
    tolerance: f64,
    /// The error measure: flip or rmse.
    #[arg(long, value_enum, default_value = "flip")]
    metric: shadelab::accuracy::Metric,
    /// Measure candidates and reference as exact 8-bit sRGB, as the plan's PNGs and windows show them, or as floats.
    #[arg(long, value_enum, default_value = "srgb8")]
    measure: shadelab::accuracy::Measure,
    /// How an object's error is averaged: over its own pixels (object) or as its share of the image (image).
    #[arg(long, value_enum, default_value = "object")]
    weight: shadelab::accuracy::auto::Weight,
    /// The declared reflection model of objects without their own `reflect`.
    #[arg(long, default_value = "blinn-phong", value_parser = parse::<Reflection>)]
    reflect: Reflection,
    /// Image size, WIDTHxHEIGHT.
    #[arg(long, default_value = "800x600", value_parser = cli::parse_size)]
    size: (u32, u32),
    /// Samples per pixel of the reference (a square number). 1 (pixel centres) by default: no variant removes
    /// aliasing, so an antialiased reference would charge every candidate the same edge error.
    #[arg(long, default_value_t = 1)]
    samples: u32,
    /// MSAA sample counts to plan for, comma-separated (default: 1 and, where offered, 4 against an
    /// antialiased reference, `--samples` > 1; only 1 against pixel centres, where MSAA can only add error).
    #[arg(long, value_delimiter = ',', value_parser = parse::<shadelab::render::Samples>)]
    msaa: Option<Vec<shadelab::render::Samples>>,
    /// Timed frames per candidate.
    #[arg(long, default_value_t = 10)]
    frames: u32,
    /// Write the plan as a scene file that `render --scene` accepts.
    #[arg(long)]
    out: Option<PathBuf>,
    /// Print the plan as JSON instead of a table.
    #[arg(long)]
    json: bool,
}

#[derive(Args)]
struct DemoArgs {
    /// The scene and the first view's variant.
    #[command(flatten)]
    view: ViewArgs,
    /// Split views, each INTERP/REFLECT, comma-separated (2 to 4), e.g. flat/phong,gouraud/phong,phong/phong.
    #[arg(long, value_delimiter = ',', value_parser = parse::<Variant>)]
    compare: Vec<Variant>,
    /// fifo, mailbox or immediate (falls back to fifo where unsupported).
    #[arg(long, default_value = "fifo", value_parser = parse::<PresentMode>)]
    present_mode: PresentMode,
    /// Window size in physical pixels, WIDTHxHEIGHT.
    #[arg(long, default_value = "1024x768", value_parser = cli::parse_size)]
    size: (u32, u32),
    /// Samples per pixel (MSAA): 1 = off, or a count the device offers. Default: the scene's `msaa`, else 1.
    #[arg(long, value_parser = parse::<shadelab::render::Samples>)]
    msaa: Option<shadelab::render::Samples>,
    /// Render this many frames (at least 1), then exit.
    #[arg(long, value_parser = clap::value_parser!(u64).range(1..))]
    frames: Option<u64>,
    /// With --frames: save the last frame as a PNG.
    #[arg(long, requires = "frames")]
    screenshot: Option<PathBuf>,
    /// Replay scripted input (see `shadelab::demo::script` for the commands); exits when it ends.
    #[arg(long)]
    script: Option<PathBuf>,
    /// Show each view's label (variant, tessellation, samples, GPU time, FLIP against the exact reference);
    /// L switches. `off` gives frames with nothing drawn over the views.
    #[arg(long, value_enum, default_value = "on")]
    labels: OnOff,
    /// Open the lab panel at the start (F1 shows and hides it).
    #[arg(long)]
    panel: bool,
    /// Ordered (8x8 Bayer) dithering of the window's 8-bit codes instead of exact rounding.
    #[arg(long)]
    dither: bool,
    /// Print the key and mouse bindings and exit.
    #[arg(long)]
    help_keys: bool,
}

#[derive(Args)]
struct BenchArgs {
    /// A built-in scene (default), the path of a .toml scene file, or an .obj model (framed automatically).
    #[arg(long, default_value = "default")]
    scene: String,
    /// `all` or comma-separated INTERP/REFLECT variants.
    #[arg(long, default_value = "all")]
    variants: String,
    /// Build ways, comma-separated: spec, uber, separate, floor.
    #[arg(long, value_delimiter = ',', default_value = "spec,uber,separate,floor", value_parser = parse::<Build>)]
    builds: Vec<Build>,
    /// Tessellations of the scene's shapes, comma-separated; `scene` keeps the scene's own.
    #[arg(long, value_delimiter = ',', default_value = "scene")]
    tess: Vec<String>,
    /// Image sizes, comma-separated WIDTHxHEIGHT.
    #[arg(long, value_delimiter = ',', default_value = "800x600", value_parser = cli::parse_size)]
    size: Vec<(u32, u32)>,
    /// Frames measured per configuration.
    #[arg(long, default_value_t = 30)]
    frames: u32,
    /// Frames rendered before measuring.
    #[arg(long, default_value_t = 5)]
    warmup: u32,
    /// Folder for bench.json and bench.csv.
    #[arg(long, default_value = "bench-results")]
    out: PathBuf,
    /// An earlier bench.json to print ratios against.
    #[arg(long)]
    compare: Option<PathBuf>,
    /// A small, fast sweep (2 variants unless --variants names them, 160x120, 3 frames) to check the command.
    #[arg(long, conflicts_with_all = ["size", "frames", "warmup"])]
    quick: bool,
    /// Sections to run, comma-separated: draw (the timed sweep), creation (pipeline building), capture
    /// (readback and PNG cost). `--only draw` makes a sweep of draws fast.
    #[arg(long, value_delimiter = ',', default_value = "draw,creation,capture", value_enum)]
    only: Vec<shadelab::bench::Section>,
    /// What the draws are timed into: srgb8, the 8-bit target a PNG is drawn into (the pass writing each
    /// colour's exact code), or float, the RGBA32F target an EXR is read from.
    #[arg(long, default_value = "srgb8", value_enum)]
    target: shadelab::capture::TargetKind,
}

#[derive(Clone, Copy, clap::ValueEnum)]
enum OnOff {
    On,
    Off,
}

fn parse<T: std::str::FromStr<Err: std::fmt::Display>>(s: &str) -> Result<T, String> {
    s.parse().map_err(|e: T::Err| e.to_string())
}

fn main() -> ExitCode {
    shadelab::util::keep_freed_memory();
    env_logger::Builder::from_env(env_logger::Env::default().default_filter_or("warn")).format_timestamp(None).init();
    let cli = Cli::parse();
    let validation = match cli.validation {
        Some(OnOff::On) => true,
        Some(OnOff::Off) => false,
        None => cfg!(debug_assertions),
    };
    // From here on no file this run reads can be replaced by what it writes.
    shadelab::util::protect_inputs();
    let scene = match &cli.command {
        None => Some(cli.render.view.scene.as_str()),
        Some(Command::Render(a)) => Some(a.view.scene.as_str()),
        Some(Command::Demo(a)) => Some(a.view.scene.as_str()),
        Some(Command::Bench(a)) => Some(a.scene.as_str()),
        Some(Command::Reference(a)) => Some(a.scene.as_str()),
        Some(Command::Chart(a)) => Some(a.scene.as_str()),
        Some(Command::Auto(a)) => Some(a.scene.as_str()),
        Some(Command::Compare(a)) => a.scene.as_deref(),
        _ => None,
    };
    let saved_scene = match cli::scene_for_model(scene, cli.save_scene.as_deref(), &named_outputs(&cli)) {
        Ok(saved) => saved,
        Err(e) => {
            eprintln!("error: {e:#}");
            return ExitCode::from(1);
        }
    };
    let result = match cli.command {
        Some(Command::Devices) => cli::devices().map(|text| print!("{text}")),
        Some(Command::Demo(args)) => demo(args, cli.device, validation),
        Some(Command::Bench(args)) => bench(args, cli.device, cli.validation),
        Some(Command::ExportMesh { shape, tessellation, out }) => {
            cli::export_mesh(shape, tessellation, &out).map(|line| println!("{line}"))
        }
        Some(Command::Render(args)) => render(args, cli.device, validation),
        Some(Command::Reference(args)) => reference(args),
        Some(Command::Compare(args)) => compare(args),
        Some(Command::Chart(args)) => chart(args, cli.device, cli.validation),
        Some(Command::Auto(args)) => auto(args, cli.device, cli.validation),
        Some(Command::Gallery { out }) => cli::gallery(&out, cli.device, validation).map(|written| {
            println!("wrote {} files in {}", written.len(), out.display());
        }),
        Some(Command::Stability(args)) => {
            cli::stability(&args.out, args.quick, cli.device, validation).map(|(findings, written)| {
                findings.iter().for_each(|f| println!("- {}", f.replace("**", "")));
                println!("\nwrote {} files in {}", written.len(), args.out.display());
            })
        }
        None => render(cli.render, cli.device, validation),
    };
    // The model's scene is written only once the command has done its work.
    let result = result.and_then(|()| saved_scene.as_ref().map_or(Ok(()), cli::save_scene));
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e:#}");
            ExitCode::from(if cli::is_no_device(&e) { cli::EXIT_NO_DEVICE as u8 } else { 1 })
        }
    }
}

/// The files and folders the command names as its outputs (`--out`, `--map`, `--screenshot`; auto's report beside
/// its plan): `--save-scene` may be none of them.
fn named_outputs(cli: &Cli) -> Vec<PathBuf> {
    let mut outputs: Vec<PathBuf> = match &cli.command {
        None => cli.render.out.iter().cloned().collect(),
        Some(Command::Render(a)) => a.out.iter().cloned().collect(),
        Some(Command::Reference(a)) => a.out.iter().cloned().collect(),
        Some(Command::Compare(a)) => a.map.iter().cloned().collect(),
        Some(Command::Auto(a)) => a.out.iter().flat_map(|o| [o.clone(), o.with_extension("md")]).collect(),
        Some(Command::Demo(a)) => a.screenshot.iter().cloned().collect(),
        Some(Command::Bench(a)) => vec![a.out.clone()],
        Some(Command::Chart(a)) => vec![a.out.clone()],
        Some(Command::Stability(a)) => vec![a.out.clone()],
        Some(Command::Gallery { out }) | Some(Command::ExportMesh { out, .. }) => vec![out.clone()],
        Some(Command::Devices) => Vec::new(),
    };
    outputs.retain(|o| !o.as_os_str().is_empty());
    outputs
}

fn render(args: RenderArgs, device: DeviceSelector, validation: bool) -> anyhow::Result<()> {
    let options = RenderOptions {
        scene: args.view.scene,
        interpolation: args.view.interp,
        reflection: args.view.reflect,
        terms: args.terms,
        space: args.view.interp_space,
        size: args.size,
        msaa: args.msaa,
        out: args.out,
        dither: args.dither,
        device,
        validation,
    };
    let path = cli::render(&options)?;
    println!("{}", path.display());
    Ok(())
}

fn reference(args: ReferenceArgs) -> anyhow::Result<()> {
    let (path, took) = cli::reference(&cli::ReferenceOptions {
        scene: args.scene,
        reflection: args.reflect,
        terms: args.terms,
        size: args.size,
        samples: args.samples,
        out: args.out,
    })?;
    println!("{}", path.display());
    eprintln!("ray cast in {:.3} s", took.as_secs_f64());
    Ok(())
}

fn compare(args: CompareArgs) -> anyhow::Result<()> {
    let outcome = cli::compare(&cli::CompareOptions {
        reference: args.reference,
        test: args.test,
        map: args.map,
        scene: args.scene,
        objects: args.objects,
        max_flip: args.max_flip,
        max_rmse: args.max_rmse,
        measure: args.measure,
        json: args.json,
    })?;
    for warning in &outcome.warnings {
        eprintln!("warning: {warning}");
    }
    print!("{}", outcome.text);
    match outcome.exceeded {
        Some(bound) => anyhow::bail!(bound),
        None => Ok(()),
    }
}

fn chart(args: ChartArgs, device: DeviceSelector, validation: Option<OnOff>) -> anyhow::Result<()> {
    shadelab::util::check_folder(&args.out)?;
    let options = cli::chart_options(cli::ChartRequest {
        scene: &args.scene,
        tessellations: &args.tess,
        size: args.size,
        samples: args.samples,
        msaa: args.msaa,
        frames: args.frames,
        metric: args.metric,
        measure: args.measure,
        quick: args.quick,
        device,
        // Validation distorts timings: off unless asked for.
        validation: matches!(validation, Some(OnOff::On)),
    })?;
    let (report, messages) = shadelab::accuracy::chart::run(&options)?;
    print!("{}", report.summary());
    let written = report.write(&args.out)?;
    println!("\nwrote {}", written.iter().map(|p| p.display().to_string()).collect::<Vec<_>>().join(", "));
    cli::fail_on_validation_messages(messages)?;
    Ok(())
}

fn auto(args: AutoArgs, device: DeviceSelector, validation: Option<OnOff>) -> anyhow::Result<()> {
    let (plan, written, messages) = cli::auto(cli::AutoRequest {
        scene: &args.scene,
        tolerance: args.tolerance,
        metric: args.metric,
        measure: args.measure,
        weight: args.weight,
        reflection: args.reflect,
        size: args.size,
        samples: args.samples,
        msaa: args.msaa,
        frames: args.frames,
        out: args.out,
        device,
        // Validation distorts timings: off unless asked for.
        validation: matches!(validation, Some(OnOff::On)),
    })?;
    if args.json {
        println!("{}", serde_json::to_string_pretty(&plan)?);
        plan.warnings.iter().for_each(|w| eprintln!("warning: {w}"));
    } else {
        print!("{}", plan.table());
    }
    if let Some(path) = written {
        eprintln!("wrote {} and {}", path.display(), path.with_extension("md").display());
    }
    cli::fail_on_validation_messages(messages)?;
    Ok(())
}

fn demo(args: DemoArgs, device: DeviceSelector, validation: bool) -> anyhow::Result<()> {
    if args.help_keys {
        println!("{}", shadelab::demo::controls::HELP);
        return Ok(());
    }
    let options = cli::demo_options(cli::DemoRequest {
        scene: &args.view.scene,
        variant: Variant::new(args.view.interp, args.view.reflect),
        space: args.view.interp_space,
        compare: args.compare,
        present_mode: args.present_mode,
        size: args.size,
        frames: args.frames,
        screenshot: args.screenshot,
        msaa: args.msaa,
        script: args.script.as_deref(),
        device,
        validation,
        labels: matches!(args.labels, OnOff::On),
        panel: args.panel,
        dither: args.dither,
    })?;
    let report = shadelab::demo::run(options)?;
    let s = report.stats;
    println!(
        "rendered {} frames ({} swapchain rebuilds, {} idle ticks while minimised), {} pipelines built up front, \
         {} on demand, {} validation messages",
        s.frames,
        s.rebuilds,
        report.idle_ticks,
        s.pipelines_up_front,
        s.pipelines_on_demand,
        report.validation_messages
    );
    if s.timed_frames > 0 {
        println!(
            "views: {:.3} ms GPU a frame on average over {} timed frames",
            s.gpu_ms_sum / s.timed_frames as f64,
            s.timed_frames
        );
    }
    if s.ui_frames > 0 {
        println!(
            "UI overlay: {:.3} ms GPU a frame on average over {} timed frames (apart from the views' times)",
            s.ui_ms_sum / s.ui_frames as f64,
            s.ui_frames
        );
    }
    if !report.label_boxes.is_empty() {
        let boxes: Vec<String> =
            report.label_boxes.iter().map(|b| format!("{},{} {}x{}", b[0], b[1], b[2], b[3])).collect();
        println!("view labels at {}", boxes.join("; "));
    }
    if let Some(b) = report.panel_box {
        println!("lab panel at {},{} {}x{}", b[0], b[1], b[2], b[3]);
    }
    if report.measurements > 0 {
        println!(
            "{} error measurements against the exact reference, {:.2} s each on average (on their own thread)",
            report.measurements,
            report.measuring_seconds / report.measurements as f64
        );
    }
    cli::fail_on_validation_messages(report.validation_messages)
}

fn bench(args: BenchArgs, device: DeviceSelector, validation: Option<OnOff>) -> anyhow::Result<()> {
    shadelab::util::check_folder(&args.out)?;
    let options = cli::bench_options(cli::BenchRequest {
        scene: &args.scene,
        variants: &args.variants,
        builds: args.builds,
        tessellations: &args.tess,
        sizes: args.size,
        frames: args.frames,
        warmup: args.warmup,
        quick: args.quick,
        sections: args.only,
        device,
        // Validation distorts timings: off unless asked for.
        validation: matches!(validation, Some(OnOff::On)),
        target: args.target,
    })?;
    let baseline = args.compare.as_deref().map(shadelab::bench::read).transpose()?;
    let (report, messages) = shadelab::bench::run(&options)?;
    print!("{}", report.tables());
    if let Some(baseline) = baseline {
        print!("\n{}", report.compare(&baseline));
    }
    let [json, csv, markdown] = shadelab::bench::write(&report, &args.out)?;
    println!("\nwrote {}, {} and {}", json.display(), csv.display(), markdown.display());
    cli::fail_on_validation_messages(messages)?;
    Ok(())
}
