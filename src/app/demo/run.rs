//! The demo's entry point: the event loop runs the window's [`App`] until it ends, then the run's report.

use anyhow::Context as _;
use winit::event_loop::EventLoop;

use super::DemoOptions;
use super::app::App;

/// Opens the window and runs until it is closed, the frame count is reached or the script ends.
pub fn run(options: DemoOptions) -> anyhow::Result<super::DemoReport> {
    // winit's message ends with its own source location; keep only its reason.
    let event_loop = EventLoop::new().map_err(|e| {
        let text = e.to_string();
        let reason = text.rsplit_once(": ").map_or(text.as_str(), |(_, r)| r).trim_end_matches('.');
        anyhow::anyhow!(
            "cannot open a window: {reason} — set DISPLAY (X11) or WAYLAND_DISPLAY (Wayland), or run under Xvfb: \
             `xvfb-run shadelab demo`"
        )
    })?;
    let mut app = App::new(options);
    event_loop.run_app(&mut app).context("the window's event loop failed")?;
    if let Some(e) = app.error.take() {
        return Err(e);
    }
    let running = app.running.take();
    let stats = running.as_ref().map(|r| r.renderer.stats).unwrap_or_default();
    let counts = running.as_ref().and_then(|r| r.ctx.message_counts());
    let label_boxes = running.as_ref().map(|r| r.lab.label_boxes.clone()).unwrap_or_default();
    let panel_box = running.as_ref().and_then(|r| r.lab.panel_box);
    drop(running);
    let planning = app.planning.as_ref().map(|p| p.summary()).unwrap_or_default();
    let fitter_messages = app.planning.as_ref().map_or(0, |p| p.validation_messages());
    Ok(super::DemoReport {
        stats,
        validation_messages: counts.map_or(0, |c| c.total()) + fitter_messages,
        idle_ticks: app.idle_ticks,
        label_boxes,
        panel_box,
        measurements: app.measurements,
        measuring_seconds: app.measuring_seconds,
        planning,
    })
}
