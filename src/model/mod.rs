//! What is drawn and how it is lit, with no GPU: scenes and their files, the shading equations and their CPU
//! oracle, images and their encodings, samples per pixel, spectra.

pub mod image;
mod samples;
pub mod scene;
pub mod shading;
pub mod spectrum;

pub use samples::Samples;
