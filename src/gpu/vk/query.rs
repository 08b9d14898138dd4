//! GPU timestamps and pipeline statistics. Timestamps: a query pool with two or more timestamps (marks) per
//! frame slot, read after the slot's fence, masked to the queue family's valid bits and scaled by
//! `timestampPeriod`. On lavapipe timestamps are CPU wall-clock time, and a timestamp anywhere but TOP_OF_PIPE
//! flushes the work recorded before it.

use std::sync::Arc;

use ash::vk;

use super::commands::Recording;
use super::context::Context;
use super::error::{Result, VkResultExt};

/// Timestamps for `slots` frames: `marks` a frame (begin, end and any in between, e.g. one after each view).
pub struct TimestampPool {
    ctx: Arc<Context>,
    raw: vk::QueryPool,
    valid_mask: u64,
    period_ns: f64,
    marks: u32,
    /// Queries written for each mark: 2 on lavapipe ([`TimestampPool::mark`]), 1 elsewhere.
    writes: u32,
    /// Per slot: the marks its last recording wrote (all `marks` make a readable frame).
    written: Vec<u32>,
}

impl TimestampPool {
    /// A pool with a begin and an end mark for `slots` frames, or `None` when the queue cannot time graphics work.
    pub fn new(ctx: &Arc<Context>, slots: usize) -> Result<Option<Self>> {
        Self::with_marks(ctx, slots, 2)
    }

    /// A pool with `marks` (at least 2) timestamps for each of `slots` frames.
    pub fn with_marks(ctx: &Arc<Context>, slots: usize, marks: u32) -> Result<Option<Self>> {
        let marks = marks.max(2);
        // SAFETY: the physical device comes from the context's instance.
        let families =
            unsafe { ctx.instance().raw().get_physical_device_queue_family_properties(ctx.physical_device()) };
        // The family's own valid bits decide (timestampComputeAndGraphics only says whether *every* graphics
        // and compute family has them).
        let bits = families[ctx.queue_family() as usize].timestamp_valid_bits;
        if bits == 0 || ctx.mask.timestamps {
            log::info!("{} cannot time graphics work; GPU times are not shown", ctx.info.name);
            return Ok(None);
        }
        let writes = if ctx.features.lavapipe() { 2 } else { 1 };
        let info = vk::QueryPoolCreateInfo::default()
            .query_type(vk::QueryType::TIMESTAMP)
            .query_count(writes * marks * slots as u32);
        // SAFETY: the device is valid; the pool is destroyed in Drop.
        let raw = unsafe { ctx.device().create_query_pool(&info, None) }.ctx("vkCreateQueryPool")?;
        ctx.name(raw, "frame timestamps");
        let valid_mask = if bits >= 64 { u64::MAX } else { (1u64 << bits) - 1 };
        Ok(Some(Self {
            ctx: ctx.clone(),
            raw,
            valid_mask,
            period_ns: f64::from(ctx.properties.limits.timestamp_period),
            marks,
            writes,
            written: vec![0; slots],
        }))
    }

    /// Records the reset of `slot`'s queries and its first mark (at the top of the pipe, which does not flush).
    /// Outside a rendering scope.
    pub fn begin(&mut self, rec: &mut Recording<'_>, slot: usize) {
        // Checked before anything is recorded: a reset of queries past the pool is invalid usage.
        assert!(slot < self.written.len(), "timestamp slot {slot} of {}", self.written.len());
        let cmd = rec.raw();
        let first = self.writes * self.marks * slot as u32;
        // SAFETY: cmd is recording outside a render pass; the slot's previous results were read after its fence.
        unsafe {
            self.ctx.device().cmd_reset_query_pool(cmd, self.raw, first, self.writes * self.marks);
            for q in first..first + self.writes {
                self.ctx.cmd_write_timestamp2(cmd, vk::PipelineStageFlags2::TOP_OF_PIPE, self.raw, q);
            }
        }
        self.written[slot] = 1;
    }

    /// Records the next mark of `slot`, after all work recorded before it (inside or outside a rendering scope).
    /// Marks beyond the pool's count are ignored.
    pub fn mark(&mut self, rec: &Recording<'_>, slot: usize) {
        let next = self.written[slot];
        if next == 0 || next >= self.marks {
            return;
        }
        // On lavapipe each mark is written twice and the first is read. lavapipe flushes the work recorded before
        // a timestamp and then records the timestamp in the *next* batch of work, so a single write would be
        // stamped only when the following view's work runs; the second write flushes that batch at once, stamping
        // the first when the work before it is done. A GPU stamps a timestamp when the work before it is done, so
        // there one write is enough (a second would cost a query and, on a tiler, a flush).
        let query = self.writes * (self.marks * slot as u32 + next);
        // SAFETY: cmd is recording; begin() reset these queries in the same command buffer.
        unsafe {
            for q in query..query + self.writes {
                self.ctx.cmd_write_timestamp2(rec.raw(), vk::PipelineStageFlags2::ALL_COMMANDS, self.raw, q);
            }
        }
        self.written[slot] = next + 1;
    }

    /// Records the last mark of `slot` (the marks between that were not written are written here too).
    pub fn end(&mut self, rec: &Recording<'_>, slot: usize) {
        while self.written[slot] != 0 && self.written[slot] < self.marks {
            self.mark(rec, slot);
        }
    }

    /// The GPU time of `slot`'s last frame in milliseconds, first mark to last (`None` before the slot's first
    /// frame); call after its fence signalled. A driver error is an error, not a missing time.
    pub fn read_ms(&mut self, slot: usize) -> Result<Option<f64>> {
        Ok(self.read_intervals(slot)?.map(|v| v.iter().sum()))
    }

    /// The milliseconds between consecutive marks of `slot`'s last frame (`marks − 1` of them).
    pub fn read_intervals(&mut self, slot: usize) -> Result<Option<Vec<f64>>> {
        if self.written[slot] != self.marks {
            return Ok(None);
        }
        let mut written = vec![0u64; (self.writes * self.marks) as usize];
        // SAFETY: all the slot's queries were written by a submission whose fence has signalled.
        let result = unsafe {
            self.ctx.device().get_query_pool_results(
                self.raw,
                self.writes * self.marks * slot as u32,
                &mut written,
                vk::QueryResultFlags::TYPE_64,
            )
        };
        result.ctx("vkGetQueryPoolResults (timestamps)")?;
        let ticks: Vec<u64> = written.iter().step_by(self.writes as usize).copied().collect();
        let mask = self.valid_mask;
        let ms = |a: u64, b: u64| ((b & mask).wrapping_sub(a & mask) & mask) as f64 * self.period_ns / 1e6;
        Ok(Some(ticks.windows(2).map(|w| ms(w[0], w[1])).collect()))
    }
}

impl Drop for TimestampPool {
    fn drop(&mut self) {
        let raw = self.raw;
        // SAFETY: released once no submission that could write its queries is still open (lifetimes.rs).
        self.ctx.release(move |ctx| unsafe { ctx.device().destroy_query_pool(raw, None) });
    }
}

/// Counts from a pipeline-statistics query. On lavapipe fragment invocations are counted per 4 × 4 block.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub struct PipelineStats {
    /// Primitives assembled.
    pub input_primitives: u64,
    /// Vertex-shader invocations.
    pub vertex_invocations: u64,
    /// Geometry-shader invocations (flat interpolation).
    pub geometry_invocations: u64,
    /// Primitives that reached clipping.
    pub clipping_invocations: u64,
    /// Primitives that left clipping.
    pub clipping_primitives: u64,
    /// Fragment-shader invocations.
    pub fragment_invocations: u64,
}

const STATISTICS: [vk::QueryPipelineStatisticFlags; 6] = [
    vk::QueryPipelineStatisticFlags::INPUT_ASSEMBLY_PRIMITIVES,
    vk::QueryPipelineStatisticFlags::VERTEX_SHADER_INVOCATIONS,
    vk::QueryPipelineStatisticFlags::GEOMETRY_SHADER_INVOCATIONS,
    vk::QueryPipelineStatisticFlags::CLIPPING_INVOCATIONS,
    vk::QueryPipelineStatisticFlags::CLIPPING_PRIMITIVES,
    vk::QueryPipelineStatisticFlags::FRAGMENT_SHADER_INVOCATIONS,
];

/// One pipeline-statistics query.
pub struct StatisticsQuery {
    ctx: Arc<Context>,
    raw: vk::QueryPool,
}

impl StatisticsQuery {
    /// A query, or `None` where the device lacks pipeline statistics.
    pub fn new(ctx: &Arc<Context>) -> Result<Option<Self>> {
        if !ctx.pipeline_statistics {
            return Ok(None);
        }
        let flags = STATISTICS.iter().fold(vk::QueryPipelineStatisticFlags::empty(), |a, &f| a | f);
        let info = vk::QueryPoolCreateInfo::default()
            .query_type(vk::QueryType::PIPELINE_STATISTICS)
            .query_count(1)
            .pipeline_statistics(flags);
        // SAFETY: the feature is enabled; the pool is destroyed in Drop.
        let raw = unsafe { ctx.device().create_query_pool(&info, None) }.ctx("vkCreateQueryPool")?;
        ctx.name(raw, "pipeline statistics");
        Ok(Some(Self { ctx: ctx.clone(), raw }))
    }

    /// Resets and begins the query: outside a rendering scope, where a reset may be recorded (so it takes the
    /// recording mutably, which an open scope holds).
    pub fn begin(&self, rec: &mut Recording<'_>) {
        let cmd = rec.raw();
        // SAFETY: cmd is recording; the previous result was read after its fence.
        unsafe {
            self.ctx.device().cmd_reset_query_pool(cmd, self.raw, 0, 1);
            self.ctx.device().cmd_begin_query(cmd, self.raw, 0, vk::QueryControlFlags::empty());
        }
    }

    /// Ends the query.
    pub fn end(&self, rec: &Recording<'_>) {
        let cmd = rec.raw();
        // SAFETY: begin() was recorded earlier in this command buffer.
        unsafe { self.ctx.device().cmd_end_query(cmd, self.raw, 0) };
    }

    /// The counts; call after the submission's fence. A driver error is an error, not missing counts.
    pub fn read(&self) -> Result<PipelineStats> {
        // One query whose result is six counters (ash takes one array element per query).
        let mut results = [[0u64; 6]; 1];
        // SAFETY: the query was ended by a submission whose fence has signalled.
        let result = unsafe {
            self.ctx.device().get_query_pool_results(self.raw, 0, &mut results, vk::QueryResultFlags::TYPE_64)
        };
        result.ctx("vkGetQueryPoolResults (pipeline statistics)")?;
        let v = results[0];
        Ok(PipelineStats {
            input_primitives: v[0],
            vertex_invocations: v[1],
            geometry_invocations: v[2],
            clipping_invocations: v[3],
            clipping_primitives: v[4],
            fragment_invocations: v[5],
        })
    }
}

impl Drop for StatisticsQuery {
    fn drop(&mut self) {
        let raw = self.raw;
        // SAFETY: released once no submission that could write the query is still open (lifetimes.rs).
        self.ctx.release(move |ctx| unsafe { ctx.device().destroy_query_pool(raw, None) });
    }
}
