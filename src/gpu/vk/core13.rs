//! The Vulkan 1.3 commands shadelab records — dynamic rendering and synchronization2's barriers and timestamps —
//! from the core on a 1.3 device, or from VK_KHR_dynamic_rendering and VK_KHR_synchronization2 on a 1.2 one
//! (the same commands under other names). [`required`] names the extensions a 1.2 device lacks.

use std::ffi::CStr;

use ash::vk;

/// Where the commands come from.
pub(crate) enum Commands13 {
    /// The device's core (Vulkan 1.3).
    Core,
    /// The extensions of a 1.2 device.
    Extensions { rendering: ash::khr::dynamic_rendering::Device, sync2: ash::khr::synchronization2::Device },
}

/// The device extensions a 1.2 device must offer for what shadelab uses of 1.3: dynamic rendering,
/// synchronization2 and maintenance4 (a vertex stage may write outputs the next stage does not declare).
pub(crate) const EXTENSIONS_1_2: [&CStr; 3] =
    [ash::khr::dynamic_rendering::NAME, ash::khr::synchronization2::NAME, ash::khr::maintenance4::NAME];

/// The extensions of `EXTENSIONS_1_2` a device used at `api` lacks, for the message that refuses it; none on a
/// 1.3 device.
pub(crate) fn required(api: u32, extensions: &[vk::ExtensionProperties]) -> Vec<String> {
    if api >= vk::API_VERSION_1_3 {
        return Vec::new();
    }
    EXTENSIONS_1_2
        .iter()
        .filter(|name| !extensions.iter().any(|e| e.extension_name_as_c_str() == Ok(**name)))
        .map(|name| name.to_string_lossy().into_owned())
        .collect()
}

impl Commands13 {
    /// The commands of `device`, made at `api`.
    pub(crate) fn new(instance: &ash::Instance, device: &ash::Device, api: u32) -> Self {
        if api >= vk::API_VERSION_1_3 {
            Self::Core
        } else {
            Self::Extensions {
                rendering: ash::khr::dynamic_rendering::Device::new(instance, device),
                sync2: ash::khr::synchronization2::Device::new(instance, device),
            }
        }
    }
}

impl Commands13 {
    /// `vkCmdBeginRendering` on `device`.
    ///
    /// # Safety
    /// As the command's: `cmd` is recording outside a rendering scope and everything `info` names outlives the
    /// submission.
    pub(crate) unsafe fn begin_rendering(
        &self,
        device: &ash::Device,
        cmd: vk::CommandBuffer,
        info: &vk::RenderingInfo<'_>,
    ) {
        // SAFETY: the caller's contract.
        unsafe {
            match self {
                Self::Core => device.cmd_begin_rendering(cmd, info),
                Self::Extensions { rendering, .. } => rendering.cmd_begin_rendering(cmd, info),
            }
        }
    }

    /// `vkCmdEndRendering` on `device`.
    ///
    /// # Safety
    /// `cmd` is recording inside a rendering scope.
    pub(crate) unsafe fn end_rendering(&self, device: &ash::Device, cmd: vk::CommandBuffer) {
        // SAFETY: the caller's contract.
        unsafe {
            match self {
                Self::Core => device.cmd_end_rendering(cmd),
                Self::Extensions { rendering, .. } => rendering.cmd_end_rendering(cmd),
            }
        }
    }

    /// `vkCmdPipelineBarrier2` on `device`.
    ///
    /// # Safety
    /// `cmd` is recording and every resource the barriers name outlives the submission.
    pub(crate) unsafe fn pipeline_barrier2(
        &self,
        device: &ash::Device,
        cmd: vk::CommandBuffer,
        info: &vk::DependencyInfo<'_>,
    ) {
        // SAFETY: the caller's contract.
        unsafe {
            match self {
                Self::Core => device.cmd_pipeline_barrier2(cmd, info),
                Self::Extensions { sync2, .. } => sync2.cmd_pipeline_barrier2(cmd, info),
            }
        }
    }

    /// `vkCmdWriteTimestamp2` on `device`.
    ///
    /// # Safety
    /// `cmd` is recording and query `query` of `pool` was reset and is not yet written.
    pub(crate) unsafe fn write_timestamp2(
        &self,
        device: &ash::Device,
        cmd: vk::CommandBuffer,
        stage: vk::PipelineStageFlags2,
        pool: vk::QueryPool,
        query: u32,
    ) {
        // SAFETY: the caller's contract.
        unsafe {
            match self {
                Self::Core => device.cmd_write_timestamp2(cmd, stage, pool, query),
                Self::Extensions { sync2, .. } => sync2.cmd_write_timestamp2(cmd, stage, pool, query),
            }
        }
    }
}
