//! The Vulkan instance: loader, validation layer and debug messenger when asked for, and device listing.

use std::ffi::{CStr, c_char};
use std::sync::Arc;

use ash::vk;

use super::debug::{MessageCounts, Messenger};
use super::error::{Error, Result, VkResultExt};

const VALIDATION_LAYER: &CStr = c"VK_LAYER_KHRONOS_validation";

/// A loaded Vulkan instance. Dropped after every device made from it.
pub struct Instance {
    pub(crate) entry: ash::Entry,
    pub(crate) raw: ash::Instance,
    messenger: Option<Messenger>,
    // The messenger chained into instance creation also reports during vkDestroyInstance, so the counters its
    // user data points to must live until then.
    counts: Arc<MessageCounts>,
    /// Whether VK_LAYER_KHRONOS_validation is active.
    pub validation: bool,
    /// The API version the instance was created for: no device is used past it.
    pub api_version: u32,
}

/// One physical device as `shadelab devices` lists it.
#[derive(Debug, Clone)]
pub struct DeviceInfo {
    /// Position in the loader's enumeration (what `--device N` takes).
    pub index: usize,
    /// The driver's device name.
    pub name: String,
    /// Discrete, integrated, virtual, CPU or other.
    pub kind: vk::PhysicalDeviceType,
    /// Vulkan version the device supports.
    pub api_version: u32,
    /// Driver name and version string (VK_KHR_driver_properties).
    pub driver: String,
    /// What shadelab uses that a device may lack, as the device reports it.
    pub features: DeviceFeatures,
}

/// The optional features and the limits shadelab adapts to, as a device reports them (before any mask).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DeviceFeatures {
    /// `geometryShader`: flat interpolation's geometry stage.
    pub geometry_shader: bool,
    /// `pipelineStatisticsQuery`: `bench`'s invocation counts.
    pub pipeline_statistics: bool,
    /// The sample counts both colour and depth framebuffers offer.
    pub sample_counts: vk::SampleCountFlags,
    /// `timestampValidBits` of the first graphics queue family (0: no timestamps there).
    pub timestamp_bits: u32,
    /// `timestampPeriod`: nanoseconds a timestamp tick.
    pub timestamp_period: f32,
    /// The driver (VK_KHR_driver_properties' `driverID`): what the driver-specific measures are chosen by.
    pub driver_id: vk::DriverId,
    /// VK_KHR_portability_subset's `minVertexInputBindingStrideAlignment` on a portability implementation
    /// (MoltenVK); `None` on a full Vulkan implementation.
    pub portability_stride_alignment: Option<u32>,
}

impl DeviceFeatures {
    /// Whether the driver is lavapipe (Mesa's llvmpipe): the measures tuned to how it runs (a CPU rasteriser in
    /// the process) are taken there only.
    pub fn lavapipe(&self) -> bool {
        self.driver_id == vk::DriverId::MESA_LLVMPIPE
    }
}

impl Instance {
    /// Loads the Vulkan library and creates an instance for Vulkan 1.3 (or 1.2: `api_version`, which makes
    /// every device a 1.2 device); `validation` enables the Khronos layer when installed, `extensions` are further
    /// instance extensions (a window's surface extensions). Portability devices (MoltenVK) are enumerated where
    /// the loader offers VK_KHR_portability_enumeration.
    pub fn new(validation: bool, extensions: &[*const c_char], api_version: u32) -> Result<Self> {
        // SAFETY: loading the system Vulkan loader runs its initialisation; nothing else is loaded yet.
        let entry = unsafe { ash::Entry::load() }.map_err(|e| Error::Loader(e.to_string()))?;
        // SAFETY: entry is a valid loader.
        let api = unsafe { entry.try_enumerate_instance_version() }.ctx("vkEnumerateInstanceVersion")?;
        if api.unwrap_or(vk::API_VERSION_1_0) < vk::API_VERSION_1_2 {
            return Err(Error::Loader("the Vulkan loader is older than 1.2".into()));
        }
        // SAFETY: entry is valid.
        let layers =
            unsafe { entry.enumerate_instance_layer_properties() }.ctx("vkEnumerateInstanceLayerProperties")?;
        let has_layer = layers.iter().any(|l| l.layer_name_as_c_str() == Ok(VALIDATION_LAYER));
        // SAFETY: entry is valid.
        let available = unsafe { entry.enumerate_instance_extension_properties(None) }
            .ctx("vkEnumerateInstanceExtensionProperties")?;
        let has = |name: &CStr| available.iter().any(|e| e.extension_name_as_c_str() == Ok(name));
        let has_debug_utils = has(ash::ext::debug_utils::NAME);
        let portability = has(ash::khr::portability_enumeration::NAME);
        if validation && !has_layer {
            log::warn!(
                "VK_LAYER_KHRONOS_validation is not installed (Debian: vulkan-validationlayers); running without it"
            );
        }
        let use_layer = validation && has_layer;
        let use_debug = use_layer && has_debug_utils;

        let app = vk::ApplicationInfo::default()
            .application_name(c"shadelab")
            .application_version(1)
            .engine_name(c"shadelab")
            .api_version(api_version);
        let layer_names: Vec<*const c_char> = if use_layer { vec![VALIDATION_LAYER.as_ptr()] } else { vec![] };
        let mut ext_names: Vec<*const c_char> =
            if use_debug { vec![ash::ext::debug_utils::NAME.as_ptr()] } else { vec![] };
        // Synchronization validation catches missing barriers (off by default in the layer).
        let sync_validation = use_layer && layer_has_extension(&entry, ash::ext::validation_features::NAME);
        if sync_validation {
            ext_names.push(ash::ext::validation_features::NAME.as_ptr());
        }
        if portability {
            ext_names.push(ash::khr::portability_enumeration::NAME.as_ptr());
        }
        ext_names.extend_from_slice(extensions);
        let enabled_features = [vk::ValidationFeatureEnableEXT::SYNCHRONIZATION_VALIDATION];
        let mut features = vk::ValidationFeaturesEXT::default().enabled_validation_features(&enabled_features);
        let counts = Arc::new(MessageCounts::default());
        let mut debug_info = super::debug::create_info(&counts);
        let flags = if portability {
            vk::InstanceCreateFlags::ENUMERATE_PORTABILITY_KHR
        } else {
            vk::InstanceCreateFlags::empty()
        };
        let mut info = vk::InstanceCreateInfo::default()
            .flags(flags)
            .application_info(&app)
            .enabled_layer_names(&layer_names)
            .enabled_extension_names(&ext_names);
        if use_debug {
            info = info.push_next(&mut debug_info);
        }
        if sync_validation {
            info = info.push_next(&mut features);
        }
        // SAFETY: every pointer in `info` refers to locals that outlive the call.
        let raw = match unsafe { entry.create_instance(&info, None) } {
            Ok(raw) => raw,
            // The loader found no driver (ICD) at all.
            Err(vk::Result::ERROR_INCOMPATIBLE_DRIVER | vk::Result::ERROR_INITIALIZATION_FAILED) => {
                return Err(Error::NoDevice);
            }
            Err(e) => return Err(e).ctx("vkCreateInstance"),
        };
        let messenger = if use_debug {
            match Messenger::new(&entry, &raw, counts.clone()) {
                Ok(m) => Some(m),
                Err(e) => {
                    // SAFETY: nothing else was created from this instance.
                    unsafe { raw.destroy_instance(None) };
                    return Err(e);
                }
            }
        } else {
            None
        };
        Ok(Self { entry, raw, messenger, counts, validation: use_layer, api_version })
    }

    /// The loader entry points (surface creation needs them).
    pub fn entry(&self) -> &ash::Entry {
        &self.entry
    }

    /// The raw `ash` instance.
    pub fn raw(&self) -> &ash::Instance {
        &self.raw
    }

    /// The validation message counters, when the messenger is active.
    pub fn message_counts(&self) -> Option<Arc<MessageCounts>> {
        self.messenger.as_ref().map(|_| self.counts.clone())
    }

    /// Whether object names and the messenger are available.
    pub fn debug_utils(&self) -> bool {
        self.messenger.is_some()
    }

    /// Physical devices in the loader's order.
    pub fn physical_devices(&self) -> Result<Vec<(vk::PhysicalDevice, DeviceInfo)>> {
        // SAFETY: the instance is valid.
        let devices = unsafe { self.raw.enumerate_physical_devices() }.ctx("vkEnumeratePhysicalDevices")?;
        Ok(devices.into_iter().enumerate().map(|(index, pd)| (pd, self.describe(index, pd))).collect())
    }

    fn describe(&self, index: usize, pd: vk::PhysicalDevice) -> DeviceInfo {
        // SAFETY: pd comes from this instance. A device whose extensions cannot be listed is taken to have none.
        let extensions = unsafe { self.raw.enumerate_device_extension_properties(pd) }.unwrap_or_default();
        let subset = extensions.iter().any(|e| e.extension_name_as_c_str() == Ok(ash::khr::portability_subset::NAME));
        let mut driver = vk::PhysicalDeviceDriverProperties::default();
        let mut portability = vk::PhysicalDevicePortabilitySubsetPropertiesKHR::default();
        let mut props = vk::PhysicalDeviceProperties2::default().push_next(&mut driver);
        if subset {
            props = props.push_next(&mut portability);
        }
        // SAFETY: pd comes from this instance; the chained structs live through the call, and the portability
        // one is chained only where the device has its extension.
        unsafe { self.raw.get_physical_device_properties2(pd, &mut props) };
        let p = props.properties;
        let driver_text = format!(
            "{} {}",
            driver.driver_name_as_c_str().map(|s| s.to_string_lossy().into_owned()).unwrap_or_default(),
            driver.driver_info_as_c_str().map(|s| s.to_string_lossy().into_owned()).unwrap_or_default()
        );
        // SAFETY: pd comes from this instance.
        let (supported, families) = unsafe {
            (self.raw.get_physical_device_features(pd), self.raw.get_physical_device_queue_family_properties(pd))
        };
        let graphics = families.iter().find(|f| f.queue_flags.contains(vk::QueueFlags::GRAPHICS));
        let features = DeviceFeatures {
            geometry_shader: supported.geometry_shader == vk::TRUE,
            pipeline_statistics: supported.pipeline_statistics_query == vk::TRUE,
            sample_counts: p.limits.framebuffer_color_sample_counts & p.limits.framebuffer_depth_sample_counts,
            timestamp_bits: graphics.map_or(0, |f| f.timestamp_valid_bits),
            timestamp_period: p.limits.timestamp_period,
            driver_id: driver.driver_id,
            portability_stride_alignment: subset
                .then_some(portability.min_vertex_input_binding_stride_alignment.max(1)),
        };
        DeviceInfo {
            index,
            name: p.device_name_as_c_str().map(|s| s.to_string_lossy().into_owned()).unwrap_or_default(),
            kind: p.device_type,
            api_version: p.api_version,
            driver: driver_text.trim().to_string(),
            features,
        }
    }
}

impl Drop for Instance {
    fn drop(&mut self) {
        self.messenger = None;
        // SAFETY: every device and messenger made from this instance is gone (devices hold an Arc to it).
        unsafe { self.raw.destroy_instance(None) };
    }
}

/// Whether the validation layer provides instance extension `name`.
fn layer_has_extension(entry: &ash::Entry, name: &CStr) -> bool {
    // SAFETY: entry is valid; the layer name is NUL-terminated.
    let extensions = unsafe { entry.enumerate_instance_extension_properties(Some(VALIDATION_LAYER)) };
    extensions.is_ok_and(|list| list.iter().any(|e| e.extension_name_as_c_str() == Ok(name)))
}

/// Preference order for automatic device choice: discrete > integrated > virtual > CPU > other.
pub fn kind_rank(kind: vk::PhysicalDeviceType) -> u32 {
    match kind {
        vk::PhysicalDeviceType::DISCRETE_GPU => 0,
        vk::PhysicalDeviceType::INTEGRATED_GPU => 1,
        vk::PhysicalDeviceType::VIRTUAL_GPU => 2,
        vk::PhysicalDeviceType::CPU => 3,
        _ => 4,
    }
}

/// A human name for a device type.
pub fn kind_name(kind: vk::PhysicalDeviceType) -> &'static str {
    match kind {
        vk::PhysicalDeviceType::DISCRETE_GPU => "discrete GPU",
        vk::PhysicalDeviceType::INTEGRATED_GPU => "integrated GPU",
        vk::PhysicalDeviceType::VIRTUAL_GPU => "virtual GPU",
        vk::PhysicalDeviceType::CPU => "CPU",
        _ => "other",
    }
}
