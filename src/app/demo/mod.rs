//! `shadelab demo`: a winit window with a swapchain, live switching between the prebuilt variants, split
//! views comparing variants side by side, an orbit camera, a lab panel and per-view labels (egui), error views
//! measured in the background, and a scripted mode for tests and screenshots.

mod actions;
mod app;
pub mod controls;
mod error_maps;
mod events;
mod frame_times;
mod lab;
pub mod measure;
mod overlay;
mod pick;
pub(crate) mod planning;
mod renderer;
mod run;
pub mod script;
mod stats;
mod ui_boxes;
mod ui_cache;
mod window_ui;

use std::path::PathBuf;

use crate::gpu::vk::{DeviceSelector, PresentMode};
use crate::model::scene::Scene;
use crate::model::shading::Variant;
pub use renderer::{Drawn, FRAMES_IN_FLIGHT, WindowRenderer};
pub use run::run;
use script::Line;
pub use stats::Stats;

/// The most one mesh may take when the demo re-tessellates live (the mesh is rebuilt, its normals and vertex order
/// made again, and uploaded while the window waits): 64 MiB. At the 1 GiB a mesh may take, a few key presses froze
/// the window for tens of seconds and took gigabytes. Scene files and `render` may still ask for `MAX_MESH_BYTES`.
pub const LIVE_MESH_BYTES: u64 = 64 << 20;

/// How to run the demo.
#[derive(Debug, Clone)]
pub struct DemoOptions {
    /// What to show.
    pub scene: Scene,
    /// The scene file's path and text (for saving the edited scene).
    pub source: (PathBuf, String),
    /// The first view's variant.
    pub variant: Variant,
    /// Where the views interpolate at the start (N switches).
    pub space: crate::model::shading::InterpSpace,
    /// Variants of split views (empty: one view).
    pub compare: Vec<Variant>,
    /// Presentation mode.
    pub present_mode: PresentMode,
    /// Window size in physical pixels (`None`: [`DEFAULT_SIZE`], or less on a smaller screen).
    pub size: Option<[u32; 2]>,
    /// Samples per pixel (MSAA).
    pub msaa: crate::model::Samples,
    /// Exit after this many frames.
    pub frames: Option<u64>,
    /// Save the last frame here (with `frames`) before exiting.
    pub screenshot: Option<PathBuf>,
    /// Scripted input (`--script`; `None` without one): the demo exits when it ends, an empty one at once.
    pub script: Option<Vec<Line>>,
    /// Validation layer.
    pub validation: bool,
    /// Device choice.
    pub device: DeviceSelector,
    /// Where the pipeline cache is loaded from and saved to.
    pub pipeline_cache: Option<PathBuf>,
    /// Start with the per-view labels shown (L switches).
    pub labels: bool,
    /// Start with the lab panel shown (F1 switches).
    pub panel: bool,
    /// Ordered dithering of the window's 8-bit codes instead of exact rounding.
    pub dither: bool,
    /// Who makes the window's codes ([`WINDOW_ENCODE`] unless asked).
    pub encode: crate::model::shading::Encode,
    /// Live planning from the start, at this tolerance (each object's mean FLIP over its own pixels, or under
    /// the image weight a view's).
    pub auto: Option<f64>,
    /// How live planning's tolerance bounds an object.
    pub weight: crate::studies::truth::bound::Weight,
    /// FLIP's viewing condition, pixels per degree (the lab's measurements and live planning's models).
    pub ppd: f64,
    /// Fit error models with the small ladder (for tests: quicker, coarser).
    pub quick_fit: bool,
    /// Where error models are cached (`None`: not at all).
    pub model_cache: Option<PathBuf>,
}

/// What a finished run reports.
#[derive(Debug, Clone)]
pub struct DemoReport {
    /// Frame counters.
    pub stats: Stats,
    /// Validation errors and warnings seen (zero when the layer is off).
    pub validation_messages: u32,
    /// Event-loop wake-ups that drew nothing because the window had no area.
    pub idle_ticks: u64,
    /// Where the labels were in the last frame, physical pixels (x, y, width, height).
    pub label_boxes: Vec<[u32; 4]>,
    /// Where the lab panel was in the last frame, if shown.
    pub panel_box: Option<[u32; 4]>,
    /// Error measurements finished.
    pub measurements: u64,
    /// Seconds they took, summed (on the measuring thread, not the frames').
    pub measuring_seconds: f64,
    /// Live planning's choices and checks, per object (empty when it was never on).
    pub planning: Vec<String>,
}

/// The window's size when none is asked for, on a screen large enough (physical pixels).
pub const DEFAULT_SIZE: [u32; 2] = [1024, 768];

/// Who makes the window's codes unless `--encode` says (docs/lab.md, "The window's encode").
pub const WINDOW_ENCODE: crate::model::shading::Encode = crate::model::shading::Encode::Driver;
