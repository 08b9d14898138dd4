//! Headless capture: offscreen targets and readback into the images of [`crate::image`] (re-exported here,
//! where renders hand them out).

mod headless;
mod target;

pub use crate::image::{
    FloatImage, ImageKind, MAX_IMAGE_FILE_BYTES, MAX_IMAGE_SIDE, Rgba8Image, decode_png, linear_to_srgb, png_size,
};
pub use headless::{HeadlessRenderer, RenderRequest};
pub use target::{LINEAR_FORMAT, Offscreen, SRGB8_FORMAT, TargetKind, srgb8_format};
