//! Drawing into the window: two frames in flight, each with a fence, an acquire semaphore, a command buffer and a
//! uniform slot; a render-finished semaphore per swapchain image (in [`Swapchain`]); the swapchain rebuilt on
//! resize, OUT_OF_DATE and SUBOPTIMAL; GPU time from timestamps read after the frame's fence; screenshots copied
//! from the swapchain image itself, so they show exactly what the window shows.

use std::path::PathBuf;
use std::sync::Arc;

use ash::vk;
use gpu_allocator::MemoryLocation;

use crate::image::Rgba8Image;
use crate::render::scope::Attachments;
use crate::render::{DEPTH_FORMAT, DrawSettings, ForwardPass, GpuScene, Samples};
use crate::scene::Scene;
use crate::shading::{InterpSpace, Terms, Variant};
use crate::vk::{
    Acquired, Buffer, Commands, Context, Error, Image, PresentMode, Result, Swapchain, TimestampPool, VkResultExt,
};

use super::controls::Layout;

/// Frames the CPU may record ahead of the GPU.
pub const FRAMES_IN_FLIGHT: usize = 2;

struct FrameSync {
    acquired: vk::Semaphore,
    /// The frame's command buffer and its fence (created signalled: a slot never submitted is free).
    commands: Commands,
}

/// What one call to [`WindowRenderer::draw`] did.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Drawn {
    /// A frame was presented.
    Frame,
    /// The window has no area (minimised): nothing was drawn.
    Minimised,
    /// The swapchain was out of date and has been rebuilt; nothing was presented.
    Rebuilt,
}

/// Counters the demo reports at exit.
#[derive(Debug, Clone, Copy, Default)]
pub struct Stats {
    /// Frames presented.
    pub frames: u64,
    /// Swapchain rebuilds (the first creation not counted).
    pub rebuilds: u32,
    /// GPU time of the last timed frame.
    pub gpu_ms: Option<f64>,
    /// Pipelines built when the swapchain format became known (all 15 variants).
    pub pipelines_up_front: usize,
    /// Pipelines built later, while frames were drawn (zero: switching never compiles).
    pub pipelines_on_demand: usize,
}

/// The scene on the GPU and everything needed to present it.
pub struct WindowRenderer {
    frames: Vec<FrameSync>,
    current: usize,
    timestamps: Option<TimestampPool>,
    depth: Option<Image>,
    /// With MSAA: the multisampled colour image drawn into and resolved into the swapchain image.
    multisampled: Option<Image>,
    samples: Samples,
    swapchain: Option<Swapchain>,
    wanted: vk::Extent2D,
    stale: bool,
    present_mode: PresentMode,
    gpu: GpuScene,
    pass: ForwardPass,
    /// Frame counters.
    pub stats: Stats,
    ctx: Arc<Context>,
}

impl WindowRenderer {
    /// Uploads `scene` and creates the frame resources; the swapchain is made on the first draw.
    pub fn new(
        ctx: &Arc<Context>,
        scene: &Scene,
        present_mode: PresentMode,
        size: [u32; 2],
        samples: Samples,
    ) -> Result<Self> {
        let pass = ForwardPass::new(ctx)?;
        let gpu = GpuScene::new(ctx, pass.set_layouts(), scene, FRAMES_IN_FLIGHT)?;
        let mut renderer = Self {
            frames: Vec::new(),
            current: 0,
            timestamps: TimestampPool::new(ctx, FRAMES_IN_FLIGHT)?,
            depth: None,
            multisampled: None,
            samples,
            swapchain: None,
            wanted: vk::Extent2D { width: size[0], height: size[1] },
            stale: true,
            present_mode,
            gpu,
            pass,
            stats: Stats::default(),
            ctx: ctx.clone(),
        };
        for i in 0..FRAMES_IN_FLIGHT {
            // SAFETY: the device is valid; the semaphore is destroyed in Drop after the device is idle.
            let acquired = unsafe { ctx.device().create_semaphore(&vk::SemaphoreCreateInfo::default(), None) }
                .ctx("vkCreateSemaphore")?;
            ctx.name(acquired, &format!("frame {i} image acquired"));
            let commands = Commands::with_fence(ctx, &format!("frame {i} commands"), true)?;
            renderer.frames.push(FrameSync { acquired, commands });
        }
        Ok(renderer)
    }

    /// Notes a new window size (physical pixels); the swapchain follows on the next draw.
    pub fn resize(&mut self, size: [u32; 2]) {
        self.wanted = vk::Extent2D { width: size[0], height: size[1] };
        self.stale = true;
    }

    /// Re-uploads the scene (new meshes or materials); waits for the GPU first.
    pub fn reupload(&mut self, scene: &Scene) -> Result<()> {
        self.wait_idle();
        self.gpu = GpuScene::new(&self.ctx, self.pass.set_layouts(), scene, FRAMES_IN_FLIGHT)?;
        Ok(())
    }

    /// How a view of `variant` is drawn into this window.
    fn settings(&self, variant: Variant, terms: Terms, space: InterpSpace, format: vk::Format) -> DrawSettings {
        DrawSettings { samples: self.samples, space, ..DrawSettings::shade(variant, terms, format) }
    }

    fn wait_idle(&self) {
        // SAFETY: the device is valid; waiting has no other effect.
        if let Err(e) = unsafe { self.ctx.device().device_wait_idle() } {
            log::warn!("vkDeviceWaitIdle failed: {e}");
        }
    }

    fn rebuild(&mut self, scene: &Scene) -> Result<()> {
        self.wait_idle();
        let old = self.swapchain.take();
        let swapchain = Swapchain::new(&self.ctx, self.wanted, self.present_mode, old.as_ref())?;
        drop(old);
        self.samples.check(&self.ctx, swapchain.format).map_err(Error::Invalid)?;
        self.depth = None;
        self.multisampled = None;
        self.depth = Some(Image::multisampled(
            &self.ctx,
            swapchain.extent,
            DEPTH_FORMAT,
            self.samples.vk(),
            vk::ImageUsageFlags::DEPTH_STENCIL_ATTACHMENT,
            vk::ImageAspectFlags::DEPTH,
            "window depth",
        )?);
        if self.samples.is_multisampled() {
            self.multisampled = Some(Image::multisampled(
                &self.ctx,
                swapchain.extent,
                swapchain.format,
                self.samples.vk(),
                vk::ImageUsageFlags::COLOR_ATTACHMENT | vk::ImageUsageFlags::TRANSIENT_ATTACHMENT,
                vk::ImageAspectFlags::COLOR,
                "window MSAA colour",
            )?);
        }
        if self.stats.frames > 0 || self.swapchain.is_some() {
            self.stats.rebuilds += 1;
        }
        let before = self.pass.pipeline_count();
        self.pass.prepare_all(scene, swapchain.format, self.samples)?;
        self.stats.pipelines_up_front += self.pass.pipeline_count() - before;
        self.swapchain = Some(swapchain);
        self.stale = false;
        Ok(())
    }

    /// Draws one frame of `scene` with `views` laid out by `layout`; saves it to `screenshot` when given.
    pub fn draw(
        &mut self,
        scene: &Scene,
        views: &[Variant],
        layout: Layout,
        terms: Terms,
        space: InterpSpace,
        screenshot: Option<&PathBuf>,
    ) -> Result<Drawn> {
        if self.wanted.width == 0 || self.wanted.height == 0 {
            return Ok(Drawn::Minimised);
        }
        if self.stale || self.swapchain.is_none() {
            self.rebuild(scene)?;
        }
        let slot = self.current;
        let device = self.ctx.device().clone();
        let frame = &self.frames[slot];
        let (fence, acquired, cmd) = (frame.commands.fence().raw, frame.acquired, frame.commands.raw());
        frame.commands.fence().wait()?;
        if let Some(ms) = self.timestamps.as_mut().map(|t| t.read_ms(slot)).transpose()?.flatten() {
            self.stats.gpu_ms = Some(ms);
        }
        let swapchain = self.swapchain.as_ref().expect("rebuilt above");
        let (index, suboptimal) = match swapchain.acquire(acquired)? {
            Acquired::Image { index, suboptimal } => (index, suboptimal),
            Acquired::OutOfDate => {
                self.rebuild(scene)?;
                return Ok(Drawn::Rebuilt);
            }
        };

        let extent = swapchain.extent;
        let rects = layout.viewports(extent.width, extent.height);
        let aspect = rects[0][2] as f32 / rects[0][3] as f32;
        self.gpu.write_frame(slot, scene, aspect)?;
        let format = swapchain.format;
        let before = self.pass.pipeline_count();
        for &variant in views {
            let settings = self.settings(variant, terms, space, format);
            self.pass.prepare(scene, &settings)?;
        }
        self.stats.pipelines_on_demand += self.pass.pipeline_count() - before;
        let readback = match screenshot {
            Some(_) if !swapchain.copyable => {
                return Err(Error::Invalid(
                    "this surface's images cannot be copied, so no screenshot can be taken".into(),
                ));
            }
            Some(_) => Some(Buffer::new(
                &self.ctx,
                u64::from(extent.width) * u64::from(extent.height) * 4,
                vk::BufferUsageFlags::TRANSFER_DST,
                MemoryLocation::GpuToCpu,
                "screenshot readback",
            )?),
            None => None,
        };
        let attachments = Attachments {
            color: swapchain.images[index as usize],
            color_view: swapchain.views[index as usize],
            depth: self.depth.as_ref().expect("made with the swapchain").raw,
            depth_view: self.depth.as_ref().expect("made with the swapchain").view,
            multisampled: self.multisampled.as_ref().map(|m| (m.raw, m.view)),
            extent,
        };
        let rec = self.frames[slot].commands.begin()?;
        if let Some(t) = self.timestamps.as_mut() {
            t.begin(&rec, slot);
        }
        let draws: Vec<(DrawSettings, vk::Rect2D)> = views
            .iter()
            .zip(&rects)
            .map(|(variant, rect)| {
                let area = vk::Rect2D {
                    offset: vk::Offset2D { x: rect[0] as i32, y: rect[1] as i32 },
                    extent: vk::Extent2D { width: rect[2], height: rect[3] },
                };
                (self.settings(*variant, terms, space, format), area)
            })
            .collect();
        let frame = crate::render::Frame {
            pass: &self.pass,
            scene,
            gpu: &self.gpu,
            slot,
            attachments: &attachments,
            clear: scene.background.extend(1.0).to_array(),
            readback: readback.as_ref().map(|b| b.raw),
            final_layout: vk::ImageLayout::PRESENT_SRC_KHR,
        };
        frame.record(&device, &rec, &draws);
        if let Some(t) = self.timestamps.as_mut() {
            t.end(&rec, slot);
        }
        rec.end()?;
        let finished = swapchain.render_finished[index as usize];
        // Reset only now, just before the submit that signals it: a failure anywhere above (acquire, uniform
        // writes, pipeline builds, the screenshot buffer) leaves it signalled, so the next draw() does not wait
        // for ever.
        self.frames[slot].commands.fence().reset()?;
        let wait = [(acquired, vk::PipelineStageFlags::COLOR_ATTACHMENT_OUTPUT)];
        self.ctx.submit(cmd, &wait, Some(finished), fence)?;
        let rebuild = swapchain.present(index)? || suboptimal;
        self.stats.frames += 1;
        self.current = (slot + 1) % FRAMES_IN_FLIGHT;
        if let (Some(path), Some(buffer)) = (screenshot, readback) {
            // Waiting makes the copy visible to the host.
            self.frames[slot].commands.fence().wait()?;
            let mut pixels = buffer.mapped()?.to_vec();
            if matches!(format, vk::Format::B8G8R8A8_SRGB | vk::Format::B8G8R8A8_UNORM) {
                pixels.chunks_exact_mut(4).for_each(|p| p.swap(0, 2));
            }
            let image = Rgba8Image { width: extent.width, height: extent.height, pixels };
            image.write_png(path).map_err(|e| Error::Invalid(format!("{e:#}")))?;
        }
        if rebuild {
            self.stale = true;
        }
        Ok(Drawn::Frame)
    }
}

impl Drop for WindowRenderer {
    fn drop(&mut self) {
        self.wait_idle();
        let device = self.ctx.device();
        // SAFETY: the device is idle, so no frame object is in use.
        unsafe {
            for f in &self.frames {
                device.destroy_semaphore(f.acquired, None);
            }
        }
    }
}
