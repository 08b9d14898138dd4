//! Picking what a pixel shows: the view is drawn again with the position AOV (object index + 1 in alpha) into a
//! 1 × 1 target, its viewport shifted so that target is the clicked pixel and its scissor that one pixel — the
//! tessellated geometry the window shows, not the exact surfaces, so a click picks what is under the cursor.

use std::sync::Arc;

use ash::vk;
use gpu_allocator::MemoryLocation;

use crate::gpu::render::scope::{self, Attachments};
use crate::gpu::render::{DEPTH_FORMAT, DrawSettings, ForwardPass, Frame, GpuScene};
use crate::gpu::vk::{Buffer, Commands, Context, Image, Result};
use crate::model::scene::Scene;
use crate::model::shading::{InterpSpace, Output, Terms, Variant};

/// The AOV target's format: exact floats, so the index survives.
const FORMAT: vk::Format = crate::gpu::capture::LINEAR_FORMAT;

/// One pixel's worth of target, readback and commands, made at the first pick.
pub struct Picker {
    color: Image,
    depth: Image,
    readback: Buffer,
    commands: Commands,
}

/// Where to pick: a view's rectangle and settings, and the window pixel.
pub struct PickAt {
    /// The view's rectangle (x, y, width, height) in window pixels.
    pub view: [u32; 4],
    /// The camera's aspect (width ÷ height of the views).
    pub aspect: f32,
    /// The view's variant (its interpolation decides flat shading's geometry shader, not the position).
    pub variant: Variant,
    /// Where the view interpolates.
    pub space: InterpSpace,
    /// The window pixel.
    pub pixel: [u32; 2],
}

impl Picker {
    /// The target and commands.
    pub fn new(ctx: &Arc<Context>) -> Result<Self> {
        let one = vk::Extent2D { width: 1, height: 1 };
        let usage = vk::ImageUsageFlags::COLOR_ATTACHMENT | vk::ImageUsageFlags::TRANSFER_SRC;
        Ok(Self {
            color: Image::new(ctx, one, FORMAT, usage, vk::ImageAspectFlags::COLOR, "pick colour")?,
            depth: Image::new(
                ctx,
                one,
                DEPTH_FORMAT,
                vk::ImageUsageFlags::DEPTH_STENCIL_ATTACHMENT,
                vk::ImageAspectFlags::DEPTH,
                "pick depth",
            )?,
            readback: Buffer::new(
                ctx,
                16,
                vk::BufferUsageFlags::TRANSFER_DST,
                MemoryLocation::GpuToCpu,
                "pick readback",
            )?,
            commands: Commands::new(ctx, "pick commands")?,
        })
    }

    /// The object the pixel shows (`None`: background).
    ///
    /// # Safety
    /// No submission that reads `gpu`'s uniform slot 0 may be pending: this writes it.
    pub unsafe fn pick(
        &mut self,
        ctx: &Arc<Context>,
        pass: &mut ForwardPass,
        gpu: &mut GpuScene,
        scene: &Scene,
        at: &PickAt,
    ) -> Result<Option<usize>> {
        let settings = DrawSettings {
            output: Output::Position,
            space: at.space,
            ..DrawSettings::shade(at.variant, Terms::ALL, FORMAT)
        };
        pass.prepare(scene, &settings)?;
        // SAFETY: no submission reading slot 0 is pending (this function's contract).
        unsafe { gpu.write_frame(0, scene, at.aspect) }?;
        let one = vk::Extent2D { width: 1, height: 1 };
        let attachments =
            Attachments::new(self.color.target(), self.depth.target(), None, crate::model::shading::Encode::Exact);
        let frame = Frame {
            pass,
            scene,
            gpu,
            slot: 0,
            attachments: &attachments,
            clear: [0.0; 4],
            readback: Some(&self.readback),
            final_layout: vk::ImageLayout::TRANSFER_SRC_OPTIMAL,
        };
        let [x, y, w, h] = at.view;
        // The view's viewport moved so that the clicked pixel lands on the target's only pixel.
        let viewport = vk::Rect2D {
            offset: vk::Offset2D { x: x as i32 - at.pixel[0] as i32, y: y as i32 - at.pixel[1] as i32 },
            extent: vk::Extent2D { width: w, height: h },
        };
        let mut rec = self.commands.begin()?;
        let scope = frame.begin(ctx, &mut rec);
        pass.record_clipped(
            &scope,
            scene,
            gpu,
            0,
            &settings,
            viewport,
            vk::Rect2D { offset: vk::Offset2D::default(), extent: one },
        );
        scope::end(ctx, scope, &attachments, Some(&self.readback), vk::ImageLayout::TRANSFER_SRC_OPTIMAL);
        rec.end()?.submit()?;
        self.commands.wait()?;
        // SAFETY: the submission that wrote the readback buffer was waited for above.
        let texel: [f32; 4] = bytemuck::pod_read_unaligned(&unsafe { self.readback.mapped() }?[..16]);
        let id = texel[3].round();
        Ok((id >= 1.0).then(|| id as usize - 1).filter(|&i| i < scene.objects.len()))
    }
}
