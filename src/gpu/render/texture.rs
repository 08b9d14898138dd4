//! Diffuse textures on the GPU: an `R8G8B8A8_SRGB` image (8-bit files) or an `R16G16B16A16_SFLOAT` one of
//! linear values (16-bit files) with the CPU-built mip chain, uploaded through a staging buffer and left in
//! `SHADER_READ_ONLY_OPTIMAL`. Sampling either gives linear light.

use std::sync::Arc;

use ash::vk;

use crate::gpu::vk::{Buffer, Context, Error, Image, Result, image_barrier, subresource_range};
use crate::model::scene::{TexelEncoding, Texture};

/// Uploads `texture` with all its mip levels: those of a cut-out alpha-tested at `cutoff` keep its coverage
/// ([`Texture::mip_chain_for_cutoff`]).
pub fn upload(ctx: &Arc<Context>, texture: &Texture, cutoff: Option<f32>) -> Result<Image> {
    let max = ctx.limits.max_image_side;
    if texture.width > max || texture.height > max {
        return Err(Error::Invalid(format!(
            "texture {} is {}x{}, larger than {}'s limit of {max} per side",
            texture.name, texture.width, texture.height, ctx.info.name
        )));
    }
    let chain = match cutoff {
        Some(cutoff) => texture.mip_chain_for_cutoff(cutoff),
        None => texture.mip_chain(),
    };
    let mut bytes = Vec::with_capacity(chain.iter().map(|l| l.pixels.len()).sum());
    let mut regions = Vec::with_capacity(chain.len());
    for (level, mip) in chain.iter().enumerate() {
        regions.push(
            vk::BufferImageCopy::default()
                .buffer_offset(bytes.len() as u64)
                .image_subresource(vk::ImageSubresourceLayers {
                    aspect_mask: vk::ImageAspectFlags::COLOR,
                    mip_level: level as u32,
                    base_array_layer: 0,
                    layer_count: 1,
                })
                .image_extent(vk::Extent3D { width: mip.width, height: mip.height, depth: 1 }),
        );
        bytes.extend_from_slice(&mip.pixels);
    }
    let name = format!("texture {}", texture.name);
    let staging = Buffer::with_data(ctx, &bytes, vk::BufferUsageFlags::TRANSFER_SRC, &format!("{name} (staging)"))?;
    let image = Image::with_mips(
        ctx,
        vk::Extent2D { width: texture.width, height: texture.height },
        match texture.encoding {
            TexelEncoding::Srgb8 => vk::Format::R8G8B8A8_SRGB,
            TexelEncoding::LinearHalf => vk::Format::R16G16B16A16_SFLOAT,
            TexelEncoding::Unorm8 => vk::Format::R8G8B8A8_UNORM,
        },
        vk::ImageUsageFlags::SAMPLED | vk::ImageUsageFlags::TRANSFER_DST,
        vk::ImageAspectFlags::COLOR,
        chain.len() as u32,
        &name,
    )?;
    ctx.one_shot(|cmd| {
        // SAFETY: staging and image live until the one-shot submission has completed; the image is new.
        unsafe { record_staged_copy(ctx, cmd, &staging, &image, &regions) }
    })?;
    Ok(image)
}

/// Records copying `regions` of `staging` into `image` (all its mip levels, whose contents are discarded) and
/// leaving it in `SHADER_READ_ONLY_OPTIMAL` for fragment shaders to sample.
///
/// # Safety
/// `cmd` is recording outside a rendering scope (`staging` and `image` may be dropped after: their destruction
/// waits for the submission), and no other pending submission uses `image`.
pub unsafe fn record_staged_copy(
    ctx: &Context,
    cmd: vk::CommandBuffer,
    staging: &Buffer,
    image: &Image,
    regions: &[vk::BufferImageCopy],
) {
    let range =
        vk::ImageSubresourceRange { level_count: image.mip_levels(), ..subresource_range(vk::ImageAspectFlags::COLOR) };
    let barrier = |old, new, src_stage, src_access, dst_stage, dst_access| {
        image_barrier(image.raw(), range)
            .old_layout(old)
            .new_layout(new)
            .src_stage_mask(src_stage)
            .src_access_mask(src_access)
            .dst_stage_mask(dst_stage)
            .dst_access_mask(dst_access)
    };
    let to_copy = [barrier(
        vk::ImageLayout::UNDEFINED,
        vk::ImageLayout::TRANSFER_DST_OPTIMAL,
        vk::PipelineStageFlags2::NONE,
        vk::AccessFlags2::NONE,
        vk::PipelineStageFlags2::COPY,
        vk::AccessFlags2::TRANSFER_WRITE,
    )];
    let to_read = [barrier(
        vk::ImageLayout::TRANSFER_DST_OPTIMAL,
        vk::ImageLayout::SHADER_READ_ONLY_OPTIMAL,
        vk::PipelineStageFlags2::COPY,
        vk::AccessFlags2::TRANSFER_WRITE,
        vk::PipelineStageFlags2::FRAGMENT_SHADER,
        vk::AccessFlags2::SHADER_SAMPLED_READ,
    )];
    // SAFETY: the caller's contract.
    unsafe {
        ctx.cmd_pipeline_barrier2(cmd, &vk::DependencyInfo::default().image_memory_barriers(&to_copy));
        ctx.device().cmd_copy_buffer_to_image(
            cmd,
            staging.raw(),
            image.raw(),
            vk::ImageLayout::TRANSFER_DST_OPTIMAL,
            regions,
        );
        ctx.cmd_pipeline_barrier2(cmd, &vk::DependencyInfo::default().image_memory_barriers(&to_read));
    }
}
