//! Samplers.

use std::sync::Arc;

use ash::vk;

use super::context::Context;
use super::error::{Result, VkResultExt};

/// A sampler, destroyed in Drop.
pub struct Sampler {
    ctx: Arc<Context>,
    /// The raw handle.
    raw: vk::Sampler,
}

impl Sampler {
    /// The raw handle.
    pub fn raw(&self) -> vk::Sampler {
        self.raw
    }
}

impl Sampler {
    /// Trilinear filtering with repeat addressing over every mip level, no anisotropy (so CPU references can
    /// reproduce the filter).
    pub fn trilinear_repeat(ctx: &Arc<Context>, name: &str) -> Result<Self> {
        let lod = vk::LOD_CLAMP_NONE;
        Self::new(ctx, vk::Filter::LINEAR, vk::SamplerMipmapMode::LINEAR, vk::SamplerAddressMode::REPEAT, lod, name)
    }

    /// Nearest texel, clamped, one level: for reading an image texel by texel (`texelFetch` ignores the filter,
    /// but a combined image sampler needs one).
    pub fn nearest_clamp(ctx: &Arc<Context>, name: &str) -> Result<Self> {
        let (mipmap, address) = (vk::SamplerMipmapMode::NEAREST, vk::SamplerAddressMode::CLAMP_TO_EDGE);
        Self::new(ctx, vk::Filter::NEAREST, mipmap, address, 0.0, name)
    }

    fn new(
        ctx: &Arc<Context>,
        filter: vk::Filter,
        mipmap: vk::SamplerMipmapMode,
        address: vk::SamplerAddressMode,
        max_lod: f32,
        name: &str,
    ) -> Result<Self> {
        let info = vk::SamplerCreateInfo::default()
            .mag_filter(filter)
            .min_filter(filter)
            .mipmap_mode(mipmap)
            .address_mode_u(address)
            .address_mode_v(address)
            .address_mode_w(address)
            .max_lod(max_lod);
        // SAFETY: the device is valid; the sampler is destroyed in Drop.
        let raw = unsafe { ctx.device.create_sampler(&info, None) }.ctx("vkCreateSampler")?;
        ctx.name(raw, name);
        Ok(Self { ctx: ctx.clone(), raw })
    }
}

impl Drop for Sampler {
    fn drop(&mut self) {
        let raw = self.raw;
        // SAFETY: released once no submission that could use the sampler is still open (lifetimes.rs).
        self.ctx.release(move |ctx| unsafe { ctx.device.destroy_sampler(raw, None) });
    }
}
