//! The UI drawn only when it changes: egui's triangles go into an image of the window's size and format
//! (premultiplied colour over transparent black) on the frames whose UI differs from the last, there only in the
//! boxes where it differs ([`super::ui_boxes`]), and every frame lays that image over the views. The side panel is opaque, so its pixels in the image are the window's pixels
//! exactly (the same blending into the same format): they are copied. The rest of the UI (labels, popups) is laid
//! over the views by premultiplied "over" blending (`shaders/ui_composite.frag`), which is what drawing it onto
//! them gives ("over" is associative; the image holds 8 bits a channel, so a translucent pixel may land a code
//! away). A driver that draws on the CPU pays per pixel written: a copy costs a fraction of a blended draw.

use std::sync::Arc;

use ash::vk;

use super::overlay::{Overlay, UiFrame};
use super::ui_boxes::{add_box, clipped_to, covered, empty, intersect, rect, same, union};
use crate::gpu::render::encode::{covering_pipeline, draw_covering_triangle};
use crate::gpu::render::scope::{self, Attachments};
use crate::gpu::vk::{
    Blend, Context, DescriptorPool, DescriptorSetLayout, Image, Pipeline, PipelineLayout, Recording, Result, Sampler,
    ShaderModule, spirv, subresource_range, write_sampled_image,
};

/// The UI's image, what it holds, and the composite pass.
pub struct UiCache {
    /// The UI as last drawn (`None` until the first UI frame after a swapchain rebuild).
    image: Option<Image>,
    /// Whether `image` holds the UI as last drawn (and has been made shader-readable).
    drawn: bool,
    /// The triangles last drawn and their pixels per point, to tell whether a frame's UI differs and where.
    last: (Vec<egui::ClippedPrimitive>, f32),
    /// The box the last whole drawing cleared: every pixel in it holds the UI as last drawn.
    cleared: [u32; 4],
    /// The image's layout as the commands recorded so far leave it (a frame's commands run in the order they are
    /// recorded, after the last frame's).
    image_layout: vk::ImageLayout,
    /// Whether a texture the UI reads changed since it was last drawn.
    textures_changed: bool,
    /// The opaque box of the UI last drawn, copied (physical pixels: x, y, width, height).
    copied: [u32; 4],
    /// The boxes the rest of its triangles cover (outside `copied`), blended.
    blended: Vec<[u32; 4]>,
    pipelines: Vec<(vk::Format, Pipeline)>,
    layout: PipelineLayout,
    set: vk::DescriptorSet,
    _pool: DescriptorPool,
    _set_layout: DescriptorSetLayout,
    sampler: Sampler,
    vert: ShaderModule,
    frag: ShaderModule,
    ctx: Arc<Context>,
}

impl UiCache {
    /// The pass, with no image yet.
    pub fn new(ctx: &Arc<Context>) -> Result<Self> {
        let set_layout = DescriptorSetLayout::one_sampled_image(ctx, "UI composite set layout")?;
        let sizes = [vk::DescriptorPoolSize { ty: vk::DescriptorType::COMBINED_IMAGE_SAMPLER, descriptor_count: 1 }];
        let pool = DescriptorPool::new(ctx, 1, &sizes, "UI composite descriptor pool")?;
        let set = pool.allocate(&set_layout, "UI image")?;
        let layout = PipelineLayout::new(ctx, &[&set_layout], &[], "UI composite pipeline layout")?;
        Ok(Self {
            image: None,
            drawn: false,
            last: (Vec::new(), 0.0),
            cleared: [0; 4],
            image_layout: vk::ImageLayout::UNDEFINED,
            textures_changed: false,
            copied: [0; 4],
            blended: Vec::new(),
            pipelines: Vec::new(),
            layout,
            set,
            _pool: pool,
            _set_layout: set_layout,
            sampler: Sampler::nearest_clamp(ctx, "UI composite sampler")?,
            vert: ShaderModule::new(ctx, spirv::ENCODE_VERT, "encode.vert")?,
            frag: ShaderModule::new(ctx, spirv::UI_COMPOSITE_FRAG, "ui_composite.frag")?,
            ctx: ctx.clone(),
        })
    }

    /// Forgets the image (the swapchain is being rebuilt, at another size); the next UI frame makes a new one.
    ///
    /// # Safety
    /// No submitted frame that composites the UI may still be pending: the next redraw points the descriptor set
    /// they bind at the new image, rewriting it in place (the window calls this after waiting for the device).
    /// The image itself may be in use: its destruction waits for the frames that read it.
    pub unsafe fn forget(&mut self) {
        self.image = None;
        self.image_layout = vk::ImageLayout::UNDEFINED;
        self.drawn = false;
    }

    /// Notes that a texture the UI reads was set whole: the UI is drawn again, whole, on the next frame.
    pub fn textures_changed(&mut self) {
        self.textures_changed = true;
    }

    /// Whether `ui` must be drawn: the image does not hold it (its triangles or a texture they read differ from
    /// what was last drawn, or nothing is drawn yet). Otherwise [`Self::composite`] alone shows it.
    pub fn needs_redraw(&self, ui: &UiFrame) -> bool {
        !self.drawn
            || self.textures_changed
            || ui.primitives.len() != self.last.0.len()
            || ui.primitives.iter().zip(&self.last.0).any(|(a, b)| !same(a, b))
    }

    /// Records drawing `ui` into the image (made at `extent` and `format`, the window's, if there is none),
    /// which is then readable by the composite (copied from, then sampled). Outside a rendering
    /// scope. The image is made only after [`Self::forget`] (which the caller makes sure no pending frame still
    /// needs), so rewriting the descriptor set then is sound. Returns whether it was drawn in part (only where
    /// it changed).
    pub fn redraw(
        &mut self,
        rec: &mut Recording<'_>,
        overlay: &mut Overlay,
        ui: &UiFrame,
        extent: vk::Extent2D,
        format: vk::Format,
    ) -> Result<bool> {
        if self.image.as_ref().is_some_and(|i| i.format() != format) {
            return Err(crate::gpu::vk::Error::Invalid("the UI's image is of another format than the window's".into()));
        }
        if self.image.is_none() {
            let image = Image::new(
                &self.ctx,
                extent,
                format,
                vk::ImageUsageFlags::COLOR_ATTACHMENT
                    | vk::ImageUsageFlags::SAMPLED
                    | vk::ImageUsageFlags::TRANSFER_SRC,
                vk::ImageAspectFlags::COLOR,
                "window UI",
            )?;
            let (sampler, layout) = (self.sampler.raw(), vk::ImageLayout::SHADER_READ_ONLY_OPTIMAL);
            // SAFETY: no pending frame uses the set (the image was forgotten after a wait for the device, or
            // never made); sampler and view are alive.
            unsafe { write_sampled_image(&self.ctx, self.set, 0, sampler, image.view(), layout) };
            self.image = Some(image);
        }
        let image = self.image.as_ref().expect("made above");
        let extent = image.extent();
        // Only what the composite reads is drawn (and cleared): the opaque box and the boxes the rest covers.
        let within = |b: [u32; 4]| vk::Extent2D { width: b[0].saturating_add(b[2]), height: b[1].saturating_add(b[3]) };
        self.copied = ui.opaque.map_or([0; 4], |b| {
            let end = within(b);
            let (x, y) = (b[0].min(extent.width), b[1].min(extent.height));
            [x, y, end.width.min(extent.width) - x, end.height.min(extent.height) - y]
        });
        self.blended = covered(&ui.primitives, ui.pixels_per_point, extent, self.copied);
        let drawn = self.blended.iter().fold(self.copied, |a, b| union(a, *b));
        // Drawn again in part where only some triangles changed and the whole UI lies where the image was last
        // cleared: the boxes those triangles cover, before and after, are cleared and everything in them drawn
        // again, each triangle under the scissor it has when all is drawn, cut to the box. A driver that draws on
        // the CPU pays per pixel: a changed number costs its box, not the panel's.
        let partial = self.changed_boxes(ui, extent).filter(|_| intersect(drawn, self.cleared) == drawn);
        let (area, primitives) = match &partial {
            Some(boxes) => (boxes.iter().fold([0; 4], |a, b| union(a, *b)), clipped_to(ui, boxes, extent)),
            None => (drawn, ui.primitives.clone()),
        };
        let color = subresource_range(vk::ImageAspectFlags::COLOR);
        // The last frames' composites read the image: their reads come before this frame's writes (and a whole
        // drawing discards what it held).
        let (attachment, source) = (vk::ImageLayout::COLOR_ATTACHMENT_OPTIMAL, vk::ImageLayout::TRANSFER_SRC_OPTIMAL);
        let before = if partial.is_some() { self.image_layout } else { vk::ImageLayout::UNDEFINED };
        let to_attachment = [rec
            .transition(image.raw(), color, before, attachment, "the UI's redraw")
            .src_stage_mask(vk::PipelineStageFlags2::FRAGMENT_SHADER | vk::PipelineStageFlags2::COPY)
            .dst_stage_mask(vk::PipelineStageFlags2::COLOR_ATTACHMENT_OUTPUT)
            .dst_access_mask(vk::AccessFlags2::COLOR_ATTACHMENT_READ | vk::AccessFlags2::COLOR_ATTACHMENT_WRITE)];
        let to_read = [rec
            .transition(image.raw(), color, attachment, source, "the UI's redraw")
            .src_stage_mask(vk::PipelineStageFlags2::COLOR_ATTACHMENT_OUTPUT)
            .src_access_mask(vk::AccessFlags2::COLOR_ATTACHMENT_WRITE)
            .dst_stage_mask(vk::PipelineStageFlags2::COPY)
            .dst_access_mask(vk::AccessFlags2::TRANSFER_READ)];
        let transparent = vk::ClearValue { color: vk::ClearColorValue { float32: [0.0; 4] } };
        let attachment = [vk::RenderingAttachmentInfo::default()
            .image_view(image.view())
            .image_layout(vk::ImageLayout::COLOR_ATTACHMENT_OPTIMAL)
            .load_op(if partial.is_some() { vk::AttachmentLoadOp::LOAD } else { vk::AttachmentLoadOp::CLEAR })
            .store_op(vk::AttachmentStoreOp::STORE)
            .clear_value(transparent)];
        let rendering =
            vk::RenderingInfo::default().render_area(rect(area)).layer_count(1).color_attachments(&attachment);
        let cmd = rec.raw();
        // Marked undrawn until the draws are recorded: a failure leaves nothing to composite.
        self.drawn = false;
        // SAFETY: cmd is recording outside a rendering scope; the image outlives the submission (it is forgotten
        // only after a wait for the device).
        unsafe {
            self.ctx.cmd_pipeline_barrier2(cmd, &vk::DependencyInfo::default().image_memory_barriers(&to_attachment));
            self.ctx.cmd_begin_rendering(cmd, &rendering);
            if let Some(boxes) = &partial {
                let clear = [vk::ClearAttachment {
                    aspect_mask: vk::ImageAspectFlags::COLOR,
                    color_attachment: 0,
                    clear_value: transparent,
                }];
                let rects: Vec<vk::ClearRect> = boxes
                    .iter()
                    .map(|b| vk::ClearRect { rect: rect(*b), base_array_layer: 0, layer_count: 1 })
                    .collect();
                self.ctx.device().cmd_clear_attachments(cmd, &clear, &rects);
            }
        }
        let frame = UiFrame { primitives, pixels_per_point: ui.pixels_per_point, opaque: ui.opaque };
        let recorded = overlay.record(cmd, extent, &frame);
        // SAFETY: the rendering scope begun above is open, and is closed before the barrier.
        unsafe {
            self.ctx.cmd_end_rendering(cmd);
            self.ctx.cmd_pipeline_barrier2(cmd, &vk::DependencyInfo::default().image_memory_barriers(&to_read));
        }
        self.image_layout = vk::ImageLayout::TRANSFER_SRC_OPTIMAL;
        recorded?;
        if partial.is_none() {
            self.cleared = drawn;
        }
        self.drawn = true;
        self.textures_changed = false;
        self.last = (ui.primitives.clone(), ui.pixels_per_point);
        Ok(partial.is_some())
    }

    /// The boxes (physical pixels, disjoint) where `ui` differs from the UI last drawn: those its changed
    /// triangles cover and those they covered. `None` when it must be drawn whole: nothing drawn yet, a texture
    /// changed, or triangles were added or removed (or the scale changed), so that no two can be matched.
    fn changed_boxes(&self, ui: &UiFrame, extent: vk::Extent2D) -> Option<Vec<[u32; 4]>> {
        let (last, last_ppp) = &self.last;
        if !self.drawn || self.textures_changed || ui.primitives.len() != last.len() || ui.pixels_per_point != *last_ppp
        {
            return None;
        }
        let mut boxes = Vec::new();
        for (now, before) in ui.primitives.iter().zip(last).filter(|(a, b)| !same(a, b)) {
            for p in [now, before] {
                for b in covered(std::slice::from_ref(p), ui.pixels_per_point, extent, [0; 4]) {
                    add_box(&mut boxes, b);
                }
            }
        }
        Some(boxes)
    }

    /// Builds the composite's pipeline for targets of `format`, unless it exists.
    pub fn prepare(&mut self, format: vk::Format) -> Result<()> {
        if self.pipelines.iter().any(|(f, _)| *f == format) {
            return Ok(());
        }
        let name = format!("UI composite into {format:?}");
        let shaders = [&self.vert, &self.frag];
        let blend = Blend::PremultipliedOver;
        let pipeline = covering_pipeline(&self.ctx, &self.layout, shaders, (&[], &[]), format, blend, &name)?;
        self.pipelines.push((format, pipeline));
        Ok(())
    }

    /// Records laying the UI as last drawn over `target`: its opaque box copied (where `writable`: the target
    /// can be copied into; else blended with the rest), the box the rest covers blended, in a rendering scope of
    /// its own. Nothing is recorded before the UI is drawn. The target is in COLOR_ATTACHMENT_OPTIMAL before and
    /// after. The pipeline for the target's format must be prepared.
    pub fn composite(&mut self, rec: &mut Recording<'_>, target: &Attachments, writable: bool) {
        if !self.drawn {
            return;
        }
        let mut blended = self.blended.clone();
        if writable {
            if !empty(self.copied) {
                self.transition(rec, vk::ImageLayout::TRANSFER_SRC_OPTIMAL);
                self.copy(rec, target);
            }
        } else {
            blended.push(self.copied);
        }
        let scissors: Vec<vk::Rect2D> = blended
            .iter()
            .filter(|b| !empty(**b))
            .map(|b| vk::Rect2D {
                offset: vk::Offset2D { x: b[0] as i32, y: b[1] as i32 },
                extent: vk::Extent2D { width: b[2], height: b[3] },
            })
            .collect();
        if scissors.is_empty() {
            return;
        }
        self.transition(rec, vk::ImageLayout::SHADER_READ_ONLY_OPTIMAL);
        let image = self.image.as_ref().expect("drawn");
        let pipeline = self.pipelines.iter().find(|(f, _)| *f == target.format()).expect("UiCache::prepare first");
        let ctx = self.ctx.clone();
        // The scope covers only the boxes drawn: a driver that loads and stores a scope's area tile by tile
        // touches no more pixels than the blend writes.
        let b = blended.iter().fold([0; 4], |a, b| union(a, *b));
        let area = vk::Rect2D {
            offset: vk::Offset2D { x: b[0] as i32, y: b[1] as i32 },
            extent: vk::Extent2D { width: b[2], height: b[3] },
        };
        let scope = scope::begin_overlay(&ctx, rec, target, area);
        // SAFETY: the overlay's rendering scope is open on the target, of the image's size; the pipeline, set and
        // image outlive the submission (the image was made readable above).
        unsafe {
            draw_covering_triangle(&ctx, scope.raw(), &pipeline.1, &self.layout, self.set, image.extent(), &scissors)
        };
        scope::end_rendering(scope);
    }

    /// Records the copy of the opaque box from the image into the target (which goes through TRANSFER_DST and
    /// back to COLOR_ATTACHMENT_OPTIMAL).
    fn copy(&self, rec: &mut Recording<'_>, target: &Attachments) {
        let image = self.image.as_ref().expect("drawn");
        let color = subresource_range(vk::ImageAspectFlags::COLOR);
        let target_image = target.color().raw();
        let (attachment, destination) =
            (vk::ImageLayout::COLOR_ATTACHMENT_OPTIMAL, vk::ImageLayout::TRANSFER_DST_OPTIMAL);
        let step = "the UI's copy into the frame";
        rec.expect_layout(image.raw(), vk::ImageLayout::TRANSFER_SRC_OPTIMAL, step);
        let before = [rec
            .transition(target_image, color, attachment, destination, step)
            .src_stage_mask(vk::PipelineStageFlags2::COLOR_ATTACHMENT_OUTPUT)
            .src_access_mask(vk::AccessFlags2::COLOR_ATTACHMENT_WRITE)
            .dst_stage_mask(vk::PipelineStageFlags2::COPY)
            .dst_access_mask(vk::AccessFlags2::TRANSFER_WRITE)];
        let after = [rec
            .transition(target_image, color, destination, attachment, step)
            .src_stage_mask(vk::PipelineStageFlags2::COPY)
            .src_access_mask(vk::AccessFlags2::TRANSFER_WRITE)
            .dst_stage_mask(vk::PipelineStageFlags2::COLOR_ATTACHMENT_OUTPUT | vk::PipelineStageFlags2::COPY)
            .dst_access_mask(
                vk::AccessFlags2::COLOR_ATTACHMENT_READ
                    | vk::AccessFlags2::COLOR_ATTACHMENT_WRITE
                    | vk::AccessFlags2::TRANSFER_READ,
            )];
        let layers = vk::ImageSubresourceLayers {
            aspect_mask: vk::ImageAspectFlags::COLOR,
            mip_level: 0,
            base_array_layer: 0,
            layer_count: 1,
        };
        let b = self.copied;
        let offset = vk::Offset3D { x: b[0] as i32, y: b[1] as i32, z: 0 };
        let region = vk::ImageCopy {
            src_subresource: layers,
            src_offset: offset,
            dst_subresource: layers,
            dst_offset: offset,
            extent: vk::Extent3D { width: b[2], height: b[3], depth: 1 },
        };
        let cmd = rec.raw();
        // SAFETY: cmd is recording outside a rendering scope; both images outlive the submission, and the box lies
        // within both (it was cut to the image's extent, which is the target's).
        unsafe {
            self.ctx.cmd_pipeline_barrier2(cmd, &vk::DependencyInfo::default().image_memory_barriers(&before));
            self.ctx.device().cmd_copy_image(
                cmd,
                image.raw(),
                vk::ImageLayout::TRANSFER_SRC_OPTIMAL,
                target_image,
                vk::ImageLayout::TRANSFER_DST_OPTIMAL,
                &[region],
            );
            self.ctx.cmd_pipeline_barrier2(cmd, &vk::DependencyInfo::default().image_memory_barriers(&after));
        }
    }
}

impl UiCache {
    /// Records the image's move to `layout` (from the copy's or the composite's), unless it is there.
    fn transition(&mut self, rec: &mut Recording<'_>, layout: vk::ImageLayout) {
        if self.image_layout == layout {
            return;
        }
        let image = self.image.as_ref().expect("drawn");
        let stage_access = |l| match l {
            vk::ImageLayout::TRANSFER_SRC_OPTIMAL => (vk::PipelineStageFlags2::COPY, vk::AccessFlags2::TRANSFER_READ),
            _ => (vk::PipelineStageFlags2::FRAGMENT_SHADER, vk::AccessFlags2::SHADER_SAMPLED_READ),
        };
        let ((src_stage, _), (dst_stage, dst_access)) = (stage_access(self.image_layout), stage_access(layout));
        // Reads before reads: an execution dependency and the layout change.
        let color = subresource_range(vk::ImageAspectFlags::COLOR);
        let barrier = [rec
            .transition(image.raw(), color, self.image_layout, layout, "the UI's composite")
            .src_stage_mask(src_stage)
            .dst_stage_mask(dst_stage)
            .dst_access_mask(dst_access)];
        // SAFETY: cmd is recording outside a rendering scope; the image outlives the submission.
        unsafe {
            self.ctx.cmd_pipeline_barrier2(rec.raw(), &vk::DependencyInfo::default().image_memory_barriers(&barrier))
        };
        self.image_layout = layout;
    }
}

#[cfg(test)]
mod tests {
    use super::same as same_primitive;
    use super::*;
    use crate::gpu::vk::{Buffer, Commands, ContextOptions, DeviceSelector};

    /// Two translucent labels over an opaque backdrop, each in an area with a clip rectangle of its own (so each is
    /// a primitive of its own), the second saying `text`; 320x200 points at `ppp` pixels a point.
    fn labels(egui_ctx: &egui::Context, text: &str, ppp: f32) -> (UiFrame, egui::TexturesDelta) {
        let input = egui::RawInput {
            screen_rect: Some(egui::Rect::from_min_size(egui::Pos2::ZERO, egui::vec2(320.0, 200.0))),
            ..Default::default()
        };
        egui_ctx.set_pixels_per_point(ppp);
        let output = egui_ctx.run_ui(input, |ui| {
            // An opaque backdrop under both, so the edges of a box drawn again cut through drawn pixels.
            let backdrop = egui::Rect::from_min_size(egui::pos2(2.0, 2.0), egui::vec2(316.0, 196.0));
            ui.ctx().layer_painter(egui::LayerId::background()).rect_filled(
                backdrop,
                0.0,
                egui::Color32::from_gray(40),
            );
            for (name, y, line) in [("fixed", 10.0, "GPU 1.25 ms · FLIP 0.0123"), ("moving", 90.0, text)] {
                egui::Area::new(egui::Id::new(name)).fade_in(false).fixed_pos(egui::pos2(10.3, y)).show(
                    ui.ctx(),
                    |ui| {
                        ui.set_clip_rect(egui::Rect::from_min_size(egui::pos2(5.0, y - 5.0), egui::vec2(300.0, 70.0)));
                        egui::Frame::NONE.fill(egui::Color32::from_black_alpha(200)).inner_margin(5).show(ui, |ui| {
                            ui.label(line);
                            ui.label("a second line that stays");
                        });
                    },
                );
            }
        });
        let primitives = egui_ctx.tessellate(output.shapes, output.pixels_per_point);
        (UiFrame { primitives, pixels_per_point: output.pixels_per_point, opaque: None }, output.textures_delta)
    }

    /// The UI image's pixels in `boxes` (row by row, box after box).
    fn pixels_in(ctx: &Arc<Context>, cache: &UiCache, boxes: &[[u32; 4]]) -> Vec<u8> {
        let image = cache.image.as_ref().expect("drawn");
        let extent = image.extent();
        let size = u64::from(extent.width) * u64::from(extent.height) * 4;
        let buffer =
            Buffer::new(ctx, size, vk::BufferUsageFlags::TRANSFER_DST, gpu_allocator::MemoryLocation::GpuToCpu, "read")
                .unwrap();
        let region = crate::gpu::vk::whole_image_copy(extent);
        // SAFETY: the image (left in TRANSFER_SRC_OPTIMAL by the redraw) and the buffer outlive the submission.
        ctx.one_shot(|cmd| unsafe {
            ctx.device().cmd_copy_image_to_buffer(
                cmd,
                image.raw(),
                vk::ImageLayout::TRANSFER_SRC_OPTIMAL,
                buffer.raw(),
                &[region],
            )
        })
        .unwrap();
        // SAFETY: the one-shot submission was waited for.
        let all = unsafe { buffer.mapped() }.unwrap();
        let mut out = Vec::new();
        for b in boxes {
            for y in b[1]..b[1] + b[3] {
                let row = 4 * (y * extent.width) as usize;
                out.extend_from_slice(&all[row + 4 * b[0] as usize..row + 4 * (b[0] + b[2]) as usize]);
            }
        }
        out
    }

    /// Uploads `delta` and draws `ui` into `cache`; returns whether it was drawn in part.
    fn draw(
        ctx: &Arc<Context>,
        cache: &mut UiCache,
        overlay: &mut Overlay,
        ui: &UiFrame,
        mut delta: egui::TexturesDelta,
    ) -> bool {
        if overlay.prepare(&mut delta).unwrap() {
            cache.textures_changed();
        }
        let mut commands = Commands::new(ctx, "UI test").unwrap();
        let mut rec = commands.begin().unwrap();
        let format = overlay.format();
        let partial = cache.redraw(&mut rec, overlay, ui, vk::Extent2D { width: 400, height: 300 }, format).unwrap();
        rec.end().unwrap().submit().unwrap();
        commands.wait().unwrap();
        partial
    }

    #[test]
    fn a_ui_drawn_again_where_it_changed_equals_it_drawn_whole() {
        let ci = std::env::var("CI").is_ok_and(|v| !v.is_empty() && v != "0" && v != "false");
        let ctx = match Context::new(&ContextOptions::headless(true, DeviceSelector::default())) {
            Ok(ctx) => ctx,
            Err(e) if ci => panic!("CI=true but no usable Vulkan device: {e}"),
            Err(e) => return eprintln!("skipping a GPU test: {e}"),
        };
        let counts = ctx.message_counts();
        // Scales whose points fall between pixels too: the boxes' edges must land where a whole drawing's do.
        for ppp in [1.0, 1.25] {
            let format = vk::Format::B8G8R8A8_SRGB;
            let mut overlay = Overlay::new(&ctx, format, 2).unwrap();
            let (egui_ctx, whole_ctx) = (egui::Context::default(), egui::Context::default());
            let mut cache = UiCache::new(&ctx).unwrap();
            // egui lays areas out unseen on their first frame: the second is what the window shows (no fading in).
            let (_, mut delta) = labels(&egui_ctx, "GPU 3.14 ms", ppp);
            let (before, more) = labels(&egui_ctx, "GPU 3.14 ms", ppp);
            delta.append(more);
            assert!(!draw(&ctx, &mut cache, &mut overlay, &before, delta), "the first drawing is whole");
            // New digits: new glyphs in the font atlas (set in part) and the second label's triangles changed.
            let (after, delta) = labels(&egui_ctx, "GPU 27.98 ms", ppp);
            let changed = cache.changed_boxes(&after, vk::Extent2D { width: 400, height: 300 });
            let changed = changed
                .unwrap_or_else(|| panic!("{} primitives, {} before", after.primitives.len(), before.primitives.len()));
            assert_eq!(changed.len(), 1, "only the second label changed: {changed:?}");
            assert!(cache.blended.len() == 1, "the backdrop holds all: {:?}", cache.blended);
            assert!(changed[0][1] as f32 >= 80.0 * ppp, "{changed:?}");
            assert!(draw(&ctx, &mut cache, &mut overlay, &after, delta), "drawn in part");
            let shown: Vec<[u32; 4]> = cache.blended.clone();
            let in_part = pixels_in(&ctx, &cache, &shown);
            // The same UI drawn whole by another cache (and egui context, with its own atlas of the same glyphs).
            let mut whole = UiCache::new(&ctx).unwrap();
            let mut whole_overlay = Overlay::new(&ctx, format, 2).unwrap();
            // Its atlas made as the first's was (the same glyphs in the same places), then uploaded at once.
            let mut atlas = egui::TexturesDelta::default();
            for text in ["GPU 3.14 ms", "GPU 3.14 ms"] {
                atlas.append(labels(&whole_ctx, text, ppp).1);
            }
            let (same, more) = labels(&whole_ctx, "GPU 27.98 ms", ppp);
            atlas.append(more);
            assert!(same.primitives.iter().zip(&after.primitives).all(|(a, b)| same_primitive(a, b)));
            assert!(!draw(&ctx, &mut whole, &mut whole_overlay, &same, atlas));
            assert_eq!(whole.blended, shown, "the same boxes");
            let drawn_whole = pixels_in(&ctx, &whole, &shown);
            let differing = in_part.chunks(4).zip(drawn_whole.chunks(4)).filter(|(a, b)| a != b).count();
            assert_eq!(differing, 0, "at {ppp} pixels a point, {differing} pixels differ from the UI drawn whole");
            assert!(in_part.chunks(4).filter(|p| p[3] > 0).count() > 1000, "the labels were drawn");
        }
        drop(ctx);
        if let Some(counts) = counts {
            assert_eq!(counts.total(), 0, "validation messages");
        }
    }
}
