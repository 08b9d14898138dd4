//! What gets rendered: camera, global ambient S_amb, lights, and objects (mesh + transform + material).

mod camera;
pub mod edit;
mod file;
mod file_colours;
pub mod framing;
pub mod geometry;
mod given;
mod gltf_file;
mod gltf_material;
mod gltf_uri;
mod light;
mod mesh;
pub mod mesh_order;
pub mod model_file;
mod mtl_maps;
pub mod obj;
pub mod obj_export;
mod open;
mod oracle_input;
mod orientation;
mod part;
mod ply;
pub mod primitives;
pub mod save;
mod spectra;
mod stl;
mod texture;

use std::path::{Path, PathBuf};
use std::sync::Arc;

use glam::{Mat3, Mat4, Vec3};

use crate::model::shading::{Material, Reflection, check_colour};

pub use camera::{Camera, FovAxis};
pub use file::{load_scene, parse_scene};
pub use given::{Given, GivenMetal, LightSpectra, SceneSpectra, SurfaceSpectra};
pub use light::{Light, LightKind};
pub use mesh::{Mesh, Vertex};
pub use model_file::is_model;
pub use orientation::{Axis, ModelView, Side, ViewChoice, parse_orbit, parse_view};
pub use primitives::{MAX_MESH_BYTES, MAX_TESSELLATION, Shape};
pub use texture::{
    MAX_TEXTURE_PIXELS, MAX_TEXTURE_SIDE, MipLevel, TermMaps, TexelEncoding, Texels, Texture, TextureError,
};

use crate::model::shading::VariantOverride;

/// Whether a transform is finite and its 3×3 part invertible at any scale: the determinant relative to the
/// product of the column lengths (1 for any rotation and uniform scale, 0 for a flattened axis), and a finite
/// inverse for the normal matrix. (An absolute determinant bound would reject a model scaled by 1e-4.)
fn invertible(transform: Mat4) -> bool {
    let m = Mat3::from_mat4(transform);
    let lengths = m.x_axis.length() * m.y_axis.length() * m.z_axis.length();
    transform.is_finite() && lengths > 0.0 && (m.determinant() / lengths).abs() > 1e-6 && m.inverse().is_finite()
}

/// The most lights the forward pass takes (the size of the uniform array in `shaders/include/scene.glsl`).
pub const MAX_LIGHTS: usize = 16;

/// A problem with a scene, mesh, material or texture file: the file, the line where it is known, what to fix.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{}{}: {message}", path.display(), line.map(|l| format!(":{l}")).unwrap_or_default())]
pub struct SceneError {
    /// The file at fault.
    pub path: PathBuf,
    /// 1-based line, where the parser knows it.
    pub line: Option<usize>,
    /// What is wrong and how to fix it.
    pub message: String,
}

impl SceneError {
    /// An error at `path` (and `line`).
    pub fn at(path: &Path, line: Option<usize>, message: impl Into<String>) -> Self {
        Self { path: path.to_path_buf(), line, message: message.into() }
    }

    /// A file that cannot be read.
    pub fn io(path: &Path, e: &std::io::Error) -> Self {
        let hint = if e.kind() == std::io::ErrorKind::NotFound {
            " — check the path (paths in a scene file are relative to the scene file)"
        } else {
            ""
        };
        Self::at(path, None, format!("cannot read: {e}{hint}"))
    }
}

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
    /// The parts of the variant this object always uses, whatever the render asks for.
    pub variant: VariantOverride,
    /// A diffuse texture modulating m_amb and m_diff.
    pub texture: Option<Arc<Texture>>,
    /// Maps of the ambient and emission terms.
    pub maps: TermMaps,
    /// The procedural shape and tessellation the mesh was made from (the demo re-tessellates these).
    pub shape: Option<(Shape, u32)>,
    /// The scene file's `normals` for this object, if it gave one: re-tessellation applies it again.
    pub normals: Option<geometry::NormalMode>,
    /// Which `[[object]]` table of the scene file it came from, counted from 0 (an OBJ file's parts share one).
    pub entry: usize,
    /// Which of the scene's lights the rasteriser lights it with: bit k for light k, every light by default
    /// ([`ALL_LIGHTS`]; a scene file's `lights = [0, 2]`). Live planning and `auto` drop the lights that cannot
    /// reach it enough to matter (studies::live::lights); the exact reference always uses every light.
    pub raster_lights: u32,
    /// The spectra the scene file gave for its material's colours (none for RGB colours).
    pub spectra: Option<Arc<SurfaceSpectra>>,
}

/// [`Object::raster_lights`] of an object lit by every light.
pub const ALL_LIGHTS: u32 = u32::MAX;

impl Object {
    /// The matrix normals are transformed by: the inverse transpose of the transform's upper 3×3.
    pub fn normal_matrix(&self) -> Mat3 {
        Mat3::from_mat4(self.transform).inverse().transpose()
    }

    /// Rebuilds a procedural shape's mesh at tessellation `t`, clamped to 1..=[`MAX_TESSELLATION`] and to the
    /// largest whose mesh fits [`MAX_MESH_BYTES`] (checked before building); returns the tessellation it has now,
    /// or `None`, changing nothing, for meshes from files.
    pub fn retessellate(&mut self, t: u32) -> Option<u32> {
        self.retessellate_within(t, MAX_MESH_BYTES)
    }

    /// [`Self::retessellate`] with the mesh held to `bytes` (and [`MAX_MESH_BYTES`]).
    pub fn retessellate_within(&mut self, t: u32, bytes: u64) -> Option<u32> {
        let (shape, current) = self.shape?;
        let t = t.clamp(1, MAX_TESSELLATION.min(shape.largest_tessellation_within(bytes)));
        if t != current {
            let mut mesh = shape.mesh(Some(t));
            if let Some(mode) = self.normals {
                mesh = geometry::apply_normals(&mesh, mode);
            }
            self.mesh = Arc::new(mesh_order::optimize_vertex_order(mesh));
            self.shape = Some((shape, t));
        }
        Some(t)
    }
}

/// The shaders' LIGHT_KINDS of `lights`: bit k set when the k-th is directional, bit 16 + k when it is a spot
/// light (a point light has neither).
fn light_kinds_mask<'a>(lights: impl Iterator<Item = &'a Light>) -> u32 {
    lights.enumerate().fold(0, |m, (k, l)| match l.kind {
        LightKind::Directional { .. } => m | 1 << k,
        LightKind::Spot { .. } => m | 1 << (16 + k),
        LightKind::Point { .. } => m,
    })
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
    /// Samples per pixel the scene asks to be rendered with (`msaa = 4`; `render --msaa` overrides it).
    pub msaa: crate::model::Samples,
    /// Up to [`MAX_LIGHTS`] lights.
    pub lights: Vec<Light>,
    /// What to draw.
    pub objects: Vec<Object>,
    /// The spectra the scene file gave for S_amb and the background.
    pub spectra: SceneSpectra,
}

impl Scene {
    /// The reflection model every object without its own `reflect` declares through its material (glTF's for a
    /// glTF file), if they all declare the same one.
    pub fn declared_reflection(&self) -> Option<Reflection> {
        let mut free = self.objects.iter().filter(|o| o.variant.reflection.is_none());
        let first = free.next()?.material.declared?;
        free.all(|o| o.material.declared == Some(first)).then_some(first)
    }

    /// The reflection model a render of this scene uses for objects without their own: `asked` (a `--reflect`),
    /// else the one the scene's materials declare ([`Self::declared_reflection`]), else Blinn-Phong.
    pub fn reflection(&self, asked: Option<Reflection>) -> Reflection {
        asked.or_else(|| self.declared_reflection()).unwrap_or(Reflection::BlinnPhong)
    }

    /// This scene with every procedural shape at tessellation `t` (`None`: as it is), each clamped as
    /// [`Object::retessellate`] clamps: the one scene-wide re-tessellation (bench, chart, stability, gallery).
    pub fn retessellated(&self, t: Option<u32>) -> Self {
        let mut scene = self.clone();
        if let Some(t) = t {
            scene.objects.iter_mut().for_each(|o| {
                o.retessellate(t);
            });
        }
        scene
    }

    /// Bit k set when light k (of the first [`MAX_LIGHTS`]) is directional: the shaders' LIGHT_KINDS.
    pub fn light_kinds(&self) -> u32 {
        light_kinds_mask(self.lights.iter().take(MAX_LIGHTS))
    }

    /// The lights the rasteriser lights `object` with, in order ([`Object::raster_lights`]).
    pub fn raster_lights<'a>(&'a self, object: &Object) -> impl Iterator<Item = &'a Light> + use<'a> {
        let mask = object.raster_lights;
        self.lights.iter().take(MAX_LIGHTS).enumerate().filter(move |(k, _)| mask & (1 << k) != 0).map(|(_, l)| l)
    }

    /// How many lights `object`'s pipeline loops over (LIGHT_COUNT) and which of them are directional
    /// (LIGHT_KINDS, bit k for its k-th light).
    pub fn light_constants(&self, object: &Object) -> (u32, u32) {
        (self.raster_lights(object).count() as u32, light_kinds_mask(self.raster_lights(object)))
    }

    /// Checks everything the GPU will read; the message names the object or light at fault.
    pub fn validate(&self) -> Result<(), String> {
        self.camera.validate()?;
        if self.lights.len() > MAX_LIGHTS {
            return Err(format!("{} lights: at most {MAX_LIGHTS} are supported", self.lights.len()));
        }
        for (name, c) in [("scene ambient", self.ambient), ("scene background", self.background)] {
            check_colour(name, c)?;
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
            if !invertible(o.transform) {
                return Err(format!("object {:?}: its transform is not finite or not invertible", o.name));
            }
        }
        Ok(())
    }
}
