//! shadelab: a Vulkan renderer for seeing and measuring the classic illumination models side by side.
//!
//! One forward pass renders every combination of interpolation (flat, Gouraud, Phong) and reflection model
//! (Lambert, Phong, Blinn-Phong, Cook-Torrance, Schlick), picked by specialization constants. A CPU oracle in
//! f64 ([`shading::oracle`]) evaluates the same equations so tests can check GPU pixels.
#![warn(unsafe_op_in_unsafe_fn, missing_docs)]

pub mod accuracy;
pub mod bench;
pub mod capture;
pub mod cli;
pub mod demo;
pub mod gallery;
pub mod image;
pub mod render;
pub mod scene;
pub mod shading;
pub mod stability;
pub mod util;
pub mod vk;
