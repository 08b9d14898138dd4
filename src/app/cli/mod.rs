//! The command line: its schema ([`args`]), what each command does with it ([`commands`]), and the library calls
//! behind them, one file per command or shared step. `main.rs` only sets up logging, parses and runs.

mod accuracy;
pub mod args;
mod bench;
mod commands;
mod demo;
mod live;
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
    crate::util::cache_dir().map(|d| d.join("pipeline-cache.bin"))
}

/// Lists the Vulkan devices, marking the one `auto` would choose.
pub fn devices() -> anyhow::Result<String> {
    let mask = crate::gpu::vk::DeviceMask::from_env()?;
    let api = if mask.vulkan_1_3 { ash::vk::API_VERSION_1_2 } else { ash::vk::API_VERSION_1_3 };
    let instance = Instance::new(false, &[], api)?;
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
        // The version it is used at: no more than the instance's.
        // Versions compared without their patch numbers: the instance asks for x.y.0.
        let used = d.api_version.min(api);
        let at = if ash::vk::make_api_version(0, major, minor, 0) > api {
            format!(" (used at {}.{})", ash::vk::api_version_major(used), ash::vk::api_version_minor(used))
        } else {
            String::new()
        };
        text += &format!(
            "{}: {} [{}] Vulkan {major}.{minor}.{patch}{at}, {}{mark}\n",
            d.index,
            d.name,
            kind_name(d.kind),
            d.driver
        );
        text += &features_line(&d.features.masked(&mask));
    }
    if mask.any() {
        text += &format!("(as if lacking what {} names: {mask})\n", crate::gpu::vk::MASK_VARIABLE);
    }
    Ok(text)
}

/// The features and limits of a device that shadelab adapts to (as masked), and the paths it takes there, on one
/// line.
fn features_line(f: &crate::gpu::vk::DeviceFeatures) -> String {
    use crate::gpu::render::FlatPath;
    let samples: Vec<String> = (0..7)
        .map(|k| 1u32 << k)
        .filter(|&n| f.sample_counts.contains(ash::vk::SampleCountFlags::from_raw(n)))
        .map(|n| n.to_string())
        .collect();
    let timestamps = if f.timestamp_bits == 0 {
        "none (bench reports CPU wall time)".to_string()
    } else {
        let writes = if f.lavapipe() { "each written twice, lavapipe" } else { "each written once" };
        format!("{} bits, {} ns a tick ({writes})", f.timestamp_bits, f.timestamp_period)
    };
    let flat = if f.geometry_shader { FlatPath::Geometry } else { FlatPath::Pulled };
    let portability = match f.portability_stride_alignment {
        Some(align) => format!("yes (vertex strides a multiple of {align})"),
        None => "no".to_string(),
    };
    format!(
        "   geometry shaders: {} (flat interpolation by {}); MSAA samples: {}; timestamps: {timestamps}; pipeline \
         statistics: {}; portability subset: {portability}\n",
        if f.geometry_shader { "yes" } else { "no" },
        flat.name(),
        samples.join(", "),
        if f.pipeline_statistics { "yes" } else { "no" },
    )
}

/// Whether an error means "no Vulkan available" (exit code [`EXIT_NO_DEVICE`]).
pub fn is_no_device(error: &anyhow::Error) -> bool {
    matches!(
        error.downcast_ref::<crate::gpu::vk::Error>(),
        Some(crate::gpu::vk::Error::NoDevice | crate::gpu::vk::Error::Loader(_))
    )
}
