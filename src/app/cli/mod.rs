//! The command line: its schema ([`args`]), what each command does with it ([`commands`]), and the library calls
//! behind them, one file per command or shared step. `main.rs` only sets up logging, parses and runs.

mod accuracy;
pub mod args;
mod bench;
mod commands;
mod demo;
mod render;
mod saved_scene;
mod stability;
mod tessellation;

pub use args::Cli;
pub use commands::run;

use std::path::PathBuf;

use crate::gpu::vk::{Instance, kind_name};

/// Exit code for "no Vulkan device / loader": the user must install a driver.
pub const EXIT_NO_DEVICE: i32 = 2;

/// Where the pipeline cache lives: `$XDG_CACHE_HOME/shadelab` or `~/.cache/shadelab`.
pub fn default_pipeline_cache() -> Option<PathBuf> {
    let base = std::env::var_os("XDG_CACHE_HOME")
        .map(PathBuf::from)
        .or_else(|| std::env::var_os("HOME").map(|h| PathBuf::from(h).join(".cache")))?;
    Some(base.join("shadelab").join("pipeline-cache.bin"))
}

/// Lists the Vulkan devices, marking the one `auto` would choose.
pub fn devices() -> anyhow::Result<String> {
    let instance = Instance::new(false, &[])?;
    let devices = instance.physical_devices()?;
    if devices.is_empty() {
        return Err(crate::gpu::vk::Error::NoDevice.into());
    }
    let best =
        devices.iter().min_by_key(|(_, d)| (crate::gpu::vk::instance_kind_rank(d.kind), d.index)).map(|(_, d)| d.index);
    let mut text = String::new();
    for (_, d) in &devices {
        let mark = if Some(d.index) == best { " (default)" } else { "" };
        let (major, minor, patch) = (
            ash::vk::api_version_major(d.api_version),
            ash::vk::api_version_minor(d.api_version),
            ash::vk::api_version_patch(d.api_version),
        );
        text += &format!(
            "{}: {} [{}] Vulkan {major}.{minor}.{patch}, {}{mark}\n",
            d.index,
            d.name,
            kind_name(d.kind),
            d.driver
        );
    }
    Ok(text)
}

/// Whether an error means "no Vulkan available" (exit code [`EXIT_NO_DEVICE`]).
pub fn is_no_device(error: &anyhow::Error) -> bool {
    matches!(
        error.downcast_ref::<crate::gpu::vk::Error>(),
        Some(crate::gpu::vk::Error::NoDevice | crate::gpu::vk::Error::Loader(_))
    )
}
