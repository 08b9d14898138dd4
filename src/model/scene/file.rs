//! Scene files (TOML): camera, global ambient, lights, objects (a procedural shape or an OBJ file) with a
//! transform, material overrides, a texture and per-object `interp` / `reflect`. The format is documented in
//! docs/scene-files.md; `assets/scenes/default.toml` is the embedded default scene. Unknown keys are errors, and every
//! error names the file and line.

use std::path::Path;
use std::sync::Arc;

use glam::{EulerRot, Mat4, Quat, Vec3};
use serde::Deserialize;

use super::file_colours::{ColourSpec, Role, Xyz, metal, resolve};
use super::geometry::NormalMode;
use super::primitives::Shape;
use super::{
    Camera, Light, LightKind, LightSpectra, Object, Scene, SceneError, SceneSpectra, SurfaceSpectra, TermMaps, Texels,
    Texture, TextureError,
};
use crate::model::shading::Material;
use crate::model::shading::{Interpolation, Reflection, VariantOverride};

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct SceneFile {
    name: Option<String>,
    ambient: Option<toml::Spanned<ColourSpec>>,
    background: Option<toml::Spanned<ColourSpec>>,
    msaa: Option<crate::model::Samples>,
    camera: CameraSpec,
    #[serde(default, rename = "light")]
    lights: Vec<toml::Spanned<LightSpec>>,
    #[serde(default, rename = "object")]
    objects: Vec<toml::Spanned<ObjectSpec>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct CameraSpec {
    position: Xyz,
    target: Xyz,
    up: Option<Xyz>,
    fov: Option<f32>,
    fov_axis: Option<super::FovAxis>,
    near: Option<f32>,
    far: Option<f32>,
}

#[derive(Deserialize, Clone, Copy, PartialEq)]
#[serde(rename_all = "lowercase")]
enum LightType {
    Point,
    Directional,
    Spot,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct LightSpec {
    #[serde(rename = "type")]
    kind: LightType,
    position: Option<Xyz>,
    direction: Option<Xyz>,
    /// A spot light's cone half-angles, degrees (default 0 and 45, glTF's).
    inner: Option<f32>,
    outer: Option<f32>,
    diffuse: Option<ColourSpec>,
    specular: Option<ColourSpec>,
}

#[derive(Deserialize, Clone, Copy)]
#[serde(rename_all = "lowercase")]
enum NormalSpec {
    File,
    Flat,
    Smooth,
    Auto,
}

#[derive(Deserialize)]
#[serde(untagged)]
enum ScaleSpec {
    Uniform(f32),
    Axes(Xyz),
}

#[derive(Deserialize, Default)]
#[serde(deny_unknown_fields)]
struct MaterialSpec {
    ambient: Option<ColourSpec>,
    diffuse: Option<ColourSpec>,
    specular: Option<ColourSpec>,
    emission: Option<ColourSpec>,
    /// A metal: a name or a file of wavelength, n, k rows.
    metal: Option<String>,
    shininess: Option<f32>,
    roughness: Option<f32>,
    ior: Option<f32>,
    isotropy: Option<f32>,
    opacity: Option<f32>,
    alpha_cutoff: Option<f32>,
    double_sided: Option<bool>,
    normal_scale: Option<f32>,
    normalized: Option<bool>,
    physical: Option<bool>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct ObjectSpec {
    name: Option<String>,
    shape: Option<Shape>,
    tessellation: Option<u32>,
    /// The model file (`mesh =`, or `obj =` as older scene files say).
    #[serde(alias = "mesh")]
    obj: Option<String>,
    normals: Option<NormalSpec>,
    translate: Option<Xyz>,
    rotate: Option<Xyz>,
    scale: Option<ScaleSpec>,
    interp: Option<Interpolation>,
    reflect: Option<Reflection>,
    texture: Option<String>,
    ambient_texture: Option<String>,
    emission_texture: Option<String>,
    normal_texture: Option<String>,
    /// The `[[light]]` tables (counted from 0) the rasteriser lights it with; all when missing.
    lights: Option<Vec<i64>>,
    #[serde(default)]
    material: MaterialSpec,
}

/// The [`Object::raster_lights`] mask of `lights = [...]` in a scene of `count` lights.
fn raster_lights(lights: Option<&[i64]>, count: usize) -> Result<u32, String> {
    let Some(lights) = lights else { return Ok(super::ALL_LIGHTS) };
    let mut mask = 0u32;
    for &k in lights {
        if k < 0 || k as usize >= count {
            return Err(format!(
                "lights = {lights:?}: {k} is no light of this scene — give the [[light]] tables by number, counted \
                 from 0 (this scene has {count})"
            ));
        }
        if mask & (1 << k) != 0 {
            return Err(format!("lights = {lights:?} names light {k} twice — give each once"));
        }
        mask |= 1 << k;
    }
    Ok(mask)
}

/// Reads and builds the scene file at `path`. Paths inside it are relative to its folder.
pub fn load_scene(path: &Path) -> Result<Scene, SceneError> {
    let text = crate::util::read_text_limited(path, crate::util::limits::SCENE, "scene file")
        .map_err(|e| SceneError::io(path, &e))?;
    parse_scene(&text, path)
}

/// Builds a scene from TOML `text`; `path` names it in errors and anchors its relative paths.
pub fn parse_scene(text: &str, path: &Path) -> Result<Scene, SceneError> {
    let file: SceneFile = toml::from_str(text).map_err(|e| {
        let line = e.span().map(|s| line_of(text, s.start));
        SceneError::at(path, line, e.message().trim().to_string())
    })?;
    let dir = path.parent().map(Path::to_path_buf).unwrap_or_default();
    let global = |spec: &Option<toml::Spanned<ColourSpec>>, key: &str| match spec {
        None => Ok((Vec3::ZERO, None)),
        Some(s) => resolve(s.get_ref(), Role::Light, &dir, key)
            .map_err(|e| SceneError::at(path, Some(line_of(text, s.span().start)), e)),
    };
    let (ambient, ambient_spectrum) = global(&file.ambient, "ambient")?;
    let (background, background_spectrum) = global(&file.background, "background")?;
    let c = file.camera;
    let defaults = Camera::default();
    let camera = Camera {
        position: c.position.into(),
        target: c.target.into(),
        up: c.up.map_or(defaults.up, Vec3::from),
        fov_y_degrees: c.fov.unwrap_or(defaults.fov_y_degrees),
        fov_axis: c.fov_axis.unwrap_or_default(),
        near: c.near.unwrap_or(defaults.near),
        far: c.far.unwrap_or(defaults.far),
    };
    let camera_line = text.lines().position(|l| l.trim() == "[camera]").map(|i| i + 1);
    camera.validate().map_err(|e| SceneError::at(path, camera_line, e))?;

    let mut lights = Vec::new();
    for (i, spanned) in file.lights.iter().enumerate() {
        let at = |message: String| {
            SceneError::at(path, Some(line_of(text, spanned.span().start)), format!("light {}: {message}", i + 1))
        };
        lights.push(light(spanned.get_ref(), &dir).map_err(at)?);
    }
    if lights.len() > super::MAX_LIGHTS {
        return Err(SceneError::at(
            path,
            None,
            format!("{} lights; at most {} are supported", lights.len(), super::MAX_LIGHTS),
        ));
    }

    let mut objects = Vec::new();
    let mut warnings = Vec::new();
    for (i, spanned) in file.objects.iter().enumerate() {
        let line = line_of(text, spanned.span().start);
        let here = |message: String| SceneError::at(path, Some(line), format!("object {}: {message}", i + 1));
        let mut built = object(spanned.get_ref(), i, &dir, &mut warnings).map_err(|e| match e {
            ObjectError::Here(message) => here(message),
            ObjectError::File(e) => e,
        })?;
        let mask = raster_lights(spanned.get_ref().lights.as_deref(), lights.len()).map_err(here)?;
        built.iter_mut().for_each(|o| o.raster_lights = mask);
        // Material values are checked here too, so their errors point at the object's table.
        for o in &built {
            o.material.validate().map_err(here)?;
        }
        objects.extend(built);
    }
    if objects.is_empty() {
        return Err(SceneError::at(path, None, "the scene has no objects — add an [[object]] table"));
    }
    warnings.into_iter().for_each(crate::util::notice);
    let name =
        file.name.unwrap_or_else(|| path.file_stem().map_or("scene".into(), |s| s.to_string_lossy().into_owned()));
    let scene = Scene {
        name,
        camera,
        ambient,
        background,
        msaa: file.msaa.unwrap_or_default(),
        lights,
        objects,
        spectra: SceneSpectra { ambient: ambient_spectrum, background: background_spectrum },
    };
    scene.validate().map_err(|e| SceneError::at(path, None, e))?;
    Ok(scene)
}

fn line_of(text: &str, offset: usize) -> usize {
    text[..offset.min(text.len())].matches('\n').count() + 1
}

fn light(spec: &LightSpec, dir: &Path) -> Result<Light, String> {
    let kind = match (spec.kind, spec.position, spec.direction) {
        (LightType::Point | LightType::Directional, ..) if spec.inner.is_some() || spec.outer.is_some() => {
            return Err("only a spot light (`type = \"spot\"`) takes `inner` and `outer` cone angles".into());
        }
        (LightType::Point, Some(p), None) => LightKind::Point { position: p.into() },
        (LightType::Directional, None, Some(d)) => LightKind::Directional { direction: d.into() },
        (LightType::Spot, Some(p), Some(d)) => LightKind::Spot {
            position: p.into(),
            direction: d.into(),
            inner: spec.inner.unwrap_or(0.0).to_radians(),
            outer: spec.outer.unwrap_or(45.0).to_radians(),
        },
        (LightType::Spot, _, _) => {
            return Err("a spot light takes `position = [x, y, z]` and `direction = [x, y, z]` (where it shines), \
                        and cone half-angles `inner` and `outer` in degrees (default 0 and 45)"
                .into());
        }
        (LightType::Point, _, _) => return Err("a point light takes `position = [x, y, z]` and no `direction`".into()),
        (LightType::Directional, _, _) => {
            return Err(
                "a directional light takes `direction = [x, y, z]` (where the light travels) and no `position`".into(),
            );
        }
    };
    let colour = |c: &Option<ColourSpec>, key: &str| match c {
        None => Ok((Vec3::ONE, None)),
        Some(c) => resolve(c, Role::Light, dir, key),
    };
    let (diffuse, diffuse_spectrum) = colour(&spec.diffuse, "diffuse")?;
    let (specular, specular_spectrum) = colour(&spec.specular, "specular")?;
    let spectra = LightSpectra { diffuse: diffuse_spectrum, specular: specular_spectrum };
    let spectra = (spectra != LightSpectra::default()).then(|| Arc::new(spectra));
    let light = Light { kind, diffuse, specular, spectra };
    light.validate()?;
    Ok(light)
}

/// Why an `[[object]]` failed: something in its own table, or an error in the OBJ file it names.
enum ObjectError {
    Here(String),
    File(SceneError),
}

impl From<String> for ObjectError {
    fn from(message: String) -> Self {
        Self::Here(message)
    }
}

/// Builds the objects of one `[[object]]` (an OBJ file gives one per part).
fn object(spec: &ObjectSpec, index: usize, dir: &Path, warnings: &mut Vec<String>) -> Result<Vec<Object>, ObjectError> {
    let transform = transform(spec)?;
    let variant = VariantOverride { interpolation: spec.interp, reflection: spec.reflect };
    let normals = spec.normals.map(|n| match n {
        NormalSpec::File => NormalMode::File,
        NormalSpec::Flat => NormalMode::Flat,
        NormalSpec::Smooth => NormalMode::Smooth { crease_degrees: 180.0 },
        NormalSpec::Auto => NormalMode::AUTO,
    });
    let texture = scene_texture(dir, "texture", spec.texture.as_deref())?;
    let ambient_map = scene_texture(dir, "ambient_texture", spec.ambient_texture.as_deref())?;
    let emission_map = scene_texture(dir, "emission_texture", spec.emission_texture.as_deref())?;
    let normal_map = scene_texture_as(dir, "normal_texture", spec.normal_texture.as_deref(), Texels::Data)?;
    let maps = |file: TermMaps| TermMaps {
        ambient: ambient_map.clone().or(file.ambient),
        emission: emission_map.clone().or(file.emission),
        normal: normal_map.clone().or(file.normal),
        metal_rough: file.metal_rough,
    };
    let default_name = |what: &str| spec.name.clone().unwrap_or_else(|| format!("{what} {}", index + 1));
    match (spec.shape, &spec.obj) {
        (Some(shape), None) => {
            let t = spec.tessellation;
            if let Some(t) = t.filter(|&t| t == 0 || t > super::MAX_TESSELLATION) {
                return Err(format!("tessellation {t} must be 1 to {}", super::MAX_TESSELLATION).into());
            }
            shape.check_budget(t.unwrap_or(shape.default_tessellation()))?;
            let mut mesh = shape.mesh(t);
            if let Some(mode) = normals {
                mesh = super::geometry::apply_normals(&mesh, mode);
            }
            let mesh = super::mesh_order::optimize_vertex_order(mesh);
            let (material, spectra) = overridden(Material::default(), &spec.material, dir)?;
            let name = default_name(shape.name());
            let shape = Some((shape, t.unwrap_or(shape.default_tessellation())));
            Ok(vec![Object {
                name,
                mesh: Arc::new(mesh),
                transform,
                material,
                variant,
                texture,
                maps: maps(TermMaps::default()),
                shape,
                normals,
                entry: index,
                raster_lights: crate::model::scene::ALL_LIGHTS,
                spectra,
            }])
        }
        (None, Some(file)) => {
            if spec.tessellation.is_some() {
                return Err("`tessellation` applies to shapes, not model files".to_string().into());
            }
            let loaded = super::model_file::load(&crate::util::tidy_path(&dir.join(file)), normals)
                .map_err(ObjectError::File)?;
            warnings.extend(loaded.warnings);
            // Named by the file's stem, never its path: names head tables and address objects in scripts.
            let stem = Path::new(file).file_stem().map(|s| s.to_string_lossy().into_owned());
            let base = spec.name.clone().unwrap_or_else(|| stem.unwrap_or_else(|| format!("obj {}", index + 1)));
            let many = loaded.parts.len() > 1;
            loaded
                .parts
                .into_iter()
                .map(|part| {
                    let (material, spectra) = overridden(part.material, &spec.material, dir)?;
                    Ok(Object {
                        name: if many { format!("{base}/{}", part.name) } else { base.clone() },
                        mesh: Arc::new(super::mesh_order::optimize_vertex_order(part.mesh)),
                        transform,
                        material,
                        variant,
                        texture: texture.clone().or(part.texture),
                        maps: maps(part.maps),
                        shape: None,
                        normals,
                        entry: index,
                        raster_lights: crate::model::scene::ALL_LIGHTS,
                        spectra,
                    })
                })
                .collect()
        }
        (Some(_), Some(_)) => Err("give either `shape` or `mesh`, not both".to_string().into()),
        (None, None) => Err(
            "needs `shape = \"sphere\"` (or plane, cube, torus, cylinder) or `mesh = \"model.obj\"` (.obj, .ply, .stl)"
                .to_string()
                .into(),
        ),
    }
}

fn transform(spec: &ObjectSpec) -> Result<Mat4, String> {
    let translate = spec.translate.map_or(Vec3::ZERO, Vec3::from);
    let [rx, ry, rz] = spec.rotate.map_or([0.0; 3], |r| r.0).map(f32::to_radians);
    let scale = match spec.scale {
        None => Vec3::ONE,
        Some(ScaleSpec::Uniform(s)) => Vec3::splat(s),
        Some(ScaleSpec::Axes(a)) => a.into(),
    };
    if !(translate.is_finite() && scale.is_finite() && rx.is_finite() && ry.is_finite() && rz.is_finite()) {
        return Err("translate, rotate and scale must be finite".into());
    }
    if scale.abs().min_element() < 1e-6 {
        return Err(format!("scale {scale} has a zero axis; the object would be flat and its normals undefined"));
    }
    let rotation = Quat::from_euler(EulerRot::ZYX, rz, ry, rx);
    Ok(Mat4::from_scale_rotation_translation(scale, rotation, translate))
}

/// The texture a scene's `key` names: `checker` (built in) or a file, which must be readable — the scene names it
/// itself, and rendering without it would not be what the file asks for.
fn scene_texture(dir: &Path, key: &str, name: Option<&str>) -> Result<Option<Arc<Texture>>, ObjectError> {
    scene_texture_as(dir, key, name, Texels::Colour)
}

/// [`scene_texture`] of a colour map or a data map (a normal map).
fn scene_texture_as(
    dir: &Path,
    key: &str,
    name: Option<&str>,
    texels: Texels,
) -> Result<Option<Arc<Texture>>, ObjectError> {
    let Some(name) = name else { return Ok(None) };
    if name == "checker" && texels == Texels::Colour {
        return Ok(Some(Arc::new(Texture::builtin_checker())));
    }
    match Texture::load_as(&crate::util::tidy_path(&dir.join(name)), texels) {
        Ok(t) => Ok(Some(Arc::new(t))),
        Err(TextureError::TooLarge(e)) => Err(e.into()),
        Err(TextureError::Unreadable(e)) => {
            Err(format!("{e} — fix the file, or change or remove the object's `{key}` key").into())
        }
    }
}

/// `m` with the scene file's overrides, and the spectra given among them. A metal reflects by its Fresnel term
/// alone: its m_diff is 0 and its m_amb what its lobe reflects of uniform light (its colour,
/// [`uniform_albedo`](crate::model::shading::albedo::uniform_albedo), times m_spec) unless the table gives them.
fn overridden(
    mut m: Material,
    spec: &MaterialSpec,
    dir: &Path,
) -> Result<(Material, Option<Arc<SurfaceSpectra>>), String> {
    let mut spectra = SurfaceSpectra::default();
    if let Some(source) = &spec.metal {
        let given = metal(source, dir, "material.metal")?;
        m.conductor = Some(given.rgb);
        m.ambient = Vec3::ZERO;
        m.diffuse = Vec3::ZERO;
        spectra.metal = Some(given);
    }
    type Colour<'a> = (&'a mut Vec3, &'a mut Option<super::Given>, &'a Option<ColourSpec>, Role, &'a str);
    let colours: [Colour; 4] = [
        (&mut m.ambient, &mut spectra.ambient, &spec.ambient, Role::Reflectance, "material.ambient"),
        (&mut m.diffuse, &mut spectra.diffuse, &spec.diffuse, Role::Reflectance, "material.diffuse"),
        (&mut m.specular, &mut spectra.specular, &spec.specular, Role::Reflectance, "material.specular"),
        (&mut m.emission, &mut spectra.emission, &spec.emission, Role::Light, "material.emission"),
    ];
    for (rgb, given, colour, role, key) in colours {
        if let Some(colour) = colour {
            (*rgb, *given) = resolve(colour, role, dir, key)?;
        }
    }
    m.shininess = spec.shininess.unwrap_or(m.shininess);
    m.roughness = spec.roughness.unwrap_or(m.roughness);
    m.ior = spec.ior.unwrap_or(m.ior);
    m.isotropy = spec.isotropy.unwrap_or(m.isotropy);
    m.opacity = spec.opacity.unwrap_or(m.opacity);
    m.alpha_cutoff = spec.alpha_cutoff.unwrap_or(m.alpha_cutoff);
    m.double_sided = spec.double_sided.unwrap_or(m.double_sided);
    m.normal_scale = spec.normal_scale.unwrap_or(m.normal_scale);
    m.normalized = spec.normalized.unwrap_or(m.normalized);
    m.physical = spec.physical.unwrap_or(m.physical);
    if spec.metal.is_some() && spec.ambient.is_none() {
        let f0 = m.fresnel().normal().as_vec3();
        m.ambient = m.specular * crate::model::shading::albedo::uniform_albedo(Vec3::ZERO, f0, m.roughness);
    }
    Ok((m, (!spectra.is_empty()).then(|| Arc::new(spectra))))
}
