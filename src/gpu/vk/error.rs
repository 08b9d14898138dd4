//! The error type of the Vulkan layer and the `.ctx("vkCall")` extension that attaches the call's name.

use ash::vk;

/// Everything that can fail below the renderer.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// A Vulkan call returned an error code.
    #[error("{call} failed: {result}")]
    Vk {
        /// The Vulkan entry point that failed.
        call: &'static str,
        /// What it returned.
        result: vk::Result,
    },
    /// gpu-allocator could not satisfy an allocation.
    #[error("GPU memory allocation failed: {0}")]
    Alloc(#[from] gpu_allocator::AllocationError),
    /// The Vulkan loader library is missing.
    #[error("no Vulkan loader found ({0}) — install libvulkan1 and mesa-vulkan-drivers (lavapipe) or a GPU driver")]
    Loader(String),
    /// The loader works but lists no usable physical device.
    #[error("no Vulkan device found — install mesa-vulkan-drivers or a GPU driver")]
    NoDevice,
    /// `--device` named a device that is not there.
    #[error("no Vulkan device matches {wanted:?}; available: {available} (see `shadelab devices`)")]
    DeviceNotFound {
        /// What the user asked for.
        wanted: String,
        /// The devices there are, for the message.
        available: String,
    },
    /// The chosen device lacks something shadelab needs.
    #[error("{device} cannot run shadelab: {missing}")]
    Unsupported {
        /// The device's name.
        device: String,
        /// What it lacks.
        missing: String,
    },
    /// A request outside what the device or the renderer allows.
    #[error("{0}")]
    Invalid(String),
    /// Embedded SPIR-V that does not parse (a build problem, not a user one).
    #[error("invalid SPIR-V in {name}: {source}")]
    Spirv {
        /// The module's name.
        name: &'static str,
        /// Why it was rejected.
        source: std::io::Error,
    },
}

/// Result of the Vulkan layer.
pub type Result<T, E = Error> = std::result::Result<T, E>;

/// Attaches the name of the failing Vulkan call to a raw `VkResult`.
pub trait VkResultExt<T> {
    /// Maps `Err(result)` to [`Error::Vk`] naming `call`.
    fn ctx(self, call: &'static str) -> Result<T>;
}

impl<T> VkResultExt<T> for Result<T, vk::Result> {
    fn ctx(self, call: &'static str) -> Result<T> {
        self.map_err(|result| Error::Vk { call, result })
    }
}
