//! The renderer: GPU data layouts, the uploaded scene and the forward pass.

pub mod encode;
pub mod forward;
mod frame;
pub mod gpu;
mod gpu_scene;
mod pipeline_key;
mod samples;
pub mod scope;
mod srgb_table;
mod texture;

pub use forward::{DEPTH_FORMAT, ForwardPass};
pub use frame::Frame;
pub use gpu_scene::{GpuMesh, GpuScene, check_mesh_fits};
pub use pipeline_key::{DrawSettings, FlatPath, PipelineKey};
pub use samples::sweep as sample_sweep;
pub use srgb_table::SrgbTable;
pub use texture::record_staged_copy;
