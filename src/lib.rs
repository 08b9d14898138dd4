//! shadelab: a Vulkan renderer for seeing and measuring the classic illumination models side by side.
//!
//! One forward pass renders every combination of interpolation (flat, Gouraud, Phong) and reflection model
//! (Lambert, Phong, Blinn-Phong, Cook-Torrance, Schlick), picked by specialization constants. A CPU oracle in
//! f64 ([`model::shading::oracle`]) evaluates the same equations so tests can check GPU pixels.
//!
//! The modules are layers, each using only those before it: [`util`], [`model`] (scenes, shading, images: no
//! GPU), [`gpu`] (Vulkan, the renderer, headless capture), [`report`] (charts and documents), [`studies`] (the
//! exact reference and what measures against it) and [`app`] (the command line and the window).
#![warn(unsafe_op_in_unsafe_fn, missing_docs)]

pub mod app;
pub mod gpu;
pub mod model;
pub mod report;
pub mod studies;
pub mod util;
