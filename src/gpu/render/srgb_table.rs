//! The exact sRGB encoding's table as the shaders read it (shaders/include/srgb_encode.glsl): a small uniform
//! buffer holding the very f32s `crate::model::image::encode_srgb` compares with, so GPU and CPU give the same codes.
//! A uniform block, not a GLSL constant array: a constant array indexed at run time is copied into every
//! invocation's private memory (glslang emits a function-local copy), which cost lavapipe more than the shading.

use std::sync::Arc;

use ash::vk;
use gpu_allocator::MemoryLocation;

use crate::gpu::vk::{Buffer, Context, Result};
use crate::model::image::{srgb_thresholds, srgb_to_linear};

/// `SrgbTable` of srgb_encode.glsl (std140: two `uvec4[64]`, i.e. two tightly packed `uint[256]`).
#[repr(C)]
#[derive(Clone, Copy, bytemuck::Pod, bytemuck::Zeroable)]
pub struct SrgbTable {
    /// Code k + 1 starts at `thresholds[k]` (k < 255); entry 255, never reached, is +inf.
    pub thresholds: [f32; 256],
    /// Code k's own linear value: what an sRGB target is written to store code k.
    pub decoded: [f32; 256],
}

impl SrgbTable {
    /// The table of `crate::model::image::srgb`.
    pub fn new() -> Self {
        let mut thresholds = [f32::INFINITY; 256];
        thresholds[..255].copy_from_slice(srgb_thresholds());
        Self { thresholds, decoded: std::array::from_fn(|k| srgb_to_linear(k as u8)) }
    }

    /// A uniform buffer holding the table.
    pub fn upload(ctx: &Arc<Context>, name: &str) -> Result<Buffer> {
        let mut buffer = Buffer::new(
            ctx,
            size_of::<Self>() as u64,
            vk::BufferUsageFlags::UNIFORM_BUFFER,
            MemoryLocation::CpuToGpu,
            name,
        )?;
        // SAFETY: the buffer was just made: no submission reads it.
        unsafe { buffer.write(0, bytemuck::bytes_of(&Self::new())) }?;
        Ok(buffer)
    }
}

impl Default for SrgbTable {
    fn default() -> Self {
        Self::new()
    }
}
