//! What the window counts while it draws: frames, rebuilds, GPU times of the views, the UI and live planning's
//! baseline, how often the UI was drawn anew, and pipelines built; the demo's exit summary prints them.

/// Counters the demo reports at exit.
#[derive(Debug, Clone, Copy, Default)]
pub struct Stats {
    /// Frames presented.
    pub frames: u64,
    /// Swapchain rebuilds (the first creation not counted).
    pub rebuilds: u32,
    /// Who made the views' codes at the last rebuild (the driver only where asked and the swapchain is sRGB).
    pub encode: crate::model::shading::Encode,
    /// GPU time of the last timed frame's views (the UI excluded).
    pub gpu_ms: Option<f64>,
    /// GPU time of each view in the last timed frame.
    pub view_ms: [f64; 4],
    /// Per view: the sum of its GPU times over `view_frames` timed frames that drew it.
    pub view_ms_sum: [f64; 4],
    /// Per view: timed frames that drew it.
    pub view_frames: [u64; 4],
    /// GPU time of the last timed frame's UI overlay.
    pub ui_ms: Option<f64>,
    /// Sum of the views' GPU times (UI excluded) over `timed_frames`.
    pub gpu_ms_sum: f64,
    /// Frames whose timestamps were read.
    pub timed_frames: u64,
    /// Sum of the UI overlay's GPU times over `ui_frames` timed frames that drew it.
    pub ui_ms_sum: f64,
    /// Timed frames that drew the UI.
    pub ui_frames: u64,
    /// Frames that showed the UI.
    pub ui_shown: u64,
    /// Of those, the frames that drew it anew (the others laid the image of the last over the views).
    pub ui_redraws: u64,
    /// Of those, the frames that drew it anew only where it changed.
    pub ui_partial_redraws: u64,
    /// Times the UI's texture changes (egui's own: the font atlas) waited for the device.
    pub ui_texture_waits: u64,
    /// Error maps uploaded in a frame's command buffer (none waits for the device).
    pub error_maps: u64,
    /// The last frame that drew the baseline (live planning's all-finest choice in view 0's area): view 0's GPU
    /// time and the baseline's.
    pub baseline_ms: Option<(f64, f64)>,
    /// Sums over the timed frames that drew the baseline: its times, and view 0's on the same frames.
    pub baseline_ms_sum: f64,
    /// View 0's time summed over the frames that drew the baseline.
    pub planned_ms_sum: f64,
    /// Timed frames that drew the baseline.
    pub baseline_frames: u64,
    /// Pipelines built when the swapchain format became known (every variant).
    pub pipelines_up_front: usize,
    /// Pipelines built later, while frames were drawn (zero: switching never compiles).
    pub pipelines_on_demand: usize,
}
