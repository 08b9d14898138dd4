//! The demo as a lab: an egui side panel (F1) that edits every parameter, a label in each view (variant,
//! tessellation, samples, GPU time, FLIP against the exact reference), error views (one view showing another's
//! FLIP map) and picking. The UI only proposes [`Edit`]s; the demo applies them through the same code as the
//! script's `set` commands, so what the panel does is what a script can do and test.

mod labels;
mod panel;
mod widgets;

use std::collections::VecDeque;
use std::time::Instant;

use winit::window::Window;

use super::controls::{Action, Controls};
use super::overlay::UiFrame;
use super::stats::Stats;
use crate::model::Samples;
use crate::model::scene::Scene;

/// Seconds of GPU time the panel's plot shows.
const HISTORY_SECONDS: f64 = 5.0;

/// A change the UI asks for.
#[derive(Debug, Clone, PartialEq)]
pub enum Edit {
    /// A setting by name, as the script's `set PATH VALUE…` (scene settings and `view.N.…`).
    Set(String, Vec<String>),
    /// What a key does.
    Act(Action),
}

/// What the UI shows of the demo's state in one frame.
pub struct LabInput<'a> {
    /// The scene as drawn.
    pub scene: &'a Scene,
    /// Views, layout, interpolation space.
    pub controls: &'a Controls,
    /// The views' rectangles in physical pixels.
    pub rects: &'a [[u32; 4]],
    /// Frame counters and GPU times.
    pub stats: &'a Stats,
    /// Samples per pixel.
    pub samples: Samples,
    /// The most bytes one mesh may take live (the device's budget and the demo's 64 MiB): bounds the tessellation the
    /// panel offers.
    pub mesh_budget: u64,
    /// The demo's state generation (to tell a current measurement from a stale one).
    pub generation: u64,
    /// The last message (a refused edit, a saved file), shown in the panel.
    pub status: &'a str,
    /// Live planning's lines for view 0's label (empty when off).
    pub plan: &'a [String],
    /// The tolerance of a view's FLIP under live planning with the view-share weight (a view over it is marked;
    /// under the object weight each object's own line says).
    pub tolerance: Option<f64>,
    /// Live planning: whether on and its tolerance (`None`: never turned on).
    pub planning: Option<(bool, f64)>,
    /// Live planning's tables.
    pub units: &'a [crate::app::demo::planning::Unit],
    /// How live planning's tolerance bounds an object.
    pub weight: crate::studies::truth::bound::Weight,
}

/// One view's measured error: the generation measured, the mean FLIP and the map as the UI's texture.
struct ShownError {
    generation: u64,
    flip: f64,
    map: egui::TextureId,
}

/// What the panel and labels show besides the demo's state: the selection, measurements, recent GPU times.
pub struct LabState {
    /// The object the material editor edits.
    pub selected: usize,
    /// Per view: its latest measured error (a view of a measurement under way has its new one as soon as it
    /// is measured, the others keep their last).
    errors: Vec<Option<ShownError>>,
    /// The latest whole measurement: its generation and seconds taken.
    measured: Option<(u64, f64)>,
    /// Per view: (seconds since start, GPU ms) of recent frames.
    history: [VecDeque<(f64, f64)>; 4],
    /// Live planning's all-finest baseline, timed in view 0's area every so many frames: (seconds, GPU ms).
    baseline: VecDeque<(f64, f64)>,
    /// How many frames that timed the baseline were recorded.
    baseline_seen: u64,
    /// The GPU times the labels show, refreshed a few times a second (digits changing every frame are unreadable),
    /// and when they were.
    label_ms: ([Option<f64>; 4], f64),
    /// The UI overlay's GPU time as the panel shows it, refreshed with the labels.
    ui_ms: Option<f64>,
    start: Instant,
}

/// Seconds of recent frames a label's GPU time averages (a single frame's time jitters too much to read).
const LABEL_AVERAGE_SECONDS: f64 = 1.0;

/// Seconds between updates of the labels' GPU times (and the panel's plot): the UI is drawn anew only when
/// something in it changes, so this also sets how often it is.
const LABEL_REFRESH_SECONDS: f64 = 1.0;

impl LabState {
    /// View `i`'s mean GPU time over the last [`LABEL_AVERAGE_SECONDS`] (`None` before a timed frame).
    pub fn recent_ms(&self, i: usize) -> Option<f64> {
        let history = self.history.get(i)?;
        let (latest, _) = *history.back()?;
        let recent: Vec<f64> =
            history.iter().rev().take_while(|(t, _)| latest - t <= LABEL_AVERAGE_SECONDS).map(|p| p.1).collect();
        Some(recent.iter().sum::<f64>() / recent.len() as f64)
    }

    /// View `i`'s GPU time as its label shows it.
    pub fn label_ms(&self, i: usize) -> Option<f64> {
        self.label_ms.0.get(i).copied().flatten()
    }
}

impl Default for LabState {
    fn default() -> Self {
        Self {
            selected: 0,
            errors: Vec::new(),
            measured: None,
            history: Default::default(),
            baseline: VecDeque::new(),
            baseline_seen: 0,
            label_ms: ([None; 4], f64::NEG_INFINITY),
            ui_ms: None,
            start: Instant::now(),
        }
    }
}

/// The UI's state.
pub struct Lab {
    ctx: egui::Context,
    winit: egui_winit::State,
    /// Whether the side panel is shown.
    pub panel: bool,
    /// Whether the per-view labels are shown.
    pub labels: bool,
    /// Selection, measurements and GPU time history.
    pub state: LabState,
    /// Where the labels were drawn in the last frame, physical pixels (x, y, width, height).
    pub label_boxes: Vec<[u32; 4]>,
    /// Where the panel was drawn in the last frame (physical pixels), if it was.
    pub panel_box: Option<[u32; 4]>,
}

impl Lab {
    /// The UI for `window`.
    pub fn new(window: &Window, panel: bool, labels: bool) -> Self {
        let ctx = egui::Context::default();
        let winit = egui_winit::State::new(
            ctx.clone(),
            egui::ViewportId::ROOT,
            window,
            Some(window.scale_factor() as f32),
            None,
            None,
        );
        Self { ctx, winit, panel, labels, state: LabState::default(), label_boxes: Vec::new(), panel_box: None }
    }

    /// Passes a window event to egui; true when egui used it (the demo then ignores it).
    pub fn on_event(&mut self, window: &Window, event: &winit::event::WindowEvent) -> bool {
        self.winit.on_window_event(window, event).consumed
    }

    /// Whether a press at window pixel `at` belongs to the UI (a click there is not a pick, a drag not an orbit):
    /// the UI is dragging, or `at` is on the panel or on a popup (a combo box's list). Decided from `at` and last
    /// frame's layout, not egui's idea of the pointer, which lags a frame behind a fast press.
    pub fn owns_press(&self, at: glam::Vec2) -> bool {
        if !self.shown_anything() {
            return false;
        }
        if self.ctx.egui_is_using_pointer() {
            return true;
        }
        let p = egui::Pos2::new(at.x, at.y) / self.ctx.pixels_per_point();
        match self.ctx.layer_id_at(p) {
            None => false,
            // The root layer covers the window; of it only the panel is the UI's.
            Some(layer) if layer.order == egui::Order::Background => {
                self.panel_box.is_some_and(|b| super::controls::contains(b, at))
            }
            Some(_) => true,
        }
    }

    /// Whether a text field has the keyboard (keys then do not reach the demo).
    pub fn wants_keyboard(&self) -> bool {
        self.ctx.egui_wants_keyboard_input()
    }

    fn shown_anything(&self) -> bool {
        self.panel || self.labels
    }

    /// Whether anything of the UI is drawn this frame: the panel, the labels or an error view — each of which
    /// shows the error measurement, so this is also whether it is wanted.
    pub fn active(&self, controls: &Controls) -> bool {
        self.shown_anything()
            || controls.visible().iter().any(|v| matches!(v.shows, super::controls::Shows::ErrorOf(_)))
    }

    /// The generation of the latest measurement.
    pub fn measured_generation(&self) -> Option<u64> {
        self.state.measured.as_ref().map(|m| m.0)
    }

    /// Takes view `view`'s error as measured for `generation`, with its FLIP map as the texture `map`.
    pub fn set_view_error(&mut self, generation: u64, view: usize, flip: f64, map: egui::TextureId) {
        let errors = &mut self.state.errors;
        if errors.len() <= view {
            errors.resize_with(view + 1, || None);
        }
        errors[view] = Some(ShownError { generation, flip, map });
    }

    /// Takes the end of a measurement (its views were set before).
    pub fn set_measured(&mut self, generation: u64, seconds: f64) {
        self.state.measured = Some((generation, seconds));
    }

    /// Records the last frame's per-view GPU times for the plot.
    pub fn record_times(&mut self, stats: &Stats, views: usize) {
        let now = self.state.start.elapsed().as_secs_f64();
        for (i, history) in self.state.history.iter_mut().enumerate() {
            if i < views && stats.gpu_ms.is_some() {
                history.push_back((now, stats.view_ms[i]));
            }
            // Kept a refresh longer than the plot shows: the plot draws up to the last refresh.
            while history.front().is_some_and(|(t, _)| now - t > HISTORY_SECONDS + LABEL_REFRESH_SECONDS) {
                history.pop_front();
            }
        }
        let state = &mut self.state;
        if stats.baseline_frames > state.baseline_seen {
            state.baseline_seen = stats.baseline_frames;
            state.baseline.extend(stats.baseline_ms.map(|(_, finest)| (now, finest)));
        }
        while state.baseline.front().is_some_and(|(t, _)| now - t > HISTORY_SECONDS + LABEL_REFRESH_SECONDS) {
            state.baseline.pop_front();
        }
        if now - state.label_ms.1 >= LABEL_REFRESH_SECONDS || (0..views).any(|i| state.label_ms.0[i].is_none()) {
            state.label_ms = (std::array::from_fn(|i| state.recent_ms(i)), now);
            state.ui_ms = stats.ui_ms.or(state.ui_ms);
        }
    }

    /// Runs the UI for one frame: what to draw, the texture changes, and the edits asked for.
    pub fn run(&mut self, window: &Window, input: &LabInput<'_>) -> (UiFrame, egui::TexturesDelta, Vec<Edit>) {
        let raw = self.winit.take_egui_input(window);
        let mut edits = Vec::new();
        let mut boxes = Vec::new();
        let mut panel_box = None;
        let mut opaque = None;
        let ctx = self.ctx.clone();
        let output = ctx.run_ui(raw, |ui| {
            let mut free = ui.ctx().content_rect();
            if self.panel {
                let panel = panel::show(ui, &mut self.state, input, &mut edits);
                free.max.x = free.max.x.min(panel.min.x);
                panel_box = Some(labels::to_pixels(panel, ui.ctx().content_rect(), ui.ctx().pixels_per_point()));
                opaque = Some(labels::inner_pixels(panel, ui.ctx().content_rect(), ui.ctx().pixels_per_point()));
            }
            boxes = labels::show(ui.ctx(), &self.state, self.labels, input, free);
        });
        self.label_boxes = boxes;
        self.panel_box = panel_box;
        self.winit.handle_platform_output(window, output.platform_output);
        let primitives = self.ctx.tessellate(output.shapes, output.pixels_per_point);
        (UiFrame { primitives, pixels_per_point: output.pixels_per_point, opaque }, output.textures_delta, edits)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_label_shows_the_mean_of_the_last_second() {
        let mut state = LabState::default();
        assert_eq!(state.recent_ms(0), None);
        state.history[0].extend([(0.0, 100.0), (1.0, 2.0), (1.3, 4.0), (1.5, 6.0)]);
        assert_eq!(state.recent_ms(0), Some(4.0), "the frame a second and a half before is not averaged in");
        assert_eq!(state.recent_ms(1), None);
        assert_eq!(state.recent_ms(9), None);
    }
}
