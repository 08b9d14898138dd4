//! Surface materials: the lecture's m_amb, m_diff, m_spec, m_shi plus what the physical models need.

use glam::Vec3;

/// A material. Colours are linear RGB.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Material {
    /// m_amb: how much of the global ambient S_amb is reflected.
    pub ambient: Vec3,
    /// m_diff: Lambert diffuse reflectance.
    pub diffuse: Vec3,
    /// m_spec: specular colour (a tint on the physical models' Fresnel term).
    pub specular: Vec3,
    /// m_shi: Phong / Blinn exponent, ≥ 0.
    pub shininess: f32,
    /// Microfacet roughness in [0, 1]: Beckmann m for Cook-Torrance; Schlick's r is its square.
    /// Values below 0.01 are treated as 0.01 (see docs/models.md).
    pub roughness: f32,
    /// Index of refraction ≥ 1: Cook-Torrance's Fresnel and Schlick's f0 = ((n − 1) / (n + 1))².
    pub ior: f32,
    /// Schlick's isotropy p in [0, 1]: 1 isotropic, towards 0 stretched along the tangent.
    pub isotropy: f32,
}

impl Default for Material {
    fn default() -> Self {
        Self {
            ambient: Vec3::splat(0.5),
            diffuse: Vec3::splat(0.5),
            specular: Vec3::ONE,
            shininess: 32.0,
            roughness: 0.3,
            ior: 1.5,
            isotropy: 1.0,
        }
    }
}

impl Material {
    /// Checks every parameter is finite and in range; the message names the parameter and the valid range.
    pub fn validate(&self) -> Result<(), String> {
        for (name, c) in [("m_amb", self.ambient), ("m_diff", self.diffuse), ("m_spec", self.specular)] {
            if !c.is_finite() || c.min_element() < 0.0 {
                return Err(format!("{name} = {c} must be finite and ≥ 0"));
            }
        }
        let ranges = [
            ("m_shi (shininess)", self.shininess, 0.0, 1.0e4),
            ("roughness", self.roughness, 0.0, 1.0),
            ("ior", self.ior, 1.0, 10.0),
            ("isotropy", self.isotropy, 0.0, 1.0),
        ];
        for (name, value, lo, hi) in ranges {
            if !value.is_finite() || !(lo..=hi).contains(&value) {
                return Err(format!("{name} = {value} must be in [{lo}, {hi}]"));
            }
        }
        Ok(())
    }
}
