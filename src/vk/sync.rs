//! Fences.

use ash::vk;

use super::context::Context;
use super::error::{Result, VkResultExt};

/// A fence that destroys itself; borrows the device so it cannot outlive it.
pub struct Fence<'a> {
    device: &'a ash::Device,
    /// The raw handle.
    pub raw: vk::Fence,
}

impl<'a> Fence<'a> {
    /// Creates a fence, signalled or not.
    pub fn new(ctx: &'a Context, signaled: bool, name: &str) -> Result<Self> {
        let flags = if signaled { vk::FenceCreateFlags::SIGNALED } else { vk::FenceCreateFlags::empty() };
        // SAFETY: the device is valid for 'a.
        let raw = unsafe { ctx.device.create_fence(&vk::FenceCreateInfo::default().flags(flags), None) }
            .ctx("vkCreateFence")?;
        ctx.name(raw, name);
        Ok(Self { device: &ctx.device, raw })
    }

    /// Blocks until the fence signals.
    pub fn wait(&self) -> Result<()> {
        // SAFETY: the fence belongs to this device.
        unsafe { self.device.wait_for_fences(&[self.raw], true, u64::MAX) }.ctx("vkWaitForFences")
    }
}

impl Drop for Fence<'_> {
    fn drop(&mut self) {
        // SAFETY: a fence is only dropped after its submission was waited on (or was never submitted).
        unsafe { self.device.destroy_fence(self.raw, None) };
    }
}
