//! GPU timestamps: a query pool with two timestamps per frame slot, read after the slot's fence, masked to the
//! queue's valid bits and scaled by `timestampPeriod`. On lavapipe timestamps are CPU wall-clock time, and a
//! timestamp anywhere but TOP_OF_PIPE flushes the work recorded before it.

use std::sync::Arc;

use ash::vk;

use super::context::Context;
use super::error::{Result, VkResultExt};

/// Begin / end timestamps for `slots` frames.
pub struct TimestampPool {
    ctx: Arc<Context>,
    raw: vk::QueryPool,
    valid_mask: u64,
    period_ns: f64,
    written: Vec<bool>,
}

impl TimestampPool {
    /// A pool for `slots` frames, or `None` when the queue cannot time graphics work.
    pub fn new(ctx: &Arc<Context>, slots: usize) -> Result<Option<Self>> {
        // SAFETY: the physical device comes from the context's instance.
        let families =
            unsafe { ctx.instance().raw().get_physical_device_queue_family_properties(ctx.physical_device()) };
        let bits = families[ctx.queue_family() as usize].timestamp_valid_bits;
        if bits == 0 || ctx.properties.limits.timestamp_compute_and_graphics == vk::FALSE {
            log::info!("{} cannot time graphics work; GPU times are not shown", ctx.info.name);
            return Ok(None);
        }
        let info =
            vk::QueryPoolCreateInfo::default().query_type(vk::QueryType::TIMESTAMP).query_count(2 * slots as u32);
        // SAFETY: the device is valid; the pool is destroyed in Drop.
        let raw = unsafe { ctx.device().create_query_pool(&info, None) }.ctx("vkCreateQueryPool")?;
        ctx.name(raw, "frame timestamps");
        let valid_mask = if bits >= 64 { u64::MAX } else { (1u64 << bits) - 1 };
        Ok(Some(Self {
            ctx: ctx.clone(),
            raw,
            valid_mask,
            period_ns: f64::from(ctx.properties.limits.timestamp_period),
            written: vec![false; slots],
        }))
    }

    /// Records the reset and the begin timestamp of `slot` (at the top of the pipe, which does not flush).
    pub fn begin(&mut self, cmd: vk::CommandBuffer, slot: usize) {
        // SAFETY: cmd is recording outside a render pass; the slot's previous results were read after its fence.
        unsafe {
            self.ctx.device().cmd_reset_query_pool(cmd, self.raw, 2 * slot as u32, 2);
            self.ctx.device().cmd_write_timestamp2(
                cmd,
                vk::PipelineStageFlags2::TOP_OF_PIPE,
                self.raw,
                2 * slot as u32,
            );
        }
    }

    /// Records the end timestamp of `slot`, after all the frame's work.
    pub fn end(&mut self, cmd: vk::CommandBuffer, slot: usize) {
        // SAFETY: cmd is recording; begin() reset this query in the same command buffer.
        unsafe {
            self.ctx.device().cmd_write_timestamp2(
                cmd,
                vk::PipelineStageFlags2::ALL_COMMANDS,
                self.raw,
                2 * slot as u32 + 1,
            );
        }
        self.written[slot] = true;
    }

    /// The GPU time of `slot`'s last frame in milliseconds; call after its fence signalled.
    pub fn read_ms(&mut self, slot: usize) -> Option<f64> {
        if !self.written[slot] {
            return None;
        }
        let mut ticks = [0u64; 2];
        // SAFETY: both queries were written by a submission whose fence has signalled.
        let result = unsafe {
            self.ctx.device().get_query_pool_results(
                self.raw,
                2 * slot as u32,
                &mut ticks,
                vk::QueryResultFlags::TYPE_64,
            )
        };
        result.ok()?;
        let elapsed = (ticks[1] & self.valid_mask).wrapping_sub(ticks[0] & self.valid_mask) & self.valid_mask;
        Some(elapsed as f64 * self.period_ns / 1e6)
    }
}

impl Drop for TimestampPool {
    fn drop(&mut self) {
        // SAFETY: the owner waits for its frames' fences before dropping the pool.
        unsafe { self.ctx.device().destroy_query_pool(self.raw, None) };
    }
}
