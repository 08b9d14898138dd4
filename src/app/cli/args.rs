//! The command line's schema (clap): every command, its arguments, their defaults and help. What each command
//! does is in [`super::commands`].

use std::path::PathBuf;

use clap::{Args, Parser, Subcommand};

use crate::gpu::vk::{DeviceSelector, PresentMode};
use crate::model::scene::{Axis, Shape, ViewChoice, parse_orbit, parse_view};
use crate::model::shading::{Build, Encode, InterpSpace, Interpolation, Reflection, Terms, Variant};

/// See and measure the classic illumination models side by side.
#[derive(Parser)]
#[command(version, about, args_conflicts_with_subcommands = true)]
pub struct Cli {
    /// The command (none: `render`).
    #[command(subcommand)]
    pub command: Option<Command>,
    /// Without a command, `shadelab` renders: `shadelab --reflect phong` is `shadelab render --reflect phong`.
    #[command(flatten)]
    pub render: RenderArgs,
    /// Say more: the scene made for an opened model, and the log at level info (RUST_LOG overrides).
    #[arg(short, long, global = true)]
    pub verbose: bool,
}

/// The commands.
#[derive(Subcommand)]
pub enum Command {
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
        /// The Vulkan device and the validation layer.
        #[command(flatten)]
        gpu: GpuArgs,
    },
    /// Pick each object's cheapest variant whose error stays within a tolerance; write the plan as a scene file.
    Auto(AutoArgs),
    /// Fit (or load from the cache) each object's error model for live planning (`demo --auto`); with --check,
    /// measure how well it predicts from views the fit did not use.
    ErrorModel(ErrorModelArgs),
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

/// The Vulkan device and whether the validation layer runs: options of the commands that draw on the GPU.
#[derive(Args, Clone)]
pub struct GpuArgs {
    /// Vulkan device: an index or part of a name from `shadelab devices` (default: the best by type).
    #[arg(long, default_value = "auto")]
    pub device: DeviceSelector,
    /// Turn the Khronos validation layer on or off (default: on in debug builds, except for the timed bench,
    /// chart, auto and error-model).
    #[arg(long, value_name = "on|off")]
    pub validation: Option<OnOff>,
}

/// How a model file opened as `--scene` is viewed, and where the scene made for it is saved: options of the
/// commands that take a scene.
#[derive(Args, Clone, Default)]
pub struct ModelArgs {
    /// With a model file as --scene: write the scene made for it to FILE (-v prints it).
    #[arg(long, value_name = "FILE")]
    pub save_scene: Option<PathBuf>,
    /// With a model as --scene: its up axis (Y for most OBJ and glTF files, Z for many scans and CAD models).
    #[arg(long, value_name = "AXIS", allow_hyphen_values = true)]
    pub up: Option<Axis>,
    /// With a model as --scene: the side the camera looks from (front, back, left, right, top, bottom; default: a
    /// three-quarter view from the front, right and above), or camera:N, the file's own camera N (glTF).
    #[arg(long, value_name = "SIDE|camera:N", value_parser = parse_view)]
    pub view: Option<ViewChoice>,
    /// With a model as --scene: turn the camera AZIMUTH degrees about the up axis (towards the model's right) and
    /// ELEVATION degrees above the horizon (-90 to 90), from --view's side (default: the front).
    #[arg(long, value_name = "AZIMUTH,ELEVATION", value_parser = parse_orbit, allow_hyphen_values = true)]
    pub orbit: Option<(f32, f32)>,
}

/// What to look at: shared by `render` and `demo`.
#[derive(Args)]
pub struct ViewArgs {
    /// A built-in scene (default), the path of a .toml scene file, or a model file: .obj, .gltf, .glb, .ply, .stl
    /// (framed automatically).
    #[arg(long, default_value = "default")]
    pub scene: String,
    /// How a model opened as `scene` is viewed.
    #[command(flatten)]
    pub model: ModelArgs,
    /// Interpolation: flat, gouraud or phong.
    #[arg(long, default_value = "phong", value_parser = parse::<Interpolation>)]
    pub interp: Interpolation,
    /// Reflection model: lambert, phong, blinn-phong, cook-torrance, schlick or gltf (glTF 2.0's metallic-roughness
    /// BRDF). Default: the model the scene's materials declare (gltf for a glTF file), else blinn-phong.
    #[arg(long, value_parser = parse::<Reflection>)]
    pub reflect: Option<Reflection>,
    /// Where Gouraud's colours and Phong's normals are interpolated: perspective (correct, the GPU's way) or
    /// screen (linear on the screen, the lecture's scanline formulas).
    #[arg(long, default_value = "perspective", value_parser = parse::<InterpSpace>)]
    pub interp_space: InterpSpace,
}

/// `render`'s arguments (and those of `shadelab` without a command).
#[derive(Args)]
pub struct RenderArgs {
    /// What to look at.
    #[command(flatten)]
    pub view: ViewArgs,
    /// Terms of the equation, comma-separated: ambient,diffuse,specular,emission (or all).
    #[arg(long, default_value = "all", value_parser = parse::<Terms>)]
    pub terms: Terms,
    /// Image size, WIDTHxHEIGHT.
    #[arg(long, default_value = "800x600", value_parser = parse_size)]
    pub size: (u32, u32),
    /// Samples per pixel (MSAA, averaged): 1 = off, or a count the device offers (lavapipe: 4). Default: the
    /// scene's `msaa`, else 1.
    #[arg(long, value_parser = parse::<crate::model::Samples>)]
    pub msaa: Option<crate::model::Samples>,
    /// Output .png (8-bit sRGB, exactly rounded) or .exr (linear float) (default: <scene>-<interp>-<reflect>.png
    /// here).
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Ordered (8x8 Bayer) dithering of the PNG instead of exact rounding: no banding in smooth gradients.
    #[arg(long)]
    pub dither: bool,
    /// Who makes the PNG's codes: exact (each colour's exactly rounded code, the same on every driver) or driver
    /// (linear colour into an sRGB target, the driver's encoder rounding it: what a real-time renderer shows).
    #[arg(long, default_value = "exact", value_enum)]
    pub encode: Encode,
    /// The Vulkan device and the validation layer.
    #[command(flatten)]
    pub gpu: GpuArgs,
}

/// `reference`'s arguments.
#[derive(Args)]
pub struct ReferenceArgs {
    /// A built-in scene (default), the path of a .toml scene file, or a model file: .obj, .gltf, .glb, .ply, .stl
    /// (framed automatically).
    #[arg(long, default_value = "default")]
    pub scene: String,
    /// How a model opened as `scene` is viewed.
    #[command(flatten)]
    pub model: ModelArgs,
    /// Reflection model of objects without their own: lambert, phong, blinn-phong, cook-torrance, schlick or gltf.
    /// Default: the model the scene's materials declare (gltf for a glTF file), else blinn-phong.
    #[arg(long, value_parser = parse::<Reflection>)]
    pub reflect: Option<Reflection>,
    /// Terms of the equation, comma-separated: ambient,diffuse,specular,emission (or all).
    #[arg(long, default_value = "all", value_parser = parse::<Terms>)]
    pub terms: Terms,
    /// Image size, WIDTHxHEIGHT.
    #[arg(long, default_value = "800x600", value_parser = parse_size)]
    pub size: (u32, u32),
    /// Samples per pixel, a square number: 1 = the pixel centre (what the rasteriser computes), 64 = a stratified
    /// 8×8 grid (the antialiased truth).
    #[arg(long, default_value_t = 1)]
    pub samples: u32,
    /// Carry light per wavelength (81 samples, 5 nm apart over 380-780 nm) instead of as RGB: the truth about
    /// coloured light on coloured surfaces, fluorescent and LED lamps, and metals.
    #[arg(long)]
    pub spectral: bool,
    /// Output .png (8-bit sRGB) or .exr (linear float) (default: <scene>-reference-<reflect>.png here, with
    /// -spectral before .png for a spectral one).
    #[arg(long)]
    pub out: Option<PathBuf>,
}

/// `compare`'s arguments.
#[derive(Args)]
pub struct CompareArgs {
    /// The reference image (.png or .exr).
    pub reference: PathBuf,
    /// The image under test (.png or .exr), the same size.
    pub test: PathBuf,
    /// Write the FLIP error map here (.png, magma colours).
    #[arg(long)]
    pub map: Option<PathBuf>,
    /// A scene whose geometry says which object each pixel shows: adds interior, silhouette and per-object rows.
    #[arg(long)]
    pub scene: Option<String>,
    /// How a model opened as `scene` is viewed.
    #[command(flatten)]
    pub model: ModelArgs,
    /// With --scene: only these objects' rows (comma-separated names).
    #[arg(long = "object", value_delimiter = ',')]
    pub objects: Vec<String>,
    /// Exit with status 1 when the whole image's FLIP mean is above this (a golden-image test) — with --scene, or
    /// any object's over its own pixels (a small object is not let off by the background around it).
    #[arg(long)]
    pub max_flip: Option<f64>,
    /// Exit with status 1 when the whole image's linear RMSE is above this (with --scene, or any object's).
    #[arg(long)]
    pub max_rmse: Option<f64>,
    /// Measure the float images as they are, or both as exact 8-bit sRGB (default: srgb8 when either file is
    /// a PNG, float for two EXRs).
    #[arg(long, value_enum)]
    pub measure: Option<crate::studies::truth::Measure>,
    /// Print JSON instead of a table.
    #[arg(long)]
    pub json: bool,
    /// FLIP's viewing condition in pixels per degree of visual angle: 67 (FLIP's default) is a 0.7 m wide 4K
    /// display seen from 0.7 m; a viewer twice as far sees twice as many, and forgives smaller faults.
    #[arg(long, default_value_t = crate::studies::truth::bound::DEFAULT_PPD, value_parser = crate::studies::truth::bound::parse_ppd)]
    pub ppd: f64,
}

/// `chart`'s arguments.
#[derive(Args)]
pub struct ChartArgs {
    /// A built-in scene (default), the path of a .toml scene file, or a model file: .obj, .gltf, .glb, .ply, .stl
    /// (framed automatically).
    #[arg(long, default_value = "default")]
    pub scene: String,
    /// How a model opened as `scene` is viewed.
    #[command(flatten)]
    pub model: ModelArgs,
    /// Tessellations of the scene's shapes, comma-separated; `scene` keeps the scene's own.
    #[arg(long, value_delimiter = ',', default_value = "8,16,32,64,128,256,512")]
    pub tess: Vec<String>,
    /// Image size, WIDTHxHEIGHT.
    #[arg(long, default_value = "800x600", value_parser = parse_size)]
    pub size: (u32, u32),
    /// Samples per pixel of the reference (a square number).
    #[arg(long, default_value_t = 64)]
    pub samples: u32,
    /// MSAA sample counts to sweep, comma-separated (default: 1 and, where the device offers it, 4).
    #[arg(long, value_delimiter = ',', value_parser = parse::<crate::model::Samples>)]
    pub msaa: Option<Vec<crate::model::Samples>>,
    /// Timed frames per configuration.
    #[arg(long, default_value_t = 20)]
    pub frames: u32,
    /// The error on the y axis and the frontier: flip or rmse.
    #[arg(long, value_enum, default_value = "flip")]
    pub metric: crate::studies::truth::Metric,
    /// Measure renders and references as exact 8-bit sRGB, as PNGs and windows show them, or as floats.
    #[arg(long, value_enum, default_value = "srgb8")]
    pub measure: crate::studies::truth::Measure,
    /// Folder for chart.json, chart.csv, chart.svg/png and triangles.svg/png.
    #[arg(long, default_value = "chart-results")]
    pub out: PathBuf,
    /// A small sweep (tessellations 8,32,128 at 320x240, 16-sample reference, 3 frames) to check the command.
    #[arg(long, conflicts_with_all = ["tess", "size", "frames"])]
    pub quick: bool,
    /// Measure against the spectral reference (light carried per wavelength) instead of the RGB one: the colour
    /// model becomes part of what the scene needs.
    #[arg(long)]
    pub spectral: bool,
    /// FLIP's viewing condition in pixels per degree of visual angle: 67 (FLIP's default) is a 0.7 m wide 4K
    /// display seen from 0.7 m; a viewer twice as far sees twice as many, and forgives smaller faults.
    #[arg(long, default_value_t = crate::studies::truth::bound::DEFAULT_PPD, value_parser = crate::studies::truth::bound::parse_ppd)]
    pub ppd: f64,
    /// The Vulkan device and the validation layer.
    #[command(flatten)]
    pub gpu: GpuArgs,
}

/// `stability`'s arguments.
#[derive(Args)]
pub struct StabilityArgs {
    /// Folder for report.md, index.html, the CSV files and charts.
    #[arg(long, default_value = "stability-report")]
    pub out: PathBuf,
    /// Fewer cases, tessellations and frames at smaller sizes (seconds): a check that everything runs.
    #[arg(long)]
    pub quick: bool,
    /// The Vulkan device and the validation layer.
    #[command(flatten)]
    pub gpu: GpuArgs,
}

/// `auto`'s arguments.
#[derive(Args)]
pub struct AutoArgs {
    /// A built-in scene (default), the path of a .toml scene file, or a model file: .obj, .gltf, .glb, .ply, .stl
    /// (framed automatically).
    #[arg(long, default_value = "default")]
    pub scene: String,
    /// How a model opened as `scene` is viewed.
    #[command(flatten)]
    pub model: ModelArgs,
    /// The largest error allowed over each object's pixels (FLIP mean in [0, 1], or linear RMSE); with FLIP and
    /// the object weight, the 99th percentile of the object's pixels' FLIP must also be within ten times it.
    #[arg(long)]
    pub tolerance: f64,
    /// The error measure: flip or rmse.
    #[arg(long, value_enum, default_value = "flip")]
    pub metric: crate::studies::truth::Metric,
    /// Measure candidates and reference as exact 8-bit sRGB, as the plan's PNGs and windows show them, or as floats.
    #[arg(long, value_enum, default_value = "srgb8")]
    pub measure: crate::studies::truth::Measure,
    /// How an object's error is averaged: over its own pixels (object) or as its share of the image (image).
    #[arg(long, value_enum, default_value = "object")]
    pub weight: crate::studies::truth::bound::Weight,
    /// The declared reflection model of objects without their own `reflect`. Default: the model the scene's
    /// materials declare (gltf for a glTF file), else blinn-phong.
    #[arg(long, value_parser = parse::<Reflection>)]
    pub reflect: Option<Reflection>,
    /// Image size, WIDTHxHEIGHT.
    #[arg(long, default_value = "800x600", value_parser = parse_size)]
    pub size: (u32, u32),
    /// Samples per pixel of the reference (a square number). 1 (pixel centres) by default: no variant removes
    /// aliasing, so an antialiased reference would charge every candidate the same edge error.
    #[arg(long, default_value_t = 1)]
    pub samples: u32,
    /// MSAA sample counts to plan for, comma-separated (default: 1 and, where offered, 4 against an
    /// antialiased reference, `--samples` > 1; only 1 against pixel centres, where MSAA can only add error).
    #[arg(long, value_delimiter = ',', value_parser = parse::<crate::model::Samples>)]
    pub msaa: Option<Vec<crate::model::Samples>>,
    /// Timed frames per candidate.
    #[arg(long, default_value_t = 10)]
    pub frames: u32,
    /// Write the plan as a scene file that `render --scene` accepts.
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Print the plan as JSON instead of a table.
    #[arg(long)]
    pub json: bool,
    /// Measure against the spectral reference (light carried per wavelength): the plan then says which
    /// objects no RGB rendering gets within the tolerance.
    #[arg(long)]
    pub spectral: bool,
    /// FLIP's viewing condition in pixels per degree of visual angle: 67 (FLIP's default) is a 0.7 m wide 4K
    /// display seen from 0.7 m; a viewer twice as far sees twice as many, and forgives smaller faults.
    #[arg(long, default_value_t = crate::studies::truth::bound::DEFAULT_PPD, value_parser = crate::studies::truth::bound::parse_ppd)]
    pub ppd: f64,
    /// The Vulkan device and the validation layer.
    #[command(flatten)]
    pub gpu: GpuArgs,
}

/// `error-model`'s arguments.
#[derive(Args)]
pub struct ErrorModelArgs {
    /// A built-in scene (default), the path of a .toml scene file, or a model file: .obj, .gltf, .glb, .ply, .stl
    /// (framed automatically).
    #[arg(long, default_value = "default")]
    pub scene: String,
    /// How a model opened as `scene` is viewed.
    #[command(flatten)]
    pub model: ModelArgs,
    /// The declared reflection model of objects without their own `reflect` (the demo's first view's). Default:
    /// the model the scene's materials declare (gltf for a glTF file), else blinn-phong.
    #[arg(long, value_parser = parse::<Reflection>)]
    pub reflect: Option<Reflection>,
    /// Samples per pixel the frames are drawn with (as the demo's --msaa). Default: the scene's `msaa`, else 1.
    #[arg(long, value_parser = parse::<crate::model::Samples>)]
    pub msaa: Option<crate::model::Samples>,
    /// A small fit (three sizes, one direction): for tests, not for planning.
    #[arg(long)]
    pub quick: bool,
    /// Also measure every candidate from held-back views and report predicted against measured.
    #[arg(long)]
    pub check: bool,
    /// Write the models (and the check) as JSON here, a Markdown summary beside it.
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Where models are cached (default: ~/.cache/shadelab/error-models); `none` fits without reading or writing it.
    #[arg(long)]
    pub cache: Option<PathBuf>,
    /// FLIP's viewing condition in pixels per degree of visual angle: 67 (FLIP's default) is a 0.7 m wide 4K
    /// display seen from 0.7 m; a viewer twice as far sees twice as many, and forgives smaller faults.
    #[arg(long, default_value_t = crate::studies::truth::bound::DEFAULT_PPD, value_parser = crate::studies::truth::bound::parse_ppd)]
    pub ppd: f64,
    /// The Vulkan device and the validation layer.
    #[command(flatten)]
    pub gpu: GpuArgs,
}

/// `demo`'s arguments.
#[derive(Args)]
pub struct DemoArgs {
    /// The scene and the first view's variant.
    #[command(flatten)]
    pub view: ViewArgs,
    /// Split views, each INTERP/REFLECT, comma-separated (2 to 4), e.g. flat/phong,gouraud/phong,phong/phong.
    #[arg(long, value_delimiter = ',', value_parser = parse::<Variant>)]
    pub compare: Vec<Variant>,
    /// fifo, mailbox or immediate (falls back to fifo where unsupported).
    #[arg(long, default_value = "fifo", value_parser = parse::<PresentMode>)]
    pub present_mode: PresentMode,
    /// Window size in physical pixels, WIDTHxHEIGHT. Default: 1024x768, or less where the screen is smaller
    #[arg(long, value_parser = parse_size)]
    pub size: Option<(u32, u32)>,
    /// Samples per pixel (MSAA): 1 = off, or a count the device offers. Default: the scene's `msaa`, else 1.
    #[arg(long, value_parser = parse::<crate::model::Samples>)]
    pub msaa: Option<crate::model::Samples>,
    /// Render this many frames (at least 1), then exit.
    #[arg(long, value_parser = clap::value_parser!(u64).range(1..))]
    pub frames: Option<u64>,
    /// With --frames: save the last frame as a PNG.
    #[arg(long, requires = "frames")]
    pub screenshot: Option<PathBuf>,
    /// Replay scripted input (see `shadelab::app::demo::script` for the commands); exits when it ends.
    #[arg(long)]
    pub script: Option<PathBuf>,
    /// Show each view's label (variant, tessellation, samples, GPU time, FLIP against the exact reference);
    /// L switches. `off` gives frames with nothing drawn over the views.
    #[arg(long, value_enum, default_value = "on")]
    pub labels: OnOff,
    /// Open the lab panel at the start (F1 shows and hides it).
    #[arg(long)]
    pub panel: bool,
    /// Ordered (8x8 Bayer) dithering of the window's 8-bit codes instead of exact rounding.
    #[arg(long)]
    pub dither: bool,
    /// Who makes the window's codes: exact (code for code what `render` writes to a PNG) or driver (linear colour
    /// into the sRGB swapchain, the driver's encoder rounding it: at one sample within a code of exact). Default: driver (a
    /// fifth less GPU time a frame on the default scene here: docs/lab/window-encode.md); exact with --dither.
    #[arg(long, value_enum)]
    pub encode: Option<Encode>,
    /// Live planning: every frame, each object drawn with the cheapest variant and tessellation its error model
    /// predicts within TOLERANCE over the object's own pixels (its FLIP mean, e.g. 0.02, at most 0.25, and its 99th
    /// percentile within ten times that). Models are fitted once per material and device (`shadelab error-model`
    /// does it ahead) and cached.
    #[arg(long, value_name = "TOLERANCE")]
    pub auto: Option<f64>,
    /// Fit error models with a small ladder (three sizes, one direction): quicker and coarser, for tests.
    #[arg(long)]
    pub quick_fit: bool,
    /// Where error models are cached (default: ~/.cache/shadelab/error-models); `none`: fitted every time.
    #[arg(long, value_name = "DIR")]
    pub model_cache: Option<PathBuf>,
    /// With --auto: how an object's error is bounded — over its own pixels, its FLIP mean within TOLERANCE and
    /// its 99th percentile within ten times it (object), or its share of the view's mean FLIP (image).
    #[arg(long, value_enum, default_value = "object")]
    pub weight: crate::studies::truth::bound::Weight,
    /// FLIP's viewing condition in pixels per degree of visual angle: 67 (FLIP's default) is a 0.7 m wide 4K
    /// display seen from 0.7 m; a viewer twice as far sees twice as many, and forgives smaller faults.
    #[arg(long, default_value_t = crate::studies::truth::bound::DEFAULT_PPD, value_parser = crate::studies::truth::bound::parse_ppd)]
    pub ppd: f64,

    /// Print the key and mouse bindings and exit.
    #[arg(long)]
    pub help_keys: bool,
    /// The Vulkan device and the validation layer.
    #[command(flatten)]
    pub gpu: GpuArgs,
}

/// `bench`'s arguments.
#[derive(Args)]
pub struct BenchArgs {
    /// A built-in scene (default), the path of a .toml scene file, or a model file: .obj, .gltf, .glb, .ply, .stl
    /// (framed automatically).
    #[arg(long, default_value = "default")]
    pub scene: String,
    /// How a model opened as `scene` is viewed.
    #[command(flatten)]
    pub model: ModelArgs,
    /// `all` or comma-separated INTERP/REFLECT variants.
    #[arg(long, default_value = "all")]
    pub variants: String,
    /// Build ways, comma-separated: spec, pulled (flat without a geometry stage), uber, separate, floor.
    #[arg(long, value_delimiter = ',', default_value = "spec,pulled,uber,separate,floor", value_parser = parse::<Build>)]
    pub builds: Vec<Build>,
    /// Tessellations of the scene's shapes, comma-separated; `scene` keeps the scene's own.
    #[arg(long, value_delimiter = ',', default_value = "scene")]
    pub tess: Vec<String>,
    /// Image sizes, comma-separated WIDTHxHEIGHT.
    #[arg(long, value_delimiter = ',', default_value = "800x600", value_parser = parse_size)]
    pub size: Vec<(u32, u32)>,
    /// Frames measured per configuration.
    #[arg(long, default_value_t = 30)]
    pub frames: u32,
    /// Frames rendered before measuring.
    #[arg(long, default_value_t = 5)]
    pub warmup: u32,
    /// Folder for bench.json and bench.csv.
    #[arg(long, default_value = "bench-results")]
    pub out: PathBuf,
    /// An earlier bench.json to print ratios against.
    #[arg(long)]
    pub compare: Option<PathBuf>,
    /// A small, fast sweep (2 variants unless --variants names them, 160x120, 3 frames) to check the command.
    #[arg(long, conflicts_with_all = ["size", "frames", "warmup"])]
    pub quick: bool,
    /// Sections to run, comma-separated: draw (the timed sweep), creation (pipeline building), capture
    /// (readback and PNG cost), load (opening the model file --scene names, against parsing it with its format's
    /// crate). `--only draw` makes a sweep of draws fast.
    #[arg(long, value_delimiter = ',', default_value = "draw,creation,capture", value_enum)]
    pub only: Vec<crate::studies::bench::Section>,
    /// What the draws are timed into: srgb8, the 8-bit target a PNG is drawn into (the pass writing each
    /// colour's exact code), or float, the RGBA32F target an EXR is read from.
    #[arg(long, default_value = "srgb8", value_enum)]
    pub target: crate::gpu::capture::TargetKind,
    /// Who makes the 8-bit target's codes, comma-separated, each timed round-robin with the rest: exact (the
    /// pass writes each colour's exactly rounded code, what PNGs hold) or driver (linear colour into an sRGB
    /// target, the driver's encoder rounding it, as real-time renderers do).
    #[arg(long, value_delimiter = ',', default_value = "exact", value_enum)]
    pub encode: Vec<Encode>,
    /// The Vulkan device and the validation layer.
    #[command(flatten)]
    pub gpu: GpuArgs,
}

/// A switch given as `on` or `off`.
#[derive(Clone, Copy, clap::ValueEnum)]
#[allow(missing_docs)] // `on` and `off` say what they are; documented, clap would list them in every --help
pub enum OnOff {
    On,
    Off,
}

pub(crate) fn parse<T: std::str::FromStr<Err: std::fmt::Display>>(s: &str) -> Result<T, String> {
    s.parse().map_err(|e: T::Err| e.to_string())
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
