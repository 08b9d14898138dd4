//! 2D images with one view, allocated through gpu-allocator, freed in Drop.

use std::sync::Arc;

use ash::vk;
use gpu_allocator::MemoryLocation;
use gpu_allocator::vulkan::Allocation;

use super::context::Context;
use super::error::{Error, Result, VkResultExt};

/// A device-local 2D image and its view.
pub struct Image {
    ctx: Arc<Context>,
    /// The raw image.
    raw: vk::Image,
    /// A view of the whole image.
    view: vk::ImageView,
    allocation: Option<Allocation>,
    format: vk::Format,
    extent: vk::Extent2D,
    mip_levels: u32,
}

impl Image {
    /// The raw image.
    pub fn raw(&self) -> vk::Image {
        self.raw
    }

    /// A view of the whole image.
    pub fn view(&self) -> vk::ImageView {
        self.view
    }

    /// Its format.
    pub fn format(&self) -> vk::Format {
        self.format
    }

    /// Its size.
    pub fn extent(&self) -> vk::Extent2D {
        self.extent
    }

    /// Number of mip levels.
    pub fn mip_levels(&self) -> u32 {
        self.mip_levels
    }

    /// The image as recordings name it, borrowed from it.
    pub fn target(&self) -> ImageRef<'_> {
        ImageRef::new(self.raw, self.view, self.extent, self.format)
    }
}

/// Bytes per texel of the colour formats shadelab draws into, copies or presents (`None` for any other).
pub fn texel_bytes(format: vk::Format) -> Option<u64> {
    use vk::Format as F;
    match format {
        F::R8G8B8A8_UNORM | F::R8G8B8A8_SRGB | F::B8G8R8A8_UNORM | F::B8G8R8A8_SRGB | F::A8B8G8R8_SRGB_PACK32 => {
            Some(4)
        }
        F::A8B8G8R8_UNORM_PACK32 | F::A2B10G10R10_UNORM_PACK32 | F::A2R10G10B10_UNORM_PACK32 => Some(4),
        F::R16G16B16A16_SFLOAT | F::R16G16B16A16_UNORM => Some(8),
        F::R32G32B32A32_SFLOAT => Some(16),
        _ => None,
    }
}

/// An image, its view, size and format as a recording names them, borrowed from the owner that destroys them (an
/// [`Image`], or one of a [`super::Swapchain`]'s images): while a recording's inputs hold one, the owner can be
/// neither dropped nor replaced. Only owners make them.
#[derive(Debug, Clone, Copy)]
pub struct ImageRef<'a> {
    raw: vk::Image,
    view: vk::ImageView,
    extent: vk::Extent2D,
    format: vk::Format,
    owner: std::marker::PhantomData<&'a ()>,
}

impl ImageRef<'_> {
    pub(super) fn new(raw: vk::Image, view: vk::ImageView, extent: vk::Extent2D, format: vk::Format) -> Self {
        Self { raw, view, extent, format, owner: std::marker::PhantomData }
    }

    /// The raw image.
    pub fn raw(&self) -> vk::Image {
        self.raw
    }

    /// Its view.
    pub fn view(&self) -> vk::ImageView {
        self.view
    }

    /// Its size.
    pub fn extent(&self) -> vk::Extent2D {
        self.extent
    }

    /// Its format.
    pub fn format(&self) -> vk::Format {
        self.format
    }
}

impl Image {
    /// Creates a single-mip, single-layer image with a view on `aspect`.
    pub fn new(
        ctx: &Arc<Context>,
        extent: vk::Extent2D,
        format: vk::Format,
        usage: vk::ImageUsageFlags,
        aspect: vk::ImageAspectFlags,
        name: &str,
    ) -> Result<Self> {
        Self::with_mips(ctx, extent, format, usage, aspect, 1, name)
    }

    /// Creates a single-layer image with `mip_levels` levels and a view of all of them.
    pub fn with_mips(
        ctx: &Arc<Context>,
        extent: vk::Extent2D,
        format: vk::Format,
        usage: vk::ImageUsageFlags,
        aspect: vk::ImageAspectFlags,
        mip_levels: u32,
        name: &str,
    ) -> Result<Self> {
        let shape = Shape { extent, format, mip_levels, samples: vk::SampleCountFlags::TYPE_1 };
        Self::create(ctx, shape, usage, aspect, name)
    }

    /// Creates a single-mip attachment with `samples` samples per pixel (the caller checks the device offers
    /// them for `format`).
    pub fn multisampled(
        ctx: &Arc<Context>,
        extent: vk::Extent2D,
        format: vk::Format,
        samples: vk::SampleCountFlags,
        usage: vk::ImageUsageFlags,
        aspect: vk::ImageAspectFlags,
        name: &str,
    ) -> Result<Self> {
        Self::create(ctx, Shape { extent, format, mip_levels: 1, samples }, usage, aspect, name)
    }

    fn create(
        ctx: &Arc<Context>,
        shape: Shape,
        usage: vk::ImageUsageFlags,
        aspect: vk::ImageAspectFlags,
        name: &str,
    ) -> Result<Self> {
        let Shape { extent, format, mip_levels, samples } = shape;
        // What the device offers for this format and use, asked before creating: a sample count, size or mip
        // count beyond it is an error here, never an invalid vkCreateImage.
        // SAFETY: the physical device comes from the context's instance.
        let offered = unsafe {
            ctx.instance().raw().get_physical_device_image_format_properties(
                ctx.physical_device(),
                format,
                vk::ImageType::TYPE_2D,
                vk::ImageTiling::OPTIMAL,
                usage,
                vk::ImageCreateFlags::empty(),
            )
        }
        .map_err(|e| Error::Invalid(format!("{name}: {format:?} images for {usage:?} are not offered ({e})")))?;
        let too_big = extent.width > offered.max_extent.width || extent.height > offered.max_extent.height;
        if !offered.sample_counts.contains(samples) || too_big || mip_levels > offered.max_mip_levels {
            return Err(Error::Invalid(format!(
                "{name}: {}x{} with {} mip levels and {samples:?} is beyond what {} offers for {format:?} (up to \
                 {}x{}, {} mip levels, {:?})",
                extent.width,
                extent.height,
                mip_levels,
                ctx.info.name,
                offered.max_extent.width,
                offered.max_extent.height,
                offered.max_mip_levels,
                offered.sample_counts
            )));
        }
        let info = vk::ImageCreateInfo::default()
            .image_type(vk::ImageType::TYPE_2D)
            .format(format)
            .extent(vk::Extent3D { width: extent.width, height: extent.height, depth: 1 })
            .mip_levels(mip_levels)
            .array_layers(1)
            .samples(samples)
            .tiling(vk::ImageTiling::OPTIMAL)
            .usage(usage)
            .initial_layout(vk::ImageLayout::UNDEFINED);
        // SAFETY: the device is valid; the image is destroyed in Drop.
        let raw = unsafe { ctx.device.create_image(&info, None) }.ctx("vkCreateImage")?;
        // SAFETY: raw was just created on this device.
        let requirements = unsafe { ctx.device.get_image_memory_requirements(raw) };
        let allocation = match ctx.allocate(requirements, MemoryLocation::GpuOnly, false, name) {
            Ok(a) => a,
            Err(e) => {
                // SAFETY: the image was never bound or used.
                unsafe { ctx.device.destroy_image(raw, None) };
                return Err(e);
            }
        };
        let mut image = Self {
            ctx: ctx.clone(),
            raw,
            view: vk::ImageView::null(),
            allocation: Some(allocation),
            format,
            extent,
            mip_levels,
        };
        let a = image.allocation.as_ref().expect("set above");
        // SAFETY: the allocation satisfies the image's requirements.
        unsafe { ctx.device.bind_image_memory(raw, a.memory(), a.offset()) }.ctx("vkBindImageMemory")?;
        let view_info = vk::ImageViewCreateInfo::default()
            .image(raw)
            .view_type(vk::ImageViewType::TYPE_2D)
            .format(format)
            .subresource_range(vk::ImageSubresourceRange { level_count: mip_levels, ..subresource_range(aspect) });
        // SAFETY: the image is bound to memory.
        image.view = unsafe { ctx.device.create_image_view(&view_info, None) }.ctx("vkCreateImageView")?;
        ctx.name(raw, name);
        ctx.name(image.view, &format!("{name} view"));
        Ok(image)
    }
}

/// Size, format, mip count and sample count of an image to create.
#[derive(Clone, Copy)]
struct Shape {
    extent: vk::Extent2D,
    format: vk::Format,
    mip_levels: u32,
    samples: vk::SampleCountFlags,
}

/// The copy of a whole single-level colour image of `extent` to or from tightly packed rows at a buffer's start.
pub fn whole_image_copy(extent: vk::Extent2D) -> vk::BufferImageCopy {
    vk::BufferImageCopy::default()
        .image_subresource(vk::ImageSubresourceLayers {
            aspect_mask: vk::ImageAspectFlags::COLOR,
            mip_level: 0,
            base_array_layer: 0,
            layer_count: 1,
        })
        .image_extent(vk::Extent3D { width: extent.width, height: extent.height, depth: 1 })
}

/// A layout-transition barrier for `range` of `image` on one queue family; the caller sets stages, accesses and
/// layouts. The one image-barrier builder of the renderer (attachments, textures).
pub fn image_barrier(image: vk::Image, range: vk::ImageSubresourceRange) -> vk::ImageMemoryBarrier2<'static> {
    vk::ImageMemoryBarrier2::default()
        .image(image)
        .subresource_range(range)
        .src_queue_family_index(vk::QUEUE_FAMILY_IGNORED)
        .dst_queue_family_index(vk::QUEUE_FAMILY_IGNORED)
}

/// The whole single-mip, single-layer range of `aspect`.
pub fn subresource_range(aspect: vk::ImageAspectFlags) -> vk::ImageSubresourceRange {
    vk::ImageSubresourceRange {
        aspect_mask: aspect,
        base_mip_level: 0,
        level_count: 1,
        base_array_layer: 0,
        layer_count: 1,
    }
}

impl Drop for Image {
    fn drop(&mut self) {
        let (raw, view, allocation) = (self.raw, self.view, self.allocation.take());
        self.ctx.release(move |ctx| {
            // SAFETY: released once no submission that could use the image is still open (lifetimes.rs).
            unsafe {
                if view != vk::ImageView::null() {
                    ctx.device.destroy_image_view(view, None);
                }
                ctx.device.destroy_image(raw, None);
            }
            ctx.forget_image_name(raw);
            ctx.free(allocation);
        });
    }
}
