//! `shadelab demo`: a winit window with a swapchain, live switching between the 15 prebuilt variants, split
//! views comparing variants side by side, an orbit camera, and a scripted mode for tests and screenshots.

pub mod controls;
mod renderer;
pub mod script;

use std::path::PathBuf;
use std::sync::Arc;
use std::time::{Duration, Instant};

use anyhow::Context as _;
use glam::{Vec2, Vec3};
use raw_window_handle::{HasDisplayHandle, HasWindowHandle};
use winit::application::ApplicationHandler;
use winit::dpi::{PhysicalPosition, PhysicalSize};
use winit::event::{ElementState, MouseButton, MouseScrollDelta, WindowEvent};
use winit::event_loop::{ActiveEventLoop, ControlFlow, EventLoop};
use winit::keyboard::{Key, NamedKey};
use winit::window::{Window, WindowId};

use crate::scene::{LightKind, Scene};
use crate::shading::Variant;
use crate::vk::{Context, ContextOptions, DeviceSelector, PresentMode, WindowHandles};
use controls::{Action, Controls, HELP, Orbit, action_for_key};
pub use renderer::{Drawn, FRAMES_IN_FLIGHT, Stats, WindowRenderer};
use script::Step;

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
    pub space: crate::shading::InterpSpace,
    /// Variants of split views (empty: one view).
    pub compare: Vec<Variant>,
    /// Presentation mode.
    pub present_mode: PresentMode,
    /// Window size in physical pixels.
    pub size: [u32; 2],
    /// Samples per pixel (MSAA).
    pub msaa: crate::render::Samples,
    /// Exit after this many frames.
    pub frames: Option<u64>,
    /// Save the last frame here (with `frames`) before exiting.
    pub screenshot: Option<PathBuf>,
    /// Scripted input.
    pub script: Vec<Step>,
    /// Validation layer.
    pub validation: bool,
    /// Device choice.
    pub device: DeviceSelector,
    /// Where the pipeline cache is loaded from and saved to.
    pub pipeline_cache: Option<PathBuf>,
}

/// What a finished run reports.
#[derive(Debug, Clone, Copy)]
pub struct DemoReport {
    /// Frame counters.
    pub stats: Stats,
    /// Validation errors and warnings seen (zero when the layer is off).
    pub validation_messages: u32,
    /// Event-loop wake-ups that drew nothing because the window had no area.
    pub idle_ticks: u64,
}

/// Opens the window and runs until it is closed, the frame count is reached or the script ends.
pub fn run(options: DemoOptions) -> anyhow::Result<DemoReport> {
    // winit's message ends with its own source location; keep only its reason.
    let event_loop = EventLoop::new().map_err(|e| {
        let text = e.to_string();
        let reason = text.rsplit_once(": ").map_or(text.as_str(), |(_, r)| r).trim_end_matches('.');
        anyhow::anyhow!("cannot open a window: {reason} — set DISPLAY, or run under Xvfb: `xvfb-run shadelab demo`")
    })?;
    let mut app = App::new(options);
    event_loop.run_app(&mut app).context("the window's event loop failed")?;
    if let Some(e) = app.error.take() {
        return Err(e);
    }
    let running = app.running.take();
    let stats = running.as_ref().map(|r| r.renderer.stats).unwrap_or_default();
    let counts = running.as_ref().and_then(|r| r.ctx.message_counts());
    drop(running);
    Ok(DemoReport { stats, validation_messages: counts.map_or(0, |c| c.total()), idle_ticks: app.idle_ticks })
}

struct Running {
    renderer: WindowRenderer,
    ctx: Arc<Context>,
    // Dropped last: the surface in `ctx` refers to it.
    window: Arc<Window>,
}

struct App {
    options: DemoOptions,
    scene: Scene,
    controls: Controls,
    orbit: Orbit,
    running: Option<Running>,
    error: Option<anyhow::Error>,
    script: std::collections::VecDeque<Step>,
    wait_frames: u32,
    pending_screenshot: Option<PathBuf>,
    size: [u32; 2],
    cursor: Vec2,
    dragging: Option<MouseButton>,
    idle_ticks: u64,
    title_at: Instant,
    frames_at_title: u64,
}

impl App {
    fn new(options: DemoOptions) -> Self {
        let mut controls = Controls::new(options.variant, &options.compare);
        controls.space = options.space;
        Self {
            scene: options.scene.clone(),
            orbit: Orbit::new(options.scene.camera),
            controls,
            script: options.script.iter().cloned().collect(),
            size: options.size,
            options,
            running: None,
            error: None,
            wait_frames: 0,
            pending_screenshot: None,
            cursor: Vec2::ZERO,
            dragging: None,
            idle_ticks: 0,
            title_at: Instant::now(),
            frames_at_title: 0,
        }
    }

    fn fail(&mut self, event_loop: &ActiveEventLoop, error: anyhow::Error) {
        self.error.get_or_insert(error);
        event_loop.exit();
    }

    fn start(&mut self, event_loop: &ActiveEventLoop) -> anyhow::Result<()> {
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
        })?;
        let size = window.inner_size();
        self.size = [size.width, size.height];
        let renderer = WindowRenderer::new(&ctx, &self.scene, self.options.present_mode, self.size, self.options.msaa)?;
        self.running = Some(Running { renderer, ctx, window });
        Ok(())
    }

    /// Runs script steps until one needs frames drawn.
    fn advance_script(&mut self, event_loop: &ActiveEventLoop) -> anyhow::Result<()> {
        while self.wait_frames == 0 {
            let Some(step) = self.script.pop_front() else {
                if !self.options.script.is_empty() && self.options.frames.is_none() {
                    event_loop.exit();
                }
                return Ok(());
            };
            match step {
                Step::Frames(n) => self.wait_frames = n,
                Step::Resize(w, h) => {
                    // The window may be missing when starting failed; the failure is reported, not this.
                    let Some(running) = self.running.as_ref() else { return Ok(()) };
                    if w == 0 || h == 0 {
                        // X11 has no 0 × 0 window; hand the demo the size a minimised window reports.
                        self.resized([0, 0]);
                    } else if let Some(now) = running.window.request_inner_size(PhysicalSize::new(w, h)) {
                        // Applied at once (no Resized event follows when the size did not change).
                        self.resized([now.width, now.height]);
                    }
                }
                Step::Key(_, action) => self.act(event_loop, action)?,
                Step::Drag(d) => self.orbit.rotate(d),
                Step::Pan(d) => self.orbit.pan(d),
                Step::Zoom(s) => self.orbit.zoom(s),
                Step::Focus(i) => self.controls.focus = i,
                Step::Open(path) => self.open(&path)?,
                Step::Save(path) => self.save(&path)?,
                Step::Set(path, values) => {
                    self.scene.camera = self.orbit.camera();
                    let values: Vec<&str> = values.iter().map(String::as_str).collect();
                    let touched = crate::scene::edit::apply(&mut self.scene, &path, &values)
                        .map_err(|e| anyhow::anyhow!("script: set {path}: {e}"))?;
                    if touched == crate::scene::edit::Touched::Camera {
                        self.orbit = Orbit::new(self.scene.camera);
                    }
                    self.reupload()?;
                }
                Step::Screenshot(path) => {
                    self.pending_screenshot = Some(path);
                    self.wait_frames = 1;
                }
                Step::Quit => event_loop.exit(),
            }
        }
        Ok(())
    }

    fn resized(&mut self, size: [u32; 2]) {
        self.size = size;
        if let Some(r) = self.running.as_mut() {
            r.renderer.resize(size);
        }
    }

    fn act(&mut self, event_loop: &ActiveEventLoop, action: Action) -> anyhow::Result<()> {
        if self.controls.apply(action) {
            return Ok(());
        }
        match action {
            Action::Quit => event_loop.exit(),
            Action::Help => println!("{HELP}"),
            Action::SaveScene => {
                let path = PathBuf::from(format!("{}-edited.toml", crate::util::file_stem(&self.scene.name)));
                if let Err(e) = self.save(&path) {
                    eprintln!("cannot save the scene: {e:#}");
                }
            }
            Action::Screenshot => {
                let path = PathBuf::from(format!(
                    "shadelab-demo-{}.png",
                    self.running.as_ref().map_or(0, |r| r.renderer.stats.frames)
                ));
                println!("screenshot: {}", path.display());
                self.pending_screenshot = Some(path);
            }
            Action::Tessellation(step) => {
                let mut changed = false;
                for o in &mut self.scene.objects {
                    if let Some((shape, t)) = o.shape {
                        let wanted = if step > 0 { t.saturating_mul(2) } else { t / 2 };
                        let now = o.retessellate(wanted);
                        changed |= now != Some(t);
                        if now.is_some_and(|n| n < wanted) {
                            println!(
                                "{}: tessellation stays at {} — a finer {} would take more than the {} MiB a mesh may",
                                o.name,
                                now.unwrap_or(t),
                                shape.name(),
                                crate::scene::MAX_MESH_BYTES >> 20
                            );
                        }
                    }
                }
                if changed {
                    self.reupload()?;
                }
            }
            Action::Shininess(factor) => {
                self.scene
                    .objects
                    .iter_mut()
                    .for_each(|o| o.material.shininess = (o.material.shininess * factor).clamp(0.0, 1e4));
                self.reupload()?;
            }
            Action::Roughness(delta) => {
                self.scene
                    .objects
                    .iter_mut()
                    .for_each(|o| o.material.roughness = (o.material.roughness + delta).clamp(0.0, 1.0));
                self.reupload()?;
            }
            Action::MoveLight { turn, lift } => {
                if let Some(light) = self.scene.lights.first_mut() {
                    light.kind = match light.kind {
                        LightKind::Point { position } => {
                            let p = glam::Quat::from_rotation_y(turn) * position + Vec3::Y * lift;
                            LightKind::Point { position: p }
                        }
                        LightKind::Directional { direction } => {
                            let d = glam::Quat::from_rotation_y(turn) * direction - Vec3::Y * lift * 0.2;
                            // A direction must not vanish (Light::validate; the shaders rely on it).
                            LightKind::Directional { direction: if d.length_squared() < 1e-12 { direction } else { d } }
                        }
                    };
                }
            }
            _ => {}
        }
        Ok(())
    }

    /// Replaces the scene with the scene file or OBJ model at `path` (an OBJ framed as `--scene` frames it) and
    /// puts the camera where that scene's is.
    fn open(&mut self, path: &std::path::Path) -> anyhow::Result<()> {
        let source = Scene::source(&path.to_string_lossy())?;
        let scene = crate::scene::parse_scene(&source.1, &source.0)?;
        self.options.source = source;
        scene.validate().map_err(anyhow::Error::msg)?;
        println!("opened {} ({} objects)", path.display(), scene.objects.len());
        self.orbit = Orbit::new(scene.camera);
        self.scene = scene;
        self.reupload()
    }

    /// Writes the scene as it is now (camera included) as a scene file that reproduces it.
    fn save(&mut self, path: &std::path::Path) -> anyhow::Result<()> {
        crate::cli::check_writable(path)?;
        self.scene.camera = self.orbit.camera();
        let (source, text) = &self.options.source;
        let dir = source.parent().unwrap_or(std::path::Path::new("."));
        let saved = crate::scene::save::edited_scene_text(text, dir, &self.scene).map_err(anyhow::Error::msg)?;
        crate::util::write_atomic(path, saved.as_bytes())
            .with_context(|| format!("cannot write {}", path.display()))?;
        println!("saved the scene as {}", path.display());
        Ok(())
    }

    fn reupload(&mut self) -> anyhow::Result<()> {
        if let Some(r) = self.running.as_mut() {
            r.renderer.reupload(&self.scene)?;
        }
        Ok(())
    }

    fn draw(&mut self, event_loop: &ActiveEventLoop) -> anyhow::Result<()> {
        let Some(running) = self.running.as_mut() else { return Ok(()) };
        self.scene.camera = self.orbit.camera();
        let last = self.options.frames.is_some_and(|n| running.renderer.stats.frames + 1 >= n);
        let screenshot =
            self.pending_screenshot.clone().or_else(|| if last { self.options.screenshot.clone() } else { None });
        let drawn = running.renderer.draw(
            &self.scene,
            self.controls.visible(),
            self.controls.layout,
            self.controls.terms,
            self.controls.space,
            screenshot.as_ref(),
        )?;
        match drawn {
            Drawn::Frame => {
                if screenshot.is_some() {
                    self.pending_screenshot = None;
                }
                self.wait_frames = self.wait_frames.saturating_sub(1);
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
        Ok(())
    }
}

fn key_name(key: &Key) -> Option<String> {
    match key {
        Key::Character(c) => Some(c.to_string()),
        Key::Named(NamedKey::Escape) => Some("Escape".into()),
        Key::Named(NamedKey::ArrowLeft) => Some("Left".into()),
        Key::Named(NamedKey::ArrowRight) => Some("Right".into()),
        Key::Named(NamedKey::ArrowUp) => Some("Up".into()),
        Key::Named(NamedKey::ArrowDown) => Some("Down".into()),
        Key::Named(NamedKey::F1) => Some("F1".into()),
        _ => None,
    }
}

impl ApplicationHandler for App {
    fn resumed(&mut self, event_loop: &ActiveEventLoop) {
        if self.running.is_none() {
            if let Err(e) = self.start(event_loop) {
                self.fail(event_loop, e);
            }
        }
    }

    fn window_event(&mut self, event_loop: &ActiveEventLoop, _id: WindowId, event: WindowEvent) {
        let result = match event {
            WindowEvent::CloseRequested => {
                event_loop.exit();
                Ok(())
            }
            WindowEvent::Resized(size) => {
                self.resized([size.width, size.height]);
                Ok(())
            }
            WindowEvent::ScaleFactorChanged { .. } => {
                let size = self.running.as_ref().map(|r| r.window.inner_size());
                if let Some(size) = size {
                    self.resized([size.width, size.height]);
                }
                Ok(())
            }
            WindowEvent::RedrawRequested => self.draw(event_loop),
            // A dropped scene file or model replaces the scene; one that cannot be opened leaves it as it was.
            WindowEvent::DroppedFile(path) => {
                if let Err(e) = self.open(&path) {
                    eprintln!("cannot open {}: {e:#}", path.display());
                }
                Ok(())
            }
            WindowEvent::KeyboardInput { event, .. } if event.state == ElementState::Pressed && !event.repeat => {
                match key_name(&event.logical_key).as_deref().and_then(action_for_key) {
                    Some(action) => self.act(event_loop, action),
                    None => Ok(()),
                }
            }
            WindowEvent::CursorMoved { position: PhysicalPosition { x, y }, .. } => {
                let now = Vec2::new(x as f32, y as f32);
                let delta = now - self.cursor;
                self.cursor = now;
                match self.dragging {
                    Some(MouseButton::Left) => self.orbit.rotate(delta),
                    Some(MouseButton::Right) => self.orbit.pan(delta),
                    _ => {
                        let rects = self.controls.layout.viewports(self.size[0], self.size[1]);
                        if let Some(i) = rects.iter().position(|r| {
                            let (x, y) = (now.x as u32, now.y as u32);
                            x >= r[0] && x < r[0] + r[2] && y >= r[1] && y < r[1] + r[3]
                        }) {
                            self.controls.focus = i;
                        }
                    }
                }
                Ok(())
            }
            WindowEvent::MouseInput { state, button, .. } => {
                self.dragging = (state == ElementState::Pressed).then_some(button);
                Ok(())
            }
            WindowEvent::MouseWheel { delta, .. } => {
                let steps = match delta {
                    MouseScrollDelta::LineDelta(_, y) => y,
                    MouseScrollDelta::PixelDelta(p) => p.y as f32 / 40.0,
                };
                self.orbit.zoom(steps);
                Ok(())
            }
            _ => Ok(()),
        };
        if let Err(e) = result {
            self.fail(event_loop, e);
        }
    }

    fn about_to_wait(&mut self, event_loop: &ActiveEventLoop) {
        if let Err(e) = self.advance_script(event_loop) {
            return self.fail(event_loop, e);
        }
        let minimised = self.size[0] == 0 || self.size[1] == 0;
        if minimised {
            // Nothing to draw: sleep until an event, or (scripted) until the next script tick.
            self.idle_ticks += 1;
            if !self.script.is_empty() || self.wait_frames > 0 {
                if self.wait_frames > 0 {
                    self.wait_frames -= 1;
                }
                event_loop.set_control_flow(ControlFlow::WaitUntil(Instant::now() + Duration::from_millis(16)));
            } else {
                event_loop.set_control_flow(ControlFlow::Wait);
            }
        } else {
            event_loop.set_control_flow(ControlFlow::Poll);
            if let Some(r) = self.running.as_ref() {
                r.window.request_redraw();
            }
        }
    }
}
