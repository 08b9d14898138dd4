//! The `VkPipelineCache` file: loaded at start when its header matches this device, saved atomically at exit.
//! Corrupt or foreign data is dropped with a warning — the driver never sees it.

use std::path::Path;

use ash::vk;

use super::error::{Result, VkResultExt};

const HEADER_LEN: usize = 32;

/// Reads a cache file; returns no data (with a warning) when it is missing, unreadable or from another device.
pub(crate) fn read(path: &Path, props: &vk::PhysicalDeviceProperties) -> Vec<u8> {
    let data = match std::fs::read(path) {
        Ok(d) => d,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Vec::new(),
        Err(e) => {
            log::warn!("ignoring pipeline cache {}: {e}", path.display());
            return Vec::new();
        }
    };
    match check_header(&data, props) {
        Ok(()) => data,
        Err(why) => {
            log::warn!("ignoring pipeline cache {}: {why}; it will be rebuilt", path.display());
            Vec::new()
        }
    }
}

/// Checks VkPipelineCacheHeaderVersionOne against the device: length, version, vendor, device and UUID.
pub fn check_header(data: &[u8], props: &vk::PhysicalDeviceProperties) -> Result<(), String> {
    if data.len() < HEADER_LEN {
        return Err(format!("{} bytes is shorter than a cache header", data.len()));
    }
    let word = |i: usize| u32::from_le_bytes(data[i * 4..i * 4 + 4].try_into().expect("4-byte slice"));
    let (len, version, vendor, device) = (word(0), word(1), word(2), word(3));
    if len as usize != HEADER_LEN || version != vk::PipelineCacheHeaderVersion::ONE.as_raw() as u32 {
        return Err("not a pipeline cache (bad header)".into());
    }
    if vendor != props.vendor_id || device != props.device_id || data[16..32] != props.pipeline_cache_uuid {
        return Err("made by another device or driver".into());
    }
    Ok(())
}

/// Creates the cache from `data`, falling back to an empty cache if the driver rejects it.
pub(crate) fn create(device: &ash::Device, data: &[u8]) -> Result<vk::PipelineCache> {
    let info = vk::PipelineCacheCreateInfo::default().initial_data(data);
    // SAFETY: data was checked against this device's header; the driver validates the rest.
    match unsafe { device.create_pipeline_cache(&info, None) } {
        Ok(cache) => Ok(cache),
        Err(e) if !data.is_empty() => {
            log::warn!("the driver rejected the pipeline cache ({e}); starting empty");
            // SAFETY: as above, with no initial data.
            unsafe { device.create_pipeline_cache(&vk::PipelineCacheCreateInfo::default(), None) }
                .ctx("vkCreatePipelineCache")
        }
        Err(e) => Err(e).ctx("vkCreatePipelineCache"),
    }
}

/// Saves the cache next to `path` and renames it into place, so a crash never leaves half a file.
pub(crate) fn save(device: &ash::Device, cache: vk::PipelineCache, path: &Path) {
    // SAFETY: the cache belongs to this device.
    let data = match unsafe { device.get_pipeline_cache_data(cache) } {
        Ok(d) => d,
        Err(e) => return log::warn!("cannot read the pipeline cache: {e}"),
    };
    if let Err(e) = crate::util::write_atomic(path, &data) {
        log::warn!("cannot save the pipeline cache to {}: {e}", path.display());
    }
}
