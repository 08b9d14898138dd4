//! Shader modules from the SPIR-V that build.rs embeds.

use std::sync::Arc;

use ash::vk;

use super::context::Context;
use super::error::{Error, Result, VkResultExt};

/// SPIR-V compiled from `shaders/` by build.rs.
pub mod spirv {
    include!(concat!(env!("OUT_DIR"), "/shaders.rs"));
}

/// A shader module, destroyed in Drop.
pub struct ShaderModule {
    ctx: Arc<Context>,
    /// The raw handle.
    raw: vk::ShaderModule,
}

impl ShaderModule {
    /// The raw handle.
    pub fn raw(&self) -> vk::ShaderModule {
        self.raw
    }
}

impl ShaderModule {
    /// Creates a module from the crate's own SPIR-V (a module of [`spirv`], compiled by build.rs with shaderc;
    /// read with `ash::util::read_spv`, which handles alignment). Crate-private: the driver trusts a module's
    /// code, so no other bytes may reach it.
    pub(crate) fn new(ctx: &Arc<Context>, bytes: &'static [u8], name: &'static str) -> Result<Self> {
        let words =
            ash::util::read_spv(&mut std::io::Cursor::new(bytes)).map_err(|source| Error::Spirv { name, source })?;
        let info = vk::ShaderModuleCreateInfo::default().code(&words);
        // SAFETY: words is one of the crate's embedded modules, valid SPIR-V produced by shaderc.
        let raw = unsafe { ctx.device.create_shader_module(&info, None) }.ctx("vkCreateShaderModule")?;
        ctx.name(raw, name);
        Ok(Self { ctx: ctx.clone(), raw })
    }
}

impl Drop for ShaderModule {
    fn drop(&mut self) {
        // SAFETY: modules may be destroyed once the pipelines using them are created.
        unsafe { self.ctx.device.destroy_shader_module(self.raw, None) };
    }
}

#[cfg(test)]
mod tests {
    use super::spirv;
    use crate::model::shading::{Interpolation, Output, Reflection, SurfaceInputs, Varyings};

    #[test]
    fn every_pipeline_finds_its_modules() {
        let has = |table: &[(u32, &[u8])], set: Varyings| table.iter().any(|(bits, b)| *bits == set.0 && !b.is_empty());
        for &i in Interpolation::ALL {
            for &r in Reflection::ALL {
                for &o in Output::ALL {
                    for surface in SurfaceInputs::KINDS {
                        let plain = Varyings::fragment(i.value(), r.value(), o.value(), surface);
                        for set in [plain, plain.screen_multisampled()] {
                            let frag = o == Output::Primitive || has(spirv::FORWARD_FRAG_SETS, set);
                            assert!(frag, "{i}/{r} {o}: {set:?}");
                            let vertex = set.vertex(r.value(), surface.coloured);
                            assert!(has(spirv::FORWARD_VERT_SETS, vertex), "{i}/{r} {o}: {set:?}");
                            // Flat's face colour: a geometry stage, or without one a vertex stage that pulls.
                            if i == Interpolation::Flat && set.contains(Varyings::FLAT) {
                                assert!(has(spirv::FLAT_GEOM_SETS, set), "{i}/{r} {o}: {set:?}");
                                let pulled = set.pulled(r.value(), surface.coloured);
                                assert!(has(spirv::FORWARD_VERT_PULLED_SETS, pulled), "{i}/{r} {o}: {pulled:?}");
                            }
                        }
                    }
                }
            }
        }
    }
}
