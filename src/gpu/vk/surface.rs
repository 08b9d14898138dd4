//! A window surface (VK_KHR_surface through ash-window), owned by the context and destroyed before the instance.

use ash::vk;
use raw_window_handle::{RawDisplayHandle, RawWindowHandle};

use super::error::{Result, VkResultExt};
use super::instance::Instance;

/// The raw handles of a window to present to. Only [`WindowHandles::new`], which is unsafe, makes them: holding
/// one is the promise that the window outlives every surface (and context) made from it, so the safe functions
/// that take them need no further care.
#[derive(Debug, Clone, Copy)]
pub struct WindowHandles {
    display: RawDisplayHandle,
    window: RawWindowHandle,
}

impl WindowHandles {
    /// Handles of a live window on `display`.
    ///
    /// # Safety
    /// The window and its display connection must stay alive until every [`Surface`] and context made from these
    /// handles has been dropped.
    pub unsafe fn new(display: RawDisplayHandle, window: RawWindowHandle) -> Self {
        Self { display, window }
    }

    /// The display connection (X11, Wayland…).
    pub fn display(&self) -> RawDisplayHandle {
        self.display
    }
}

/// A `VkSurfaceKHR` and its loader.
pub struct Surface {
    /// VK_KHR_surface entry points.
    pub loader: ash::khr::surface::Instance,
    /// The raw handle.
    raw: vk::SurfaceKHR,
}

impl Surface {
    /// The raw handle.
    pub fn raw(&self) -> vk::SurfaceKHR {
        self.raw
    }
}

impl Surface {
    /// The instance extensions a window on this display needs.
    pub fn required_extensions(display: RawDisplayHandle) -> Result<&'static [*const std::ffi::c_char]> {
        ash_window::enumerate_required_extensions(display).ctx("vkEnumerateInstanceExtensionProperties (surface)")
    }

    /// Creates the surface of `window` (which outlives it: [`WindowHandles::new`]).
    pub fn new(instance: &Instance, window: WindowHandles) -> Result<Self> {
        // SAFETY: WindowHandles::new's contract: the window outlives this surface.
        let raw = unsafe {
            ash_window::create_surface(instance.entry(), instance.raw(), window.display, window.window, None)
        }
        .ctx("vkCreateSurfaceKHR")?;
        Ok(Self { loader: ash::khr::surface::Instance::new(instance.entry(), instance.raw()), raw })
    }

    /// Whether queue family `family` of `physical` can present to this surface (a driver error is an error, not
    /// a "no").
    pub fn supports(&self, physical: vk::PhysicalDevice, family: u32) -> Result<bool> {
        // SAFETY: physical and the surface come from the same instance.
        unsafe { self.loader.get_physical_device_surface_support(physical, family, self.raw) }
            .ctx("vkGetPhysicalDeviceSurfaceSupportKHR")
    }
}

impl Drop for Surface {
    fn drop(&mut self) {
        // SAFETY: the swapchains made from the surface are gone (the context drops the surface after the device).
        unsafe { self.loader.destroy_surface(self.raw, None) };
    }
}
