//! What a model file loads into, whatever its format: named parts with normals, tangents, a material and a
//! texture, and the warnings met on the way.

use std::path::Path;
use std::sync::Arc;

use glam::Vec3;

use super::geometry::{NormalMode, apply_normals, compute_tangents, wind_as_normals};
use super::mesh::Mesh;
use super::texture::{TermMaps, Texture};
use crate::model::shading::Material;

/// One drawable piece of a model file.
#[derive(Debug, Clone)]
pub struct ModelPart {
    /// The part's name in the file (`object/material` where an OBJ object uses several materials).
    pub name: String,
    /// Triangles with normals and tangents.
    pub mesh: Mesh,
    /// Its material, mapped from the file's (or the default one).
    pub material: Material,
    /// Its colour texture (an MTL's `map_Kd`, glTF's base colour), when it loaded.
    pub texture: Option<Arc<Texture>>,
    /// Its ambient and emission maps (an MTL's `map_Ka` and `map_Ke`, glTF's emissive texture).
    pub maps: TermMaps,
    /// Whether the file had normals for this part (else they were computed).
    pub had_normals: bool,
}

/// The most parts of a model file drawn as objects of their own; past it, parts that look alike (one material,
/// the same textures) are joined into one object each, with a notice.
pub const MAX_SEPARATE_PARTS: usize = 1024;

/// The most parts a model file may have once alike parts are joined: each is an object with its own draw and,
/// in the exact reference, its own hierarchy.
pub const MAX_PARTS: usize = 4096;

/// Holds `loaded` to [`MAX_SEPARATE_PARTS`] objects where it can, joining alike parts, and refuses a file still
/// over [`MAX_PARTS`].
pub fn bound_parts(path: &Path, mut loaded: LoadedModel) -> Result<LoadedModel, super::SceneError> {
    let count = loaded.parts.len();
    if count <= MAX_SEPARATE_PARTS {
        return Ok(loaded);
    }
    let same = |a: &Option<Arc<Texture>>, b: &Option<Arc<Texture>>| match (a, b) {
        (Some(a), Some(b)) => Arc::ptr_eq(a, b),
        (a, b) => a.is_none() && b.is_none(),
    };
    let alike = |a: &ModelPart, b: &ModelPart| {
        a.material == b.material
            && a.had_normals == b.had_normals
            && same(&a.texture, &b.texture)
            && a.maps.each().iter().zip(b.maps.each()).all(|(x, y)| same(&x.cloned(), &y.cloned()))
    };
    let mut joined: Vec<ModelPart> = Vec::new();
    let mut joins: Vec<usize> = Vec::new();
    for part in std::mem::take(&mut loaded.parts) {
        match joined.iter().position(|j| alike(j, &part)) {
            Some(k) => {
                joined[k].mesh.append(part.mesh);
                joins[k] += 1;
            }
            None => {
                joined.push(part);
                joins.push(0);
            }
        }
        if joined.len() > MAX_PARTS {
            return Err(super::SceneError::at(
                path,
                None,
                format!(
                    "it has {count} parts, and more than {MAX_PARTS} of them differ in material or texture: \
                     shadelab draws at most {MAX_PARTS} parts of a file — join parts that share a material in a \
                     modelling tool"
                ),
            ));
        }
    }
    for (part, n) in joined.iter_mut().zip(&joins) {
        if *n > 0 {
            part.name = format!("{} (+{n} alike)", part.name);
        }
    }
    loaded.warnings.push(format!(
        "{}: its {count} parts are more than the {MAX_SEPARATE_PARTS} shadelab draws separately: those alike (one \
         material, the same textures) are joined, {} in all",
        path.display(),
        match joined.len() {
            1 => "one object".to_string(),
            n => format!("{n} objects"),
        }
    ));
    loaded.parts = joined;
    Ok(loaded)
}

/// A loaded model file.
#[derive(Debug, Clone, Default)]
pub struct LoadedModel {
    /// Its parts, in file order.
    pub parts: Vec<ModelPart>,
    /// What was wrong but survivable, each naming the file (and line where known).
    pub warnings: Vec<String>,
    /// The lights the file places (glTF's KHR_lights_punctual), in the model's space.
    pub lights: Vec<FileLight>,
    /// The cameras the file places (glTF's), in the model's space.
    pub cameras: Vec<FileCamera>,
}

/// A light a model file places, in its own units: framing turns its intensity into the lecture's S_diff and
/// S_spec for where the model is ([`FileLight::colour_at`]).
#[derive(Debug, Clone, PartialEq)]
pub struct FileLight {
    /// Where it is and which way it shines.
    pub kind: super::LightKind,
    /// Its linear RGB colour times its intensity: candela for a point or spot light, lux for a directional one.
    pub intensity: Vec3,
}

impl FileLight {
    /// S_diff = S_spec of the light for a model centred at `centre`: the irradiance it brings there over π (a
    /// white Lambertian surface facing it then shows the radiance glTF's viewers show), a point or spot light's
    /// I / d² taken at the model's centre, as the lecture's point lights do not fall off with distance.
    pub fn colour_at(&self, centre: Vec3, radius: f32) -> Vec3 {
        let irradiance = match self.kind {
            super::LightKind::Directional { .. } => self.intensity,
            super::LightKind::Point { position } | super::LightKind::Spot { position, .. } => {
                let d = (position - centre).length().max(radius * 0.01);
                self.intensity / (d * d)
            }
        };
        (irradiance / std::f32::consts::PI).clamp(Vec3::ZERO, Vec3::splat(crate::model::shading::MAX_COLOUR))
    }
}

/// A perspective camera a model file places (glTF's), in the model's space.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FileCamera {
    /// Where it is.
    pub position: Vec3,
    /// The unit direction it looks along.
    pub forward: Vec3,
    /// Its unit up.
    pub up: Vec3,
    /// Vertical field of view, degrees.
    pub fov_y_degrees: f32,
    /// Near plane distance.
    pub near: f32,
    /// Far plane distance (`None`: infinite, placed by framing beyond the model).
    pub far: Option<f32>,
}

/// A model part's mesh with its normals (the file's, `normals` overriding; computed where it has none) and
/// tangents; faces that wind against the file's normals are turned, with a warning.
pub(super) fn finish_mesh(
    path: &Path,
    part: &str,
    mesh: Mesh,
    had_normals: bool,
    normals: Option<NormalMode>,
    warnings: &mut Vec<String>,
) -> Mesh {
    let start = std::time::Instant::now();
    let mode = normals.unwrap_or(if had_normals { NormalMode::File } else { NormalMode::AUTO });
    // The file's normals are renormalised in place: a model of millions of triangles is not copied for it.
    let mut mesh = match mode {
        NormalMode::File => {
            let mut mesh = mesh;
            for v in &mut mesh.vertices {
                v.normal = glam::Vec3::from(v.normal).normalize_or_zero().into();
            }
            mesh
        }
        _ => apply_normals(&mesh, mode),
    };
    if mode == NormalMode::File {
        let turned = wind_as_normals(&mut mesh);
        if turned > 0 {
            warnings.push(format!(
                "{}: {turned} of {} faces of {part:?} wind clockwise seen from the side their normals face; turned \
                 so that their front is where the normals point",
                path.display(),
                mesh.triangle_count(),
            ));
        }
    }
    compute_tangents(&mut mesh);
    log::info!("{}: {part}: {mode:?} normals and tangents in {:.2} s", path.display(), start.elapsed().as_secs_f64());
    mesh
}

/// One part named after the file's stem, from a mesh read without materials (PLY, STL).
pub(super) fn single_part(
    path: &Path,
    mesh: Mesh,
    had_normals: bool,
    normals: Option<NormalMode>,
    mut warnings: Vec<String>,
) -> LoadedModel {
    let name = path.file_stem().map_or_else(|| "model".into(), |s| s.to_string_lossy().into_owned());
    let mesh = finish_mesh(path, &name, mesh, had_normals, normals, &mut warnings);
    let part =
        ModelPart { name, mesh, material: Material::default(), texture: None, maps: TermMaps::default(), had_normals };
    LoadedModel { parts: vec![part], warnings, ..LoadedModel::default() }
}
