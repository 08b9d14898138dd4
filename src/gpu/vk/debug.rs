//! The debug-utils messenger that forwards validation messages to `log` and counts them, and object naming.

use std::ffi::CStr;
use std::sync::Arc;
use std::sync::atomic::{AtomicU32, Ordering};

use ash::vk;

use super::error::{Result, VkResultExt};

/// How many validation messages of each severity this instance has seen.
#[derive(Debug, Default)]
pub struct MessageCounts {
    errors: AtomicU32,
    warnings: AtomicU32,
}

impl MessageCounts {
    /// Errors reported so far.
    pub fn errors(&self) -> u32 {
        self.errors.load(Ordering::Relaxed)
    }

    /// Warnings reported so far.
    pub fn warnings(&self) -> u32 {
        self.warnings.load(Ordering::Relaxed)
    }

    /// Errors plus warnings: what tests require to be zero.
    pub fn total(&self) -> u32 {
        self.errors() + self.warnings()
    }
}

/// The messenger and the counters it writes; the counters outlive it through the `Arc`.
pub(crate) struct Messenger {
    loader: ash::ext::debug_utils::Instance,
    raw: vk::DebugUtilsMessengerEXT,
    // The callback's user data points here; it must live as long as `raw`.
    _counts: Arc<MessageCounts>,
}

impl Messenger {
    pub(crate) fn new(entry: &ash::Entry, instance: &ash::Instance, counts: Arc<MessageCounts>) -> Result<Self> {
        let loader = ash::ext::debug_utils::Instance::new(entry, instance);
        let info = create_info(&counts);
        // SAFETY: the instance was created with VK_EXT_debug_utils; `counts` outlives the messenger (held by self).
        let raw = unsafe { loader.create_debug_utils_messenger(&info, None) }.ctx("vkCreateDebugUtilsMessengerEXT")?;
        Ok(Self { loader, raw, _counts: counts })
    }
}

impl Drop for Messenger {
    fn drop(&mut self) {
        // SAFETY: the messenger was created by this loader; the instance is destroyed after this drop.
        unsafe { self.loader.destroy_debug_utils_messenger(self.raw, None) };
    }
}

/// The messenger description, also chained into instance creation so creation itself is validated.
pub(crate) fn create_info(counts: &Arc<MessageCounts>) -> vk::DebugUtilsMessengerCreateInfoEXT<'static> {
    vk::DebugUtilsMessengerCreateInfoEXT::default()
        .message_severity(
            vk::DebugUtilsMessageSeverityFlagsEXT::ERROR
                | vk::DebugUtilsMessageSeverityFlagsEXT::WARNING
                | vk::DebugUtilsMessageSeverityFlagsEXT::INFO,
        )
        .message_type(
            vk::DebugUtilsMessageTypeFlagsEXT::GENERAL
                | vk::DebugUtilsMessageTypeFlagsEXT::VALIDATION
                | vk::DebugUtilsMessageTypeFlagsEXT::PERFORMANCE,
        )
        .pfn_user_callback(Some(callback))
        .user_data(Arc::as_ptr(counts) as *mut std::ffi::c_void)
}

unsafe extern "system" fn callback(
    severity: vk::DebugUtilsMessageSeverityFlagsEXT,
    kind: vk::DebugUtilsMessageTypeFlagsEXT,
    data: *const vk::DebugUtilsMessengerCallbackDataEXT<'_>,
    user: *mut std::ffi::c_void,
) -> vk::Bool32 {
    // SAFETY: the layer passes valid callback data for the duration of the call.
    let data = unsafe { &*data };
    let text = if data.p_message.is_null() {
        "(no message)".into()
    } else {
        // SAFETY: p_message is a NUL-terminated string owned by the layer.
        unsafe { CStr::from_ptr(data.p_message) }.to_string_lossy()
    };
    // SAFETY: user data is the `MessageCounts` the messenger keeps alive.
    let counts = unsafe { (user as *const MessageCounts).as_ref() };
    let validation =
        kind.intersects(vk::DebugUtilsMessageTypeFlagsEXT::VALIDATION | vk::DebugUtilsMessageTypeFlagsEXT::PERFORMANCE);
    if severity.contains(vk::DebugUtilsMessageSeverityFlagsEXT::ERROR) {
        log::error!(target: "vulkan", "{text}");
        if let Some(c) = counts {
            c.errors.fetch_add(1, Ordering::Relaxed);
        }
    } else if severity.contains(vk::DebugUtilsMessageSeverityFlagsEXT::WARNING) {
        log::warn!(target: "vulkan", "{text}");
        if let Some(c) = counts.filter(|_| validation) {
            c.warnings.fetch_add(1, Ordering::Relaxed);
        }
    } else {
        log::debug!(target: "vulkan", "{text}");
    }
    vk::FALSE
}

/// Gives `handle` a debug name when debug utils are enabled (RenderDoc and validation messages show it).
pub(crate) fn set_name<H: vk::Handle>(device: Option<&ash::ext::debug_utils::Device>, handle: H, name: &str) {
    let Some(device) = device else { return };
    let Ok(name) = std::ffi::CString::new(name) else {
        return;
    };
    let info = vk::DebugUtilsObjectNameInfoEXT::default().object_handle(handle).object_name(&name);
    // SAFETY: the handle belongs to this device; naming is advisory, so a failure is ignored.
    let _ = unsafe { device.set_debug_utils_object_name(&info) };
}
