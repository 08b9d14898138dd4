//! The demo as a lab: an egui side panel (F1) that edits every parameter, a label in each view (variant,
//! tessellation, samples, GPU time, FLIP against the exact reference), error views (one view showing another's
//! FLIP map) and picking. The UI only proposes [`Edit`]s; the demo applies them through the same code as the
//! script's `set` commands, so what the panel does is what a script can do and test.

mod labels;
mod panel;
mod ui;
mod widgets;

pub use ui::Lab;

use std::collections::VecDeque;
use std::time::Instant;

use super::controls::{Action, Controls};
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
