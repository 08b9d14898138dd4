//! The headless renderer: draws a scene into an offscreen target, copies it to a host-visible buffer, waits on
//! a fence and hands back the pixels. `shadelab render`, the tests, `chart`, `auto`, `stability` and `gallery` use
//! it; the benchmark's runner and the window record the same [`Frame`] with their own targets.

use std::sync::Arc;

use ash::vk;

use super::target::{LINEAR_FORMAT, Offscreen, srgb8_format};
use crate::gpu::render::{DrawSettings, ForwardPass, Frame, GpuScene};
use crate::gpu::vk::{Commands, Context, Error, Result};
use crate::model::Samples;
use crate::model::image::{FloatImage, Rgba8Image};
use crate::model::scene::Scene;
use crate::model::shading::{Build, Encode, InterpSpace, Output, Terms, Variant};

/// What to render.
#[derive(Debug, Clone, Copy)]
pub struct RenderRequest {
    /// Interpolation × reflection for objects without their own.
    pub variant: Variant,
    /// Which terms of the equation.
    pub terms: Terms,
    /// Shaded colour or an AOV.
    pub output: Output,
    /// Image width.
    pub width: u32,
    /// Image height.
    pub height: u32,
    /// How the pipelines pick the variant ([`Build::Spec`] unless comparing build ways).
    pub build: Build,
    /// Samples per pixel (MSAA, resolved by averaging).
    pub samples: Samples,
    /// Where varyings are interpolated linearly (perspective-correct unless showing the lecture's scanline form).
    pub space: InterpSpace,
    /// Who makes an 8-bit image's codes ([`HeadlessRenderer::render_srgb8`]): exactly (the default) or the
    /// driver's sRGB attachment; a float image is linear either way.
    pub encode: Encode,
}

impl RenderRequest {
    /// The full equation, shaded, at `width` × `height`, one sample per pixel.
    pub fn new(variant: Variant, width: u32, height: u32) -> Self {
        Self {
            variant,
            terms: Terms::ALL,
            output: Output::Shade,
            width,
            height,
            build: Build::Spec,
            samples: Samples::ONE,
            space: InterpSpace::Perspective,
            encode: Encode::Exact,
        }
    }
}

/// A scene on the GPU with everything needed to render it offscreen.
pub struct HeadlessRenderer {
    target: Option<Offscreen>,
    gpu: GpuScene,
    pass: ForwardPass,
    commands: Commands,
    scene: Scene,
    ctx: Arc<Context>,
}

impl HeadlessRenderer {
    /// Uploads `scene` and prepares the forward pass.
    pub fn new(ctx: &Arc<Context>, scene: Scene) -> Result<Self> {
        let pass = ForwardPass::new(ctx)?;
        let gpu = GpuScene::new(ctx, pass.set_layouts(), &scene, 1)?;
        let commands = Commands::new(ctx, "headless commands")?;
        Ok(Self { target: None, gpu, pass, commands, scene, ctx: ctx.clone() })
    }

    /// Renders `scene` from now on, keeping the pipelines built so far (they depend on the light count and kinds,
    /// not on the scene's data): for sweeps over many scenes.
    pub fn replace_scene(&mut self, scene: Scene) -> Result<()> {
        self.gpu = GpuScene::new(&self.ctx, self.pass.set_layouts(), &scene, 1)?;
        self.scene = scene;
        Ok(())
    }

    /// The scene being rendered.
    pub fn scene(&self) -> &Scene {
        &self.scene
    }

    /// The forward pass (pipeline count and creation time).
    pub fn pass(&self) -> &ForwardPass {
        &self.pass
    }

    /// Makes flat interpolation take `path` ([`ForwardPass::set_flat_path`]).
    pub fn set_flat_path(&mut self, path: crate::gpu::render::FlatPath) -> Result<()> {
        self.pass.set_flat_path(path)
    }

    /// Renders into an RGBA32F target and returns linear floats.
    pub fn render_float(&mut self, request: &RenderRequest) -> Result<FloatImage> {
        let bytes = self.render(request, LINEAR_FORMAT)?;
        let pixels = bytes.chunks_exact(16).map(bytemuck::pod_read_unaligned::<[f32; 4]>).collect();
        Ok(FloatImage { width: request.width, height: request.height, pixels })
    }

    /// Renders an 8-bit sRGB image. Under [`Encode::Exact`] it is the exactly rounded encoding of the float image
    /// [`Self::render_float`] returns ([`FloatImage::to_srgb8`]), the same on every driver: at one sample the
    /// pass's last step writes the codes into an 8-bit target (a quarter of the memory traffic and readback);
    /// multisampled, the resolved floats are encoded here. Under [`Encode::Driver`] the pass writes linear
    /// colour into an sRGB target and the driver's encoder makes the codes (resolving first, multisampled).
    pub fn render_srgb8(&mut self, request: &RenderRequest) -> Result<Rgba8Image> {
        let format = srgb8_format(request.samples, request.encode);
        if format == LINEAR_FORMAT {
            return Ok(self.render_float(request)?.to_srgb8());
        }
        let pixels = self.render(request, format)?.to_vec();
        Ok(Rgba8Image { width: request.width, height: request.height, pixels })
    }

    fn render(&mut self, request: &RenderRequest, format: vk::Format) -> Result<&[u8]> {
        let extent = vk::Extent2D { width: request.width, height: request.height };
        let reuse = self
            .target
            .as_ref()
            .is_some_and(|t| t.samples == request.samples && t.format == format && t.extent() == extent);
        if !reuse {
            self.target = None;
            self.target = Some(Offscreen::new(&self.ctx, request.width, request.height, request.samples, format)?);
        }
        let settings = DrawSettings {
            variant: request.variant,
            output: request.output,
            terms: request.terms,
            color_format: format,
            encode: if format == LINEAR_FORMAT { Encode::Exact } else { request.encode },
            build: request.build,
            samples: request.samples,
            space: request.space,
        };
        self.pass.prepare(&self.scene, &settings)?;
        let aspect = request.width as f32 / request.height as f32;
        self.commands.wait()?;
        // SAFETY: slot 0's only submissions are this renderer's, all waited for (just above).
        unsafe { self.gpu.write_frame(0, &self.scene, aspect) }?;
        let clear =
            if request.output == Output::Shade { self.scene.background.extend(1.0).to_array() } else { [0.0; 4] };
        self.record(&settings, clear)?;
        self.commands.wait()?;
        let target = self.target.as_ref().ok_or_else(|| Error::Invalid("no target".into()))?;
        // SAFETY: the submission that wrote the readback buffer was waited for above.
        let bytes = unsafe { target.readback.mapped() }?;
        let len = bytes.len().min(target.readback_len());
        Ok(&bytes[..len])
    }

    /// Records the frame into `target` and submits it (the caller waits).
    fn record(&mut self, settings: &DrawSettings, clear: [f32; 4]) -> Result<()> {
        let target = self.target.as_ref().ok_or_else(|| Error::Invalid("no target".into()))?;
        let extent = target.extent();
        let attachments = target.attachments();
        let frame = Frame {
            pass: &self.pass,
            scene: &self.scene,
            gpu: &self.gpu,
            slot: 0,
            attachments: &attachments,
            clear,
            readback: Some(&target.readback),
            final_layout: vk::ImageLayout::TRANSFER_SRC_OPTIMAL,
        };
        let mut rec = self.commands.begin()?;
        frame.record(&self.ctx, &mut rec, &[(*settings, vk::Rect2D { offset: vk::Offset2D::default(), extent })]);
        rec.end()?.submit()
    }
}
