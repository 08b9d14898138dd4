//! The encode pass: the forward pass's linear float image into an 8-bit target as the exactly rounded sRGB codes
//! of `crate::model::image::encode_srgb` (`shaders/encode.frag` compares with the same thresholds, [`SrgbTable`]), so that
//! a window shows code for code what a PNG of the same float image holds, on any driver. The window needs it where
//! its views cannot write codes themselves: multisampled (codes cannot be averaged), dithered, or into a swapchain
//! format that is not 8-bit. One full-screen triangle reads each texel; the target (a swapchain image) is left an
//! attachment for an overlay, a copy or presentation.

use std::sync::Arc;

use ash::vk;

use super::SrgbTable;
use super::scope::Attachments;
use crate::gpu::vk::{
    Blend, Buffer, Context, DescriptorPool, DescriptorSetLayout, GraphicsPipelineDesc, Image, Pipeline, PipelineLayout,
    Recording, Result, Sampler, ShaderModule, Stage, spirv, subresource_range, write_sampled_image,
};

/// Whether `format` applies the sRGB transfer function itself when written: then the pass writes each code's
/// linear value, half a code from either boundary, which the driver's encoder maps back to the code.
pub fn encodes_itself(format: vk::Format) -> bool {
    matches!(format, vk::Format::B8G8R8A8_SRGB | vk::Format::R8G8B8A8_SRGB | vk::Format::A8B8G8R8_SRGB_PACK32)
}

/// The pipeline of a covering-triangle pass ([`draw_covering_triangle`]): `encode.vert` and the fragment stage
/// `frag` specialised by `spec_data`/`spec_entries`, into a single-sample `format` target without depth,
/// writing by `blend`.
pub fn covering_pipeline(
    ctx: &Arc<Context>,
    layout: &PipelineLayout,
    shaders: [&ShaderModule; 2],
    spec: (&[u8], &[vk::SpecializationMapEntry]),
    format: vk::Format,
    blend: Blend,
    name: &str,
) -> Result<Pipeline> {
    let stages = [
        Stage { stage: vk::ShaderStageFlags::VERTEX, module: shaders[0] },
        Stage { stage: vk::ShaderStageFlags::FRAGMENT, module: shaders[1] },
    ];
    let desc = GraphicsPipelineDesc {
        stages: &stages,
        spec_data: spec.0,
        spec_entries: spec.1,
        vertex_bindings: &[],
        vertex_attributes: &[],
        color_format: format,
        depth_format: vk::Format::UNDEFINED,
        cull: vk::CullModeFlags::NONE,
        front_face: vk::FrontFace::COUNTER_CLOCKWISE,
        samples: vk::SampleCountFlags::TYPE_1,
        blend,
    };
    Pipeline::graphics(ctx, layout, &desc, name)
}

/// Records, inside a rendering scope, the triangle `encode.vert` makes to cover an `extent` target, drawn with
/// `pipeline` and descriptor set `set` once within each of `scissors`.
///
/// # Safety
/// `cmd` is recording inside a rendering scope on a target of `extent`; the pipeline, layout and set (and what
/// it points at) outlive the submission.
pub unsafe fn draw_covering_triangle(
    ctx: &Context,
    cmd: vk::CommandBuffer,
    pipeline: &Pipeline,
    layout: &PipelineLayout,
    set: vk::DescriptorSet,
    extent: vk::Extent2D,
    scissors: &[vk::Rect2D],
) {
    let viewport = vk::Viewport {
        x: 0.0,
        y: 0.0,
        width: extent.width as f32,
        height: extent.height as f32,
        min_depth: 0.0,
        max_depth: 1.0,
    };
    let device = ctx.device();
    // SAFETY: the caller's contract.
    unsafe {
        device.cmd_bind_pipeline(cmd, vk::PipelineBindPoint::GRAPHICS, pipeline.raw());
        device.cmd_bind_descriptor_sets(cmd, vk::PipelineBindPoint::GRAPHICS, layout.raw(), 0, &[set], &[]);
        device.cmd_set_viewport(cmd, 0, &[viewport]);
        for scissor in scissors {
            device.cmd_set_scissor(cmd, 0, std::slice::from_ref(scissor));
            device.cmd_draw(cmd, 3, 1, 0, 0);
        }
    }
}

/// The pipelines (one per target format and dithering), the descriptor set pointing at the float image, and the
/// shaders.
pub struct EncodePass {
    pipelines: Vec<((vk::Format, bool), Pipeline)>,
    layout: PipelineLayout,
    set: vk::DescriptorSet,
    /// The image the set reads ([`Self::set_source`]).
    source: std::cell::Cell<vk::Image>,
    _table: Buffer,
    _pool: DescriptorPool,
    _set_layout: DescriptorSetLayout,
    sampler: Sampler,
    vert: ShaderModule,
    frag: ShaderModule,
    ctx: Arc<Context>,
}

impl EncodePass {
    /// The pass, without a source image yet ([`Self::set_source`]) or pipelines ([`Self::prepare`]).
    pub fn new(ctx: &Arc<Context>) -> Result<Self> {
        let binding = |binding, ty| {
            vk::DescriptorSetLayoutBinding::default()
                .binding(binding)
                .descriptor_type(ty)
                .descriptor_count(1)
                .stage_flags(vk::ShaderStageFlags::FRAGMENT)
        };
        let bindings =
            [binding(0, vk::DescriptorType::COMBINED_IMAGE_SAMPLER), binding(1, vk::DescriptorType::UNIFORM_BUFFER)];
        let set_layout = DescriptorSetLayout::new(ctx, &bindings, "encode set layout")?;
        let sizes = [
            vk::DescriptorPoolSize { ty: vk::DescriptorType::COMBINED_IMAGE_SAMPLER, descriptor_count: 1 },
            vk::DescriptorPoolSize { ty: vk::DescriptorType::UNIFORM_BUFFER, descriptor_count: 1 },
        ];
        let pool = DescriptorPool::new(ctx, 1, &sizes, "encode descriptor pool")?;
        let set = pool.allocate(&set_layout, "encode source")?;
        let table = SrgbTable::upload(ctx, "encode sRGB table")?;
        let info = [vk::DescriptorBufferInfo { buffer: table.raw(), offset: 0, range: vk::WHOLE_SIZE }];
        let write = vk::WriteDescriptorSet::default()
            .dst_set(set)
            .dst_binding(1)
            .descriptor_type(vk::DescriptorType::UNIFORM_BUFFER)
            .buffer_info(&info);
        // SAFETY: the set and buffer are alive and the set is not in use yet.
        unsafe { ctx.device().update_descriptor_sets(&[write], &[]) };
        let layout = PipelineLayout::new(ctx, &[&set_layout], &[], "encode pipeline layout")?;
        Ok(Self {
            pipelines: Vec::new(),
            layout,
            set,
            source: std::cell::Cell::new(vk::Image::null()),
            _table: table,
            _pool: pool,
            _set_layout: set_layout,
            sampler: Sampler::nearest_clamp(ctx, "encode sampler")?,
            vert: ShaderModule::new(ctx, spirv::ENCODE_VERT, "encode.vert")?,
            frag: ShaderModule::new(ctx, spirv::ENCODE_FRAG, "encode.frag")?,
            ctx: ctx.clone(),
        })
    }

    /// Reads from `source` (an RGBA32F image) from now on.
    ///
    /// # Safety
    /// No submitted command buffer that records this pass may still be pending: the descriptor set is
    /// rewritten in place (the window calls it after waiting for the device).
    pub unsafe fn set_source(&self, source: &Image) {
        self.source.set(source.raw());
        let (sampler, layout) = (self.sampler.raw(), vk::ImageLayout::SHADER_READ_ONLY_OPTIMAL);
        // SAFETY: the caller guarantees no pending use of the set; sampler and view are alive.
        unsafe { write_sampled_image(&self.ctx, self.set, 0, sampler, source.view(), layout) };
    }

    /// Builds the pipeline for a target of `format`, exactly rounded or with ordered dithering (`dither`),
    /// unless it exists.
    pub fn prepare(&mut self, format: vk::Format, dither: bool) -> Result<()> {
        if self.pipelines.iter().any(|(key, _)| *key == (format, dither)) {
            return Ok(());
        }
        let constants = [u32::from(encodes_itself(format)), u32::from(dither)];
        let entries = [
            vk::SpecializationMapEntry { constant_id: 0, offset: 0, size: 4 },
            vk::SpecializationMapEntry { constant_id: 1, offset: 4, size: 4 },
        ];
        let name = format!("encode into {format:?}{}", if dither { " dithered" } else { "" });
        let spec = (bytemuck::cast_slice(&constants), &entries[..]);
        let shaders = [&self.vert, &self.frag];
        let pipeline = covering_pipeline(&self.ctx, &self.layout, shaders, spec, format, Blend::Replace, &name)?;
        self.pipelines.push(((format, dither), pipeline));
        Ok(())
    }

    /// Records the pass: `source` (the float image [`Self::set_source`] named, just drawn as a colour
    /// attachment) becomes shader-readable, the target's colour image (discarded) is written whole, and is
    /// left in COLOR_ATTACHMENT_OPTIMAL. The pipeline for `format` and `dither` must be prepared.
    ///
    /// # Panics
    /// When `source` is not the image [`Self::set_source`] named.
    pub fn record(&self, rec: &mut Recording<'_>, source: &Image, target: &Attachments, dither: bool) {
        assert!(source.raw() == self.source.get(), "the encode pass reads another image: set_source first");
        let (source, format) = (source.raw(), target.format());
        let cmd = rec.raw();
        let color = subresource_range(vk::ImageAspectFlags::COLOR);
        let attachment = vk::ImageLayout::COLOR_ATTACHMENT_OPTIMAL;
        let step = "the encode pass";
        let barriers = [
            rec.transition(source, color, attachment, vk::ImageLayout::SHADER_READ_ONLY_OPTIMAL, step)
                .src_stage_mask(vk::PipelineStageFlags2::COLOR_ATTACHMENT_OUTPUT)
                .src_access_mask(vk::AccessFlags2::COLOR_ATTACHMENT_WRITE)
                .dst_stage_mask(vk::PipelineStageFlags2::FRAGMENT_SHADER)
                .dst_access_mask(vk::AccessFlags2::SHADER_SAMPLED_READ),
            rec.transition(target.color().raw(), color, vk::ImageLayout::UNDEFINED, attachment, step)
                .src_stage_mask(vk::PipelineStageFlags2::COLOR_ATTACHMENT_OUTPUT | vk::PipelineStageFlags2::COPY)
                .dst_stage_mask(vk::PipelineStageFlags2::COLOR_ATTACHMENT_OUTPUT)
                .dst_access_mask(vk::AccessFlags2::COLOR_ATTACHMENT_WRITE),
        ];
        let attachment = [vk::RenderingAttachmentInfo::default()
            .image_view(target.color().view())
            .image_layout(vk::ImageLayout::COLOR_ATTACHMENT_OPTIMAL)
            .load_op(vk::AttachmentLoadOp::DONT_CARE)
            .store_op(vk::AttachmentStoreOp::STORE)];
        let area = vk::Rect2D { offset: vk::Offset2D::default(), extent: target.extent() };
        let rendering = vk::RenderingInfo::default().render_area(area).layer_count(1).color_attachments(&attachment);
        let pipeline =
            self.pipelines.iter().find(|(key, _)| *key == (format, dither)).expect("EncodePass::prepare first");
        // SAFETY: cmd is recording outside a rendering scope; the images, the set and the pipeline outlive the
        // submission (the window waits for the device before replacing any of them).
        unsafe {
            self.ctx.cmd_pipeline_barrier2(cmd, &vk::DependencyInfo::default().image_memory_barriers(&barriers));
            self.ctx.cmd_begin_rendering(cmd, &rendering);
            draw_covering_triangle(&self.ctx, cmd, &pipeline.1, &self.layout, self.set, area.extent, &[area]);
            self.ctx.cmd_end_rendering(cmd);
        }
    }
}
