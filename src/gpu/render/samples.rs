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

impl Samples {
    /// The samples a command renders a scene with — `asked` (`--msaa`) where given, else `wanted`, the `msaa` of
    /// the scene file `scene_file` —
    /// checked on `ctx` for `color`: a count the device does not offer is an error naming where it came from
    /// (the scene file and its `msaa` line, or the option).
    pub fn for_scene(
        ctx: &Context,
        asked: Option<Self>,
        (wanted, scene_file): (Self, &std::path::Path),
        color: vk::Format,
    ) -> Result<Self, String> {
        let Some(asked) = asked else {
            return match wanted.check(ctx, color) {
                Ok(()) => Ok(wanted),
                Err(_) => {
                    let text = crate::util::read_text_limited(scene_file, crate::util::limits::SCENE, "scene file");
                    let line = text.ok().and_then(|text| {
                        text.lines().position(|l| l.trim_start().starts_with("msaa")).map(|i| format!(":{}", i + 1))
                    });
                    let offered: Vec<String> = Self::supported(ctx, color).iter().map(ToString::to_string).collect();
                    Err(format!(
                        "{}{}: `msaa = {wanted}`: {} does not offer {wanted} samples per pixel; it offers {} — set \
                         `msaa` to one of them (or give --msaa)",
                        scene_file.display(),
                        line.unwrap_or_default(),
                        ctx.info.name,
                        offered.join(", ")
                    ))
                }
            };
        };
        asked.check(ctx, color).map(|()| asked)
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
