//! The GPU: thin Vulkan wrappers ([`vk`]), the renderer that uploads a scene and records the forward pass
//! ([`render`]) and headless capture into images ([`capture`]).

pub mod capture;
pub mod render;
pub mod vk;
