//! Fences: the one fence type of the renderer (command buffers, the demo's frames, one-shot uploads).

use ash::vk;

use super::context::Context;
use super::error::{Result, VkResultExt};

/// A fence that destroys itself. It keeps a copy of the device's function table; its owner keeps the device
/// alive longer (every owner holds the context, or is the context).
pub struct Fence {
    device: ash::Device,
    /// The raw handle.
    pub raw: vk::Fence,
}

impl Fence {
    /// Creates a fence, signalled or not, named `name`.
    pub fn new(ctx: &Context, signaled: bool, name: &str) -> Result<Self> {
        let flags = if signaled { vk::FenceCreateFlags::SIGNALED } else { vk::FenceCreateFlags::empty() };
        // SAFETY: the device is valid; the fence is destroyed in Drop, before the device (see the type's doc).
        let raw = unsafe { ctx.device().create_fence(&vk::FenceCreateInfo::default().flags(flags), None) }
            .ctx("vkCreateFence")?;
        ctx.name(raw, name);
        Ok(Self { device: ctx.device().clone(), raw })
    }

    /// Blocks until the fence signals.
    pub fn wait(&self) -> Result<()> {
        // SAFETY: the fence belongs to this device.
        unsafe { self.device.wait_for_fences(&[self.raw], true, u64::MAX) }.ctx("vkWaitForFences")
    }

    /// Unsignals the fence; its last submission must have completed.
    pub fn reset(&self) -> Result<()> {
        // SAFETY: the fence belongs to this device and is not in use by a pending submission.
        unsafe { self.device.reset_fences(&[self.raw]) }.ctx("vkResetFences")
    }
}

impl Drop for Fence {
    fn drop(&mut self) {
        // SAFETY: a fence is only dropped after its submission was waited on (or was never submitted).
        unsafe { self.device.destroy_fence(self.raw, None) };
    }
}
