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
//! Each recording is a submission that keeps alive whatever is dropped while it is open (lifetimes.rs): a
//! resource it uses may be dropped before the submit or after it, and is destroyed once the fence is waited.
//! ```no_run
//! # fn frame(commands: &mut shadelab::gpu::vk::Commands, target: shadelab::gpu::vk::Buffer) -> shadelab::gpu::vk::Result<()> {
//! let rec = commands.begin()?;
//! // … record a copy into `target` …
//! rec.end()?.submit()?;
//! drop(target); // not destroyed yet: the submission may be running
//! commands.wait()?; // now it is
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

use std::collections::HashMap;
use std::sync::Arc;

use ash::vk;

use super::context::Context;
use super::error::{Result, VkResultExt};
use super::lifetimes::Serial;
use super::sync::Fence;

/// A pool, its one command buffer and the fence its submissions signal.
pub struct Commands {
    fence: Fence,
    pool: vk::CommandPool,
    raw: vk::CommandBuffer,
    /// Whether a submission may still be running (submitted, not yet waited for).
    pending: bool,
    /// The submission begun last, until it is waited for or was never submitted: resources dropped meanwhile
    /// wait for it ([`super::lifetimes`]).
    open: Option<Serial>,
    ctx: Arc<Context>,
}

/// Proof that a [`Commands`] buffer is recording: made by [`Commands::begin`], ended by [`Recording::end`]. The
/// functions that record into a command buffer take one, so none can record into a buffer that is not begun,
/// already ended, or gone; it borrows the buffer mutably, so nothing submits or begins it meanwhile.
///
/// What must be recorded outside a rendering scope (barriers, copies, query resets) takes `&mut Recording`,
/// which a scope holds while it is open; what is valid on either side (timestamps, query begin and end) takes
/// `&Recording`. It also knows the layout each image its steps transitioned was left in ([`Self::transition`]),
/// so a step recorded out of order fails with a message naming it, not as a validation error.
pub struct Recording<'a> {
    commands: &'a mut Commands,
    /// The layout each image was left in by this recording's transitions so far.
    layouts: HashMap<vk::Image, vk::ImageLayout>,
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

    /// The context the buffer was made on.
    pub(crate) fn context(&self) -> &Context {
        &self.commands.ctx
    }

    /// A barrier moving `range` of `image` from layout `from` to `to` (on one queue; the caller sets stages and
    /// accesses), for step `step`. `from` is checked against the layout an earlier step of this recording left
    /// the image in, if one did (`UNDEFINED`, which discards the contents, follows anything); the first
    /// transition of an image in a recording names the layout its owner left it in.
    ///
    /// # Panics
    /// When an earlier step left the image in another layout: the steps are recorded out of order.
    pub fn transition(
        &mut self,
        image: vk::Image,
        range: vk::ImageSubresourceRange,
        from: vk::ImageLayout,
        to: vk::ImageLayout,
        step: &str,
    ) -> vk::ImageMemoryBarrier2<'static> {
        if from != vk::ImageLayout::UNDEFINED {
            self.expect_layout(image, from, step);
        }
        self.layouts.insert(image, to);
        super::image::image_barrier(image, range).old_layout(from).new_layout(to)
    }

    /// Checks that step `step`, which uses `image` in `layout`, comes where an earlier step of this recording
    /// left it so (when one transitioned it).
    ///
    /// # Panics
    /// When an earlier step left it in another layout: the steps are recorded out of order.
    pub fn expect_layout(&self, image: vk::Image, layout: vk::ImageLayout, step: &str) {
        if let Some(&left) = self.layouts.get(&image) {
            assert!(
                left == layout,
                "{step} needs {} in {layout:?}, but the step recorded before it left it in {left:?}: the steps are \
                 recorded out of order",
                self.commands.ctx.image_name(image)
            );
        }
    }

    /// The layout this recording's transitions left `image` in (`None`: it has not transitioned it).
    pub fn layout(&self, image: vk::Image) -> Option<vk::ImageLayout> {
        self.layouts.get(&image).copied()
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
        Ok(Self { ctx: ctx.clone(), pool, fence, raw, pending: false, open: None })
    }

    /// Waits for the buffer's last submission, if one may still be running: afterwards the GPU is done with the
    /// buffer and with everything its commands used (what they wrote is visible to the host), and resources
    /// dropped while it was open are destroyed.
    pub fn wait(&mut self) -> Result<()> {
        if self.pending {
            self.fence.wait()?;
            self.pending = false;
        }
        // Waited, or begun and never submitted (a recording dropped, or a failed end or submit).
        if let Some(serial) = self.open.take() {
            self.ctx.close_submission(serial);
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
        self.open = Some(self.ctx.open_submission());
        Ok(Recording { commands: self, layouts: HashMap::new() })
    }
}

impl Drop for Commands {
    fn drop(&mut self) {
        // A submission still running would use the pool's buffer: wait for it (a lost device ends the wait).
        if let Err(e) = self.wait() {
            log::warn!("waiting for a command buffer before destroying it failed: {e}");
            // The device is lost: nothing runs any more, so what waited for this submission can go.
            if let Some(serial) = self.open.take() {
                self.ctx.close_submission(serial);
            }
        }
        // SAFETY: no submission is pending (waited above, or the device is lost); the fence follows, as a field.
        unsafe { self.ctx.device().destroy_command_pool(self.pool, None) };
    }
}
