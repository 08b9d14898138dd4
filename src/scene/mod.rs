//! What gets rendered: camera, global ambient S_amb, lights, and objects (mesh + transform + material).

mod camera;
pub mod geometry;
mod light;
mod material;
mod mesh;
pub mod primitives;

use std::sync::Arc;

use glam::{Mat3, Mat4, Vec3};

pub use camera::Camera;
pub use light::{Light, LightKind};
pub use material::Material;
pub use mesh::{Mesh, Vertex};

use crate::shading::Variant;

/// The most lights the forward pass takes (the size of the uniform array in `shaders/include/scene.glsl`).
pub const MAX_LIGHTS: usize = 16;

/// One drawable: a mesh placed in the world with a material.
#[derive(Debug, Clone)]
pub struct Object {
    /// Name for messages and debug labels.
    pub name: String,
    /// The triangles (shared between objects that use the same mesh).
    pub mesh: Arc<Mesh>,
    /// Object to world.
    pub transform: Mat4,
    /// Surface parameters.
    pub material: Material,
    /// A variant this object always uses, whatever the render asks for.
    pub variant: Option<Variant>,
}

impl Object {
    /// The matrix normals are transformed by: the inverse transpose of the transform's upper 3×3.
    pub fn normal_matrix(&self) -> Mat3 {
        Mat3::from_mat4(self.transform).inverse().transpose()
    }
}

/// A complete scene.
#[derive(Debug, Clone)]
pub struct Scene {
    /// Short name (used in output file names).
    pub name: String,
    /// The observer.
    pub camera: Camera,
    /// S_amb, the global ambient light.
    pub ambient: Vec3,
    /// Linear colour behind everything.
    pub background: Vec3,
    /// Up to [`MAX_LIGHTS`] lights.
    pub lights: Vec<Light>,
    /// What to draw.
    pub objects: Vec<Object>,
}

impl Scene {
    /// The embedded default scene: a glossy sphere on a plane under a point and a directional light.
    pub fn default_scene() -> Self {
        let sphere = Object {
            name: "sphere".into(),
            mesh: Arc::new(primitives::uv_sphere(1.0, 48, 24)),
            transform: Mat4::from_translation(Vec3::new(0.0, 1.0, 0.0)),
            material: Material {
                ambient: Vec3::new(0.75, 0.14, 0.08),
                diffuse: Vec3::new(0.75, 0.14, 0.08),
                specular: Vec3::ONE,
                shininess: 48.0,
                roughness: 0.25,
                ior: 1.5,
                isotropy: 0.3,
            },
            variant: None,
        };
        let floor = Object {
            name: "floor".into(),
            mesh: Arc::new(primitives::plane(8.0, 8)),
            transform: Mat4::IDENTITY,
            material: Material {
                ambient: Vec3::new(0.5, 0.5, 0.46),
                diffuse: Vec3::new(0.5, 0.5, 0.46),
                specular: Vec3::splat(0.3),
                shininess: 8.0,
                roughness: 0.6,
                ior: 1.5,
                isotropy: 1.0,
            },
            variant: None,
        };
        Self {
            name: "default".into(),
            camera: Camera::default(),
            ambient: Vec3::splat(0.12),
            background: Vec3::new(0.02, 0.022, 0.03),
            lights: vec![
                Light {
                    kind: LightKind::Point { position: Vec3::new(3.0, 4.5, 3.5) },
                    diffuse: Vec3::splat(0.85),
                    specular: Vec3::ONE,
                },
                Light {
                    kind: LightKind::Directional { direction: Vec3::new(0.7, -0.6, 0.2) },
                    diffuse: Vec3::new(0.2, 0.25, 0.38),
                    specular: Vec3::new(0.25, 0.3, 0.4),
                },
            ],
            objects: vec![sphere, floor],
        }
    }

    /// Checks everything the GPU will read; the message names the object or light at fault.
    pub fn validate(&self) -> Result<(), String> {
        self.camera.validate()?;
        if self.lights.len() > MAX_LIGHTS {
            return Err(format!("{} lights: at most {MAX_LIGHTS} are supported", self.lights.len()));
        }
        for (i, c) in [("ambient", self.ambient), ("background", self.background)] {
            if !c.is_finite() || c.min_element() < 0.0 {
                return Err(format!("scene {i} {c} must be finite and ≥ 0"));
            }
        }
        for (i, light) in self.lights.iter().enumerate() {
            light.validate().map_err(|e| format!("light {i}: {e}"))?;
        }
        if self.objects.is_empty() {
            return Err("the scene has no objects".into());
        }
        for o in &self.objects {
            o.mesh.validate().map_err(|e| format!("object {:?}: {e}", o.name))?;
            o.material.validate().map_err(|e| format!("object {:?}: {e}", o.name))?;
            if !o.transform.is_finite() || o.transform.determinant().abs() < 1e-12 {
                return Err(format!("object {:?}: its transform is not finite or not invertible", o.name));
            }
        }
        Ok(())
    }

    /// A built-in scene by name.
    pub fn builtin(name: &str) -> Result<Self, String> {
        match name {
            "default" => Ok(Self::default_scene()),
            other => Err(format!("unknown scene {other:?}; built-in scenes: default")),
        }
    }
}
