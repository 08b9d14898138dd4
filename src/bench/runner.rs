//! The timing loop: one offscreen target, one command buffer and fence, a timestamp pair and a statistics query
//! around the forward pass. Each frame is recorded, submitted and waited on; the timestamps and statistics are
//! read after its fence, never mid-frame.

use std::sync::Arc;
use std::time::Instant;

use ash::vk;

use crate::capture::{Offscreen, TargetFormat};
use crate::render::scope;
use crate::render::{DrawSettings, ForwardPass, GpuScene};
use crate::scene::Scene;
use crate::vk::{Commands, Context, PipelineStats, Result, StatisticsQuery, TimestampPool};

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

    /// Times several configurations round-robin — one frame of each per round — so that the machine's drift
    /// (other load, clock changes) falls on all of them alike and their ratios stay fair.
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
            if !self.targets.iter().any(|t| t.samples == s.samples) {
                self.targets.push(Offscreen::new(&self.ctx, size.0, size.1, TargetFormat::Srgb8, s.samples)?);
            }
            self.pass.prepare(scene, s)?;
        }
        let gpu = self.gpu.as_mut().expect("load() before measure()");
        gpu.write_frame(0, scene, size.0 as f32 / size.1 as f32)?;
        let mut samples = vec![Sample::default(); settings.len()];
        for round in 0..warmup + frames {
            for (s, sample) in settings.iter().zip(&mut samples) {
                let start = Instant::now();
                self.record(scene, s, extent)?;
                self.commands.submit()?;
                let cpu = start.elapsed();
                self.commands.wait()?;
                let wall = start.elapsed();
                let gpu_ms = self.timestamps.as_mut().and_then(|t| t.read_ms(0));
                if round >= warmup {
                    sample.cpu_ms.push(cpu.as_secs_f64() * 1e3);
                    sample.wall_ms.push(wall.as_secs_f64() * 1e3);
                    sample.gpu_ms.extend(gpu_ms);
                }
                if round + 1 == warmup + frames {
                    sample.stats = self.statistics.as_ref().and_then(StatisticsQuery::read);
                }
            }
        }
        Ok(samples)
    }

    fn record(&mut self, scene: &Scene, settings: &DrawSettings, extent: vk::Extent2D) -> Result<()> {
        let device = self.ctx.device().clone();
        let target = self.targets.iter().find(|t| t.samples == settings.samples).expect("made in measure_many()");
        let gpu = self.gpu.as_ref().expect("load() before measure()");
        self.commands.begin()?;
        let cmd = self.commands.raw;
        if let Some(t) = self.timestamps.as_mut() {
            t.begin(cmd, 0);
        }
        if let Some(q) = &self.statistics {
            q.begin(cmd);
        }
        let attachments = target.attachments();
        scope::begin(&device, cmd, &attachments, scene.background.extend(1.0).to_array());
        self.pass.record(cmd, scene, gpu, 0, settings, vk::Rect2D { offset: vk::Offset2D::default(), extent });
        scope::end(&device, cmd, &attachments, None, vk::ImageLayout::TRANSFER_SRC_OPTIMAL);
        if let Some(q) = &self.statistics {
            q.end(cmd);
        }
        if let Some(t) = self.timestamps.as_mut() {
            t.end(cmd, 0);
        }
        self.commands.end()
    }
}
