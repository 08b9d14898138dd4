//! Headless capture: offscreen targets, readback, float and 8-bit sRGB images, PNG files.

mod headless;
mod image;
mod target;

pub use headless::{HeadlessRenderer, RenderRequest};
pub use image::{FloatImage, Rgba8Image, decode_png, linear_to_srgb};
pub use target::{Offscreen, TargetFormat};
