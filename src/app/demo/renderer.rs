//! Drawing into the window: two frames in flight, each with a fence, an acquire semaphore, a command buffer and a
//! uniform slot; a render-finished semaphore per swapchain image (in [`Swapchain`]); the swapchain rebuilt on
//! resize, OUT_OF_DATE and SUBOPTIMAL; GPU times between the frame's steps ([`FrameTimes`]), read after its
//! fence; the UI laid over the views last ([`WindowUi`]). Under the exact
//! encode the window holds the codes a PNG of the same render holds: the views write them into an 8-bit
//! swapchain image themselves, or draw into a float image that the encode pass writes as codes (multisampled,
//! dithered, or a swapchain that is not 8-bit); under the driver's encode they draw linear colour into the sRGB
//! swapchain image (resolved into it, multisampled). The views are copied out after, before the overlay, when
//! the error measurement asks; screenshots are copied from the swapchain image itself, so they show what the
//! window shows.

use std::path::Path;
use std::sync::Arc;

use ash::vk;
use gpu_allocator::MemoryLocation;

use crate::gpu::capture::LINEAR_FORMAT;
use crate::gpu::render::encode::{EncodePass, encodes_itself};
use crate::gpu::render::scope::{self, Attachments};
use crate::gpu::render::{DEPTH_FORMAT, DrawSettings, ForwardPass, GpuScene};
use crate::gpu::vk::{
    Acquired, Buffer, Commands, Context, Error, Image, MemoryNeed, PresentMode, Result, Semaphore, Swapchain,
};
use crate::model::Samples;
use crate::model::image::Rgba8Image;
use crate::model::scene::Scene;
use crate::model::shading::{Encode, InterpSpace, Store, Terms, Variant};

use super::controls::{Layout, Shows, View};
use super::frame_times::{Drew, FrameTimes};
use super::overlay::UiFrame;
use super::pick::{PickAt, Picker};
use super::stats::Stats;
use super::window_ui::WindowUi;

/// Frames the CPU may record ahead of the GPU.
pub const FRAMES_IN_FLIGHT: usize = 2;

struct FrameSync {
    /// The frame's command buffer and its fence (a slot never submitted is free).
    commands: Commands,
    /// The views' pixels copied out for measuring, with the generation they show; read after the fence.
    capture: Option<(Buffer, u64, vk::Extent2D, vk::Format)>,
}

/// One frame to draw.
pub struct FrameRequest<'a> {
    /// The visible views.
    pub views: &'a [View],
    /// How they tile the window.
    pub layout: Layout,
    /// Where they interpolate.
    pub space: InterpSpace,
    /// Save the frame (UI included) here.
    pub screenshot: Option<&'a Path>,
    /// Copy the views (before the UI) for the error measurement, tagged with this generation.
    pub capture: Option<u64>,
    /// The UI to draw over the views.
    pub ui: Option<&'a UiFrame>,
    /// The area (from the window's top left, physical pixels) the views tile: the window less the lab panel.
    pub views_area: [u32; 2],
    /// Draw this baseline (the scene [`WindowRenderer::set_baseline`] uploaded, as it is now) into view 0's area
    /// first, timed, and wipe it.
    pub baseline: Option<&'a Scene>,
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

/// The scene on the GPU and everything needed to present it.
pub struct WindowRenderer {
    frames: Vec<FrameSync>,
    /// Per frame slot: signalled when its swapchain image is acquired (apart from `frames`, so that a submit can
    /// borrow it while the slot's commands are recording).
    acquired: Vec<Semaphore>,
    current: usize,
    times: FrameTimes,
    depth: Option<Image>,
    /// The views' linear float image (RGBA32F), which the encode pass writes into the swapchain image; none
    /// where the views draw into the swapchain image itself ([`Self::views_format`]).
    linear: Option<Image>,
    /// With MSAA: the multisampled float image drawn into and resolved into `linear`.
    multisampled: Option<Image>,
    encode: EncodePass,
    /// Ordered dithering instead of exact rounding in the encode pass.
    dither: bool,
    /// Who the window asks to make its codes ([`Self::views_encode`] says who does).
    codes: Encode,
    samples: Samples,
    swapchain: Option<Swapchain>,
    wanted: vk::Extent2D,
    stale: bool,
    present_mode: PresentMode,
    gpu: GpuScene,
    pass: ForwardPass,
    /// The UI laid over the views, its textures and the views' FLIP maps.
    ui: WindowUi,
    /// Made at the first click.
    picker: Option<Picker>,
    /// The views' pixels of a finished frame and the generation they show.
    captured: Option<(Rgba8Image, u64)>,
    /// Live planning's baseline: the scene with every object at its finest choice, uploaded.
    baseline: Option<GpuScene>,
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
            acquired: Vec::new(),
            current: 0,
            times: FrameTimes::new(ctx, FRAMES_IN_FLIGHT)?,
            depth: None,
            linear: None,
            multisampled: None,
            encode: EncodePass::new(ctx)?,
            dither: false,
            codes: Encode::Exact,
            samples,
            swapchain: None,
            wanted: vk::Extent2D { width: size[0], height: size[1] },
            stale: true,
            present_mode,
            gpu,
            pass,
            ui: WindowUi::new(ctx, FRAMES_IN_FLIGHT)?,
            picker: None,
            captured: None,
            baseline: None,
            stats: Stats::default(),
            ctx: ctx.clone(),
        };
        for i in 0..FRAMES_IN_FLIGHT {
            renderer.acquired.push(Semaphore::new(ctx, &format!("frame {i} image acquired"))?);
            let commands = Commands::new(ctx, &format!("frame {i} commands"))?;
            renderer.frames.push(FrameSync { commands, capture: None });
        }
        Ok(renderer)
    }

    /// Dithers the window's 8-bit codes (ordered, 8 × 8 Bayer) instead of rounding them exactly, from the next draw.
    pub fn set_dither(&mut self, dither: bool) {
        self.dither = dither;
        self.stale = true;
    }

    /// Has the window's codes made by `encode` from the next draw: exactly (by the pass, or the encode pass), or
    /// by the driver's encoder where the swapchain is sRGB and the codes are not dithered.
    pub fn set_encode(&mut self, encode: Encode) {
        self.codes = encode;
        self.stale = true;
    }

    /// Notes a new window size (physical pixels); the swapchain follows on the next draw.
    pub fn resize(&mut self, size: [u32; 2]) {
        self.wanted = vk::Extent2D { width: size[0], height: size[1] };
        self.stale = true;
    }

    /// Re-uploads the scene (new meshes or materials) without waiting for the GPU: the frames in flight keep
    /// reading the scene they were recorded with, whose destruction waits for them (every resource's does).
    pub fn reupload(&mut self, scene: &Scene) -> Result<()> {
        self.gpu = GpuScene::new(&self.ctx, self.pass.set_layouts(), scene, FRAMES_IN_FLIGHT)?;
        Ok(())
    }

    /// Uploads live planning's baseline (`None`: none), without waiting, as [`Self::reupload`] does: frames that
    /// ask draw it (with its uniforms as their request's baseline scene has them) into view 0's area before the
    /// views, timed, then wipe it.
    pub fn set_baseline(&mut self, scene: Option<&Scene>) -> Result<()> {
        self.baseline =
            scene.map(|s| GpuScene::new(&self.ctx, self.pass.set_layouts(), s, FRAMES_IN_FLIGHT)).transpose()?;
        Ok(())
    }

    /// The largest window side the device's images can take.
    pub fn max_image_side(&self) -> u32 {
        self.ctx.limits.max_image_side
    }

    /// The object the window pixel `at` shows in its view (`None`: background): the view drawn again with the
    /// position AOV into one pixel. Waits for the frames in flight.
    pub fn pick(&mut self, scene: &Scene, at: &PickAt) -> Result<Option<usize>> {
        self.ctx.wait_idle();
        if self.picker.is_none() {
            self.picker = Some(Picker::new(&self.ctx)?);
        }
        let picker = self.picker.as_mut().expect("made above");
        // SAFETY: the device is idle (waited above).
        unsafe { picker.pick(&self.ctx, &mut self.pass, &mut self.gpu, scene, at) }
    }

    /// Makes `map` view `view`'s FLIP map, a texture the UI can draw (its id), replacing the view's last one.
    /// Nothing waits: the next frame copies its pixels in before the UI is drawn, and the map it replaces lives
    /// until the frames in flight that may sample it are done.
    pub fn set_error_map(&mut self, view: usize, map: &Rgba8Image) -> Result<egui::TextureId> {
        // Before the first frame the overlay is made for the usual window format; the first frame of another
        // remakes its pipeline, keeping its textures.
        let format = self.swapchain.as_ref().map_or(vk::Format::B8G8R8A8_SRGB, Swapchain::format);
        let id = self.ui.set_error_map(view, map, format)?;
        self.stats.error_maps += 1;
        Ok(id)
    }

    /// Queues the UI's texture changes; the next drawn frame uploads them.
    pub fn queue_ui_textures(&mut self, delta: egui::TexturesDelta) {
        self.ui.queue_textures(delta);
    }

    /// The views' pixels (before the UI) of the latest finished frame that was asked to capture them.
    pub fn take_capture(&mut self) -> Option<(Rgba8Image, u64)> {
        self.captured.take()
    }

    /// How a view of `variant` is drawn for a swapchain of `swapchain_format` ([`Self::views_format`]).
    fn settings(
        &self,
        variant: Variant,
        terms: Terms,
        space: InterpSpace,
        swapchain_format: vk::Format,
    ) -> DrawSettings {
        let format = self.views_format(swapchain_format);
        let encode = self.views_encode(swapchain_format);
        DrawSettings { samples: self.samples, space, encode, ..DrawSettings::shade(variant, terms, format) }
    }

    /// Who makes the views' codes for a swapchain of `swapchain_format`: the driver when asked, into an sRGB
    /// swapchain, undithered (dithering is the encode pass's); otherwise exactly.
    fn views_encode(&self, swapchain_format: vk::Format) -> Encode {
        let driver = self.codes == Encode::Driver && !self.dither && encodes_itself(swapchain_format);
        if driver { Encode::Driver } else { Encode::Exact }
    }

    /// What the views draw into for a swapchain of `swapchain_format`: under the driver's encode, the swapchain
    /// image itself (multisampled, through an image of its format resolved into it); exactly at one sample into
    /// an 8-bit swapchain image, the forward pass's last step writing each code (no float image, no encode pass);
    /// exactly but multisampled (an average of codes is no code), dithered, or into another format, the float
    /// image the encode pass writes into the swapchain image.
    fn views_format(&self, swapchain_format: vk::Format) -> vk::Format {
        if self.views_encode(swapchain_format) == Encode::Driver {
            return swapchain_format;
        }
        let codes = Store::for_format(swapchain_format) != Store::Linear;
        if codes && !self.samples.is_multisampled() && !self.dither { swapchain_format } else { LINEAR_FORMAT }
    }

    /// Fails, saying the largest window that fits, when a window of the size wanted would take more memory than
    /// the device or the host has: its swapchain images, depth, views and multisampled images on the device, and
    /// on the host what the demo keeps a pixel besides (views captured, the exact reference the error is measured
    /// against, error maps: 80 bytes, of the 100 a pixel measured with them all).
    fn check_memory(&self) -> Result<()> {
        let (w, h) = (self.wanted.width, self.wanted.height);
        let pixels = u64::from(w) * u64::from(h);
        let samples = u64::from(self.samples.count());
        let mut allocations = vec![
            ("swapchain images", 3 * pixels * 4),
            ("depth image", pixels * 4 * samples),
            ("views image", pixels * 16),
        ];
        if self.samples.is_multisampled() {
            allocations.push(("multisampled colour image", pixels * 16 * samples));
        }
        self.ctx.check_memory(&MemoryNeed { allocations, host: pixels * 80 }).map_err(|short| {
            let (mw, mh) = short.largest_size(w, h);
            Error::Invalid(format!("a {w}x{h} window {}: make it at most {mw}x{mh} (--size)", short.describe()))
        })
    }

    fn rebuild(&mut self, scene: &Scene) -> Result<()> {
        self.ctx.wait_idle();
        self.check_memory()?;
        let old = self.swapchain.take();
        let swapchain = Swapchain::new(&self.ctx, self.wanted, self.present_mode, old.as_ref())?;
        drop(old);
        let views_format = self.views_format(swapchain.format());
        if self.codes == Encode::Driver && self.views_encode(swapchain.format()) == Encode::Exact && !self.dither {
            log::info!(
                "the swapchain's format {:?} is not sRGB, so the driver cannot encode: the codes are exact",
                swapchain.format()
            );
        }
        self.samples.check(&self.ctx, views_format).map_err(Error::Invalid)?;
        self.depth = None;
        self.linear = None;
        self.multisampled = None;
        // SAFETY: the device is idle (waited above): no frame that binds the UI's descriptor set is pending.
        unsafe { self.ui.forget() };
        self.depth = Some(Image::multisampled(
            &self.ctx,
            swapchain.extent(),
            DEPTH_FORMAT,
            self.samples.vk(),
            vk::ImageUsageFlags::DEPTH_STENCIL_ATTACHMENT,
            vk::ImageAspectFlags::DEPTH,
            "window depth",
        )?);
        if views_format == LINEAR_FORMAT {
            let linear = Image::new(
                &self.ctx,
                swapchain.extent(),
                LINEAR_FORMAT,
                vk::ImageUsageFlags::COLOR_ATTACHMENT | vk::ImageUsageFlags::SAMPLED,
                vk::ImageAspectFlags::COLOR,
                "window views (linear)",
            )?;
            // SAFETY: the device is idle (waited above), so no frame that reads the encode pass's set is pending.
            unsafe { self.encode.set_source(&linear) };
            self.linear = Some(linear);
            self.encode.prepare(swapchain.format(), self.dither)?;
        }
        if self.samples.is_multisampled() {
            self.multisampled = Some(Image::multisampled(
                &self.ctx,
                swapchain.extent(),
                views_format,
                self.samples.vk(),
                vk::ImageUsageFlags::COLOR_ATTACHMENT | vk::ImageUsageFlags::TRANSIENT_ATTACHMENT,
                vk::ImageAspectFlags::COLOR,
                "window MSAA colour",
            )?);
        }
        if self.stats.frames > 0 || self.swapchain.is_some() {
            self.stats.rebuilds += 1;
        }
        self.stats.encode = self.views_encode(swapchain.format());
        let before = self.pass.pipeline_count();
        let like = self.settings(Variant::default(), Terms::ALL, InterpSpace::Perspective, swapchain.format());
        self.pass.prepare_all(scene, &like)?;
        self.stats.pipelines_up_front += self.pass.pipeline_count() - before;
        self.swapchain = Some(swapchain);
        self.stale = false;
        Ok(())
    }

    /// Reads what the slot's finished frame left: its timestamps and its captured views.
    fn collect(&mut self, slot: usize) -> Result<()> {
        // A no-op when draw() waited already; it makes the reads below sound whoever calls this.
        self.frames[slot].commands.wait()?;
        self.times.read(slot, &mut self.stats)?;
        if let Some((buffer, generation, extent, format)) = self.frames[slot].capture.take() {
            // SAFETY: the slot's commands were waited for at the top of this function.
            self.captured = Some((unsafe { read_pixels(&buffer, extent, format) }?, generation));
        }
        Ok(())
    }

    /// Draws one frame of `scene`.
    pub fn draw(&mut self, scene: &Scene, request: &FrameRequest<'_>) -> Result<Drawn> {
        if self.wanted.width == 0 || self.wanted.height == 0 {
            return Ok(Drawn::Minimised);
        }
        if self.stale || self.swapchain.is_none() {
            self.rebuild(scene)?;
        }
        let slot = self.current;
        self.frames[slot].commands.wait()?;
        self.collect(slot)?;
        let swapchain = self.swapchain.as_ref().expect("rebuilt above");
        let (format, extent) = (swapchain.format(), swapchain.extent());
        self.ui.prepare(request.ui.is_some(), format, &mut self.stats)?;
        let swapchain = self.swapchain.as_ref().expect("rebuilt above");
        let (index, suboptimal) = match swapchain.acquire(&self.acquired[slot])? {
            Acquired::Image { index, suboptimal } => (index, suboptimal),
            Acquired::OutOfDate => {
                self.rebuild(scene)?;
                return Ok(Drawn::Rebuilt);
            }
        };

        let (w, h) = (request.views_area[0].clamp(1, extent.width), request.views_area[1].clamp(1, extent.height));
        let rects = request.layout.viewports(w, h);
        let aspect = rects[0][2] as f32 / rects[0][3] as f32;
        // SAFETY: the slot's last submission was waited for at the top of this function.
        unsafe { self.gpu.write_frame(slot, scene, aspect) }?;
        let before = self.pass.pipeline_count();
        let draws: Vec<(DrawSettings, vk::Rect2D)> = request
            .views
            .iter()
            .zip(&rects)
            .map(|(view, rect)| {
                let area = vk::Rect2D {
                    offset: vk::Offset2D { x: rect[0] as i32, y: rect[1] as i32 },
                    extent: vk::Extent2D { width: rect[2], height: rect[3] },
                };
                (self.settings(view.variant, view.terms, request.space, format), area)
            })
            .collect();
        for (settings, _) in &draws {
            self.pass.prepare(scene, settings)?;
        }
        let baseline = match (&mut self.baseline, draws.first(), request.baseline) {
            (Some(gpu), Some((settings, area)), Some(baseline)) => {
                // SAFETY: the slot's last submission was waited for at the top of this function.
                unsafe { gpu.write_frame(slot, baseline, aspect) }?;
                self.pass.prepare(baseline, settings)?;
                Some((*settings, *area))
            }
            _ => None,
        };
        self.stats.pipelines_on_demand += self.pass.pipeline_count() - before;
        let swapchain = self.swapchain.as_ref().expect("rebuilt above");
        if request.screenshot.is_some() && !swapchain.copyable() {
            return Err(Error::Invalid("this surface's images cannot be copied, so no screenshot can be taken".into()));
        }
        let pixels_buffer = |name: &str| {
            Buffer::new(
                &self.ctx,
                u64::from(extent.width) * u64::from(extent.height) * 4,
                vk::BufferUsageFlags::TRANSFER_DST,
                MemoryLocation::GpuToCpu,
                name,
            )
        };
        let readback = request.screenshot.map(|_| pixels_buffer("screenshot readback")).transpose()?;
        let capture = match request.capture {
            Some(generation) if swapchain.copyable() => Some((pixels_buffer("views for measuring")?, generation)),
            _ => None,
        };
        let steps = FrameSteps {
            slot,
            index,
            draws: &draws,
            baseline,
            readback: readback.as_ref(),
            capture: capture.as_ref().map(|(buffer, _)| buffer),
        };
        self.record_frame(scene, request, &steps)?;
        let swapchain = self.swapchain.as_ref().expect("rebuilt above");
        self.frames[slot].capture = capture.map(|(buffer, generation)| (buffer, generation, extent, format));
        let rebuild = swapchain.present(index)? || suboptimal;
        self.stats.frames += 1;
        self.current = (slot + 1) % FRAMES_IN_FLIGHT;
        if let (Some(path), Some(buffer)) = (request.screenshot, readback) {
            // Waiting makes the copy visible to the host.
            self.frames[slot].commands.wait()?;
            // SAFETY: waited for just above.
            let image = unsafe { read_pixels(&buffer, extent, format) }?;
            image.write_png(path).map_err(|e| Error::Invalid(format!("{e:#}")))?;
        }
        if rebuild {
            self.stale = true;
        }
        Ok(Drawn::Frame)
    }

    /// Records the frame's steps into slot `steps.slot`'s command buffer, in the order they must run, and
    /// submits it: the error maps' uploads, the views' scope (the baseline drawn, timed and wiped, then each
    /// view, each timed), the encode pass, the copy of the views for measuring, the UI (drawn again where it
    /// changed, then composited), and the finish that leaves the swapchain image ready to present (copied for
    /// a screenshot first). Each image transition is checked against the step before it (`Recording::transition`).
    fn record_frame(&mut self, scene: &Scene, request: &FrameRequest<'_>, steps: &FrameSteps<'_>) -> Result<()> {
        let (slot, index) = (steps.slot, steps.index);
        let ctx = self.ctx.clone();
        let swapchain = self.swapchain.as_ref().expect("rebuilt before the frame");
        let (format, extent) = (swapchain.format(), swapchain.extent());
        let swapchain_copy_target = swapchain.writable();
        let depth = self.depth.as_ref().expect("made with the swapchain");
        // What the encode pass, the copies, the overlay and presentation use: the swapchain image.
        let views_encode = self.views_encode(format);
        let attachments = Attachments::new(swapchain.image(index), depth.target(), None, views_encode);
        // What the views draw into: the float image (encoded after), or the swapchain image itself (resolved
        // into from a multisampled image under the driver's encode).
        let multisampled = self.multisampled.as_ref().map(Image::target);
        let views = match self.linear.as_ref() {
            Some(linear) => attachments.with_color(linear.target(), multisampled, Encode::Exact),
            None => attachments.with_color(swapchain.image(index), multisampled, views_encode),
        };
        let mut rec = self.frames[slot].commands.begin()?;
        self.ui.record_uploads(&mut rec);
        self.times.begin(&mut rec, slot);
        let frame = crate::gpu::render::Frame {
            pass: &self.pass,
            scene,
            gpu: &self.gpu,
            slot,
            attachments: &views,
            clear: scene.background.extend(1.0).to_array(),
            readback: steps.readback,
            final_layout: vk::ImageLayout::PRESENT_SRC_KHR,
        };
        let scope = frame.begin(&ctx, &mut rec);
        self.times.mark(scope.recording(), slot);
        if let (Some((settings, area)), Some(gpu), Some(b)) = (steps.baseline, self.baseline.as_ref(), request.baseline)
        {
            self.pass.record(&scope, b, gpu, slot, &settings, area);
        }
        self.times.mark(scope.recording(), slot);
        if let Some((_, area)) = steps.baseline {
            scope::clear_area(&ctx, &scope, views.store(), scene.background.extend(1.0).to_array(), area);
        }
        self.times.mark(scope.recording(), slot);
        for (k, (settings, area)) in steps.draws.iter().enumerate() {
            // A view showing another's error map is painted by the UI; its own render is not drawn.
            if request.views[k].shows == Shows::Image {
                frame.view(&scope, settings, *area);
            }
            self.times.mark(scope.recording(), slot);
        }
        self.times.skip_views(scope.recording(), slot, steps.draws.len());
        scope::end_rendering(scope);
        if let Some(linear) = self.linear.as_ref() {
            self.encode.record(&mut rec, linear, &attachments, self.dither);
        }
        if let Some(buffer) = steps.capture {
            scope::copy_between(&ctx, &mut rec, &attachments, buffer);
        }
        self.times.mark(&rec, slot);
        if let Some(ui) = request.ui {
            let image = (extent, format, swapchain_copy_target);
            self.ui.record(&mut rec, ui, &attachments, image, &mut self.stats)?;
        }
        let drew = Drew { views: steps.draws.len(), baseline: steps.baseline.is_some(), ui: request.ui.is_some() };
        self.times.end(&rec, slot, drew);
        scope::finish(&ctx, &mut rec, &attachments, steps.readback, vk::ImageLayout::PRESENT_SRC_KHR);
        let finished = &swapchain.render_finished()[index as usize];
        // The fence is re-armed only in this submit: a failure anywhere above (acquire, uniform writes, pipeline
        // builds, the screenshot buffer) leaves nothing pending, so the next draw() does not wait for ever.
        let wait = [(&self.acquired[slot], vk::PipelineStageFlags::COLOR_ATTACHMENT_OUTPUT)];
        rec.end()?.submit_with(&wait, Some(finished))?;
        Ok(())
    }
}

/// What one frame's recording draws, besides the scene and the request: its slot, its swapchain image, the
/// views' settings and areas, live planning's baseline, and where the screenshot and the measured views go.
struct FrameSteps<'a> {
    slot: usize,
    index: u32,
    draws: &'a [(DrawSettings, vk::Rect2D)],
    baseline: Option<(DrawSettings, vk::Rect2D)>,
    readback: Option<&'a Buffer>,
    capture: Option<&'a Buffer>,
}

/// The RGBA8 image in a finished readback of a swapchain image.
///
/// # Safety
/// The submission that copied into `buffer` was waited for.
unsafe fn read_pixels(buffer: &Buffer, extent: vk::Extent2D, format: vk::Format) -> Result<Rgba8Image> {
    // SAFETY: the caller waited for the copy.
    let mut pixels = unsafe { buffer.mapped() }?.to_vec();
    if matches!(format, vk::Format::B8G8R8A8_SRGB | vk::Format::B8G8R8A8_UNORM) {
        pixels.chunks_exact_mut(4).for_each(|p| p.swap(0, 2));
    }
    Ok(Rgba8Image { width: extent.width, height: extent.height, pixels })
}

impl Drop for WindowRenderer {
    fn drop(&mut self) {
        self.ctx.wait_idle();
        // The semaphores, command buffers, images and the UI go with the fields, the device idle.
    }
}
