//! The order of a frame's steps is checked as they are recorded: each image transition names the layout it
//! expects, and a step recorded where an earlier one left the image in another layout fails with a message
//! naming the step, the image and both layouts (never reaching the driver as an invalid barrier). A rendering
//! scope dropped open is ended, so what follows it is recorded outside a scope.

use crate::common;

use ash::vk;
use gpu_allocator::MemoryLocation;
use shadelab::gpu::capture::{LINEAR_FORMAT, Offscreen};
use shadelab::gpu::render::scope::{self, Attachments};
use shadelab::gpu::vk::{Buffer, Commands, Context, Recording};
use shadelab::model::Samples;

/// Records `steps` on a small offscreen target into a fresh command buffer, then submits it and waits for it, so
/// that anything invalid reaches the validation layer (which `common::with_gpu` requires silent).
fn record_on_target(
    ctx: &std::sync::Arc<Context>,
    steps: impl FnOnce(&mut Recording<'_>, &Attachments<'_>, &Offscreen),
) {
    let target = Offscreen::new(ctx, 16, 8, Samples::ONE, LINEAR_FORMAT).expect("a small target");
    let a = target.attachments();
    let mut commands = Commands::new(ctx, "recording order").expect("commands");
    let mut rec = commands.begin().expect("begin");
    steps(&mut rec, &a, &target);
    rec.end().expect("end").submit().expect("submit");
    commands.wait().expect("wait");
}

#[test]
fn a_frame_in_order_records_and_leaves_each_layout_known() {
    common::with_gpu(|ctx| {
        record_on_target(ctx, |rec, a, target| {
            let open = scope::begin(ctx, rec, a, [0.0; 4]);
            scope::end_rendering(open);
            let size = target.readback.size();
            let usage = vk::BufferUsageFlags::TRANSFER_DST;
            let views = Buffer::new(ctx, size, usage, MemoryLocation::GpuToCpu, "views").expect("a buffer");
            scope::copy_between(ctx, rec, a, &views);
            let ui = scope::begin_overlay(ctx, rec, a, vk::Rect2D { extent: a.extent(), ..Default::default() });
            scope::end_rendering(ui);
            scope::finish(ctx, rec, a, Some(&target.readback), vk::ImageLayout::TRANSFER_SRC_OPTIMAL);
            assert_eq!(rec.layout(a.color().raw()), Some(vk::ImageLayout::TRANSFER_SRC_OPTIMAL));
        });
    });
}

#[test]
fn a_copy_recorded_after_the_frame_was_finished_fails_naming_the_step() {
    common::with_gpu(|ctx| {
        record_on_target(ctx, |rec, a, target| {
            scope::end_rendering(scope::begin(ctx, rec, a, [0.0; 4]));
            scope::finish(ctx, rec, a, None, vk::ImageLayout::PRESENT_SRC_KHR);
            // The views' copy belongs between the scopes; moved after the finish, the image is no attachment.
            let moved = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
                scope::copy_between(ctx, rec, a, &target.readback);
            }));
            let message = moved.expect_err("a step out of order is refused");
            let message = message.downcast_ref::<String>().expect("a formatted message");
            for part in
                ["the copy of the views between scopes", "COLOR_ATTACHMENT_OPTIMAL", "PRESENT_SRC_KHR", "colour"]
            {
                assert!(message.contains(part), "{part:?} missing from: {message}");
            }
            // Nothing invalid reached the command buffer: it ends and submits cleanly (record_on_target).
        });
    });
}

#[test]
fn a_scope_dropped_open_is_ended_so_the_next_step_is_outside_it() {
    common::with_gpu(|ctx| {
        record_on_target(ctx, |rec, a, target| {
            let open = scope::begin(ctx, rec, a, [0.0; 4]);
            drop(open);
            // A copy and barriers: invalid inside a rendering scope, which the validation layer would report.
            scope::finish(ctx, rec, a, Some(&target.readback), vk::ImageLayout::TRANSFER_SRC_OPTIMAL);
        });
    });
}
