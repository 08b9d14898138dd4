//! Synchronisation objects. The fence [`super::Commands`] owns (its only user, which keeps the rule that a fence is
//! reset and destroyed only when no submission that signals it is pending), and binary semaphores, passed to
//! acquire, submit and present by reference to their owner.

use ash::vk;

use super::context::Context;
use super::error::{Result, VkResultExt};

/// A fence that destroys itself. It holds the context, so the device outlives it.
pub(crate) struct Fence {
    ctx: std::sync::Arc<Context>,
    /// The raw handle.
    pub(crate) raw: vk::Fence,
}

impl Fence {
    /// Creates a fence, signalled or not, named `name`.
    pub(crate) fn new(ctx: &std::sync::Arc<Context>, signaled: bool, name: &str) -> Result<Self> {
        let flags = if signaled { vk::FenceCreateFlags::SIGNALED } else { vk::FenceCreateFlags::empty() };
        // SAFETY: the device is valid; the fence is destroyed in Drop, before the device (see the type's doc).
        let raw = unsafe { ctx.device().create_fence(&vk::FenceCreateInfo::default().flags(flags), None) }
            .ctx("vkCreateFence")?;
        ctx.name(raw, name);
        Ok(Self { ctx: ctx.clone(), raw })
    }

    /// Blocks until the fence signals.
    pub(crate) fn wait(&self) -> Result<()> {
        // SAFETY: the fence belongs to this device.
        unsafe { self.ctx.device().wait_for_fences(&[self.raw], true, u64::MAX) }.ctx("vkWaitForFences")
    }

    /// Unsignals the fence; no submission that signals it may be pending ([`super::Commands`] keeps that).
    pub(crate) fn reset(&self) -> Result<()> {
        // SAFETY: the fence belongs to this device and, as the caller keeps, no pending submission signals it.
        unsafe { self.ctx.device().reset_fences(&[self.raw]) }.ctx("vkResetFences")
    }
}

impl Drop for Fence {
    fn drop(&mut self) {
        // SAFETY: a fence is only dropped after its submission was waited on (or was never submitted).
        unsafe { self.ctx.device().destroy_fence(self.raw, None) };
    }
}

/// A binary semaphore that destroys itself; it holds the context, so the device outlives it. Its owner drops it
/// only when no submission or presentation waits on it or signals it (the window waits for the device first).
pub struct Semaphore {
    ctx: std::sync::Arc<Context>,
    raw: vk::Semaphore,
}

impl Semaphore {
    /// Creates an unsignalled semaphore named `name`.
    pub fn new(ctx: &std::sync::Arc<Context>, name: &str) -> Result<Self> {
        // SAFETY: the device is valid; the semaphore is destroyed in Drop.
        let raw = unsafe { ctx.device().create_semaphore(&vk::SemaphoreCreateInfo::default(), None) }
            .ctx("vkCreateSemaphore")?;
        ctx.name(raw, name);
        Ok(Self { ctx: ctx.clone(), raw })
    }

    /// The raw handle.
    pub fn raw(&self) -> vk::Semaphore {
        self.raw
    }
}

impl Drop for Semaphore {
    fn drop(&mut self) {
        let raw = self.raw;
        // SAFETY: released once no submission that waits on or signals it is still open (lifetimes.rs); the
        // window waits for the device before it drops what presentation waits on.
        self.ctx.release(move |ctx| unsafe { ctx.device().destroy_semaphore(raw, None) });
    }
}
