//! Light sources: point and directional, each with S_diff and S_spec.

use std::sync::Arc;

use glam::{Vec3, Vec4};

use super::LightSpectra;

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

    /// The shader's homogeneous form: w = 1 a point at xyz, w = 0 a direction towards the light.
    pub fn homogeneous(&self) -> Vec4 {
        match self.kind {
            LightKind::Point { position } => position.extend(1.0),
            LightKind::Directional { direction } => (-direction.normalize_or_zero()).extend(0.0),
        }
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
            _ => Ok(()),
        }
    }
}
