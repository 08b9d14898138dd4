//! The window's GPU times, frame by frame: a timestamp marked between the frame's steps — the start, after the
//! clear, after live planning's baseline and after its wiping (both at once on frames without one), after each
//! of up to four views, after the views' scope (resolve and copies), after the UI — read once the frame's fence
//! is waited, into the demo's [`Stats`]. The clear is timed apart, so the first view's time is comparable with
//! the others'; the UI is timed apart from the views.

use std::sync::Arc;

use super::stats::Stats;
use crate::gpu::vk::{Context, Recording, Result, TimestampPool};

/// Timestamp marks a frame.
const MARKS: u32 = 10;

/// The intervals between marks: the clear, the baseline, its wiping, the first view, the views' scope, the UI.
const CLEAR: usize = 0;
const BASELINE: usize = 1;
const FIRST_VIEW: usize = 3;
const VIEWS_SCOPE: usize = 7;
const UI: usize = 8;

/// The views a frame has marks for (the most a layout tiles).
const VIEWS: usize = 4;

/// What a frame drew, which says what its times are of.
#[derive(Debug, Clone, Copy, Default)]
pub struct Drew {
    /// How many views.
    pub views: usize,
    /// Live planning's baseline, in view 0's area.
    pub baseline: bool,
    /// The UI overlay.
    pub ui: bool,
}

/// The frames' timestamps, a set of marks per frame slot (none where the device has no timestamps).
pub struct FrameTimes {
    pool: Option<TimestampPool>,
    /// Per slot: what its last frame drew.
    drew: Vec<Drew>,
}

impl FrameTimes {
    /// Marks for `slots` frames in flight.
    pub fn new(ctx: &Arc<Context>, slots: usize) -> Result<Self> {
        Ok(Self { pool: TimestampPool::with_marks(ctx, slots, MARKS)?, drew: vec![Drew::default(); slots] })
    }

    /// Resets `slot`'s marks and marks the frame's start (outside rendering).
    pub fn begin(&mut self, rec: &mut Recording<'_>, slot: usize) {
        if let Some(t) = self.pool.as_mut() {
            t.begin(rec, slot);
        }
    }

    /// Marks the end of the step just recorded.
    pub fn mark(&mut self, rec: &Recording<'_>, slot: usize) {
        if let Some(t) = self.pool.as_mut() {
            t.mark(rec, slot);
        }
    }

    /// Marks the views a frame of `drawn` views did not draw, so that the marks after them keep their places.
    pub fn skip_views(&mut self, rec: &Recording<'_>, slot: usize, drawn: usize) {
        for _ in drawn..VIEWS {
            self.mark(rec, slot);
        }
    }

    /// Marks the frame's end and notes what it drew.
    pub fn end(&mut self, rec: &Recording<'_>, slot: usize, drew: Drew) {
        self.drew[slot] = drew;
        if let Some(t) = self.pool.as_mut() {
            t.end(rec, slot);
        }
    }

    /// Adds the times of `slot`'s finished frame to `stats` (nothing where it has none to read). The slot's
    /// commands were waited for.
    pub fn read(&mut self, slot: usize, stats: &mut Stats) -> Result<()> {
        let Some(marks) = self.pool.as_mut().map(|t| t.read_intervals(slot)).transpose()?.flatten() else {
            return Ok(());
        };
        let drew = self.drew[slot];
        stats.view_ms.copy_from_slice(&marks[FIRST_VIEW..FIRST_VIEW + VIEWS]);
        for v in 0..drew.views {
            stats.view_ms_sum[v] += marks[FIRST_VIEW + v];
            stats.view_frames[v] += 1;
        }
        let views: f64 = marks[CLEAR] + marks[FIRST_VIEW..=VIEWS_SCOPE].iter().sum::<f64>();
        stats.gpu_ms = Some(views);
        stats.gpu_ms_sum += views;
        stats.timed_frames += 1;
        if drew.baseline {
            stats.baseline_ms = Some((marks[FIRST_VIEW], marks[BASELINE]));
            stats.baseline_ms_sum += marks[BASELINE];
            stats.planned_ms_sum += marks[FIRST_VIEW];
            stats.baseline_frames += 1;
        }
        if drew.ui {
            stats.ui_ms = Some(marks[UI]);
            stats.ui_ms_sum += marks[UI];
            stats.ui_frames += 1;
        } else {
            stats.ui_ms = None;
        }
        Ok(())
    }
}
