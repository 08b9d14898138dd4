//! The forward pass's GPU data layouts, mirroring `shaders/include/scene.glsl` (std140).

use glam::{Mat4, Vec3};

use crate::model::scene::{MAX_LIGHTS, Object, Scene};

use crate::model::shading::Material;

/// One light (std140: three vec4).
#[repr(C)]
#[derive(Debug, Clone, Copy, bytemuck::Pod, bytemuck::Zeroable)]
pub struct GpuLight {
    /// w = 1 point at xyz, w = 0 direction towards the light.
    pub position: [f32; 4],
    /// S_diff.
    pub diffuse: [f32; 4],
    /// S_spec.
    pub specular: [f32; 4],
}

/// The `Frame` uniform block.
#[repr(C)]
#[derive(Debug, Clone, Copy, bytemuck::Pod, bytemuck::Zeroable)]
pub struct FrameUniforms {
    /// World to clip.
    pub view_proj: [[f32; 4]; 4],
    /// Camera position.
    pub eye: [f32; 4],
    /// S_amb.
    pub ambient: [f32; 4],
    /// x = number of lights.
    pub counts: [u32; 4],
    /// The lights; only the first `counts[0]` are read.
    pub lights: [GpuLight; MAX_LIGHTS],
}

/// A material (four vec4).
#[repr(C)]
#[derive(Debug, Clone, Copy, bytemuck::Pod, bytemuck::Zeroable)]
pub struct GpuMaterial {
    /// m_amb; w Phong's lobe scale ([`Material::lobe_scale`]).
    pub ambient: [f32; 4],
    /// m_diff; w Blinn-Phong's lobe scale.
    pub diffuse: [f32; 4],
    /// m_spec; w 1 for a normalised lobe (multiplied by n·l), else 0.
    pub specular: [f32; 4],
    /// m_shi, roughness, ior, isotropy.
    pub params: [f32; 4],
}

/// One light as one object sees it: where it is, and the material's colours times the light's (four vec4).
#[repr(C)]
#[derive(Debug, Clone, Copy, bytemuck::Pod, bytemuck::Zeroable)]
pub struct GpuLightProducts {
    /// w = 1: a point (or spot) light at xyz; w = 0: directional, xyz towards the light.
    pub position: [f32; 4],
    /// m_diff S_diff; w a spot light's 1 / (cos(inner) − cos(outer)) ([`crate::model::scene::Light::cone`]).
    pub diffuse: [f32; 4],
    /// m_spec S_spec.
    pub specular: [f32; 4],
    /// A spot light's unit axis (xyz) and cos(outer) (w); zero for other lights.
    pub spot: [f32; 4],
}

/// One object's uniform block (`ObjectBlock`, bound at a dynamic offset per draw).
#[repr(C)]
#[derive(Debug, Clone, Copy, bytemuck::Pod, bytemuck::Zeroable)]
pub struct GpuObject {
    /// Object to world.
    pub model: [[f32; 4]; 4],
    /// Inverse transpose of the model's upper 3×3, padded to a mat4.
    pub normal_matrix: [[f32; 4]; 4],
    /// The surface.
    pub material: GpuMaterial,
    /// m_amb S_amb.
    pub ambient: [f32; 4],
    /// m_emi: the light the surface emits.
    pub emission: [f32; 4],
    /// x opacity, y alpha cutoff: the alpha test of a cut-out (CUTOUT); z the normal map's scale.
    pub surface: [f32; 4],
    /// A metal's n per RGB channel (read where CONDUCTOR is 1).
    pub conductor_n: [f32; 4],
    /// A metal's k per RGB channel.
    pub conductor_k: [f32; 4],
    /// A metallic-roughness map's factors: metallic, perceptual roughness, the F0 of the material's ior.
    pub pbr: [f32; 4],
    /// The lights the object is lit by ([`Object::raster_lights`]), in order, with the material's colours
    /// times each light's; only the first LIGHT_COUNT are read.
    pub lights: [GpuLightProducts; MAX_LIGHTS],
}

/// The push constants of one draw.
#[repr(C)]
#[derive(Debug, Clone, Copy, bytemuck::Pod, bytemuck::Zeroable)]
pub struct PushConstants {
    /// The object's index (the AOVs write index + 1; its data is bound at a dynamic offset).
    pub object: u32,
    /// `Terms` bits.
    pub terms: u32,
    /// The uber shader's variant: interpolation in bits 0–7, reflection in bits 8–15.
    pub variant: u32,
}

fn rgb(c: Vec3) -> [f32; 4] {
    c.extend(0.0).to_array()
}

impl FrameUniforms {
    /// The frame block of `scene` rendered at `aspect` (width / height).
    pub fn new(scene: &Scene, aspect: f32) -> Self {
        let mut lights = [GpuLight { position: [0.0; 4], diffuse: [0.0; 4], specular: [0.0; 4] }; MAX_LIGHTS];
        for (slot, light) in lights.iter_mut().zip(&scene.lights) {
            *slot = GpuLight {
                position: light.homogeneous().to_array(),
                diffuse: rgb(light.diffuse),
                specular: rgb(light.specular),
            };
        }
        Self {
            view_proj: scene.camera.view_projection(aspect).to_cols_array_2d(),
            eye: scene.camera.position.extend(1.0).to_array(),
            ambient: rgb(scene.ambient),
            counts: [scene.lights.len().min(MAX_LIGHTS) as u32, 0, 0, 0],
            lights,
        }
    }
}

impl From<&Material> for GpuMaterial {
    /// The w components carry the energy normalisation: Phong's and Blinn-Phong's lobe scales, and 1 where the
    /// lobe is multiplied by (n·l) (`Material::normalized`).
    fn from(m: &Material) -> Self {
        use crate::model::shading::Reflection;
        let [phong, blinn] = [Reflection::Phong, Reflection::BlinnPhong].map(|r| m.lobe_scale(r) as f32);
        let with = |c: Vec3, w: f32| [c.x, c.y, c.z, w];
        Self {
            ambient: with(m.ambient, phong),
            diffuse: with(m.diffuse, blinn),
            specular: with(m.specular, if m.normalized && !m.physical { 1.0 } else { 0.0 }),
            // The lobe's exponent: m_shi, or a physical material's matched to its roughness (Blinn-Phong's).
            params: [m.lobe_exponent(Reflection::BlinnPhong) as f32, m.roughness, m.ior, m.isotropy],
        }
    }
}

impl GpuObject {
    /// The block of `object` lit by `scene`'s lights. The products of material and light colours are formed
    /// here, in f32 as the shader did, so that the shader reads one colour per term instead of two (on lavapipe
    /// every uniform a fragment shader reads is loaded again for each block of pixels; docs/models.md).
    pub fn new(object: &Object, scene: &Scene) -> Self {
        let m = &object.material;
        let mut lights = [bytemuck::Zeroable::zeroed(); MAX_LIGHTS];
        for (slot, light) in lights.iter_mut().zip(scene.raster_lights(object)) {
            let cone = light.cone();
            *slot = GpuLightProducts {
                position: light.homogeneous().to_array(),
                diffuse: (m.diffuse * light.diffuse).extend(cone.map_or(0.0, |c| c.scale as f32)).to_array(),
                specular: rgb(m.specular * light.specular),
                spot: cone.map_or([0.0; 4], |c| c.axis.as_vec3().extend(c.cos_outer as f32).to_array()),
            };
        }
        Self {
            model: object.transform.to_cols_array_2d(),
            normal_matrix: Mat4::from_mat3(object.normal_matrix()).to_cols_array_2d(),
            material: m.into(),
            ambient: rgb(m.ambient * scene.ambient),
            emission: rgb(m.emission),
            surface: [m.opacity, m.alpha_cutoff, m.normal_scale, 0.0],
            conductor_n: m.conductor.map_or([1.0, 1.0, 1.0, 0.0], |c| rgb(c.n)),
            conductor_k: m.conductor.map_or([0.0; 4], |c| rgb(c.k)),
            pbr: m.pbr.map_or([0.0; 4], |p| [p.metallic, p.roughness, p.dielectric_f0, 0.0]),
            lights,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::mem::{offset_of, size_of};

    #[test]
    fn layouts_match_the_glsl_blocks() {
        assert_eq!(size_of::<GpuLight>(), 48);
        assert_eq!(offset_of!(FrameUniforms, eye), 64);
        assert_eq!(offset_of!(FrameUniforms, ambient), 80);
        assert_eq!(offset_of!(FrameUniforms, counts), 96);
        assert_eq!(offset_of!(FrameUniforms, lights), 112);
        assert_eq!(size_of::<FrameUniforms>(), 112 + 48 * MAX_LIGHTS);
        assert_eq!(size_of::<GpuMaterial>(), 64);
        assert_eq!(offset_of!(GpuObject, material), 128);
        assert_eq!(offset_of!(GpuObject, ambient), 192);
        assert_eq!(offset_of!(GpuObject, emission), 208);
        assert_eq!(offset_of!(GpuObject, surface), 224);
        assert_eq!(offset_of!(GpuObject, conductor_n), 240);
        assert_eq!(offset_of!(GpuObject, conductor_k), 256);
        assert_eq!(offset_of!(GpuObject, pbr), 272);
        assert_eq!(offset_of!(GpuObject, lights), 288);
        assert_eq!(size_of::<GpuLightProducts>(), 64);
        assert_eq!(size_of::<GpuObject>(), 288 + 64 * MAX_LIGHTS);
        assert_eq!(size_of::<PushConstants>(), 12);
    }
}
