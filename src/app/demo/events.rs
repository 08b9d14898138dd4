//! The window's events: each goes to the UI first; what the UI does not use (a key while no text field has the
//! keyboard, a drag or click outside the panel and labels) goes to the demo's keys, orbit and picking.

use glam::Vec2;
use winit::application::ApplicationHandler;
use winit::dpi::PhysicalPosition;
use winit::event::{ElementState, MouseButton, MouseScrollDelta, WindowEvent};
use winit::event_loop::{ActiveEventLoop, ControlFlow};
use winit::keyboard::{Key, NamedKey};
use winit::window::WindowId;

use super::app::App;
use super::controls::action_for_key;

/// A press and release closer than this (pixels) is a click, not a drag.
const CLICK_SLOP: f32 = 4.0;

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

impl App {
    fn mouse(&mut self, event: &WindowEvent) {
        let cursor = match *event {
            WindowEvent::CursorMoved { position: PhysicalPosition { x, y }, .. } => Vec2::new(x as f32, y as f32),
            _ => self.cursor,
        };
        let over_ui = self.running.as_ref().is_some_and(|r| r.lab.owns_press(cursor));
        match *event {
            WindowEvent::CursorMoved { position: PhysicalPosition { x, y }, .. } => {
                let now = Vec2::new(x as f32, y as f32);
                let delta = now - self.cursor;
                self.cursor = now;
                match self.dragging {
                    // A drag that would leave no valid camera is refused (the status says so), never fatal.
                    Some(MouseButton::Left) => {
                        let _ = self.orbit_by(|o| o.rotate(delta));
                    }
                    Some(MouseButton::Right) => {
                        let _ = self.orbit_by(|o| o.pan(delta));
                    }
                    _ => {
                        if let Some((i, _)) = self.controls.layout.view_at(self.views_size[0], self.views_size[1], now) {
                            self.controls.focus = i;
                        }
                    }
                }
            }
            WindowEvent::MouseInput { state: ElementState::Pressed, button, .. }
                // A press on the panel belongs to the panel, and so does the drag it starts.
                if !over_ui => {
                    self.dragging = Some(button);
                    self.pressed_at = (button == MouseButton::Left).then_some(self.cursor);
                }
            WindowEvent::MouseInput { state: ElementState::Released, .. } => {
                self.dragging = None;
                if let Some(at) = self.pressed_at.take()
                    && (self.cursor - at).length() < CLICK_SLOP {
                        self.click(self.cursor);
                    }
            }
            WindowEvent::MouseWheel { delta, .. } if !over_ui => {
                let steps = match delta {
                    MouseScrollDelta::LineDelta(_, y) => y,
                    MouseScrollDelta::PixelDelta(p) => p.y as f32 / 40.0,
                };
                let _ = self.orbit_by(|o| o.zoom(steps));
            }
            _ => {}
        }
    }
}

impl ApplicationHandler for App {
    fn resumed(&mut self, event_loop: &ActiveEventLoop) {
        if self.running.is_none()
            && let Err(e) = self.start(event_loop)
        {
            self.fail(event_loop, e);
        }
    }

    fn window_event(&mut self, event_loop: &ActiveEventLoop, _id: WindowId, event: WindowEvent) {
        let used_by_ui = match self.running.as_mut() {
            Some(r) if r.lab.active(&self.controls) => r.lab.on_event(&r.window, &event),
            _ => false,
        };
        if matches!(
            event,
            WindowEvent::KeyboardInput { .. }
                | WindowEvent::CursorMoved { .. }
                | WindowEvent::MouseInput { .. }
                | WindowEvent::MouseWheel { .. }
        ) {
            self.input_at = std::time::Instant::now();
        }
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
                let typing = used_by_ui && self.running.as_ref().is_some_and(|r| r.lab.wants_keyboard());
                match key_name(&event.logical_key).as_deref().and_then(action_for_key) {
                    Some(action) if !typing => self.act(event_loop, action),
                    _ => Ok(()),
                }
            }
            WindowEvent::CursorMoved { .. } | WindowEvent::MouseInput { .. } | WindowEvent::MouseWheel { .. } => {
                self.mouse(&event);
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
        if self.minimised() {
            // Nothing to draw: sleep until an event, or (scripted) until the next script tick.
            self.idle_ticks += 1;
            if !self.script.is_empty() || self.wait_frames > 0 || self.settling.is_some() {
                if self.wait_frames > 0 {
                    self.wait_frames -= 1;
                }
                event_loop.set_control_flow(ControlFlow::WaitUntil(
                    std::time::Instant::now() + std::time::Duration::from_millis(16),
                ));
            } else {
                event_loop.set_control_flow(ControlFlow::Wait);
            }
        } else if self.paused_for_measuring() {
            // Still views: the measurement takes the cores until its result (or an input) arrives.
            event_loop.set_control_flow(ControlFlow::WaitUntil(
                std::time::Instant::now() + std::time::Duration::from_millis(10),
            ));
        } else if self.paused_for_fitting() {
            // Still views: the fit takes the device and the cores until the next refresh (or an input).
            event_loop.set_control_flow(ControlFlow::WaitUntil(self.drawn_at + super::app::FITTING_REFRESH));
        } else {
            event_loop.set_control_flow(ControlFlow::Poll);
            if let Some(r) = self.running.as_ref() {
                r.window.request_redraw();
            }
        }
    }
}
