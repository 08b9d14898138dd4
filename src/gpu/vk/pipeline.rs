//! Graphics pipelines from one value-type description, pipeline layouts and descriptor-set layouts.
//! Every pipeline goes through the context's `VkPipelineCache`.

use std::ffi::CStr;
use std::sync::Arc;

use ash::vk;

use super::context::Context;
use super::error::{Result, VkResultExt};

/// One shader stage of a pipeline: its module borrowed from its owner, so it outlives the pipeline's creation.
#[derive(Clone, Copy)]
pub struct Stage<'a> {
    /// Which stage.
    pub stage: vk::ShaderStageFlags,
    /// The module.
    pub module: &'a super::ShaderModule,
}

/// How a pipeline's colour output is combined with what the attachment holds.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Blend {
    /// The output replaces it.
    Replace,
    /// Premultiplied "over": `src + (1 − src.a) · dst`, alpha alike.
    PremultipliedOver,
}

/// Everything that defines a graphics pipeline for dynamic rendering.
pub struct GraphicsPipelineDesc<'a> {
    /// Stages, entry point `main`.
    pub stages: &'a [Stage<'a>],
    /// Specialization data shared by every stage.
    pub spec_data: &'a [u8],
    /// Where each constant id sits in `spec_data`.
    pub spec_entries: &'a [vk::SpecializationMapEntry],
    /// Vertex buffer bindings.
    pub vertex_bindings: &'a [vk::VertexInputBindingDescription],
    /// Vertex attributes.
    pub vertex_attributes: &'a [vk::VertexInputAttributeDescription],
    /// The colour attachment's format.
    pub color_format: vk::Format,
    /// The depth attachment's format (`UNDEFINED` for none).
    pub depth_format: vk::Format,
    /// Face culling.
    pub cull: vk::CullModeFlags,
    /// Which winding is front facing.
    pub front_face: vk::FrontFace,
    /// Rasterisation samples per pixel (the attachments' sample count).
    pub samples: vk::SampleCountFlags,
    /// How the colour is written.
    pub blend: Blend,
}

/// A pipeline, destroyed in Drop.
pub struct Pipeline {
    ctx: Arc<Context>,
    /// The raw handle.
    raw: vk::Pipeline,
}

impl Pipeline {
    /// The raw handle.
    pub fn raw(&self) -> vk::Pipeline {
        self.raw
    }
}

const MAIN: &CStr = c"main";

impl Pipeline {
    /// Builds a graphics pipeline (viewport and scissor are dynamic).
    pub fn graphics(
        ctx: &Arc<Context>,
        layout: &PipelineLayout,
        desc: &GraphicsPipelineDesc,
        name: &str,
    ) -> Result<Self> {
        if let Some(align) = ctx.features.portability_stride_alignment
            && let Some(b) = desc.vertex_bindings.iter().find(|b| b.stride % align != 0)
        {
            return Err(super::error::Error::Unsupported {
                device: ctx.info.name.clone(),
                missing: format!(
                    "vertex strides of {} bytes for {name} (VK_KHR_portability_subset: strides a multiple of {align})",
                    b.stride
                ),
            });
        }
        let spec = vk::SpecializationInfo::default().map_entries(desc.spec_entries).data(desc.spec_data);
        let stages: Vec<_> = desc
            .stages
            .iter()
            .map(|s| {
                vk::PipelineShaderStageCreateInfo::default()
                    .stage(s.stage)
                    .module(s.module.raw())
                    .name(MAIN)
                    .specialization_info(&spec)
            })
            .collect();
        let vertex = vk::PipelineVertexInputStateCreateInfo::default()
            .vertex_binding_descriptions(desc.vertex_bindings)
            .vertex_attribute_descriptions(desc.vertex_attributes);
        let assembly =
            vk::PipelineInputAssemblyStateCreateInfo::default().topology(vk::PrimitiveTopology::TRIANGLE_LIST);
        let viewport = vk::PipelineViewportStateCreateInfo::default().viewport_count(1).scissor_count(1);
        let raster = vk::PipelineRasterizationStateCreateInfo::default()
            .polygon_mode(vk::PolygonMode::FILL)
            .cull_mode(desc.cull)
            .front_face(desc.front_face)
            .line_width(1.0);
        let multisample = vk::PipelineMultisampleStateCreateInfo::default().rasterization_samples(desc.samples);
        let has_depth = desc.depth_format != vk::Format::UNDEFINED;
        let depth = vk::PipelineDepthStencilStateCreateInfo::default()
            .depth_test_enable(has_depth)
            .depth_write_enable(has_depth)
            .depth_compare_op(vk::CompareOp::LESS);
        let attachment =
            vk::PipelineColorBlendAttachmentState::default().color_write_mask(vk::ColorComponentFlags::RGBA);
        let blend_attachments = [match desc.blend {
            Blend::Replace => attachment,
            Blend::PremultipliedOver => attachment
                .blend_enable(true)
                .src_color_blend_factor(vk::BlendFactor::ONE)
                .dst_color_blend_factor(vk::BlendFactor::ONE_MINUS_SRC_ALPHA)
                .color_blend_op(vk::BlendOp::ADD)
                .src_alpha_blend_factor(vk::BlendFactor::ONE)
                .dst_alpha_blend_factor(vk::BlendFactor::ONE_MINUS_SRC_ALPHA)
                .alpha_blend_op(vk::BlendOp::ADD),
        }];
        let blend = vk::PipelineColorBlendStateCreateInfo::default().attachments(&blend_attachments);
        let dynamic_states = [vk::DynamicState::VIEWPORT, vk::DynamicState::SCISSOR];
        let dynamic = vk::PipelineDynamicStateCreateInfo::default().dynamic_states(&dynamic_states);
        let color_formats = [desc.color_format];
        let mut rendering = vk::PipelineRenderingCreateInfo::default()
            .color_attachment_formats(&color_formats)
            .depth_attachment_format(desc.depth_format);
        let info = vk::GraphicsPipelineCreateInfo::default()
            .stages(&stages)
            .vertex_input_state(&vertex)
            .input_assembly_state(&assembly)
            .viewport_state(&viewport)
            .rasterization_state(&raster)
            .multisample_state(&multisample)
            .depth_stencil_state(&depth)
            .color_blend_state(&blend)
            .dynamic_state(&dynamic)
            .layout(layout.raw())
            .push_next(&mut rendering);
        // SAFETY: every pointer in `info` refers to locals that outlive the call; modules and layout are alive.
        let raw = unsafe { ctx.device.create_graphics_pipelines(ctx.pipeline_cache, &[info], None) }
            .map_err(|(_, e)| e)
            .ctx("vkCreateGraphicsPipelines")?[0];
        ctx.name(raw, name);
        Ok(Self { ctx: ctx.clone(), raw })
    }
}

impl Drop for Pipeline {
    fn drop(&mut self) {
        let raw = self.raw;
        // SAFETY: released once no submission that could bind the pipeline is still open (lifetimes.rs).
        self.ctx.release(move |ctx| unsafe { ctx.device.destroy_pipeline(raw, None) });
    }
}

/// A pipeline layout, destroyed in Drop.
pub struct PipelineLayout {
    ctx: Arc<Context>,
    /// The raw handle.
    raw: vk::PipelineLayout,
}

impl PipelineLayout {
    /// The raw handle.
    pub fn raw(&self) -> vk::PipelineLayout {
        self.raw
    }
}

impl PipelineLayout {
    /// A layout over descriptor-set layouts and push-constant ranges.
    pub fn new(
        ctx: &Arc<Context>,
        sets: &[&DescriptorSetLayout],
        push: &[vk::PushConstantRange],
        name: &str,
    ) -> Result<Self> {
        let sets: Vec<vk::DescriptorSetLayout> = sets.iter().map(|s| s.raw()).collect();
        let info = vk::PipelineLayoutCreateInfo::default().set_layouts(&sets).push_constant_ranges(push);
        // SAFETY: the set layouts are alive (borrowed for the call).
        let raw = unsafe { ctx.device.create_pipeline_layout(&info, None) }.ctx("vkCreatePipelineLayout")?;
        ctx.name(raw, name);
        Ok(Self { ctx: ctx.clone(), raw })
    }
}

impl Drop for PipelineLayout {
    fn drop(&mut self) {
        let raw = self.raw;
        // SAFETY: released once no submission that could use the layout (binding sets, pushing constants) is
        // still open (lifetimes.rs); pipelines made with it may outlive it.
        self.ctx.release(move |ctx| unsafe { ctx.device.destroy_pipeline_layout(raw, None) });
    }
}

/// A descriptor-set layout, destroyed in Drop.
pub struct DescriptorSetLayout {
    ctx: Arc<Context>,
    /// The raw handle.
    raw: vk::DescriptorSetLayout,
}

impl DescriptorSetLayout {
    /// The raw handle.
    pub fn raw(&self) -> vk::DescriptorSetLayout {
        self.raw
    }
}

impl DescriptorSetLayout {
    /// A layout of the given bindings.
    pub fn new(ctx: &Arc<Context>, bindings: &[vk::DescriptorSetLayoutBinding], name: &str) -> Result<Self> {
        let info = vk::DescriptorSetLayoutCreateInfo::default().bindings(bindings);
        // SAFETY: the device is valid.
        let raw = unsafe { ctx.device.create_descriptor_set_layout(&info, None) }.ctx("vkCreateDescriptorSetLayout")?;
        ctx.name(raw, name);
        Ok(Self { ctx: ctx.clone(), raw })
    }
}

impl DescriptorSetLayout {
    /// A layout of one combined image sampler at binding 0, read by fragment shaders (the UI's textures: the
    /// layout egui-ash-renderer's pipeline is made with).
    pub fn one_sampled_image(ctx: &Arc<Context>, name: &str) -> Result<Self> {
        let bindings = [vk::DescriptorSetLayoutBinding::default()
            .binding(0)
            .descriptor_type(vk::DescriptorType::COMBINED_IMAGE_SAMPLER)
            .descriptor_count(1)
            .stage_flags(vk::ShaderStageFlags::FRAGMENT)];
        Self::new(ctx, &bindings, name)
    }
}

impl Drop for DescriptorSetLayout {
    fn drop(&mut self) {
        let raw = self.raw;
        // SAFETY: released once no open submission could use it; sets allocated with it are not updated after
        // (their owners drop the layout after the pool, as fields in that order).
        self.ctx.release(move |ctx| unsafe { ctx.device.destroy_descriptor_set_layout(raw, None) });
    }
}

/// A descriptor pool, destroyed in Drop (which frees its sets).
pub struct DescriptorPool {
    ctx: Arc<Context>,
    /// The raw handle.
    raw: vk::DescriptorPool,
}

impl DescriptorPool {
    /// The raw handle.
    pub fn raw(&self) -> vk::DescriptorPool {
        self.raw
    }
}

impl DescriptorPool {
    /// A pool for `max_sets` sets with the given sizes.
    pub fn new(ctx: &Arc<Context>, max_sets: u32, sizes: &[vk::DescriptorPoolSize], name: &str) -> Result<Self> {
        let info = vk::DescriptorPoolCreateInfo::default().max_sets(max_sets).pool_sizes(sizes);
        // SAFETY: the device is valid.
        let raw = unsafe { ctx.device.create_descriptor_pool(&info, None) }.ctx("vkCreateDescriptorPool")?;
        ctx.name(raw, name);
        Ok(Self { ctx: ctx.clone(), raw })
    }

    /// Allocates one set of `layout`.
    pub fn allocate(&self, layout: &DescriptorSetLayout, name: &str) -> Result<vk::DescriptorSet> {
        let layouts = [layout.raw()];
        let info = vk::DescriptorSetAllocateInfo::default().descriptor_pool(self.raw).set_layouts(&layouts);
        // SAFETY: pool and layout are alive.
        let set = unsafe { self.ctx.device.allocate_descriptor_sets(&info) }.ctx("vkAllocateDescriptorSets")?[0];
        self.ctx.name(set, name);
        Ok(set)
    }
}

impl Drop for DescriptorPool {
    fn drop(&mut self) {
        let raw = self.raw;
        // SAFETY: released once no submission that could bind its sets is still open (lifetimes.rs).
        self.ctx.release(move |ctx| unsafe { ctx.device.destroy_descriptor_pool(raw, None) });
    }
}

/// Points binding `binding` of `set`, a combined image sampler, at `view` (in `layout`) sampled by `sampler`.
///
/// # Safety
/// No submitted command buffer that uses `set` may still be pending (it is rewritten in place); the sampler and
/// the view must be alive.
pub unsafe fn write_sampled_image(
    ctx: &Context,
    set: vk::DescriptorSet,
    binding: u32,
    sampler: vk::Sampler,
    view: vk::ImageView,
    layout: vk::ImageLayout,
) {
    let info = [vk::DescriptorImageInfo { sampler, image_view: view, image_layout: layout }];
    let write = vk::WriteDescriptorSet::default()
        .dst_set(set)
        .dst_binding(binding)
        .descriptor_type(vk::DescriptorType::COMBINED_IMAGE_SAMPLER)
        .image_info(&info);
    // SAFETY: the caller's contract: no pending use of the set; sampler and view are alive.
    unsafe { ctx.device().update_descriptor_sets(&[write], &[]) };
}
