//! The lab's UI for one window: egui's context and its winit state, run once a frame over the panel and the
//! labels, and what they drew where (the boxes the UI cache redraws and the views avoid).

use winit::window::Window;

use super::super::controls::Controls;
use super::super::overlay::UiFrame;
use super::super::stats::Stats;

use super::{Edit, HISTORY_SECONDS, LABEL_REFRESH_SECONDS, LabInput, LabState, ShownError, labels, panel};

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
                self.panel_box.is_some_and(|b| super::super::controls::contains(b, at))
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
            || controls.visible().iter().any(|v| matches!(v.shows, super::super::controls::Shows::ErrorOf(_)))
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
