//! The swapchain: images and views of the window surface, a render-finished semaphore per image, acquire and
//! present that report when the swapchain must be rebuilt (OUT_OF_DATE, SUBOPTIMAL).

use std::str::FromStr;
use std::sync::Arc;

use ash::vk;

use super::context::Context;
use super::error::{Error, Result, VkResultExt};

/// How finished frames reach the display.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum PresentMode {
    /// Wait for vertical blank; always available.
    #[default]
    Fifo,
    /// Replace the queued frame; no tearing, lowest latency where supported.
    Mailbox,
    /// Present at once; may tear.
    Immediate,
}

impl PresentMode {
    fn vk(self) -> vk::PresentModeKHR {
        match self {
            Self::Fifo => vk::PresentModeKHR::FIFO,
            Self::Mailbox => vk::PresentModeKHR::MAILBOX,
            Self::Immediate => vk::PresentModeKHR::IMMEDIATE,
        }
    }
}

impl FromStr for PresentMode {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        match s {
            "fifo" => Ok(Self::Fifo),
            "mailbox" => Ok(Self::Mailbox),
            "immediate" => Ok(Self::Immediate),
            _ => Err(format!("unknown present mode {s:?}; valid: fifo, mailbox, immediate")),
        }
    }
}

/// What acquiring an image gave.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Acquired {
    /// An image to render into; `suboptimal` asks for a rebuild after presenting it.
    Image {
        /// Its index, for [`Swapchain::image`].
        index: u32,
        /// The surface changed; the image is still usable.
        suboptimal: bool,
    },
    /// The swapchain no longer matches the surface and must be rebuilt before rendering.
    OutOfDate,
}

/// A swapchain and everything sized by its image count.
pub struct Swapchain {
    ctx: Arc<Context>,
    loader: ash::khr::swapchain::Device,
    /// The raw handle.
    raw: vk::SwapchainKHR,
    /// The presentable images.
    images: Vec<vk::Image>,
    /// A view of each image.
    views: Vec<vk::ImageView>,
    /// Signalled when rendering into image i is done; presentation waits on it.
    render_finished: Vec<super::Semaphore>,
    format: vk::Format,
    extent: vk::Extent2D,
    copyable: bool,
    writable: bool,
}

impl Swapchain {
    /// The raw handle.
    pub fn raw(&self) -> vk::SwapchainKHR {
        self.raw
    }

    /// The presentable image `index` (from [`Swapchain::acquire`]) as recordings name it.
    pub fn image(&self, index: u32) -> super::ImageRef<'_> {
        let i = index as usize;
        super::ImageRef::new(self.images[i], self.views[i], self.extent, self.format)
    }

    /// The images' format (an sRGB one where the surface offers it).
    pub fn format(&self) -> vk::Format {
        self.format
    }

    /// The images' size.
    pub fn extent(&self) -> vk::Extent2D {
        self.extent
    }

    /// Whether the images can be copied from (screenshots).
    pub fn copyable(&self) -> bool {
        self.copyable
    }

    /// Whether its images can be copied into (the UI's panel is).
    pub fn writable(&self) -> bool {
        self.writable
    }

    /// Signalled when rendering into image i is done; presentation waits on it.
    pub fn render_finished(&self) -> &[super::Semaphore] {
        &self.render_finished
    }
}

impl Swapchain {
    /// Creates a swapchain of about `wanted` pixels, reusing `old` (which the caller then drops, after the GPU
    /// is done with it).
    pub fn new(ctx: &Arc<Context>, wanted: vk::Extent2D, mode: PresentMode, old: Option<&Swapchain>) -> Result<Self> {
        let surface = ctx.surface().ok_or_else(|| Error::Invalid("the context has no window surface".into()))?;
        let pd = ctx.physical_device();
        // SAFETY: the surface and the physical device come from the context's instance.
        let (caps, formats, modes) = unsafe {
            (
                surface
                    .loader
                    .get_physical_device_surface_capabilities(pd, surface.raw())
                    .ctx("vkGetPhysicalDeviceSurfaceCapabilitiesKHR")?,
                surface
                    .loader
                    .get_physical_device_surface_formats(pd, surface.raw())
                    .ctx("vkGetPhysicalDeviceSurfaceFormatsKHR")?,
                surface
                    .loader
                    .get_physical_device_surface_present_modes(pd, surface.raw())
                    .ctx("vkGetPhysicalDeviceSurfacePresentModesKHR")?,
            )
        };
        // An sRGB format first: the UI overlay blends in linear light there and its colours are exact. The encode
        // pass writes each code's linear value, which the driver's encoder maps back to the code (render/encode.rs);
        // a UNORM image, next, stores the codes as written (the overlay then approximates sRGB by gamma 2.2).
        let offered = |wanted: &[vk::Format]| {
            formats
                .iter()
                .find(|f| wanted.contains(&f.format) && f.color_space == vk::ColorSpaceKHR::SRGB_NONLINEAR)
                .copied()
        };
        // SHADELAB_SWAPCHAIN=unorm takes the UNORM format first, as on a surface that offers no sRGB one: how
        // that path is tested on a machine whose surface offers both.
        let srgb = [vk::Format::B8G8R8A8_SRGB, vk::Format::R8G8B8A8_SRGB];
        let unorm = [vk::Format::B8G8R8A8_UNORM, vk::Format::R8G8B8A8_UNORM];
        let (first, second) =
            if std::env::var("SHADELAB_SWAPCHAIN").is_ok_and(|v| v == "unorm") { (unorm, srgb) } else { (srgb, unorm) };
        let format = offered(&first)
            .or_else(|| offered(&second))
            .or(formats.first().copied())
            .ok_or_else(|| Error::Invalid("the surface offers no formats".into()))?;
        if !matches!(
            format.format,
            vk::Format::B8G8R8A8_UNORM
                | vk::Format::R8G8B8A8_UNORM
                | vk::Format::B8G8R8A8_SRGB
                | vk::Format::R8G8B8A8_SRGB
        ) {
            log::warn!(
                "the surface has no 8-bit RGBA format; using {:?}, so the window may not show the exact codes PNGs hold",
                format.format
            );
        }
        let present_mode = if modes.contains(&mode.vk()) {
            mode.vk()
        } else {
            log::warn!("present mode {mode:?} is not supported by this surface; using fifo");
            vk::PresentModeKHR::FIFO
        };
        let extent = if caps.current_extent.width != u32::MAX {
            caps.current_extent
        } else {
            vk::Extent2D {
                width: wanted.width.clamp(caps.min_image_extent.width, caps.max_image_extent.width),
                height: wanted.height.clamp(caps.min_image_extent.height, caps.max_image_extent.height),
            }
        };
        let mut count = caps.min_image_count + 1;
        if caps.max_image_count > 0 {
            count = count.min(caps.max_image_count);
        }
        let copyable = caps.supported_usage_flags.contains(vk::ImageUsageFlags::TRANSFER_SRC);
        let writable = caps.supported_usage_flags.contains(vk::ImageUsageFlags::TRANSFER_DST);
        let usage = vk::ImageUsageFlags::COLOR_ATTACHMENT
            | if copyable { vk::ImageUsageFlags::TRANSFER_SRC } else { vk::ImageUsageFlags::empty() }
            | if writable { vk::ImageUsageFlags::TRANSFER_DST } else { vk::ImageUsageFlags::empty() };
        let info = vk::SwapchainCreateInfoKHR::default()
            .surface(surface.raw())
            .min_image_count(count)
            .image_format(format.format)
            .image_color_space(format.color_space)
            .image_extent(extent)
            .image_array_layers(1)
            .image_usage(usage)
            .image_sharing_mode(vk::SharingMode::EXCLUSIVE)
            .pre_transform(caps.current_transform)
            .composite_alpha(vk::CompositeAlphaFlagsKHR::OPAQUE)
            .present_mode(present_mode)
            .clipped(true)
            .old_swapchain(old.map_or(vk::SwapchainKHR::null(), |o| o.raw));
        let loader = ash::khr::swapchain::Device::new(ctx.instance().raw(), ctx.device());
        // SAFETY: the surface is alive; `old` is retired by this call and destroyed by its owner afterwards.
        let raw = unsafe { loader.create_swapchain(&info, None) }.ctx("vkCreateSwapchainKHR")?;
        let mut swapchain = Self {
            ctx: ctx.clone(),
            loader,
            raw,
            images: Vec::new(),
            views: Vec::new(),
            render_finished: Vec::new(),
            format: format.format,
            extent,
            copyable,
            writable,
        };
        // SAFETY: raw was just created.
        swapchain.images = unsafe { swapchain.loader.get_swapchain_images(raw) }.ctx("vkGetSwapchainImagesKHR")?;
        for (i, &image) in swapchain.images.iter().enumerate() {
            ctx.name(image, &format!("swapchain image {i}"));
            let view_info = vk::ImageViewCreateInfo::default()
                .image(image)
                .view_type(vk::ImageViewType::TYPE_2D)
                .format(format.format)
                .subresource_range(super::subresource_range(vk::ImageAspectFlags::COLOR));
            // SAFETY: the image belongs to this swapchain; the view is destroyed in Drop.
            let view = unsafe { ctx.device().create_image_view(&view_info, None) }.ctx("vkCreateImageView")?;
            ctx.name(view, &format!("swapchain view {i}"));
            swapchain.views.push(view);
            swapchain.render_finished.push(super::Semaphore::new(ctx, &format!("render finished {i}"))?);
        }
        log::info!(
            "swapchain {}x{} {:?} {:?}, {} images",
            extent.width,
            extent.height,
            format.format,
            present_mode,
            swapchain.images.len()
        );
        Ok(swapchain)
    }

    /// Acquires the next image, signalling `semaphore` when it is ready.
    pub fn acquire(&self, semaphore: &super::Semaphore) -> Result<Acquired> {
        // SAFETY: the semaphore is alive (borrowed), unsignalled and not waited on elsewhere.
        match unsafe { self.loader.acquire_next_image(self.raw, u64::MAX, semaphore.raw(), vk::Fence::null()) } {
            Ok((index, suboptimal)) => Ok(Acquired::Image { index, suboptimal }),
            Err(vk::Result::ERROR_OUT_OF_DATE_KHR) => Ok(Acquired::OutOfDate),
            Err(e) => Err(e).ctx("vkAcquireNextImageKHR"),
        }
    }

    /// Presents image `index` once its render-finished semaphore signals; `true` means "rebuild me".
    pub fn present(&self, index: u32) -> Result<bool> {
        let waits = [self.render_finished[index as usize].raw()];
        let swapchains = [self.raw];
        let indices = [index];
        let info =
            vk::PresentInfoKHR::default().wait_semaphores(&waits).swapchains(&swapchains).image_indices(&indices);
        match self.ctx.present(&self.loader, &info) {
            Ok(suboptimal) => Ok(suboptimal),
            Err(vk::Result::ERROR_OUT_OF_DATE_KHR) => Ok(true),
            Err(e) => Err(e).ctx("vkQueuePresentKHR"),
        }
    }
}

impl Drop for Swapchain {
    fn drop(&mut self) {
        let (raw, views, loader) = (self.raw, std::mem::take(&mut self.views), self.loader.clone());
        let images = std::mem::take(&mut self.images);
        self.ctx.release(move |ctx| {
            images.into_iter().for_each(|image| ctx.forget_image_name(image));
            // SAFETY: released once no submission that could draw into its images is still open (lifetimes.rs);
            // the window waits for the device (presentation included) before it drops a swapchain.
            unsafe {
                for view in views {
                    ctx.device().destroy_image_view(view, None);
                }
                loader.destroy_swapchain(raw, None);
            }
        });
    }
}
