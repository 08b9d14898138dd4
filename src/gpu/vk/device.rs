//! Opening the logical device a [`super::Context`] drives: its limits, the device with the features and
//! extensions shadelab uses (from their extensions on a Vulkan 1.2 device), and what is made with it first — the
//! allocator, the pipeline cache and the one-shot command pool — each failure undoing what came before.

use ash::vk;
use gpu_allocator::vulkan::{Allocator, AllocatorCreateDesc};

use super::error::{Result, VkResultExt};
use super::instance::{DeviceInfo, Instance};
use super::mask::DeviceMask;
use super::pipeline_cache;

/// The limits that decide whether a scene fits this device (checked before upload, so an oversized mesh is a
/// clear error rather than a failed allocation or a validation error).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct DeviceLimits {
    /// The largest single allocation (`maxMemoryAllocationSize`).
    pub max_allocation: u64,
    /// The largest index value an indexed draw may use (`maxDrawIndexedIndexValue`).
    pub max_index_value: u32,
    /// The largest storage-buffer range (`maxStorageBufferRange`).
    pub max_storage_range: u32,
    /// The largest 2D image side (`maxImageDimension2D`).
    pub max_image_side: u32,
    /// The largest device-local memory heap, bytes.
    pub device_heap: u64,
}

impl DeviceLimits {
    /// The most one mesh may take on this device: a quarter of its largest device-local heap (the rest is for
    /// the other meshes, textures and images), and no more than one allocation may hold.
    pub fn mesh_budget(&self) -> u64 {
        (self.device_heap / 4).min(self.max_allocation.saturating_mul(2))
    }
}

/// The allocator, the pipeline cache (from `cache_file`'s data when it matches this device; with the bytes it
/// started from) and the one-shot command pool of a new `device`. A failure destroys what was made, the device
/// included (it is the caller's last step before the context owns them).
pub(super) fn device_objects(
    instance: &Instance,
    device: &ash::Device,
    physical: vk::PhysicalDevice,
    queue_family: u32,
    cache_file: Option<&std::path::Path>,
    properties: &vk::PhysicalDeviceProperties,
) -> Result<(Allocator, vk::PipelineCache, usize, vk::CommandPool)> {
    let allocator = Allocator::new(&AllocatorCreateDesc {
        instance: instance.raw.clone(),
        device: device.clone(),
        physical_device: physical,
        debug_settings: Default::default(),
        buffer_device_address: false,
        allocation_sizes: Default::default(),
    });
    let allocator = match allocator {
        Ok(a) => a,
        Err(e) => {
            // SAFETY: nothing was created from the device yet.
            unsafe { device.destroy_device(None) };
            return Err(e.into());
        }
    };
    let cache_data = cache_file.map(|p| pipeline_cache::read(p, properties)).unwrap_or_default();
    // From here a failure must undo what was made: the allocator, the cache, then the device (as Drop does).
    let undo = |allocator: Allocator, cache: Option<vk::PipelineCache>| {
        drop(allocator);
        // SAFETY: nothing else was made from the device; the cache (if any) is unused.
        unsafe {
            if let Some(cache) = cache {
                device.destroy_pipeline_cache(cache, None);
            }
            device.destroy_device(None);
        }
    };
    let pipeline_cache = match pipeline_cache::create(device, &cache_data) {
        Ok(c) => c,
        Err(e) => {
            undo(allocator, None);
            return Err(e);
        }
    };
    let pool_info = vk::CommandPoolCreateInfo::default()
        .queue_family_index(queue_family)
        .flags(vk::CommandPoolCreateFlags::TRANSIENT | vk::CommandPoolCreateFlags::RESET_COMMAND_BUFFER);
    // SAFETY: device is valid.
    let pool = match unsafe { device.create_command_pool(&pool_info, None) }.ctx("vkCreateCommandPool") {
        Ok(p) => p,
        Err(e) => {
            undo(allocator, Some(pipeline_cache));
            return Err(e);
        }
    };
    Ok((allocator, pipeline_cache, cache_data.len(), pool))
}

/// The limits scenes are checked against, read from `physical`'s properties and memory heaps.
pub(super) fn device_limits(
    instance: &Instance,
    physical: vk::PhysicalDevice,
    properties: &vk::PhysicalDeviceProperties,
) -> DeviceLimits {
    let mut p11 = vk::PhysicalDeviceVulkan11Properties::default();
    let mut p2 = vk::PhysicalDeviceProperties2::default().push_next(&mut p11);
    // SAFETY: physical comes from this instance; the chain lives through the call.
    unsafe { instance.raw.get_physical_device_properties2(physical, &mut p2) };
    // SAFETY: physical comes from this instance.
    let memory = unsafe { instance.raw.get_physical_device_memory_properties(physical) };
    let device_heap = memory.memory_heaps[..memory.memory_heap_count as usize]
        .iter()
        .filter(|h| h.flags.contains(vk::MemoryHeapFlags::DEVICE_LOCAL))
        .map(|h| h.size)
        .max()
        .unwrap_or(0);
    DeviceLimits {
        max_allocation: p11.max_memory_allocation_size,
        max_index_value: properties.limits.max_draw_indexed_index_value,
        max_storage_range: properties.limits.max_storage_buffer_range,
        max_image_side: properties.limits.max_image_dimension2_d,
        device_heap,
    }
}

/// What [`open_device`] made and found.
pub(super) struct OpenedDevice {
    pub(super) device: ash::Device,
    pub(super) queue: vk::Queue,
    /// The optional features the device offers, as masked.
    pub(super) offered: super::instance::DeviceFeatures,
    pub(super) pipeline_statistics: bool,
    pub(super) geometry_shader: bool,
}

/// Creates the logical device with one queue of `queue_family`, the features shadelab uses (from their
/// extensions on a 1.2 device) and the swapchain extension where `window`.
#[allow(clippy::too_many_arguments)]
pub(super) fn open_device(
    instance: &Instance,
    physical: vk::PhysicalDevice,
    info: &DeviceInfo,
    api: u32,
    mask: &DeviceMask,
    window: bool,
    queue_family: u32,
    extensions: &[vk::ExtensionProperties],
) -> Result<OpenedDevice> {
    let has = |name: &std::ffi::CStr| extensions.iter().any(|e| e.extension_name_as_c_str() == Ok(name));
    let priorities = [1.0];
    let queues = [vk::DeviceQueueCreateInfo::default().queue_family_index(queue_family).queue_priorities(&priorities)];
    let offered = info.features.masked(mask);
    let (pipeline_statistics, geometry_shader) = (offered.pipeline_statistics, offered.geometry_shader);
    if mask.any() {
        log::warn!("{}: the device is treated as lacking {mask}", super::mask::VARIABLE);
    }
    let features = vk::PhysicalDeviceFeatures::default()
        .geometry_shader(geometry_shader)
        .pipeline_statistics_query(pipeline_statistics);
    // maintenance4 (mandatory in 1.3) relaxes interface matching: the vertex stage hands the flat colour to a
    // geometry shader that does not read it.
    // On a 1.2 device the same features come from their extensions (core13.rs).
    let mut features13 =
        vk::PhysicalDeviceVulkan13Features::default().dynamic_rendering(true).synchronization2(true).maintenance4(true);
    let mut rendering = vk::PhysicalDeviceDynamicRenderingFeatures::default().dynamic_rendering(true);
    let mut sync2 = vk::PhysicalDeviceSynchronization2Features::default().synchronization2(true);
    let mut maintenance4 = vk::PhysicalDeviceMaintenance4Features::default().maintenance4(true);
    // Depth attachments are in DEPTH_ATTACHMENT_OPTIMAL (no stencil).
    let mut features12 = vk::PhysicalDeviceVulkan12Features::default().separate_depth_stencil_layouts(true);
    let mut device_extensions = if window { vec![ash::khr::swapchain::NAME.as_ptr()] } else { vec![] };
    if api < vk::API_VERSION_1_3 {
        device_extensions.extend(super::core13::EXTENSIONS_1_2.map(std::ffi::CStr::as_ptr));
    }
    // A portability implementation (MoltenVK) must have its subset enabled; shadelab uses nothing it leaves out.
    if has(ash::khr::portability_subset::NAME) {
        device_extensions.push(ash::khr::portability_subset::NAME.as_ptr());
    }
    let mut info_create = vk::DeviceCreateInfo::default()
        .queue_create_infos(&queues)
        .enabled_extension_names(&device_extensions)
        .enabled_features(&features)
        .push_next(&mut features12);
    info_create = if api >= vk::API_VERSION_1_3 {
        info_create.push_next(&mut features13)
    } else {
        info_create.push_next(&mut rendering).push_next(&mut sync2).push_next(&mut maintenance4)
    };
    // SAFETY: the queue family and features were checked above; pointers outlive the call.
    let device = unsafe { instance.raw.create_device(physical, &info_create, None) }.ctx("vkCreateDevice")?;
    // SAFETY: queue 0 of this family was requested.
    let queue = unsafe { device.get_device_queue(queue_family, 0) };
    Ok(OpenedDevice { device, queue, offered, pipeline_statistics, geometry_shader })
}
