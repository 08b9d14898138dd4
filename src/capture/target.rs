//! The offscreen render target: a colour image, a depth image and a host-visible readback buffer.

use std::sync::Arc;

use ash::vk;
use gpu_allocator::MemoryLocation;

use crate::render::scope::Attachments;
use crate::render::{DEPTH_FORMAT, Samples};
use crate::vk::{Buffer, Context, Error, Image, Result};

/// The colour format of every offscreen target: linear RGBA32F, the exact values tests and the CPU reference
/// read. 8-bit images are its exactly rounded encoding (`crate::image::encode_srgb`), never a driver's.
pub const TARGET_FORMAT: vk::Format = vk::Format::R32G32B32A32_SFLOAT;

/// Bytes per pixel of [`TARGET_FORMAT`].
const BYTES_PER_PIXEL: u64 = 16;

/// Images and readback buffer of one size and sample count.
pub struct Offscreen {
    /// Colour attachment (with MSAA the resolve target), copied out after rendering.
    pub color: Image,
    /// With MSAA: the multisampled colour attachment drawn into.
    pub multisampled: Option<Image>,
    /// Depth attachment, with the target's sample count.
    pub depth: Image,
    /// Where the colour lands for the CPU.
    pub readback: Buffer,
    /// Samples per pixel.
    pub samples: Samples,
}

impl Offscreen {
    /// Creates a target; sizes beyond the device's `maxImageDimension2D` and sample counts it does not offer
    /// are an error, not a validation failure.
    pub fn new(ctx: &Arc<Context>, width: u32, height: u32, samples: Samples) -> Result<Self> {
        let max = ctx.limits.max_image_side;
        if width == 0 || height == 0 || width > max || height > max {
            return Err(Error::Invalid(format!(
                "image size {width}x{height} is outside 1..={max} per side on {}",
                ctx.info.name
            )));
        }
        samples.check(ctx, TARGET_FORMAT).map_err(Error::Invalid)?;
        let extent = vk::Extent2D { width, height };
        let color = Image::new(
            ctx,
            extent,
            TARGET_FORMAT,
            vk::ImageUsageFlags::COLOR_ATTACHMENT | vk::ImageUsageFlags::TRANSFER_SRC,
            vk::ImageAspectFlags::COLOR,
            "offscreen colour",
        )?;
        let multisampled = if samples.is_multisampled() {
            let usage = vk::ImageUsageFlags::COLOR_ATTACHMENT | vk::ImageUsageFlags::TRANSIENT_ATTACHMENT;
            let aspect = vk::ImageAspectFlags::COLOR;
            Some(Image::multisampled(ctx, extent, TARGET_FORMAT, samples.vk(), usage, aspect, "offscreen MSAA colour")?)
        } else {
            None
        };
        let depth = Image::multisampled(
            ctx,
            extent,
            DEPTH_FORMAT,
            samples.vk(),
            vk::ImageUsageFlags::DEPTH_STENCIL_ATTACHMENT,
            vk::ImageAspectFlags::DEPTH,
            "offscreen depth",
        )?;
        let size = u64::from(width) * u64::from(height) * BYTES_PER_PIXEL;
        let readback =
            Buffer::new(ctx, size, vk::BufferUsageFlags::TRANSFER_DST, MemoryLocation::GpuToCpu, "readback")?;
        Ok(Self { color, multisampled, depth, readback, samples })
    }

    /// Width and height.
    pub fn extent(&self) -> vk::Extent2D {
        self.color.extent
    }

    /// The images as the forward pass's recording scope takes them.
    pub fn attachments(&self) -> Attachments {
        Attachments {
            color: self.color.raw,
            color_view: self.color.view,
            depth: self.depth.raw,
            depth_view: self.depth.view,
            multisampled: self.multisampled.as_ref().map(|m| (m.raw, m.view)),
            extent: self.extent(),
        }
    }
}
