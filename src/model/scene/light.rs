//! Light sources: point, directional and spot, each with S_diff and S_spec.

use std::sync::Arc;

use glam::{Vec3, Vec4};

use super::LightSpectra;
use crate::model::shading::oracle::Cone;

/// Where light comes from.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum LightKind {
    /// A point light at a world position (no distance falloff: the lecture's equation has none).
    Point {
        /// World position.
        position: Vec3,
    },
    /// A light at infinity shining along `direction` (from the light towards the scene).
    Directional {
        /// Direction the light travels; need not be unit length.
        direction: Vec3,
    },
    /// A point light that shines in a cone about `direction` (glTF's KHR_lights_punctual spot light): at full
    /// strength within `inner` radians of its axis, dark beyond `outer`, between them glTF's smooth falloff
    /// ([`Cone`]). No distance falloff, as a point light.
    Spot {
        /// World position.
        position: Vec3,
        /// The axis the light shines along; need not be unit length.
        direction: Vec3,
        /// Half-angle of the full-strength cone, radians, 0 ≤ inner ≤ outer.
        inner: f32,
        /// Half-angle beyond which the light is dark, radians, at most π/2.
        outer: f32,
    },
}

/// A light source.
#[derive(Debug, Clone, PartialEq)]
pub struct Light {
    /// Point or directional.
    pub kind: LightKind,
    /// S_diff: colour reaching the diffuse term.
    pub diffuse: Vec3,
    /// S_spec: colour reaching the specular term.
    pub specular: Vec3,
    /// The spectra the scene file gave for its colours (none for RGB colours).
    pub spectra: Option<Arc<LightSpectra>>,
}

impl Light {
    /// A light of RGB colours `diffuse` and `specular`.
    pub fn rgb(kind: LightKind, diffuse: Vec3, specular: Vec3) -> Self {
        Self { kind, diffuse, specular, spectra: None }
    }

    /// The shader's homogeneous form: w = 1 a point at xyz (a point or spot light), w = 0 a direction towards
    /// the light.
    pub fn homogeneous(&self) -> Vec4 {
        match self.kind {
            LightKind::Point { position } | LightKind::Spot { position, .. } => position.extend(1.0),
            LightKind::Directional { direction } => (-direction.normalize_or_zero()).extend(0.0),
        }
    }

    /// A spot light's cone as the shader takes it: its unit axis, cos(outer) and 1 / (cos(inner) − cos(outer))
    /// (at most 1000: equal angles give a hard edge), all in f32 as the shader reads them.
    pub fn cone(&self) -> Option<Cone> {
        let LightKind::Spot { direction, inner, outer, .. } = self.kind else { return None };
        let (cos_inner, cos_outer) = (inner.cos(), outer.cos());
        let scale = 1.0 / (cos_inner - cos_outer).max(1e-3);
        let axis = direction.normalize_or_zero().as_dvec3();
        Some(Cone { axis, cos_outer: f64::from(cos_outer), scale: f64::from(scale) })
    }

    /// Checks colours and geometry are finite and a direction is not zero.
    pub fn validate(&self) -> Result<(), String> {
        crate::model::shading::check_colour("light colour S_diff", self.diffuse)?;
        crate::model::shading::check_colour("light colour S_spec", self.specular)?;
        match self.kind {
            LightKind::Point { position } if !position.is_finite() => {
                Err(format!("light position {position} is not finite"))
            }
            LightKind::Directional { direction } if !direction.is_finite() || direction.length_squared() < 1e-12 => {
                Err(format!("light direction {direction} must be finite and non-zero"))
            }
            LightKind::Spot { position, direction, inner, outer } => {
                if !position.is_finite() {
                    return Err(format!("light position {position} is not finite"));
                }
                if !direction.is_finite() || direction.length_squared() < 1e-12 {
                    return Err(format!("the spot light's direction {direction} must be finite and non-zero"));
                }
                let right = std::f32::consts::FRAC_PI_2;
                if !(inner.is_finite() && outer.is_finite() && 0.0 <= inner && inner <= outer && outer <= right) {
                    return Err(format!(
                        "the spot light's cone angles inner = {:.3}° and outer = {:.3}° must satisfy 0 ≤ inner ≤ \
                         outer ≤ 90°",
                        inner.to_degrees(),
                        outer.to_degrees()
                    ));
                }
                Ok(())
            }
            _ => Ok(()),
        }
    }
}
