//! A command pool with one resettable primary command buffer and a fence: what a recorder that submits and then
//! waits needs (the headless renderer, the benchmark, each frame in flight of the window).

use std::sync::Arc;

use ash::vk;

use super::context::Context;
use super::error::{Result, VkResultExt};
use super::sync::Fence;

/// A pool, its one command buffer and a fence for its submissions; the owner drops it only after the last
/// submission completed.
pub struct Commands {
    fence: Fence,
    pool: vk::CommandPool,
    raw: vk::CommandBuffer,
    ctx: Arc<Context>,
}

/// Proof that a [`Commands`] buffer is recording: made by [`Commands::begin`], ended by [`Recording::end`]. The
/// functions that record into a command buffer take one, so none can record into a buffer that is not begun,
/// already ended, or gone.
pub struct Recording<'a> {
    commands: &'a Commands,
}

impl Recording<'_> {
    /// The command buffer being recorded, for `vkCmd*` calls.
    pub fn raw(&self) -> vk::CommandBuffer {
        self.commands.raw
    }

    /// Ends the recording.
    pub fn end(self) -> Result<()> {
        // SAFETY: begin() started the recording and this token is its only handle, consumed here.
        unsafe { self.commands.ctx.device().end_command_buffer(self.commands.raw) }.ctx("vkEndCommandBuffer")
    }
}

impl Commands {
    /// A pool on the graphics queue family with one primary buffer and an unsignalled fence, named after `name`.
    pub fn new(ctx: &Arc<Context>, name: &str) -> Result<Self> {
        Self::with_fence(ctx, name, false)
    }

    /// As [`Commands::new`], with the fence created signalled when `signaled` (a frame slot that has never been
    /// submitted is ready).
    pub fn with_fence(ctx: &Arc<Context>, name: &str, signaled: bool) -> Result<Self> {
        let info = vk::CommandPoolCreateInfo::default()
            .queue_family_index(ctx.queue_family())
            .flags(vk::CommandPoolCreateFlags::RESET_COMMAND_BUFFER);
        // SAFETY: the device is valid; the pool is destroyed in Drop.
        let pool = unsafe { ctx.device().create_command_pool(&info, None) }.ctx("vkCreateCommandPool")?;
        let alloc = vk::CommandBufferAllocateInfo::default().command_pool(pool).command_buffer_count(1);
        // SAFETY: pool was just created.
        let raw = match unsafe { ctx.device().allocate_command_buffers(&alloc) } {
            Ok(c) => c[0],
            Err(e) => {
                // SAFETY: nothing uses the pool yet.
                unsafe { ctx.device().destroy_command_pool(pool, None) };
                return Err(e).ctx("vkAllocateCommandBuffers");
            }
        };
        let fence = match Fence::new(ctx, signaled, &format!("{name} fence")) {
            Ok(f) => f,
            Err(e) => {
                // SAFETY: nothing uses the pool yet.
                unsafe { ctx.device().destroy_command_pool(pool, None) };
                return Err(e);
            }
        };
        ctx.name(pool, &format!("{name} pool"));
        ctx.name(raw, name);
        Ok(Self { ctx: ctx.clone(), pool, fence, raw })
    }

    /// Resets the buffer and begins a one-time-submit recording; its previous submission must have completed
    /// (the owner waits on [`Commands::fence`] first).
    pub fn begin(&self) -> Result<Recording<'_>> {
        let begin = vk::CommandBufferBeginInfo::default().flags(vk::CommandBufferUsageFlags::ONE_TIME_SUBMIT);
        // SAFETY: the caller waited for the previous submission, so the buffer is not in use.
        unsafe {
            self.ctx
                .device()
                .reset_command_buffer(self.raw, vk::CommandBufferResetFlags::empty())
                .ctx("vkResetCommandBuffer")?;
            self.ctx.device().begin_command_buffer(self.raw, &begin).ctx("vkBeginCommandBuffer")?;
        }
        Ok(Recording { commands: self })
    }

    /// The command buffer, to submit once its recording has ended.
    pub fn raw(&self) -> vk::CommandBuffer {
        self.raw
    }
}

impl Commands {
    /// The fence the buffer's submissions signal.
    pub fn fence(&self) -> &Fence {
        &self.fence
    }

    /// Submits the recorded buffer; its fence signals when the GPU is done.
    pub fn submit(&self) -> Result<()> {
        self.ctx.submit(self.raw, &[], None, self.fence.raw)
    }

    /// Waits for the last submission and re-arms the fence.
    pub fn wait(&self) -> Result<()> {
        self.fence.wait()?;
        self.fence.reset()
    }
}

impl Drop for Commands {
    fn drop(&mut self) {
        // SAFETY: owners drop this only after the buffer's submissions completed (the fence follows, as a field).
        unsafe { self.ctx.device().destroy_command_pool(self.pool, None) };
    }
}
