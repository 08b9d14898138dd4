//! Headless capture: offscreen targets and readback into the images of [`crate::model::image`].

mod headless;
mod target;

pub use headless::{HeadlessRenderer, RenderRequest};
pub use target::{DRIVER_SRGB8_FORMAT, LINEAR_FORMAT, Offscreen, SRGB8_FORMAT, TargetKind, srgb8_format};
