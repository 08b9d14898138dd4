//! A resource dropped while a submission that may use it is open is destroyed only after that submission is
//! done, for every resource, with nothing to opt into: `…submit()?; drop(resource)` is sound in safe code. The
//! validation layer (which `common::with_gpu` requires silent) reports a resource destroyed while in use
//! (VUID-vkDestroyBuffer-buffer-00922, as it did when Drop destroyed at once).

use crate::common;

use ash::vk;
use gpu_allocator::MemoryLocation;
use shadelab::gpu::vk::{Buffer, Commands, Image, Sampler};

/// A buffer the test fills on the GPU.
fn buffer(ctx: &std::sync::Arc<shadelab::gpu::vk::Context>, name: &str) -> Buffer {
    let usage = vk::BufferUsageFlags::TRANSFER_DST;
    Buffer::new(ctx, 1 << 16, usage, MemoryLocation::GpuToCpu, name).expect("a small buffer")
}

fn fill(rec: &shadelab::gpu::vk::Recording<'_>, ctx: &shadelab::gpu::vk::Context, buffer: &Buffer, word: u32) {
    // SAFETY: the recording is open and outside any rendering scope; the buffer is alive now, and its
    // destruction waits for this submission (what the tests check).
    unsafe { ctx.device().cmd_fill_buffer(rec.raw(), buffer.raw(), 0, vk::WHOLE_SIZE, word) };
}

/// Records filling `buffer` with `word` and submits it, not waiting.
fn submit_fill(commands: &mut Commands, ctx: &shadelab::gpu::vk::Context, buffer: &Buffer, word: u32) {
    let rec = commands.begin().expect("begin");
    fill(&rec, ctx, buffer, word);
    rec.end().expect("end").submit().expect("submit");
}

#[test]
fn a_buffer_dropped_after_submit_lives_until_the_fence_is_waited() {
    common::with_gpu(|ctx| {
        let mut commands = Commands::new(ctx, "lifetimes").expect("commands");
        let target = buffer(ctx, "dropped in flight");
        submit_fill(&mut commands, ctx, &target, 7);
        drop(target);
        assert_eq!(ctx.deferred_destructions(), 1, "destroyed while its submission may run");
        commands.wait().expect("wait");
        assert_eq!(ctx.deferred_destructions(), 0, "the fence is waited: nothing keeps it");
    });
}

#[test]
fn resources_dropped_while_recording_wait_for_that_submission() {
    common::with_gpu(|ctx| {
        let mut commands = Commands::new(ctx, "lifetimes").expect("commands");
        let target = buffer(ctx, "dropped while recorded");
        let image = Image::new(
            ctx,
            vk::Extent2D { width: 8, height: 8 },
            vk::Format::R8G8B8A8_UNORM,
            vk::ImageUsageFlags::SAMPLED,
            vk::ImageAspectFlags::COLOR,
            "dropped image",
        )
        .expect("an image");
        let sampler = Sampler::nearest_clamp(ctx, "dropped sampler").expect("a sampler");
        let rec = commands.begin().expect("begin");
        fill(&rec, ctx, &target, 1);
        drop((target, image, sampler));
        assert_eq!(ctx.deferred_destructions(), 3);
        rec.end().expect("end").submit().expect("submit");
        assert_eq!(ctx.deferred_destructions(), 3, "submitted, not yet waited");
        // The next recording waits for the last one first.
        let again = commands.begin().expect("begin again");
        assert_eq!(ctx.deferred_destructions(), 0);
        drop(again);
    });
}

#[test]
fn a_recording_never_submitted_or_commands_dropped_pending_leave_nothing_behind() {
    common::with_gpu(|ctx| {
        let mut commands = Commands::new(ctx, "abandoned").expect("commands");
        let target = buffer(ctx, "abandoned recording's");
        let rec = commands.begin().expect("begin");
        fill(&rec, ctx, &target, 2);
        drop(rec);
        drop(target);
        assert_eq!(ctx.deferred_destructions(), 1);
        commands.wait().expect("a recording never submitted is done");
        assert_eq!(ctx.deferred_destructions(), 0);

        let target = buffer(ctx, "pending at the commands' drop");
        submit_fill(&mut commands, ctx, &target, 3);
        drop(target);
        drop(commands);
        assert_eq!(ctx.deferred_destructions(), 0, "dropping the commands waits for their submission");
    });
}

#[test]
fn with_nothing_open_a_resource_is_destroyed_at_once() {
    common::with_gpu(|ctx| {
        let mut commands = Commands::new(ctx, "idle").expect("commands");
        let target = buffer(ctx, "after the wait");
        submit_fill(&mut commands, ctx, &target, 4);
        commands.wait().expect("wait");
        drop(target);
        assert_eq!(ctx.deferred_destructions(), 0);
    });
}
