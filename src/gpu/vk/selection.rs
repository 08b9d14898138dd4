//! Which physical device shadelab opens, and whether it can: the selector `--device` takes, the graphics
//! queue family (one that presents, for a window) and the features and extensions checked before the device is
//! created, so a device that lacks one is refused with the list of what it lacks.

use std::str::FromStr;

use ash::vk;

use super::error::{Error, Result};
use super::instance::{DeviceInfo, Instance, kind_rank};
use super::surface::Surface;

/// Which physical device to use.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub enum DeviceSelector {
    /// The best by type: discrete > integrated > virtual > CPU.
    #[default]
    Auto,
    /// The N-th device in `shadelab devices`.
    Index(usize),
    /// The first device whose name contains this text (case-insensitive).
    Name(String),
}

impl FromStr for DeviceSelector {
    type Err = std::convert::Infallible;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        Ok(match s {
            "" | "auto" => Self::Auto,
            _ => s.parse().map(Self::Index).unwrap_or_else(|_| Self::Name(s.to_string())),
        })
    }
}

pub(super) fn select(
    devices: &[(vk::PhysicalDevice, DeviceInfo)],
    wanted: &DeviceSelector,
) -> Result<(vk::PhysicalDevice, DeviceInfo)> {
    let found = match wanted {
        DeviceSelector::Auto => devices.iter().min_by_key(|(_, info)| (kind_rank(info.kind), info.index)),
        DeviceSelector::Index(i) => devices.get(*i),
        DeviceSelector::Name(name) => {
            let name = name.to_lowercase();
            devices.iter().find(|(_, info)| info.name.to_lowercase().contains(&name))
        }
    };
    found.cloned().ok_or_else(|| Error::DeviceNotFound {
        wanted: match wanted {
            DeviceSelector::Auto => "auto".into(),
            DeviceSelector::Index(i) => i.to_string(),
            DeviceSelector::Name(n) => n.clone(),
        },
        available: devices.iter().map(|(_, d)| format!("{}: {}", d.index, d.name)).collect::<Vec<_>>().join(", "),
    })
}

pub(super) fn graphics_queue_family(
    instance: &Instance,
    physical: vk::PhysicalDevice,
    surface: Option<&Surface>,
) -> Result<Option<u32>> {
    // SAFETY: physical comes from this instance.
    let families = unsafe { instance.raw.get_physical_device_queue_family_properties(physical) };
    for i in 0..families.len() as u32 {
        let presents = match surface {
            Some(s) => s.supports(physical, i)?,
            None => true,
        };
        if families[i as usize].queue_flags.contains(vk::QueueFlags::GRAPHICS) && presents {
            return Ok(Some(i));
        }
    }
    Ok(None)
}

pub(super) fn check_features(
    instance: &Instance,
    physical: vk::PhysicalDevice,
    info: &DeviceInfo,
    api: u32,
    extensions: &[vk::ExtensionProperties],
) -> Result<()> {
    let mut f12 = vk::PhysicalDeviceVulkan12Features::default();
    let mut f13 = vk::PhysicalDeviceVulkan13Features::default();
    let mut rendering = vk::PhysicalDeviceDynamicRenderingFeatures::default();
    let mut sync2 = vk::PhysicalDeviceSynchronization2Features::default();
    let mut missing = super::core13::required(api, extensions);
    let mut f = vk::PhysicalDeviceFeatures2::default().push_next(&mut f12);
    if api >= vk::API_VERSION_1_3 {
        f = f.push_next(&mut f13);
    } else if missing.is_empty() {
        // The extensions' feature structures, queried only where the device has the extensions.
        f = f.push_next(&mut rendering).push_next(&mut sync2);
    }
    // SAFETY: physical comes from this instance; the chain lives through the call.
    unsafe { instance.raw.get_physical_device_features2(physical, &mut f) };
    let (dynamic_rendering, synchronization2) = if api >= vk::API_VERSION_1_3 {
        (f13.dynamic_rendering, f13.synchronization2)
    } else {
        (rendering.dynamic_rendering, sync2.synchronization2)
    };
    if missing.is_empty() && dynamic_rendering == vk::FALSE {
        missing.push("dynamicRendering".into());
    }
    if missing.is_empty() && synchronization2 == vk::FALSE {
        missing.push("synchronization2".into());
    }
    if f12.separate_depth_stencil_layouts == vk::FALSE {
        missing.push("separateDepthStencilLayouts".into());
    }
    if missing.is_empty() {
        Ok(())
    } else {
        let version = if api >= vk::API_VERSION_1_3 { "Vulkan 1.3" } else { "Vulkan 1.2" };
        Err(Error::Unsupported { device: info.name.clone(), missing: format!("{} (at {version})", missing.join(", ")) })
    }
}
