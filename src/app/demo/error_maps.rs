//! The FLIP maps the lab shows, as the UI's own textures: one per view, each an sRGB image uploaded through a
//! staging buffer in the next frame's command buffer and sampled by egui through a descriptor set of a layout
//! defined as egui's is. Nothing waits for the device: a map replaced while a frame in flight may still sample
//! it, and a staging buffer a frame copies from, are destroyed once those frames are done (as every resource is).

use std::sync::Arc;

use ash::vk;

use super::overlay::Overlay;
use crate::gpu::render::record_staged_copy;
use crate::gpu::vk::{
    Buffer, Context, DescriptorPool, DescriptorSetLayout, Error, Image, Recording, Result, Sampler, whole_image_copy,
    write_sampled_image,
};
use crate::model::image::Rgba8Image;

/// One uploaded map: its image and the descriptor set (of its own pool) egui samples it through.
struct Map {
    id: egui::TextureId,
    image: Image,
    _pool: DescriptorPool,
}

/// The views' maps and what uploading them takes.
pub struct ErrorMaps {
    layout: DescriptorSetLayout,
    sampler: Sampler,
    /// Per view: its map, if it has one.
    maps: Vec<Option<Map>>,
    /// Maps whose pixels are not yet copied into their image, with their staging buffers: recorded into the next
    /// frame (view index).
    pending: Vec<(usize, Buffer)>,
    ctx: Arc<Context>,
}

impl ErrorMaps {
    /// The set layout (binding 0, a combined image sampler read by fragment shaders: egui's) and a sampler.
    pub fn new(ctx: &Arc<Context>) -> Result<Self> {
        Ok(Self {
            layout: DescriptorSetLayout::one_sampled_image(ctx, "error map set layout")?,
            // Each map pixel is a FLIP value: shown as is, never blended with its neighbours.
            sampler: Sampler::nearest_clamp(ctx, "error map sampler")?,
            maps: Vec::new(),
            pending: Vec::new(),
            ctx: ctx.clone(),
        })
    }

    /// Makes `map` view `view`'s texture (registered with `overlay`) and returns its id; its pixels are copied in
    /// by the next [`Self::record_uploads`]. The map it replaces is forgotten by `overlay` and dropped (its
    /// destruction waits for the frames in flight that may sample it).
    pub fn set(&mut self, overlay: &mut Overlay, view: usize, map: &Rgba8Image) -> Result<egui::TextureId> {
        let name = format!("error map of view {view}");
        if map.width == 0 || map.height == 0 {
            return Err(Error::Invalid(format!("{name} is empty ({}x{})", map.width, map.height)));
        }
        let extent = vk::Extent2D { width: map.width, height: map.height };
        let staging = Buffer::with_data(
            &self.ctx,
            &map.pixels,
            vk::BufferUsageFlags::TRANSFER_SRC,
            &format!("{name} (staging)"),
        )?;
        let image = Image::new(
            &self.ctx,
            extent,
            vk::Format::R8G8B8A8_SRGB,
            vk::ImageUsageFlags::SAMPLED | vk::ImageUsageFlags::TRANSFER_DST,
            vk::ImageAspectFlags::COLOR,
            &name,
        )?;
        let sizes = [vk::DescriptorPoolSize { ty: vk::DescriptorType::COMBINED_IMAGE_SAMPLER, descriptor_count: 1 }];
        let pool = DescriptorPool::new(&self.ctx, 1, &sizes, &format!("{name} pool"))?;
        let set = pool.allocate(&self.layout, &name)?;
        // SAFETY: the set is new (no submission uses it); sampler and view live as long as it does.
        unsafe {
            write_sampled_image(
                &self.ctx,
                set,
                0,
                self.sampler.raw(),
                image.view(),
                vk::ImageLayout::SHADER_READ_ONLY_OPTIMAL,
            );
        }
        let id = overlay.add_user_texture(set);
        if self.maps.len() <= view {
            self.maps.resize_with(view + 1, || None);
        }
        if let Some(old) = self.maps[view].replace(Map { id, image, _pool: pool }) {
            overlay.remove_user_texture(old.id);
        }
        // A copy of the replaced map not yet recorded is dropped with it: nothing samples that image any more.
        self.pending.retain(|(v, _)| *v != view);
        self.pending.push((view, staging));
        Ok(id)
    }

    /// Records the copies of the maps set since the last frame into `rec` (outside a rendering scope, before
    /// the UI is drawn); their staging buffers are dropped, destroyed once this recording's submission is done.
    pub fn record_uploads(&mut self, rec: &mut Recording<'_>) {
        for (view, staging) in self.pending.drain(..) {
            let Some(map) = self.maps.get(view).and_then(Option::as_ref) else { continue };
            let region = whole_image_copy(map.image.extent());
            // SAFETY: outside a rendering scope (the caller's contract); the image is new, so no other
            // submission uses it; it and the staging buffer, dropped here, are destroyed only after this
            // recording's submission is done (lifetimes.rs).
            unsafe { record_staged_copy(&self.ctx, rec.raw(), &staging, &map.image, &[region]) };
        }
    }
}
