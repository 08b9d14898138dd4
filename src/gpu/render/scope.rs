//! The recording around a forward pass that the offscreen and the window paths share: layout transitions into
//! the attachment layouts, `vkCmdBeginRendering` with cleared colour and depth (with MSAA, the pass draws into a
//! multisampled colour image that the end of rendering resolves into the single-sample one), and after the
//! pass an optional copy of the colour image into a host-visible buffer, leaving the image in the layout its
//! consumer wants.

use ash::vk;

use crate::gpu::vk::{Buffer, Context, ImageRef, Recording, subresource_range, texel_bytes};
use crate::model::shading::{Encode, Store};

/// The images one pass draws into, borrowed from their owners for as long as the recording's inputs live.
#[derive(Debug, Clone, Copy)]
pub struct Attachments<'a> {
    color: ImageRef<'a>,
    depth: ImageRef<'a>,
    multisampled: Option<ImageRef<'a>>,
    encode: Encode,
}

impl<'a> Attachments<'a> {
    /// `color` (single-sample: the result lands there, read back or presented), `depth` with the pass's sample
    /// count, and with MSAA the `multisampled` colour image drawn into and resolved (averaged) into `color`;
    /// `encode` says who makes an 8-bit colour image's codes (so what its clear writes, [`Self::store`]).
    ///
    /// # Panics
    /// When the images differ in size: a pass draws into one area.
    pub fn new(color: ImageRef<'a>, depth: ImageRef<'a>, multisampled: Option<ImageRef<'a>>, encode: Encode) -> Self {
        let extent = color.extent();
        assert!(
            depth.extent() == extent && multisampled.is_none_or(|m| m.extent() == extent),
            "attachments of one pass differ in size"
        );
        Self { color, depth, multisampled, encode }
    }

    /// The same depth image with another colour image (and multisampled one) encoded by `encode`: what the
    /// window's views draw into before the encode pass writes the swapchain image.
    pub fn with_color(self, color: ImageRef<'a>, multisampled: Option<ImageRef<'a>>, encode: Encode) -> Self {
        Self::new(color, self.depth, multisampled, encode)
    }

    /// Who makes the colour image's codes; the draws into it are keyed on the same ([`super::DrawSettings`]).
    pub fn encode(&self) -> Encode {
        self.encode
    }

    /// How the colour image stores what is written into it, and so what a clear writes.
    pub fn store(&self) -> Store {
        Store::for_target(self.format(), self.encode)
    }

    /// The single-sample colour image.
    pub fn color(&self) -> ImageRef<'a> {
        self.color
    }

    /// Their size.
    pub fn extent(&self) -> vk::Extent2D {
        self.color.extent()
    }

    /// The colour format.
    pub fn format(&self) -> vk::Format {
        self.color.format()
    }
}

/// Proof that a rendering scope is open: made by [`begin`] and [`begin_overlay`], closed by [`end_rendering`]
/// (or [`end`]), or by dropping it. Draws take it. It holds the recording exclusively, so what must happen
/// outside a scope — the barriers, copies and query resets that take `&mut Recording` — cannot be recorded
/// while it is open; what may happen on either side (timestamps, query begin and end) takes the `&Recording`
/// it lends.
///
/// ```no_run
/// # use shadelab::gpu::render::scope::{self, Attachments};
/// # fn f(ctx: &shadelab::gpu::vk::Context, rec: &mut shadelab::gpu::vk::Recording<'_>, a: &Attachments, b: &shadelab::gpu::vk::Buffer) {
/// let open = scope::begin(ctx, rec, a, [0.0; 4]);
/// // … draws take `&open` …
/// scope::end_rendering(open);
/// scope::copy_between(ctx, rec, a, b);
/// # }
/// ```
/// A copy while the scope is open does not compile:
/// ```compile_fail
/// # use shadelab::gpu::render::scope::{self, Attachments};
/// # fn f(ctx: &shadelab::gpu::vk::Context, rec: &mut shadelab::gpu::vk::Recording<'_>, a: &Attachments, b: &shadelab::gpu::vk::Buffer) {
/// let open = scope::begin(ctx, rec, a, [0.0; 4]);
/// scope::copy_between(ctx, rec, a, b);
/// scope::end_rendering(open);
/// # }
/// ```
/// nor does a query reset through the recording it lends:
/// ```compile_fail
/// # use shadelab::gpu::render::scope::{self, Attachments};
/// # fn f(ctx: &shadelab::gpu::vk::Context, rec: &mut shadelab::gpu::vk::Recording<'_>, a: &Attachments, t: &mut shadelab::gpu::vk::TimestampPool) {
/// let open = scope::begin(ctx, rec, a, [0.0; 4]);
/// t.begin(open.recording(), 0);
/// # }
/// ```
/// A scope dropped open is ended then, so the recording it hands back is outside a scope again.
#[must_use = "a scope's draws take it; it ends rendering when dropped, so keep it until the last draw"]
pub struct Scope<'s, 'r> {
    /// The recording, until the scope is ended (by `end_rendering` or Drop).
    rec: Option<&'s mut Recording<'r>>,
}

impl<'s, 'r> Scope<'s, 'r> {
    fn open(rec: &'s mut Recording<'r>) -> Self {
        Self { rec: Some(rec) }
    }

    fn rec(&self) -> &Recording<'r> {
        self.rec.as_deref().expect("a scope holds its recording until it is ended")
    }

    /// The command buffer, for `vkCmd*` calls valid inside a rendering scope.
    pub fn raw(&self) -> vk::CommandBuffer {
        self.rec().raw()
    }

    /// The recording, for commands valid inside a scope as well as outside (timestamps, query begin and end).
    pub fn recording(&self) -> &Recording<'r> {
        self.rec()
    }

    /// Ends rendering and hands the recording back.
    fn close(&mut self) -> Option<&'s mut Recording<'r>> {
        let rec = self.rec.take()?;
        // SAFETY: the scope was open (it held the recording), so cmd is recording inside a rendering scope,
        // which this closes.
        unsafe { rec.context().cmd_end_rendering(rec.raw()) };
        Some(rec)
    }
}

impl Drop for Scope<'_, '_> {
    fn drop(&mut self) {
        self.close();
    }
}

const COLOR: vk::ImageAspectFlags = vk::ImageAspectFlags::COLOR;

/// `rec.transition` of the whole single-level `aspect` of `image`.
fn transition(
    rec: &mut Recording<'_>,
    image: vk::Image,
    aspect: vk::ImageAspectFlags,
    (from, to): (vk::ImageLayout, vk::ImageLayout),
    step: &str,
) -> vk::ImageMemoryBarrier2<'static> {
    rec.transition(image, subresource_range(aspect), from, to, step)
}

/// Transitions both images (discarding their contents) and begins rendering with `clear` colour and depth 1.
/// The source stages order this after any earlier submission's use of the same images (drawn into, copied, or
/// read by the window's encode pass).
pub fn begin<'s, 'r>(ctx: &Context, rec: &'s mut Recording<'r>, a: &Attachments, clear: [f32; 4]) -> Scope<'s, 'r> {
    let clear = a.store().clear(clear);
    let cmd = rec.raw();
    let to_color = (vk::ImageLayout::UNDEFINED, vk::ImageLayout::COLOR_ATTACHMENT_OPTIMAL);
    let color_barrier = |rec: &mut Recording<'_>, image| {
        transition(rec, image, COLOR, to_color, "the pass's colour attachment")
            .src_stage_mask(
                vk::PipelineStageFlags2::COLOR_ATTACHMENT_OUTPUT
                    | vk::PipelineStageFlags2::COPY
                    | vk::PipelineStageFlags2::FRAGMENT_SHADER,
            )
            .dst_stage_mask(vk::PipelineStageFlags2::COLOR_ATTACHMENT_OUTPUT)
            .dst_access_mask(vk::AccessFlags2::COLOR_ATTACHMENT_WRITE)
    };
    let to_depth = (vk::ImageLayout::UNDEFINED, vk::ImageLayout::DEPTH_ATTACHMENT_OPTIMAL);
    let mut to_attachment = vec![
        color_barrier(rec, a.color.raw()),
        transition(rec, a.depth.raw(), vk::ImageAspectFlags::DEPTH, to_depth, "the pass's depth attachment")
            .src_stage_mask(vk::PipelineStageFlags2::LATE_FRAGMENT_TESTS)
            .src_access_mask(vk::AccessFlags2::DEPTH_STENCIL_ATTACHMENT_WRITE)
            .dst_stage_mask(
                vk::PipelineStageFlags2::EARLY_FRAGMENT_TESTS | vk::PipelineStageFlags2::LATE_FRAGMENT_TESTS,
            )
            .dst_access_mask(
                vk::AccessFlags2::DEPTH_STENCIL_ATTACHMENT_WRITE | vk::AccessFlags2::DEPTH_STENCIL_ATTACHMENT_READ,
            ),
    ];
    let color = vk::RenderingAttachmentInfo::default()
        .image_layout(vk::ImageLayout::COLOR_ATTACHMENT_OPTIMAL)
        .load_op(vk::AttachmentLoadOp::CLEAR)
        .clear_value(vk::ClearValue { color: vk::ClearColorValue { float32: clear } });
    let color = match a.multisampled {
        // The samples are only needed until the resolve at the end of rendering.
        Some(samples) => {
            to_attachment.push(color_barrier(rec, samples.raw()));
            color
                .image_view(samples.view())
                .store_op(vk::AttachmentStoreOp::DONT_CARE)
                .resolve_mode(vk::ResolveModeFlags::AVERAGE)
                .resolve_image_view(a.color.view())
                .resolve_image_layout(vk::ImageLayout::COLOR_ATTACHMENT_OPTIMAL)
        }
        None => color.image_view(a.color.view()).store_op(vk::AttachmentStoreOp::STORE),
    };
    let color_attachment = [color];
    let depth_attachment = vk::RenderingAttachmentInfo::default()
        .image_view(a.depth.view())
        .image_layout(vk::ImageLayout::DEPTH_ATTACHMENT_OPTIMAL)
        .load_op(vk::AttachmentLoadOp::CLEAR)
        .store_op(vk::AttachmentStoreOp::DONT_CARE)
        .clear_value(vk::ClearValue { depth_stencil: vk::ClearDepthStencilValue { depth: 1.0, stencil: 0 } });
    let rendering = vk::RenderingInfo::default()
        .render_area(vk::Rect2D { offset: vk::Offset2D::default(), extent: a.extent() })
        .layer_count(1)
        .color_attachments(&color_attachment)
        .depth_attachment(&depth_attachment);
    // SAFETY: cmd is recording outside a rendering scope (`rec` is not lent to a Scope); the images' destruction
    // waits for the submission.
    unsafe {
        ctx.cmd_pipeline_barrier2(cmd, &vk::DependencyInfo::default().image_memory_barriers(&to_attachment));
        ctx.cmd_begin_rendering(cmd, &rendering);
    }
    Scope::open(rec)
}

/// Clears `area` of the colour attachment (storing as `store` says) to `clear` and of the depth attachment to 1,
/// inside the scope: a view drawn there for timing only is wiped before the view that is shown.
pub fn clear_area(ctx: &Context, scope: &Scope<'_, '_>, store: Store, clear: [f32; 4], area: vk::Rect2D) {
    let clear = store.clear(clear);
    let attachments = [
        vk::ClearAttachment {
            aspect_mask: vk::ImageAspectFlags::COLOR,
            color_attachment: 0,
            clear_value: vk::ClearValue { color: vk::ClearColorValue { float32: clear } },
        },
        vk::ClearAttachment {
            aspect_mask: vk::ImageAspectFlags::DEPTH,
            color_attachment: 0,
            clear_value: vk::ClearValue { depth_stencil: vk::ClearDepthStencilValue { depth: 1.0, stencil: 0 } },
        },
    ];
    let rects = [vk::ClearRect { rect: area, base_array_layer: 0, layer_count: 1 }];
    // SAFETY: the scope proves cmd is recording inside a rendering scope with a colour attachment 0 and depth.
    unsafe { ctx.device().cmd_clear_attachments(scope.raw(), &attachments, &rects) };
}

/// Ends rendering; copies the colour image into `readback` when given (tightly packed rows), and leaves the
/// image in `final_layout` (TRANSFER_SRC_OPTIMAL for offscreen targets, PRESENT_SRC_KHR for a swapchain).
pub fn end(
    ctx: &Context,
    scope: Scope<'_, '_>,
    a: &Attachments,
    readback: Option<&Buffer>,
    final_layout: vk::ImageLayout,
) {
    let rec = end_rendering(scope);
    finish(ctx, rec, a, readback, final_layout);
}

/// Ends the rendering scope `begin` (or `begin_overlay`) opened and hands the recording back; the colour image
/// stays an attachment.
pub fn end_rendering<'s, 'r>(mut scope: Scope<'s, 'r>) -> &'s mut Recording<'r> {
    scope.close().expect("a scope holds its recording until it is ended")
}

/// Copies the (single-sample, resolved) colour image into `buffer` between two rendering scopes and returns it
/// to COLOR_ATTACHMENT_OPTIMAL for the next scope: what the views drew, before an overlay is drawn over them.
pub fn copy_between(ctx: &Context, rec: &mut Recording<'_>, a: &Attachments, buffer: &Buffer) {
    let cmd = rec.raw();
    let (attachment, source) = (vk::ImageLayout::COLOR_ATTACHMENT_OPTIMAL, vk::ImageLayout::TRANSFER_SRC_OPTIMAL);
    let step = "the copy of the views between scopes";
    let to_copy = [transition(rec, a.color.raw(), COLOR, (attachment, source), step)
        .src_stage_mask(vk::PipelineStageFlags2::COLOR_ATTACHMENT_OUTPUT)
        .src_access_mask(vk::AccessFlags2::COLOR_ATTACHMENT_WRITE)
        .dst_stage_mask(vk::PipelineStageFlags2::COPY)
        .dst_access_mask(vk::AccessFlags2::TRANSFER_READ)];
    // SAFETY: cmd is recording outside a rendering scope; the image's destruction waits for the submission.
    unsafe { ctx.cmd_pipeline_barrier2(cmd, &vk::DependencyInfo::default().image_memory_barriers(&to_copy)) };
    copy_image(ctx, rec, a, buffer);
    let back = [transition(rec, a.color.raw(), COLOR, (source, attachment), step)
        .src_stage_mask(vk::PipelineStageFlags2::COPY)
        .src_access_mask(vk::AccessFlags2::NONE)
        .dst_stage_mask(vk::PipelineStageFlags2::COLOR_ATTACHMENT_OUTPUT)
        .dst_access_mask(vk::AccessFlags2::COLOR_ATTACHMENT_READ | vk::AccessFlags2::COLOR_ATTACHMENT_WRITE)];
    let to_host = [to_host(buffer)];
    let dependency = vk::DependencyInfo::default().buffer_memory_barriers(&to_host).image_memory_barriers(&back);
    // SAFETY: as above; the buffer's destruction waits for the submission too.
    unsafe { ctx.cmd_pipeline_barrier2(cmd, &dependency) };
}

/// Begins a rendering scope that draws over the single-sample colour image as it is (load, store; no depth)
/// within `area` (inside the image; loads and stores touch no pixel outside it): the window's UI overlay, after
/// the views.
pub fn begin_overlay<'s, 'r>(
    ctx: &Context,
    rec: &'s mut Recording<'r>,
    a: &Attachments,
    area: vk::Rect2D,
) -> Scope<'s, 'r> {
    let cmd = rec.raw();
    let attachment = vk::ImageLayout::COLOR_ATTACHMENT_OPTIMAL;
    let after_views = [transition(rec, a.color.raw(), COLOR, (attachment, attachment), "the overlay's scope")
        .src_stage_mask(vk::PipelineStageFlags2::COLOR_ATTACHMENT_OUTPUT)
        .src_access_mask(vk::AccessFlags2::COLOR_ATTACHMENT_WRITE)
        .dst_stage_mask(vk::PipelineStageFlags2::COLOR_ATTACHMENT_OUTPUT)
        .dst_access_mask(vk::AccessFlags2::COLOR_ATTACHMENT_READ | vk::AccessFlags2::COLOR_ATTACHMENT_WRITE)];
    let color = [vk::RenderingAttachmentInfo::default()
        .image_view(a.color.view())
        .image_layout(vk::ImageLayout::COLOR_ATTACHMENT_OPTIMAL)
        .load_op(vk::AttachmentLoadOp::LOAD)
        .store_op(vk::AttachmentStoreOp::STORE)];
    let rendering = vk::RenderingInfo::default().render_area(area).layer_count(1).color_attachments(&color);
    // SAFETY: cmd is recording outside a rendering scope (`rec` is not lent to a Scope); the image's destruction
    // waits for the submission.
    unsafe {
        ctx.cmd_pipeline_barrier2(cmd, &vk::DependencyInfo::default().image_memory_barriers(&after_views));
        ctx.cmd_begin_rendering(cmd, &rendering);
    }
    Scope::open(rec)
}

/// Records the copy of the colour image (in TRANSFER_SRC_OPTIMAL) into `buffer`, outside a rendering scope.
///
/// # Panics
/// When `buffer` is smaller than the colour image's tightly packed rows, or an earlier step of the recording
/// left the image in another layout.
fn copy_image(ctx: &Context, rec: &mut Recording<'_>, a: &Attachments, buffer: &Buffer) {
    let cmd = rec.raw();
    let extent = a.extent();
    let needed = texel_bytes(a.format()).map(|t| u64::from(extent.width) * u64::from(extent.height) * t);
    assert!(
        needed.is_some_and(|n| buffer.size() >= n),
        "a readback buffer of {} bytes for {needed:?} bytes of {:?}",
        buffer.size(),
        a.format()
    );
    let copy = crate::gpu::vk::whole_image_copy(extent);
    let (image, layout) = (a.color.raw(), vk::ImageLayout::TRANSFER_SRC_OPTIMAL);
    rec.expect_layout(image, layout, "the copy of the colour image into a buffer");
    // SAFETY: the caller records outside a rendering scope with the image in TRANSFER_SRC_OPTIMAL; the buffer
    // holds the rows (checked above).
    unsafe { ctx.device().cmd_copy_image_to_buffer(cmd, image, layout, buffer.raw(), &[copy]) };
}

fn to_host(buffer: &Buffer) -> vk::BufferMemoryBarrier2<'static> {
    vk::BufferMemoryBarrier2::default()
        .src_stage_mask(vk::PipelineStageFlags2::COPY)
        .src_access_mask(vk::AccessFlags2::TRANSFER_WRITE)
        .dst_stage_mask(vk::PipelineStageFlags2::HOST)
        .dst_access_mask(vk::AccessFlags2::HOST_READ)
        .buffer(buffer.raw())
        .size(vk::WHOLE_SIZE)
}

/// After the last rendering scope: copies the colour image into `readback` when given and leaves it in
/// `final_layout`.
pub fn finish(
    ctx: &Context,
    rec: &mut Recording<'_>,
    a: &Attachments,
    readback: Option<&Buffer>,
    final_layout: vk::ImageLayout,
) {
    let cmd = rec.raw();
    let (attachment, source) = (vk::ImageLayout::COLOR_ATTACHMENT_OPTIMAL, vk::ImageLayout::TRANSFER_SRC_OPTIMAL);
    let step = "the frame's finish";
    let after = if readback.is_some() { source } else { final_layout };
    let color = transition(rec, a.color.raw(), COLOR, (attachment, after), step)
        .src_stage_mask(vk::PipelineStageFlags2::COLOR_ATTACHMENT_OUTPUT)
        .src_access_mask(vk::AccessFlags2::COLOR_ATTACHMENT_WRITE);
    // SAFETY: cmd is recording outside a rendering scope; the images' and buffer's destruction waits for the
    // submission.
    unsafe {
        let Some(buffer) = readback else {
            ctx.cmd_pipeline_barrier2(cmd, &vk::DependencyInfo::default().image_memory_barriers(&[color]));
            return;
        };
        let to_copy =
            [color.dst_stage_mask(vk::PipelineStageFlags2::COPY).dst_access_mask(vk::AccessFlags2::TRANSFER_READ)];
        ctx.cmd_pipeline_barrier2(cmd, &vk::DependencyInfo::default().image_memory_barriers(&to_copy));
        copy_image(ctx, rec, a, buffer);
        let to_host = [to_host(buffer)];
        let mut images = Vec::new();
        if final_layout != source {
            images.push(
                transition(rec, a.color.raw(), COLOR, (source, final_layout), step)
                    .src_stage_mask(vk::PipelineStageFlags2::COPY)
                    .src_access_mask(vk::AccessFlags2::NONE),
            );
        }
        ctx.cmd_pipeline_barrier2(
            cmd,
            &vk::DependencyInfo::default().buffer_memory_barriers(&to_host).image_memory_barriers(&images),
        );
    }
}
