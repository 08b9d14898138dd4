//! Samplers.

use std::sync::Arc;

use ash::vk;

use super::context::Context;
use super::error::{Result, VkResultExt};

/// A sampler, destroyed in Drop.
pub struct Sampler {
    ctx: Arc<Context>,
    /// The raw handle.
    pub raw: vk::Sampler,
}

impl Sampler {
    /// Trilinear filtering with repeat addressing over every mip level, no anisotropy (so CPU references can
    /// reproduce the filter).
    pub fn trilinear_repeat(ctx: &Arc<Context>, name: &str) -> Result<Self> {
        let info = vk::SamplerCreateInfo::default()
            .mag_filter(vk::Filter::LINEAR)
            .min_filter(vk::Filter::LINEAR)
            .mipmap_mode(vk::SamplerMipmapMode::LINEAR)
            .address_mode_u(vk::SamplerAddressMode::REPEAT)
            .address_mode_v(vk::SamplerAddressMode::REPEAT)
            .address_mode_w(vk::SamplerAddressMode::REPEAT)
            .max_lod(vk::LOD_CLAMP_NONE);
        // SAFETY: the device is valid; the sampler is destroyed in Drop.
        let raw = unsafe { ctx.device.create_sampler(&info, None) }.ctx("vkCreateSampler")?;
        ctx.name(raw, name);
        Ok(Self { ctx: ctx.clone(), raw })
    }
}

impl Sampler {
    /// Nearest texel, clamped, one level: for reading an image texel by texel (`texelFetch` ignores the filter,
    /// but a combined image sampler needs one).
    pub fn nearest_clamp(ctx: &Arc<Context>, name: &str) -> Result<Self> {
        let info = vk::SamplerCreateInfo::default()
            .mag_filter(vk::Filter::NEAREST)
            .min_filter(vk::Filter::NEAREST)
            .mipmap_mode(vk::SamplerMipmapMode::NEAREST)
            .address_mode_u(vk::SamplerAddressMode::CLAMP_TO_EDGE)
            .address_mode_v(vk::SamplerAddressMode::CLAMP_TO_EDGE)
            .address_mode_w(vk::SamplerAddressMode::CLAMP_TO_EDGE);
        // SAFETY: the device is valid; the sampler is destroyed in Drop.
        let raw = unsafe { ctx.device.create_sampler(&info, None) }.ctx("vkCreateSampler")?;
        ctx.name(raw, name);
        Ok(Self { ctx: ctx.clone(), raw })
    }
}

impl Drop for Sampler {
    fn drop(&mut self) {
        // SAFETY: dropped after the command buffers using it have completed.
        unsafe { self.ctx.device.destroy_sampler(self.raw, None) };
    }
}
