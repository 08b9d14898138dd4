//! Headless capture: offscreen targets, readback, float and 8-bit sRGB images, PNG and OpenEXR files.

mod files;
mod headless;
mod image;
mod target;

pub use files::{ImageKind, MAX_IMAGE_FILE_BYTES, MAX_IMAGE_SIDE};
pub use headless::{HeadlessRenderer, RenderRequest};
pub use image::{FloatImage, Rgba8Image, decode_png, linear_to_srgb, png_size};
pub use target::{Offscreen, TargetFormat};
