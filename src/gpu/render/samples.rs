//! Which sample counts (MSAA) a device offers for the forward pass's attachments.

use ash::vk;

use super::DEPTH_FORMAT;
use crate::gpu::vk::Context;
use crate::model::Samples;

impl Samples {
    /// The counts `ctx` offers for a colour attachment of `color` together with the depth attachment,
    /// ascending (1 always).
    pub fn supported(ctx: &Context, color: vk::Format) -> Vec<Self> {
        let limits = &ctx.properties.limits;
        let flags = limits.framebuffer_color_sample_counts
            & limits.framebuffer_depth_sample_counts
            & ctx.sample_counts(color, vk::ImageUsageFlags::COLOR_ATTACHMENT)
            & ctx.sample_counts(DEPTH_FORMAT, vk::ImageUsageFlags::DEPTH_STENCIL_ATTACHMENT);
        (0..7)
            .map(|bit| Self::new(1 << bit).expect("a power of two up to 64"))
            .filter(|s| !s.is_multisampled() || flags.contains(s.vk()))
            .collect()
    }

    /// An error naming the offered counts unless `ctx` offers `self` for `color`.
    pub fn check(self, ctx: &Context, color: vk::Format) -> Result<(), String> {
        let offered = Self::supported(ctx, color);
        if offered.contains(&self) {
            return Ok(());
        }
        let list: Vec<String> = offered.iter().map(ToString::to_string).collect();
        Err(format!(
            "{} does not offer {self} samples per pixel for {color:?}; it offers {} (use --msaa with one of them)",
            ctx.info.name,
            list.join(", ")
        ))
    }
}

/// The sample counts a sweep over MSAA covers: the `wanted` ones (each checked against the device), or by
/// default 1 and, where the device offers it for `color`, 4. Sorted, without repeats.
pub fn sweep(ctx: &Context, color: vk::Format, wanted: Option<&[Samples]>) -> Result<Vec<Samples>, String> {
    let mut counts = match wanted {
        Some(wanted) => {
            for s in wanted {
                s.check(ctx, color)?;
            }
            wanted.to_vec()
        }
        None => {
            let four = Samples::new(4).expect("4 is a power of two");
            let offered = Samples::supported(ctx, color);
            if offered.contains(&four) { vec![Samples::ONE, four] } else { vec![Samples::ONE] }
        }
    };
    counts.sort();
    counts.dedup();
    if counts.is_empty() {
        return Err("--msaa names no sample count".into());
    }
    Ok(counts)
}
