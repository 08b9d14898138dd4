//! `shadelab stability` and `shadelab gallery`: the reports that show where each method fails.

use std::path::{Path, PathBuf};

use crate::stability::report::{self, StabilityOptions};
use crate::vk::{Context, ContextOptions, DeviceSelector};

/// Fails before any work when `out` exists and is not a folder.
pub fn check_folder(out: &Path) -> anyhow::Result<()> {
    if out.exists() && !out.is_dir() {
        anyhow::bail!("--out {} is a file, not a folder — give a folder to write the report into", out.display());
    }
    Ok(())
}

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
    if messages > 0 {
        anyhow::bail!("the validation layer reported {messages} messages (see the log above)");
    }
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
    if count > 0 {
        anyhow::bail!("the validation layer reported {count} messages (see the log above)");
    }
    Ok(written)
}
