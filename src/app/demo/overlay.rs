//! The UI overlay on the GPU: egui's triangles drawn by `egui-ash-renderer` into the UI's own image (of the
//! window's format, which [`super::ui_cache`] lays over the views), with egui's textures uploaded between
//! frames (the font atlas; the error maps are the lab's own textures, [`super::error_maps`]).

use std::sync::Arc;

use ash::vk;
use egui_ash_renderer::{DynamicRendering, Options, RenderMode, Renderer};

use crate::gpu::vk::{Context, Error, Result};

/// What the UI draws in one frame (its texture changes go through [`Overlay::prepare`] separately, so none is
/// lost when a frame is not drawn).
pub struct UiFrame {
    /// egui's clipped triangles.
    pub primitives: Vec<egui::ClippedPrimitive>,
    /// Physical pixels per egui point.
    pub pixels_per_point: f32,
    /// A box (x, y, width, height, physical pixels) the UI covers opaquely — the side panel — whose pixels are
    /// therefore the UI's alone.
    pub opaque: Option<[u32; 4]>,
}

/// The egui renderer for one swapchain format.
pub struct Overlay {
    renderer: Renderer<egui_ash_renderer::allocator::GpuAllocator>,
    format: vk::Format,
    /// Textures freed by the last frame, freed before the next (when no frame uses them).
    to_free: Vec<egui::TextureId>,
    /// How many times [`Self::prepare`] waited for the device.
    pub waits: u64,
    ctx: Arc<Context>,
}

fn ui_error(what: &str, e: impl std::fmt::Display) -> Error {
    Error::Invalid(format!("the UI overlay: {what}: {e}"))
}

impl Overlay {
    /// A renderer drawing into images of `format` (sRGB formats take linear colours).
    pub fn new(ctx: &Arc<Context>, format: vk::Format, frames_in_flight: usize) -> Result<Self> {
        let srgb = matches!(format, vk::Format::B8G8R8A8_SRGB | vk::Format::R8G8B8A8_SRGB);
        let renderer = Renderer::with_gpu_allocator(
            ctx.shared_allocator(),
            ctx.device().clone(),
            RenderMode::DynamicRendering(DynamicRendering {
                color_attachment_format: format,
                depth_attachment_format: None,
                stencil_attachment_format: None,
            }),
            Options {
                in_flight_frames: frames_in_flight,
                enable_depth_test: false,
                enable_depth_write: false,
                srgb_framebuffer: srgb,
            },
        )
        .map_err(|e| ui_error("cannot create its renderer", e))?;
        Ok(Self { renderer, format, to_free: Vec::new(), waits: 0, ctx: ctx.clone() })
    }

    /// The format it draws into.
    pub fn format(&self) -> vk::Format {
        self.format
    }

    /// Draws into images of `format` from now on; the textures egui uploaded stay (egui would not send them
    /// again to a new renderer). Whether it writes linear or sRGB-encoded colour stays as made.
    pub fn set_format(&mut self, format: vk::Format) -> Result<()> {
        self.renderer
            .set_render_mode(RenderMode::DynamicRendering(DynamicRendering {
                color_attachment_format: format,
                depth_attachment_format: None,
                stencil_attachment_format: None,
            }))
            .map_err(|e| ui_error("cannot rebuild its pipeline", e))?;
        self.format = format;
        Ok(())
    }

    /// Uploads the pending new and changed textures (emptying `pending`) and frees those freed before. Any change
    /// waits for the device first: a frame in flight may still sample a texture being replaced. Returns whether
    /// a texture was set whole (what drawn triangles read may have changed).
    pub fn prepare(&mut self, pending: &mut egui::TexturesDelta) -> Result<bool> {
        if pending.set.is_empty() && self.to_free.is_empty() {
            self.to_free.extend(pending.free.drain());
            return Ok(false);
        }
        // A texture set whole may change what drawn triangles read; a part set (egui's font atlas gaining glyphs,
        // always in texels no glyph used) changes only what triangles that use the new part read.
        let set = pending.set.values().flatten().any(|d| d.pos.is_none());
        // SAFETY: the device is valid; waiting has no other effect.
        unsafe { self.ctx.device().device_wait_idle() }.map_err(|e| ui_error("vkDeviceWaitIdle", e))?;
        self.waits += 1;
        for id in self.to_free.drain(..) {
            self.renderer.free_texture(id).map_err(|e| ui_error("cannot free a texture", e))?;
        }
        // Creations before their partial updates; the order between textures does not matter.
        for (id, deltas) in pending.set.drain() {
            for delta in deltas {
                self.ctx
                    .with_queue_and_pool(|queue, pool| self.renderer.set_texture(queue, pool, id, &delta))
                    .map_err(|e| ui_error("cannot upload a texture", e))?;
            }
        }
        self.to_free.extend(pending.free.drain());
        Ok(set)
    }

    /// Registers a texture of the caller's (a descriptor set of a layout defined as egui's: binding 0, a combined
    /// image sampler for fragment shaders) for the UI to draw with.
    pub fn add_user_texture(&mut self, set: vk::DescriptorSet) -> egui::TextureId {
        self.renderer.add_user_texture(set)
    }

    /// Forgets a texture of the caller's (which frees it once no frame in flight samples it).
    pub fn remove_user_texture(&mut self, id: egui::TextureId) {
        self.renderer.remove_user_texture(id);
    }

    /// Records the UI's draws (inside a rendering scope on an image of this overlay's format).
    pub fn record(&mut self, cmd: vk::CommandBuffer, extent: vk::Extent2D, ui: &UiFrame) -> Result<()> {
        self.renderer
            .cmd_draw(cmd, extent, ui.pixels_per_point, &ui.primitives)
            .map_err(|e| ui_error("cannot record its draws", e))
    }
}

impl Drop for Overlay {
    fn drop(&mut self) {
        // The renderer's buffers and textures must be idle before it frees them.
        self.ctx.wait_idle();
    }
}
