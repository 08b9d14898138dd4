//! The offscreen render target: a colour image, a depth image and a host-visible readback buffer.

use std::sync::Arc;

use ash::vk;
use gpu_allocator::MemoryLocation;

use crate::gpu::render::DEPTH_FORMAT;
use crate::gpu::render::scope::Attachments;
use crate::gpu::vk::{Buffer, Context, Error, Image, MemoryNeed, Result};
use crate::model::Samples;
use crate::model::shading::Encode;

/// The linear float format: the exact values tests and the CPU reference read, and every multisampled target.
pub const LINEAR_FORMAT: vk::Format = vk::Format::R32G32B32A32_SFLOAT;

/// The 8-bit format a one-sample render for an 8-bit image is drawn into under [`Encode::Exact`]: the forward
/// pass's last step writes each colour's exactly rounded sRGB code (`crate::model::shading::Store::UnormCode`).
pub const SRGB8_FORMAT: vk::Format = vk::Format::R8G8B8A8_UNORM;

/// The 8-bit format a render for an 8-bit image is drawn into under [`Encode::Driver`]: an sRGB format, whose
/// encoder the driver applies to the linear colour written (and, multisampled, to the resolved average).
pub const DRIVER_SRGB8_FORMAT: vk::Format = vk::Format::R8G8B8A8_SRGB;

/// The format a render for an 8-bit image is drawn into with `samples` when `encode` makes the codes: exactly,
/// [`SRGB8_FORMAT`] at one sample and multisampled [`LINEAR_FORMAT`], whose resolved floats are encoded after (an
/// average of codes is no code); by the driver, [`DRIVER_SRGB8_FORMAT`] at any sample count.
pub fn srgb8_format(samples: Samples, encode: Encode) -> vk::Format {
    match encode {
        Encode::Driver => DRIVER_SRGB8_FORMAT,
        Encode::Exact if samples.is_multisampled() => LINEAR_FORMAT,
        Encode::Exact => SRGB8_FORMAT,
    }
}

/// What a render is drawn into, as the output it is for needs.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum TargetKind {
    /// An 8-bit image (a PNG, a window): the 8-bit target whose codes the pass writes, float where multisampled.
    Srgb8,
    /// A float image (an EXR, a measurement): the RGBA32F target.
    Float,
}

impl TargetKind {
    /// The colour format of such a target with `samples`, its codes made as `encode` says.
    pub fn format(self, samples: Samples, encode: Encode) -> vk::Format {
        match self {
            Self::Srgb8 => srgb8_format(samples, encode),
            Self::Float => LINEAR_FORMAT,
        }
    }
}

impl std::fmt::Display for TargetKind {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            Self::Srgb8 => "srgb8",
            Self::Float => "float",
        })
    }
}

/// Bytes per pixel of an offscreen colour format.
fn bytes_per_pixel(format: vk::Format) -> Result<u64> {
    match format {
        LINEAR_FORMAT => Ok(16),
        SRGB8_FORMAT | DRIVER_SRGB8_FORMAT => Ok(4),
        other => Err(Error::Invalid(format!("{other:?} is not an offscreen format (RGBA32F, RGBA8 UNORM or sRGB)"))),
    }
}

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
    /// The colour format ([`LINEAR_FORMAT`], at one sample [`SRGB8_FORMAT`], or [`DRIVER_SRGB8_FORMAT`]).
    pub format: vk::Format,
}

impl Offscreen {
    /// Creates a target of `format`; sizes beyond the device's `maxImageDimension2D`, sample counts it does not
    /// offer and a multisampled target of exact codes are an error, not a validation failure.
    pub fn new(ctx: &Arc<Context>, width: u32, height: u32, samples: Samples, format: vk::Format) -> Result<Self> {
        let max = ctx.limits.max_image_side;
        if width == 0 || height == 0 || width > max || height > max {
            return Err(Error::Invalid(format!(
                "image size {width}x{height} is outside 1..={max} per side on {}",
                ctx.info.name
            )));
        }
        let bytes_per_pixel = bytes_per_pixel(format)?;
        if format == SRGB8_FORMAT && samples.is_multisampled() {
            return Err(Error::Invalid(format!(
                "a target of exact 8-bit codes takes one sample, not {samples}: render float"
            )));
        }
        samples.check(ctx, format).map_err(Error::Invalid)?;
        ctx.check_memory(&Self::need(width, height, samples, bytes_per_pixel)).map_err(|short| {
            let (w, h) = short.largest_size(width, height);
            let fewer = if samples.is_multisampled() { ", or fewer samples (--msaa 1)" } else { "" };
            Error::Invalid(format!(
                "a {width}x{height} render at {samples} sample{} a pixel {}: use a size of at most {w}x{h}{fewer}",
                if samples.count() == 1 { "" } else { "s" },
                short.describe()
            ))
        })?;
        let extent = vk::Extent2D { width, height };
        let color = Image::new(
            ctx,
            extent,
            format,
            vk::ImageUsageFlags::COLOR_ATTACHMENT | vk::ImageUsageFlags::TRANSFER_SRC,
            vk::ImageAspectFlags::COLOR,
            "offscreen colour",
        )?;
        let multisampled = if samples.is_multisampled() {
            let usage = vk::ImageUsageFlags::COLOR_ATTACHMENT | vk::ImageUsageFlags::TRANSIENT_ATTACHMENT;
            let aspect = vk::ImageAspectFlags::COLOR;
            Some(Image::multisampled(ctx, extent, format, samples.vk(), usage, aspect, "offscreen MSAA colour")?)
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
        let size = u64::from(width) * u64::from(height) * bytes_per_pixel;
        let readback =
            Buffer::new(ctx, size, vk::BufferUsageFlags::TRANSFER_DST, MemoryLocation::GpuToCpu, "readback")?;
        Ok(Self { color, multisampled, depth, readback, samples, format })
    }

    /// What a target takes: its images and readback buffer, and on the host a copy of what is read back and its
    /// encoding (at most a float image and an 8-bit one, 20 bytes a pixel).
    fn need(width: u32, height: u32, samples: Samples, bytes_per_pixel: u64) -> MemoryNeed {
        let pixels = u64::from(width) * u64::from(height);
        let per_sample = pixels * u64::from(samples.count());
        let mut allocations =
            vec![("colour image", pixels * bytes_per_pixel), ("readback buffer", pixels * bytes_per_pixel)];
        if samples.is_multisampled() {
            allocations.push(("multisampled colour image", per_sample * bytes_per_pixel));
        }
        allocations.push(("depth image", per_sample * 4));
        MemoryNeed { allocations, host: pixels * 20 }
    }

    /// How many bytes of the readback buffer the image fills (rows packed, no padding).
    pub fn readback_len(&self) -> usize {
        let e = self.extent();
        e.width as usize * e.height as usize * bytes_per_pixel(self.format).unwrap_or(0) as usize
    }

    /// Width and height.
    pub fn extent(&self) -> vk::Extent2D {
        self.color.extent()
    }

    /// Who makes the target's codes: the driver into its sRGB format, else the pass.
    pub fn encode(&self) -> Encode {
        if self.format == DRIVER_SRGB8_FORMAT { Encode::Driver } else { Encode::Exact }
    }

    /// The images as the forward pass's recording scope takes them.
    pub fn attachments(&self) -> Attachments<'_> {
        let multisampled = self.multisampled.as_ref().map(Image::target);
        Attachments::new(self.color.target(), self.depth.target(), multisampled, self.encode())
    }
}
