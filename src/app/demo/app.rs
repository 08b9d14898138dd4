//! The demo's state: starting the window, script steps, and each frame's draw with its UI and error
//! measurement. What changes the state (settings by name, keys, clicks, files) is in `actions.rs`.

use std::path::PathBuf;
use std::sync::Arc;
use std::time::{Duration, Instant};

use anyhow::Context as _;
use glam::Vec2;
use raw_window_handle::{HasDisplayHandle, HasWindowHandle};
use winit::dpi::PhysicalSize;
use winit::event_loop::ActiveEventLoop;
use winit::window::Window;

use super::DemoOptions;
use super::controls::{Controls, Orbit};
use super::lab::{Lab, LabInput};
use super::measure::{Job, Measurer};
use super::planning::Planning;
use super::renderer::{Drawn, FrameRequest, WindowRenderer};
use super::script::{Line, Step};
use crate::gpu::capture::LINEAR_FORMAT;
use crate::gpu::vk::{Context, ContextOptions, WindowHandles};
use crate::model::Samples;
use crate::model::scene::{Camera, Scene};
use crate::studies::truth::bound::Weight;

/// How long the state must stay unchanged before its error is measured (an orbit drag is not measured frame by
/// frame).
const SETTLE: Duration = Duration::from_millis(250);

/// How long a script's `settle` waits for a measurement before it fails.
const SETTLE_TIMEOUT: Duration = Duration::from_secs(120);

/// How often still views are redrawn while live planning fits a model: to show the fit's progress and take up
/// the models that landed (each changes the plan).
pub(super) const FITTING_REFRESH: Duration = Duration::from_millis(250);

pub(super) struct Running {
    pub renderer: WindowRenderer,
    pub lab: Lab,
    pub ctx: Arc<Context>,
    // Dropped last: the surface in `ctx` refers to it.
    pub window: Arc<Window>,
}

pub(super) struct App {
    pub options: DemoOptions,
    pub scene: Scene,
    /// The camera of the scene as opened, for the camera reset.
    pub home: Camera,
    pub controls: Controls,
    pub orbit: Orbit,
    pub running: Option<Running>,
    pub error: Option<anyhow::Error>,
    pub script: std::collections::VecDeque<Line>,
    pub wait_frames: u32,
    /// A script `settle` waiting since then for the current state's measurement.
    pub settling: Option<Instant>,
    pub pending_screenshot: Option<PathBuf>,
    /// Where a script's `resize` not yet followed by a drawn frame is (the swapchain is rebuilt at that draw, and
    /// its failure names this line).
    pub resize_at: Option<String>,
    pub size: [u32; 2],
    /// The area the views tiled in the last frame (the window less the lab panel).
    pub views_size: [u32; 2],
    pub cursor: Vec2,
    pub dragging: Option<winit::event::MouseButton>,
    /// Where the left button went down (a release near it is a click, which picks).
    pub pressed_at: Option<Vec2>,
    pub idle_ticks: u64,
    pub title_at: Instant,
    pub frames_at_title: u64,
    /// Bumped by every change that can change a view's pixels.
    pub generation: u64,
    /// Bumped by every upload of the scene's geometry (the measurement keeps its ray-casting structures until then).
    pub geometry: u64,
    pub changed_at: Instant,
    /// The last input event (a key, the mouse): the UI may answer it, so frames are drawn.
    pub input_at: Instant,
    /// When the last frame was drawn.
    pub drawn_at: Instant,
    /// When the measurement in progress started.
    pub measuring_since: Instant,
    pub measurer: Measurer,
    /// The frame (counted) whose views were asked for and have not come back yet.
    pub capture_pending: Option<u64>,
    pub measurements: u64,
    /// Seconds the measurements took, summed.
    pub measuring_seconds: f64,
    pub status: String,
    /// Live planning, once asked for (`--auto`, the panel).
    pub planning: Option<Planning>,
    /// What the last verification of the plan said (a script's `settle` prints it).
    pub plan_check: Vec<String>,
    /// How many frames that timed live planning's baseline have been handed to it.
    pub baseline_seen: u64,
}

impl App {
    pub fn new(options: DemoOptions) -> Self {
        let mut controls = Controls::new(options.variant, &options.compare);
        controls.space = options.space;
        let planning = options.auto.map(|tolerance| new_planning(&options, &options.scene, tolerance));
        Self {
            planning,
            plan_check: Vec::new(),
            baseline_seen: 0,
            scene: options.scene.clone(),
            home: options.scene.camera,
            orbit: Orbit::new(options.scene.camera),
            controls,
            script: options.script.iter().flatten().cloned().collect(),
            size: options.size.unwrap_or(super::DEFAULT_SIZE),
            views_size: options.size.unwrap_or(super::DEFAULT_SIZE),
            options,
            running: None,
            error: None,
            wait_frames: 0,
            resize_at: None,
            settling: None,
            pending_screenshot: None,
            cursor: Vec2::ZERO,
            dragging: None,
            pressed_at: None,
            idle_ticks: 0,
            title_at: Instant::now(),
            frames_at_title: 0,
            generation: 0,
            geometry: 0,
            changed_at: Instant::now(),
            input_at: Instant::now(),
            drawn_at: Instant::now(),
            measuring_since: Instant::now(),
            measurer: Measurer::new(),
            capture_pending: None,
            measurements: 0,
            measuring_seconds: 0.0,
            status: String::new(),
        }
    }

    pub fn fail(&mut self, event_loop: &ActiveEventLoop, error: anyhow::Error) {
        self.error.get_or_insert(error);
        event_loop.exit();
    }

    /// Whether frames wait while the views' error is measured: nothing has changed or been touched since it
    /// started (and no script step counts frames), so the measurement gets every core and the window shows what
    /// it showed — but for a frame that shows a view measured ahead of the rest.
    pub fn paused_for_measuring(&mut self) -> bool {
        self.wait_frames == 0
            && self.changed_at < self.measuring_since
            && self.input_at < self.measuring_since
            && self.measurer.busy()
            && !self.measurer.has_views()
    }

    /// Whether the views are held as they are while live planning fits a model: nothing changed since the last
    /// frame (no input, no edit, no script frames or capture owed) and that frame is under [`FITTING_REFRESH`]
    /// old. The fit times its candidates on this device and measures them on the cores, so frames drawn
    /// meanwhile would slow it and disturb its timings; a model that lands is taken up at the next refresh.
    pub fn paused_for_fitting(&self) -> bool {
        self.wait_frames == 0
            && self.capture_pending.is_none()
            && self.pending_screenshot.is_none()
            && self.changed_at < self.drawn_at
            && self.input_at < self.drawn_at
            && self.drawn_at.elapsed() < FITTING_REFRESH
            && self.planning.as_ref().is_some_and(|p| p.on && p.fitting())
    }

    /// The area the views tile: the window, less the lab panel where it is shown (as last drawn), so the panel
    /// never covers a view.
    pub fn views_area(&self) -> [u32; 2] {
        let panel = self.running.as_ref().and_then(|r| r.lab.panel.then_some(r.lab.panel_box).flatten());
        match panel {
            Some(b) if b[0] > 0 => [b[0].min(self.size[0]), self.size[1]],
            _ => self.size,
        }
    }

    /// Notes that the views' pixels may have changed: the error measurement starts again.
    pub fn touch(&mut self) {
        self.generation += 1;
        self.changed_at = Instant::now();
    }

    pub fn start(&mut self, event_loop: &ActiveEventLoop) -> anyhow::Result<()> {
        if self.options.size.is_none()
            && let Some(screen) = event_loop.primary_monitor().map(|m| m.size())
        {
            self.size = fit_to_screen(super::DEFAULT_SIZE, [screen.width, screen.height]);
        }
        let attributes = Window::default_attributes()
            .with_title("shadelab")
            .with_inner_size(PhysicalSize::new(self.size[0], self.size[1]));
        let window = Arc::new(event_loop.create_window(attributes).context("cannot create the window")?);
        let display = window.display_handle().context("no display handle")?.as_raw();
        let raw_window = window.window_handle().context("no window handle")?.as_raw();
        // SAFETY: `Running` keeps the window (its last field, dropped last) until the renderer and context — the
        // only holders of the surface — are gone; nothing else keeps a clone of the context.
        let handles = unsafe { WindowHandles::new(display, raw_window) };
        let ctx = Context::new(&ContextOptions {
            validation: self.options.validation,
            device: self.options.device.clone(),
            pipeline_cache: self.options.pipeline_cache.clone(),
            window: Some(handles),
            mask: None,
        })?;
        // A count the device lacks, named where it came from (a scene file's `msaa` line, or --msaa).
        let asked = (self.options.msaa != self.scene.msaa).then_some(self.options.msaa);
        Samples::for_scene(&ctx, asked, (self.scene.msaa, &self.options.source.0), LINEAR_FORMAT)
            .map_err(anyhow::Error::msg)?;
        let size = window.inner_size();
        self.size = [size.width, size.height];
        let mut renderer =
            WindowRenderer::new(&ctx, &self.scene, self.options.present_mode, self.size, self.options.msaa)?;
        renderer.set_dither(self.options.dither);
        renderer.set_encode(self.options.encode);
        let lab = Lab::new(&window, self.options.panel, self.options.labels);
        self.running = Some(Running { renderer, lab, ctx, window });
        Ok(())
    }

    /// Runs script steps until one needs frames drawn (or a measurement). A step that fails names its line.
    pub fn advance_script(&mut self, event_loop: &ActiveEventLoop) -> anyhow::Result<()> {
        while self.wait_frames == 0 && self.settling.is_none() {
            let Some(Line { at, step }) = self.script.pop_front() else {
                if self.options.script.is_some() && self.options.frames.is_none() {
                    event_loop.exit();
                }
                return Ok(());
            };
            if matches!(step, Step::Resize(..)) {
                self.resize_at = Some(at.clone());
            }
            self.run_step(event_loop, step).map_err(|e| anyhow::anyhow!("{at}: {e:#}"))?;
        }
        Ok(())
    }

    /// Whether the window is minimised (0 × 0): nothing is drawn.
    pub fn minimised(&self) -> bool {
        self.size[0] == 0 || self.size[1] == 0
    }

    fn run_step(&mut self, event_loop: &ActiveEventLoop, step: Step) -> anyhow::Result<()> {
        match step {
            Step::Frames(n) => self.wait_frames = n,
            Step::Resize(w, h) => {
                // The window may be missing when starting failed; the failure is reported, not this.
                let Some(running) = self.running.as_ref() else { return Ok(()) };
                let max = running.renderer.max_image_side();
                if w > max || h > max {
                    anyhow::bail!("resize {w} {h}: this device's images are at most {max} pixels a side");
                }
                if w == 0 || h == 0 {
                    // X11 has no 0 × 0 window; hand the demo the size a minimised window reports.
                    self.resized([0, 0]);
                } else if running.window.inner_size() == PhysicalSize::new(w, h) {
                    // The window kept this size (a `resize 0 0` only told the demo it was minimised): no Resized
                    // event will come, so the size is taken back here.
                    self.resized([w, h]);
                } else if let Some(now) = running.window.request_inner_size(PhysicalSize::new(w, h)) {
                    // Applied at once (no Resized event follows when the size did not change).
                    self.resized([now.width, now.height]);
                }
            }
            Step::Key(_, action) => self.act(event_loop, action)?,
            Step::Drag(d) => self.orbit_by(|o| o.rotate(d))?,
            Step::Pan(d) => self.orbit_by(|o| o.pan(d))?,
            Step::Zoom(s) => self.orbit_by(|o| o.zoom(s))?,
            Step::Focus(i) => self.controls.focus = i,
            Step::Click(x, y) => self.click(Vec2::new(x, y)),
            Step::Open(path) => self.open(&path)?,
            Step::Save(path) => self.save(&path)?,
            Step::SavePlan(path) => self.save_plan(&path)?,
            Step::Set(path, values) => {
                let values: Vec<&str> = values.iter().map(String::as_str).collect();
                self.set(&path, &values).map_err(|e| anyhow::anyhow!("set {path}: {e}"))?;
            }
            Step::Settle if self.minimised() => {
                anyhow::bail!("settle: the window is minimised, so nothing is drawn to measure — resize it first")
            }
            Step::Settle => self.settling = Some(Instant::now()),
            Step::Screenshot(path) => {
                if self.minimised() {
                    anyhow::bail!(
                        "screenshot {}: the window is minimised, so there is no frame to save — resize it first",
                        path.display()
                    );
                }
                crate::util::check_writable(&path).map_err(|e| anyhow::anyhow!("screenshot: {e:#}"))?;
                self.pending_screenshot = Some(path);
                self.wait_frames = 1;
            }
            Step::Quit => event_loop.exit(),
        }
        Ok(())
    }

    /// Moves the camera as `f` moves the orbit, unless that would leave a camera no scene file can hold (at
    /// infinity, or at its own target): then the camera stays and the error says why.
    pub fn orbit_by(&mut self, f: impl FnOnce(&mut Orbit)) -> anyhow::Result<()> {
        let before = self.orbit;
        f(&mut self.orbit);
        if let Err(e) = self.orbit.camera().validate() {
            self.orbit = before;
            self.status = format!("the camera stays where it is: moved so far it would be invalid ({e})");
            anyhow::bail!("{}", self.status);
        }
        self.touch();
        Ok(())
    }

    pub fn resized(&mut self, size: [u32; 2]) {
        self.size = size;
        if let Some(r) = self.running.as_mut() {
            r.renderer.resize(size);
        }
        self.touch();
    }

    /// Picks up finished measurements and views captured for one, and starts the next when the state settled.
    /// Returns whether this frame should capture its views.
    fn measure(&mut self) -> anyhow::Result<bool> {
        let Some(running) = self.running.as_mut() else { return Ok(false) };
        for v in self.measurer.take_views() {
            let map = running.renderer.set_error_map(v.view, &v.error.map)?;
            running.lab.set_view_error(v.generation, v.view, v.error.flip, map);
        }
        if let Some(result) = self.measurer.poll() {
            match result {
                Ok(measured) => {
                    self.measurements += 1;
                    self.measuring_seconds += measured.seconds;
                    if let Some(p) = self.planning.as_mut().filter(|p| p.on && measured.generation == self.generation)
                        && let Some(Some(view)) = measured.views.first()
                    {
                        self.plan_check = p.verify(view.flip, &view.groups, self.options.model_cache.as_deref());
                        self.plan_check.iter().for_each(|l| log::info!("{l}"));
                    }
                    running.lab.set_measured(measured.generation, measured.seconds);
                }
                Err(e) => log::warn!("measuring the views' error failed: {e}"),
            }
        }
        let frames = running.renderer.stats.frames;
        // A capture comes back once its slot's fence is waited on; one that never does (a surface whose images
        // cannot be copied) is given up after a few frames.
        if self.capture_pending.is_some_and(|f| frames > f + super::FRAMES_IN_FLIGHT as u64 + 2) {
            self.capture_pending = None;
        }
        if let Some((frame, generation)) = running.renderer.take_capture() {
            self.capture_pending = None;
            if generation == self.generation && !self.measurer.busy() {
                let rects = self.controls.layout.viewports(self.views_size[0], self.views_size[1]);
                self.measuring_since = Instant::now();
                self.measurer.submit(Job {
                    generation,
                    geometry: self.geometry,
                    scene: self.planning.as_ref().map_or_else(|| self.scene.clone(), |p| p.declared(&self.scene)),
                    views: self.controls.visible().iter().copied().zip(rects).collect(),
                    frame,
                    samples_per_side: if self.options.msaa.is_multisampled() { 2 } else { 1 },
                    colour: self.controls.truth,
                    ppd: self.options.ppd,
                    groups: self.planning.as_ref().filter(|p| p.on).map(Planning::groups).unwrap_or_default(),
                });
            }
        }
        let wanted = running.lab.active(&self.controls) || self.settling.is_some() || self.planning.is_some();
        let settled = self.changed_at.elapsed() >= SETTLE || self.settling.is_some();
        Ok(wanted
            && settled
            && self.capture_pending.is_none()
            && !self.measurer.busy()
            && running.lab.measured_generation() != Some(self.generation))
    }

    pub fn draw(&mut self, event_loop: &ActiveEventLoop) -> anyhow::Result<()> {
        if self.running.is_none() {
            return Ok(());
        }
        self.drawn_at = Instant::now();
        self.scene.camera = self.orbit.camera();
        self.plan_frame()?;
        let capture = self.measure()?;
        let plan_lines = self.planning.as_ref().map(|p| {
            let mut lines = p.label_lines();
            lines.extend(p.progress());
            lines
        });
        let mut plan_lines = plan_lines.unwrap_or_default();
        if let Some((planned, finest)) = self.running.as_ref().and_then(|r| r.renderer.stats.baseline_ms)
            && self.planning.as_ref().is_some_and(|p| p.on)
        {
            plan_lines.push(format!("GPU {planned:.2} ms planned, {finest:.2} ms all-finest"));
        }
        // A view's FLIP is bounded only under the view-share weight; otherwise each object's own (the plan's lines).
        let tolerance = self.planning.as_ref().filter(|p| p.on && p.weight == Weight::Image).map(|p| p.tolerance);
        // Every so many frames the plan's all-finest baseline is drawn and timed too (then wiped).
        let frames = self.running.as_ref().map_or(0, |r| r.renderer.stats.frames);
        let baseline = match self.planning.as_ref() {
            Some(p) if p.on && frames % super::planning::BASELINE_EVERY == super::planning::BASELINE_EVERY - 1 => {
                p.baseline(&self.scene)
            }
            _ => None,
        };
        if let Some(since) = self.settling {
            let current = self.running.as_ref().and_then(|r| r.lab.measured_generation()) == Some(self.generation);
            let planning = self.planning.as_ref().is_some_and(|p| p.busy());
            if planning {
                // Fitting a model takes its time once per material and device: the timeout counts from its end.
                self.settling = Some(Instant::now());
            } else if current {
                self.settling = None;
                self.plan_check.drain(..).for_each(|l| println!("{l}"));
            } else if since.elapsed() > SETTLE_TIMEOUT {
                anyhow::bail!("script: settle: no error measurement within {} s", SETTLE_TIMEOUT.as_secs());
            }
        }
        // The views resize with the panel (opened, closed, dragged wider): another generation to measure.
        let area = self.views_area();
        if area != self.views_size {
            self.views_size = area;
            self.touch();
        }
        let running = self.running.as_mut().expect("checked above");
        let last = self.options.frames.is_some_and(|n| running.renderer.stats.frames + 1 >= n);
        let screenshot =
            self.pending_screenshot.clone().or_else(|| if last { self.options.screenshot.clone() } else { None });
        let rects = self.controls.layout.viewports(area[0], area[1]);
        let (ui, edits) = if running.lab.active(&self.controls) {
            let input = LabInput {
                scene: &self.scene,
                controls: &self.controls,
                rects: &rects,
                stats: &running.renderer.stats,
                samples: self.options.msaa,
                mesh_budget: running.ctx.limits.mesh_budget().min(super::LIVE_MESH_BYTES),
                generation: self.generation,
                status: &self.status,
                plan: &plan_lines,
                tolerance,
                planning: self.planning.as_ref().map(|p| (p.on, p.tolerance)),
                units: self.planning.as_ref().map_or(&[][..], |p| &p.units[..]),
                weight: self.planning.as_ref().map_or(self.options.weight, |p| p.weight),
            };
            let (ui, textures, edits) = running.lab.run(&running.window, &input);
            running.renderer.queue_ui_textures(textures);
            (Some(ui), edits)
        } else {
            (None, Vec::new())
        };
        let request = FrameRequest {
            views: self.controls.visible(),
            layout: self.controls.layout,
            space: self.controls.space,
            screenshot: screenshot.as_deref(),
            capture: capture.then_some(self.generation),
            ui: ui.as_ref(),
            views_area: self.views_size,
            baseline: baseline.as_ref(),
        };
        let drawn = match running.renderer.draw(&self.scene, &request) {
            Ok(drawn) => drawn,
            // The swapchain a script's resize asked for is made here: its failure names the script's line.
            Err(e) => match self.resize_at.take() {
                Some(at) => return Err(anyhow::anyhow!("{at}: resize: {e}")),
                None => return Err(e.into()),
            },
        };
        match drawn {
            Drawn::Frame => {
                self.resize_at = None;
                if capture {
                    self.capture_pending = Some(running.renderer.stats.frames);
                }
                if screenshot.is_some() {
                    self.pending_screenshot = None;
                }
                self.wait_frames = self.wait_frames.saturating_sub(1);
                running.lab.record_times(&running.renderer.stats, self.controls.visible().len());
                if self.options.frames.is_some_and(|n| running.renderer.stats.frames >= n) {
                    event_loop.exit();
                }
            }
            Drawn::Minimised | Drawn::Rebuilt => {}
        }
        if self.title_at.elapsed() >= Duration::from_millis(500) || running.renderer.stats.frames == 1 {
            let elapsed = self.title_at.elapsed().as_secs_f64().max(1e-3);
            let fps = (running.renderer.stats.frames - self.frames_at_title) as f64 / elapsed;
            let gpu = running.renderer.stats.gpu_ms.map_or("n/a".into(), |ms| format!("{ms:.2} ms"));
            running.window.set_title(&format!("shadelab — {} — GPU {gpu} — {fps:.0} fps", self.controls.describe()));
            self.title_at = Instant::now();
            self.frames_at_title = running.renderer.stats.frames;
        }
        self.apply_edits(event_loop, edits)
    }
}

impl App {
    /// One frame's live planning: each planned object's variant set for its size in view 0, arrived meshes
    /// uploaded; a change starts the error measurement again.
    fn plan_frame(&mut self) -> anyhow::Result<()> {
        let Some(planning) = self.planning.as_mut() else { return Ok(()) };
        if let Some(stats) = self.running.as_ref().map(|r| r.renderer.stats)
            && stats.baseline_frames > self.baseline_seen
        {
            self.baseline_seen = stats.baseline_frames;
            if let Some((planned, finest)) = stats.baseline_ms {
                planning.timed(planned, finest);
            }
        }
        let rects = self.controls.layout.viewports(self.views_size[0], self.views_size[1]);
        let view = rects.first().map_or(self.views_size, |r| [r[2], r[3]]);
        let budget = super::LIVE_MESH_BYTES.min(self.running.as_ref().map_or(u64::MAX, |r| r.ctx.limits.mesh_budget()));
        let changed = planning.plan(&mut self.scene, view, budget);
        if changed.baseline
            && let Some(r) = self.running.as_mut()
        {
            let baseline = planning.baseline(&self.scene);
            if let Err(e) = r.renderer.set_baseline(baseline.as_ref()) {
                log::warn!("live planning's baseline cannot be uploaded ({e}); it is not timed");
            }
        }
        if changed.meshes {
            let before = self.scene.clone();
            if let Err(e) = self.upload_or_restore(before) {
                self.status = format!("live planning: {e:#}");
                log::warn!("{}", self.status);
            }
        } else if changed.variants {
            self.touch();
        }
        Ok(())
    }

    /// Turns live planning on (made at the default tolerance the first time) or off.
    pub fn set_planning(&mut self, on: bool) {
        match self.planning.as_mut() {
            Some(p) => p.on = on,
            None if on => {
                self.planning = Some(new_planning(&self.options, &self.scene, super::planning::DEFAULT_TOLERANCE))
            }
            None => {}
        }
        self.touch();
    }
}

/// Live planning of `scene` as the demo's options say (its device, sampling, cache and fit).
fn new_planning(options: &DemoOptions, scene: &Scene, tolerance: f64) -> Planning {
    use crate::studies::live::fit::FitOptions;
    let reflection = options.variant.reflection;
    let fit = if options.quick_fit {
        FitOptions::quick(reflection, options.msaa)
    } else {
        FitOptions::standard(reflection, options.msaa)
    };
    // The fit is timed work, which the validation layer distorts: its device runs without the layer, as bench,
    // chart and auto do unless asked (the same rendering is validated in the window and the tests).
    let fit = FitOptions { ppd: options.ppd, ..fit };
    Planning::new(scene, (tolerance, options.weight), fit, false, options.device.clone(), options.model_cache.clone())
}

/// `wanted` made to fit a `screen` with room for the desktop's bars and the window's frame (nine tenths of each
/// side at most), keeping its aspect; a screen reported as 0 × 0 leaves it as it is.
fn fit_to_screen(wanted: [u32; 2], screen: [u32; 2]) -> [u32; 2] {
    if screen[0] == 0 || screen[1] == 0 {
        return wanted;
    }
    let room = [screen[0] as f64 * 0.9, screen[1] as f64 * 0.9];
    let scale = (room[0] / wanted[0] as f64).min(room[1] / wanted[1] as f64).min(1.0);
    [((wanted[0] as f64 * scale) as u32).max(1), ((wanted[1] as f64 * scale) as u32).max(1)]
}

#[cfg(test)]
mod tests {
    use super::fit_to_screen;

    #[test]
    fn the_default_window_fits_a_small_screen_and_keeps_its_aspect() {
        assert_eq!(fit_to_screen([1024, 768], [1920, 1080]), [1024, 768], "a large screen takes it as it is");
        assert_eq!(fit_to_screen([1024, 768], [1280, 720]), [864, 648], "a 720p screen: nine tenths of its height");
        assert_eq!(fit_to_screen([1024, 768], [800, 1280]), [720, 540], "a portrait screen: nine tenths of its width");
        assert_eq!(fit_to_screen([1024, 768], [0, 0]), [1024, 768]);
    }
}
