//! `shadelab stability` and `shadelab gallery`: the reports that show where each method fails.

use std::path::{Path, PathBuf};

use crate::stability::report::{self, StabilityOptions};
use crate::util::check_folder;
use crate::vk::{Context, ContextOptions, DeviceSelector};

/// Runs the stability report into `out`; returns its reading and the files written.
pub fn stability(
    out: &Path,
    quick: bool,
    device: DeviceSelector,
    validation: bool,
) -> anyhow::Result<(Vec<String>, Vec<PathBuf>)> {
    check_folder(out)?;
    let options = StabilityOptions { quick, device, validation, progress: true };
    let (stability, messages) = report::run(&options)?;
    let written = stability.write(out)?;
    super::fail_on_validation_messages(messages)?;
    Ok((stability.findings(), written))
}

/// Renders the lecture's figures into `out`; returns the files written.
pub fn gallery(out: &Path, device: DeviceSelector, validation: bool) -> anyhow::Result<Vec<PathBuf>> {
    check_folder(out)?;
    let ctx = Context::new(&ContextOptions::headless(validation, device))?;
    let messages = ctx.message_counts();
    let written = crate::gallery::write(&ctx, out)?;
    drop(ctx);
    let count = messages.map_or(0, |m| m.total());
    super::fail_on_validation_messages(count)?;
    Ok(written)
}
