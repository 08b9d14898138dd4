//! A command pool with one resettable primary command buffer and its fence — the renderer's one fence protocol
//! (the headless renderer, the benchmark, picking, each frame in flight of the window) — as a typestate:
//! [`Commands::begin`] gives a [`Recording`], whose `end` gives a [`Recorded`] buffer, whose `submit` consumes it.
//! The buffer knows whether a submission may still be running, and waits for it before it is reset, re-recorded
//! or destroyed, so safe code cannot reset a pending buffer, submit one twice or while it records.
//!
//! ```no_run
//! # fn frame(commands: &mut shadelab::gpu::vk::Commands) -> shadelab::gpu::vk::Result<()> {
//! let rec = commands.begin()?; // waits for the last submission first
//! // … record with `rec` …
//! rec.end()?.submit()?;
//! commands.wait()?; // the GPU is done: what it wrote can be read
//! # Ok(()) }
//! ```
//!
//! A recorded buffer is submitted once:
//! ```compile_fail
//! # fn frame(commands: &mut shadelab::gpu::vk::Commands) -> shadelab::gpu::vk::Result<()> {
//! let recorded = commands.begin()?.end()?;
//! recorded.submit()?;
//! recorded.submit()?;
//! # Ok(()) }
//! ```
//! and nothing begins, waits for or drops a buffer while it records:
//! ```compile_fail
//! # fn frame(commands: &mut shadelab::gpu::vk::Commands) -> shadelab::gpu::vk::Result<()> {
//! let rec = commands.begin()?;
//! commands.wait()?;
//! rec.end()?.submit()?;
//! # Ok(()) }
//! ```

use std::sync::Arc;

use ash::vk;

use super::context::Context;
use super::error::{Result, VkResultExt};
use super::sync::Fence;

/// A pool, its one command buffer and the fence its submissions signal.
pub struct Commands {
    fence: Fence,
    pool: vk::CommandPool,
    raw: vk::CommandBuffer,
    /// Whether a submission may still be running (submitted, not yet waited for).
    pending: bool,
    ctx: Arc<Context>,
}

/// Proof that a [`Commands`] buffer is recording: made by [`Commands::begin`], ended by [`Recording::end`]. The
/// functions that record into a command buffer take one, so none can record into a buffer that is not begun,
/// already ended, or gone; it borrows the buffer mutably, so nothing submits or begins it meanwhile.
pub struct Recording<'a> {
    commands: &'a mut Commands,
}

/// A buffer whose recording has ended, ready to be submitted once.
pub struct Recorded<'a> {
    commands: &'a mut Commands,
}

impl<'a> Recording<'a> {
    /// The command buffer being recorded, for `vkCmd*` calls.
    pub fn raw(&self) -> vk::CommandBuffer {
        self.commands.raw
    }

    /// Ends the recording.
    pub fn end(self) -> Result<Recorded<'a>> {
        // SAFETY: begin() started the recording and this token is its only handle, consumed here.
        unsafe { self.commands.ctx.device().end_command_buffer(self.commands.raw) }.ctx("vkEndCommandBuffer")?;
        Ok(Recorded { commands: self.commands })
    }
}

impl Recorded<'_> {
    /// Submits the buffer; its fence signals when the GPU is done ([`Commands::wait`]).
    pub fn submit(self) -> Result<()> {
        self.submit_with(&[], None)
    }

    /// Submits the buffer waiting on each `(semaphore, stage)` of `wait` and signalling `signal` (if any) too.
    pub fn submit_with(
        self,
        wait: &[(&super::Semaphore, vk::PipelineStageFlags)],
        signal: Option<&super::Semaphore>,
    ) -> Result<()> {
        let c = self.commands;
        let wait: Vec<(vk::Semaphore, vk::PipelineStageFlags)> = wait.iter().map(|(s, at)| (s.raw(), *at)).collect();
        let signal = signal.map(super::Semaphore::raw);
        // Not pending (begin() waited), so the fence is not in use: re-armed just before the submit, so that a
        // failure anywhere before leaves nothing to wait for.
        c.fence.reset()?;
        c.ctx.submit(c.raw, &wait, signal, c.fence.raw)?;
        c.pending = true;
        Ok(())
    }
}

impl Commands {
    /// A pool on the graphics queue family with one primary buffer and its fence, named after `name`.
    pub fn new(ctx: &Arc<Context>, name: &str) -> Result<Self> {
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
        let fence = match Fence::new(ctx, false, &format!("{name} fence")) {
            Ok(f) => f,
            Err(e) => {
                // SAFETY: nothing uses the pool yet.
                unsafe { ctx.device().destroy_command_pool(pool, None) };
                return Err(e);
            }
        };
        ctx.name(pool, &format!("{name} pool"));
        ctx.name(raw, name);
        Ok(Self { ctx: ctx.clone(), pool, fence, raw, pending: false })
    }

    /// Waits for the buffer's last submission, if one may still be running: afterwards the GPU is done with the
    /// buffer and with everything its commands used (what they wrote is visible to the host).
    pub fn wait(&mut self) -> Result<()> {
        if self.pending {
            self.fence.wait()?;
            self.pending = false;
        }
        Ok(())
    }

    /// Whether a submission may still be running.
    pub fn is_pending(&self) -> bool {
        self.pending
    }

    /// Waits for a pending submission ([`Self::wait`]), then resets the buffer and begins a one-time-submit
    /// recording.
    pub fn begin(&mut self) -> Result<Recording<'_>> {
        self.wait()?;
        let begin = vk::CommandBufferBeginInfo::default().flags(vk::CommandBufferUsageFlags::ONE_TIME_SUBMIT);
        // SAFETY: no submission is pending (waited above), so the buffer is not in use; `&mut self` makes this the
        // only recording.
        unsafe {
            self.ctx
                .device()
                .reset_command_buffer(self.raw, vk::CommandBufferResetFlags::empty())
                .ctx("vkResetCommandBuffer")?;
            self.ctx.device().begin_command_buffer(self.raw, &begin).ctx("vkBeginCommandBuffer")?;
        }
        Ok(Recording { commands: self })
    }
}

impl Drop for Commands {
    fn drop(&mut self) {
        // A submission still running would use the pool's buffer: wait for it (a lost device ends the wait).
        if let Err(e) = self.wait() {
            log::warn!("waiting for a command buffer before destroying it failed: {e}");
        }
        // SAFETY: no submission is pending (waited above, or the device is lost); the fence follows, as a field.
        unsafe { self.ctx.device().destroy_command_pool(self.pool, None) };
    }
}
