//! The UI's side of the window's frames: egui's renderer (the overlay) and the texture changes waiting for it,
//! the views' FLIP maps as UI textures, and the UI's image — drawn anew only where the UI changed, laid over the
//! views every frame that shows it.

use std::sync::Arc;

use ash::vk;

use super::error_maps::ErrorMaps;
use super::overlay::{Overlay, UiFrame};
use super::stats::Stats;
use super::ui_cache::UiCache;
use crate::gpu::render::scope::Attachments;
use crate::gpu::vk::{Context, Recording, Result};
use crate::model::image::Rgba8Image;

pub struct WindowUi {
    /// Made for the first frame that shows the UI (or the first error map).
    overlay: Option<Overlay>,
    /// The views' FLIP maps as the UI's textures (made with the first).
    error_maps: Option<ErrorMaps>,
    /// The UI as last drawn.
    cache: UiCache,
    /// Texture changes not yet uploaded (kept across frames that draw nothing).
    textures: egui::TexturesDelta,
    /// Frames the CPU may record ahead of the GPU (each overlay frame slot has its buffers).
    frames_in_flight: usize,
    ctx: Arc<Context>,
}

impl WindowUi {
    pub fn new(ctx: &Arc<Context>, frames_in_flight: usize) -> Result<Self> {
        Ok(Self {
            overlay: None,
            error_maps: None,
            cache: UiCache::new(ctx)?,
            textures: egui::TexturesDelta::default(),
            frames_in_flight,
            ctx: ctx.clone(),
        })
    }

    /// The UI's renderer, drawing into images of `format` (made, or its pipeline remade, if it is not).
    fn overlay(&mut self, format: vk::Format) -> Result<&mut Overlay> {
        match self.overlay.as_ref().map(Overlay::format) {
            None => self.overlay = Some(Overlay::new(&self.ctx, format, self.frames_in_flight)?),
            Some(now) if now != format => {
                // The pipeline may be in use by a frame in flight.
                self.ctx.wait_idle();
                self.overlay.as_mut().expect("matched above").set_format(format)?;
            }
            Some(_) => {}
        }
        Ok(self.overlay.as_mut().expect("made above"))
    }

    /// Makes `map` view `view`'s FLIP map, a texture the UI can draw (its id), replacing the view's last one;
    /// `format` is the window's (the overlay is made for it if there is none). Nothing waits: the next frame
    /// copies its pixels in before the UI is drawn, and the map it replaces lives until the frames in flight
    /// that may sample it are done.
    pub fn set_error_map(&mut self, view: usize, map: &Rgba8Image, format: vk::Format) -> Result<egui::TextureId> {
        if self.error_maps.is_none() {
            self.error_maps = Some(ErrorMaps::new(&self.ctx)?);
        }
        self.overlay(format)?;
        let overlay = self.overlay.as_mut().expect("made above");
        self.error_maps.as_mut().expect("made above").set(overlay, view, map)
    }

    /// Queues texture changes; the next frame that prepares uploads them.
    pub fn queue_textures(&mut self, delta: egui::TexturesDelta) {
        self.textures.append(delta);
    }

    /// Before recording a frame into a swapchain of `format`: where it shows the UI (`shown`) or changes wait,
    /// uploads the texture changes and readies the UI's image.
    pub fn prepare(&mut self, shown: bool, format: vk::Format, stats: &mut Stats) -> Result<()> {
        if !shown && self.textures.is_empty() {
            return Ok(());
        }
        let mut textures = std::mem::take(&mut self.textures);
        let overlay = self.overlay(format)?;
        let changed = overlay.prepare(&mut textures);
        stats.ui_texture_waits = overlay.waits;
        // What `prepare` left (all of it, had it failed) is kept for the next frame.
        self.textures.append(textures);
        if changed? {
            self.cache.textures_changed();
        }
        self.cache.prepare(format)
    }

    /// Records copying the error maps set since the last frame into their textures (outside rendering).
    pub fn record_uploads(&mut self, rec: &mut Recording<'_>) {
        if let Some(maps) = self.error_maps.as_mut() {
            maps.record_uploads(rec);
        }
    }

    /// Records `ui` laid over the frame in `target` (of `extent` and `format`; `writable`: a copy can write its
    /// image), drawn anew first where it changed since the last frame that drew it.
    pub fn record(
        &mut self,
        rec: &mut Recording<'_>,
        ui: &UiFrame,
        target: &Attachments,
        (extent, format, writable): (vk::Extent2D, vk::Format, bool),
        stats: &mut Stats,
    ) -> Result<()> {
        let Some(overlay) = self.overlay.as_mut() else { return Ok(()) };
        if self.cache.needs_redraw(ui) {
            let partial = self.cache.redraw(rec, overlay, ui, extent, format)?;
            stats.ui_redraws += 1;
            stats.ui_partial_redraws += u64::from(partial);
            log::debug!("the UI is drawn anew on frame {}", stats.frames);
        }
        self.cache.composite(rec, target, writable);
        stats.ui_shown += 1;
        Ok(())
    }

    /// Forgets the UI's image, which the next frame makes anew (at the swapchain's new extent or format).
    ///
    /// # Safety
    /// No pending frame binds the UI's descriptor set (the device is idle).
    pub unsafe fn forget(&mut self) {
        // SAFETY: the caller's promise.
        unsafe { self.cache.forget() };
    }
}

impl Drop for WindowUi {
    fn drop(&mut self) {
        // Changes never uploaded die with the window (egui asserts a delta is not dropped unhandled).
        self.textures.clear();
    }
}
