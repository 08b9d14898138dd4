//! The plan judged by the window's own timings: every frame that times live planning's all-finest baseline
//! gives view 0's planned time beside it; a plan measured slower than the choice it is meant to beat
//! ([`planner::measured_slower`]) is given up for it until the plan changes.

use crate::studies::live::planner;

/// Live planning times its all-finest baseline once in this many frames.
pub(crate) const BASELINE_EVERY: u64 = 30;

/// Baseline frames that must be timed before the summary states what planning saved: fewer say nothing.
pub const SAVINGS_AFTER: u64 = 20;

/// The exit summary's saving line: view 0's mean GPU time planned against the all-finest baseline over the
/// `frames` that timed both (`planned_sum`, `finest_sum` their sums, ms), or "not yet measured" under
/// [`SAVINGS_AFTER`] of them — one or two frames are noise, not a measurement.
pub fn savings(frames: u64, planned_sum: f64, finest_sum: f64) -> String {
    if frames < SAVINGS_AFTER {
        return format!(
            "live planning: planned / all-finest not yet measured ({frames} of the {SAVINGS_AFTER} frames that must \
             time both; the baseline is timed every {} frames)",
            BASELINE_EVERY
        );
    }
    let (planned, finest) = (planned_sum / frames as f64, finest_sum / frames as f64);
    format!(
        "live planning: view 0 {planned:.3} ms GPU against {finest:.3} ms for the all-finest choice, timed in the \
         same {frames} frames (planned / all-finest = {:.3})",
        planned / finest
    )
}

/// The current plan's timings and whether it was given up.
#[derive(Default)]
pub struct Judge {
    /// The current plan's GPU time in view 0 beside the all-finest choice's, each pair from one frame.
    timings: Vec<(f64, f64)>,
    /// The medians (plan, all-finest) that showed the current plan slower.
    given_up: Option<(f64, f64)>,
    /// How many times a plan was given up.
    pub times: u32,
}

impl Judge {
    /// Another plan (or scene): timed afresh, drawn unless it measures slower too.
    pub fn reset(&mut self) {
        self.timings.clear();
        self.given_up = None;
    }

    /// Whether the current plan was given up for the all-finest choice.
    pub fn given_up(&self) -> bool {
        self.given_up.is_some()
    }

    /// Takes one frame's GPU times of view 0 as planned and of the all-finest choice (drawn in the same frame).
    pub fn timed(&mut self, planned_ms: f64, finest_ms: f64) {
        if self.given_up.is_some() {
            return;
        }
        self.timings.push((planned_ms, finest_ms));
        if let Some((plan, finest)) = planner::measured_slower(&self.timings) {
            log::warn!(
                "live planning: the plan measured {plan:.2} ms a frame against {finest:.2} ms for the all-finest \
                 choice over {} frames (its error models' timings do not hold here now); the all-finest choice is \
                 drawn until the plan changes",
                self.timings.len()
            );
            self.given_up = Some((plan, finest));
            self.times += 1;
        }
    }

    /// The line saying the plan was given up, while it is.
    pub fn line(&self) -> Option<String> {
        self.given_up
            .map(|(plan, finest)| format!("plan measured slower ({plan:.2} ms against {finest:.2}): all-finest drawn"))
    }

    /// The exit summary's line, if a plan was ever given up.
    pub fn summary(&self) -> Option<String> {
        (self.times > 0).then(|| {
            format!("plan: given up for the all-finest choice {} time(s), measured slower in the window", self.times)
        })
    }
}
