//! A window surface (VK_KHR_surface through ash-window), owned by the context and destroyed before the instance.

use ash::vk;
use raw_window_handle::{RawDisplayHandle, RawWindowHandle};

use super::error::{Result, VkResultExt};
use super::instance::Instance;

/// The raw handles of a window to present to.
#[derive(Debug, Clone, Copy)]
pub struct WindowHandles {
    /// The display connection (X11, Wayland…).
    pub display: RawDisplayHandle,
    /// The window.
    pub window: RawWindowHandle,
}

/// A `VkSurfaceKHR` and its loader.
pub struct Surface {
    /// VK_KHR_surface entry points.
    pub loader: ash::khr::surface::Instance,
    /// The raw handle.
    pub raw: vk::SurfaceKHR,
}

impl Surface {
    /// The instance extensions a window on this display needs.
    pub fn required_extensions(display: RawDisplayHandle) -> Result<&'static [*const std::ffi::c_char]> {
        ash_window::enumerate_required_extensions(display).ctx("vkEnumerateInstanceExtensionProperties (surface)")
    }

    /// Creates the surface of `window`; the window must outlive it.
    pub fn new(instance: &Instance, window: WindowHandles) -> Result<Self> {
        // SAFETY: the handles come from a live winit window that the demo keeps until the context is dropped.
        let raw = unsafe {
            ash_window::create_surface(instance.entry(), instance.raw(), window.display, window.window, None)
        }
        .ctx("vkCreateSurfaceKHR")?;
        Ok(Self { loader: ash::khr::surface::Instance::new(instance.entry(), instance.raw()), raw })
    }

    /// Whether queue family `family` of `physical` can present to this surface.
    pub fn supports(&self, physical: vk::PhysicalDevice, family: u32) -> bool {
        // SAFETY: physical and the surface come from the same instance.
        unsafe { self.loader.get_physical_device_surface_support(physical, family, self.raw) }.unwrap_or(false)
    }
}

impl Drop for Surface {
    fn drop(&mut self) {
        // SAFETY: the swapchains made from the surface are gone (the context drops the surface after the device).
        unsafe { self.loader.destroy_surface(self.raw, None) };
    }
}
