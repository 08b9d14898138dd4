//! Thin Vulkan wrappers with no scene knowledge: instance, device context, buffers, images, shaders,
//! pipelines, sync, debug messages and the pipeline cache. Everything frees itself in Drop.

mod budget;
mod buffer;
mod commands;
mod context;
mod core13;
mod debug;
mod device;
mod error;
mod image;
mod instance;
mod lifetimes;
mod mask;
mod pipeline;
pub mod pipeline_cache;
mod query;
mod sampler;
mod selection;
mod shader;
mod surface;
mod swapchain;
mod sync;

pub use budget::{MemoryNeed, Shortfall};
pub use buffer::Buffer;
pub use commands::{Commands, Recorded, Recording};
pub use context::{Context, ContextOptions};
pub use debug::MessageCounts;
pub use device::DeviceLimits;
pub use error::{Error, Result, VkResultExt};
pub use image::{Image, ImageRef, image_barrier, subresource_range, texel_bytes, whole_image_copy};
pub use instance::{DeviceFeatures, DeviceInfo, Instance, kind_name, kind_rank as instance_kind_rank};
pub use mask::{DeviceMask, MaskError, VARIABLE as MASK_VARIABLE};
pub use pipeline::{
    Blend, DescriptorPool, DescriptorSetLayout, GraphicsPipelineDesc, Pipeline, PipelineLayout, Stage,
    write_sampled_image,
};
pub use query::{PipelineStats, StatisticsQuery, TimestampPool};
pub use sampler::Sampler;
pub use selection::DeviceSelector;
pub use shader::{ShaderModule, spirv};
pub use surface::{Surface, WindowHandles};
pub use swapchain::{Acquired, PresentMode, Swapchain};
pub use sync::Semaphore;
