//! The timing loop: one offscreen target, one command buffer and fence, a timestamp pair around the forward
//! pass, and a statistics query around one more, untimed frame of each configuration. Each frame is recorded,
//! submitted and waited on; the timestamps and statistics are read after its fence, never mid-frame.

use std::sync::Arc;
use std::time::Instant;

use ash::vk;

use crate::gpu::capture::Offscreen;
use crate::gpu::render::Frame;
use crate::gpu::render::{DrawSettings, ForwardPass, GpuScene};
use crate::gpu::vk::{Commands, Context, PipelineStats, Result, StatisticsQuery, TimestampPool};
use crate::model::scene::Scene;

/// What one measurement gave, per measured frame.
#[derive(Debug, Clone, Default)]
pub struct Sample {
    /// GPU time of each frame (timestamps), milliseconds.
    pub gpu_ms: Vec<f64>,
    /// CPU time to record and submit each frame, milliseconds.
    pub cpu_ms: Vec<f64>,
    /// Wall time of each frame from recording to its fence, milliseconds.
    pub wall_ms: Vec<f64>,
    /// The pipeline statistics of the last frame, where supported.
    pub stats: Option<PipelineStats>,
}

/// Renders frames offscreen and times them.
pub struct Runner {
    /// One target per sample count in use, all of the last measured size.
    targets: Vec<Offscreen>,
    gpu: Option<GpuScene>,
    pass: ForwardPass,
    timestamps: Option<TimestampPool>,
    statistics: Option<StatisticsQuery>,
    commands: Commands,
    ctx: Arc<Context>,
}

impl Runner {
    /// A runner on `ctx`.
    pub fn new(ctx: &Arc<Context>) -> Result<Self> {
        Ok(Self {
            targets: Vec::new(),
            gpu: None,
            pass: ForwardPass::new(ctx)?,
            timestamps: TimestampPool::new(ctx, 1)?,
            statistics: StatisticsQuery::new(ctx)?,
            commands: Commands::new(ctx, "bench commands")?,
            ctx: ctx.clone(),
        })
    }

    /// Whether GPU timestamps are available.
    pub fn has_timestamps(&self) -> bool {
        self.timestamps.is_some()
    }

    /// Uploads `scene` (replacing the previous one).
    pub fn load(&mut self, scene: &Scene) -> Result<()> {
        self.gpu = None;
        self.gpu = Some(GpuScene::new(&self.ctx, self.pass.set_layouts(), scene, 1)?);
        Ok(())
    }

    /// Renders `warmup` + `frames` frames of the loaded `scene` at `size` and times the last `frames`.
    pub fn measure(
        &mut self,
        scene: &Scene,
        settings: &DrawSettings,
        size: (u32, u32),
        warmup: u32,
        frames: u32,
    ) -> Result<Sample> {
        Ok(self.measure_many(scene, std::slice::from_ref(settings), size, warmup, frames)?.remove(0))
    }

    /// Times several configurations round-robin — one frame of each per round, in a new order each round — so
    /// that the machine's drift (other load, clock changes) and the cost of following another configuration
    /// fall on all of them alike and their ratios stay fair.
    pub fn measure_many(
        &mut self,
        scene: &Scene,
        settings: &[DrawSettings],
        size: (u32, u32),
        warmup: u32,
        frames: u32,
    ) -> Result<Vec<Sample>> {
        let extent = vk::Extent2D { width: size.0, height: size.1 };
        self.targets.retain(|t| t.extent() == extent);
        for s in settings {
            if !self.targets.iter().any(|t| t.samples == s.samples && t.format == s.color_format) {
                self.targets.push(Offscreen::new(&self.ctx, size.0, size.1, s.samples, s.color_format)?);
            }
            self.pass.prepare(scene, s)?;
        }
        let gpu = self.gpu.as_mut().expect("load() before measure()");
        self.commands.wait()?;
        // SAFETY: slot 0's only submissions are this runner's, all waited for (just above).
        unsafe { gpu.write_frame(0, scene, size.0 as f32 / size.1 as f32) }?;
        let mut samples = vec![Sample::default(); settings.len()];
        for round in 0..warmup + frames {
            // A new order every round: what a configuration costs can depend on the one drawn just before it
            // (measured: separate modules drawn after the uber pipelines, which lavapipe recompiles at each draw,
            // timed 5-10 % slower than the same code drawn elsewhere), so no configuration keeps one neighbour.
            for i in round_order(settings.len(), round) {
                let (s, sample) = (&settings[i], &mut samples[i]);
                let start = Instant::now();
                self.record(scene, s, extent, false)?;
                let cpu = start.elapsed();
                self.commands.wait()?;
                let wall = start.elapsed();
                let gpu_ms = self.timestamps.as_mut().map(|t| t.read_ms(0)).transpose()?.flatten();
                if round >= warmup {
                    sample.cpu_ms.push(cpu.as_secs_f64() * 1e3);
                    sample.wall_ms.push(wall.as_secs_f64() * 1e3);
                    sample.gpu_ms.extend(gpu_ms);
                }
            }
        }
        // The statistics of one more frame of each, untimed: a statistics query around the timed frames costs
        // them time (measured on lavapipe, which counts as it rasterises: 3-5 % of a frame of the peer's sphere).
        if self.statistics.is_some() {
            for (s, sample) in settings.iter().zip(&mut samples) {
                self.record(scene, s, extent, true)?;
                self.commands.wait()?;
                sample.stats = self.statistics.as_ref().map(StatisticsQuery::read).transpose()?;
            }
        }
        Ok(samples)
    }

    /// Records one frame of `settings` and submits it (the caller waits); `with_stats` counts its pipeline
    /// statistics.
    fn record(&mut self, scene: &Scene, settings: &DrawSettings, extent: vk::Extent2D, with_stats: bool) -> Result<()> {
        let target = self
            .targets
            .iter()
            .find(|t| t.samples == settings.samples && t.format == settings.color_format)
            .expect("made in measure_many()");
        let gpu = self.gpu.as_ref().expect("load() before measure()");
        let mut rec = self.commands.begin()?;
        if let Some(t) = self.timestamps.as_mut() {
            t.begin(&mut rec, 0);
        }
        let stats = self.statistics.as_ref().filter(|_| with_stats);
        if let Some(q) = stats {
            q.begin(&mut rec);
        }
        let attachments = target.attachments();
        let frame = Frame {
            pass: &self.pass,
            scene,
            gpu,
            slot: 0,
            attachments: &attachments,
            clear: scene.background.extend(1.0).to_array(),
            readback: None,
            final_layout: vk::ImageLayout::TRANSFER_SRC_OPTIMAL,
        };
        frame.record(&self.ctx, &mut rec, &[(*settings, vk::Rect2D { offset: vk::Offset2D::default(), extent })]);
        if let Some(q) = stats {
            q.end(&rec);
        }
        if let Some(t) = self.timestamps.as_mut() {
            t.end(&rec, 0);
        }
        rec.end()?.submit()
    }
}

/// A permutation of `0..n` for round `round`: deterministic, different from round to round (a Fisher-Yates
/// shuffle driven by SplitMix64 seeded with the round).
fn round_order(n: usize, round: u32) -> Vec<usize> {
    let mut state = u64::from(round).wrapping_mul(0x9E37_79B9_7F4A_7C15) ^ 0xD1B5_4A32_D192_ED03;
    let mut next = || {
        state = state.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = state;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    };
    let mut order: Vec<usize> = (0..n).collect();
    for i in (1..n).rev() {
        order.swap(i, (next() % (i as u64 + 1)) as usize);
    }
    order
}

#[cfg(test)]
mod tests {
    use super::round_order;

    #[test]
    fn each_round_draws_every_configuration_once_in_a_new_order() {
        let orders: Vec<Vec<usize>> = (0..20).map(|r| round_order(46, r)).collect();
        for order in &orders {
            let mut sorted = order.clone();
            sorted.sort();
            assert_eq!(sorted, (0..46).collect::<Vec<_>>());
        }
        assert_eq!(round_order(46, 3), orders[3], "deterministic");
        // Configuration 0 is preceded by many different configurations over the rounds.
        let before: std::collections::HashSet<_> = orders
            .iter()
            .filter_map(|o| o.iter().position(|&c| c == 0).and_then(|p| p.checked_sub(1)).map(|p| o[p]))
            .collect();
        assert!(before.len() >= 10, "{before:?}");
        assert_eq!(round_order(1, 5), vec![0]);
        assert!(round_order(0, 5).is_empty());
    }
}
