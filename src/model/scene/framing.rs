//! Opening a model as it is: `--scene model.obj` (or .ply, .stl) becomes a scene file whose camera frames the mesh's bounding
//! box (near and far from its extent, so a model in millimetres or kilometres is neither clipped nor lost) and
//! whose lights are the default scene's, placed relative to the model's size. The text is what gets parsed, so
//! printing or saving it gives the user a scene file that reproduces the render exactly.

use std::path::Path;

use glam::Vec3;

use super::{LightKind, ModelView, Scene, SceneError, model_file};

/// The field of view of the framing camera across the image's shorter side, degrees.
const FOV_DEGREES: f32 = 45.0;

/// How models opened from now on are seen (the command line's `--up`, `--view` and `--orbit`).
static MODEL_VIEW: std::sync::Mutex<ModelView> =
    std::sync::Mutex::new(ModelView { up: super::Axis::Y, side: None, orbit: None, camera: None });

/// Sets how models opened from now on are seen: the command line does so once, before it opens one.
pub fn set_model_view(view: ModelView) {
    *MODEL_VIEW.lock().unwrap_or_else(|p| p.into_inner()) = view;
}

fn model_view() -> ModelView {
    *MODEL_VIEW.lock().unwrap_or_else(|p| p.into_inner())
}

/// The smallest and largest bounding radius a model opened as it is may have. Below, the eye and the lights
/// (placed a radius or more from the surface) come nearer than the shaders' guards allow a direction to be taken
/// (a squared distance of 1e-12, `MIN_LENGTH2` in illumination.glsl and the oracle): the view and the lights would
/// be dropped. Above, the squared distances the equation takes overflow f32 (the camera stands about three radii
/// away).
pub const MODEL_RADIUS: (f32, f32) = (1e-5, 1e18);
/// How small a model may be against its distance from the origin: below, its f32 coordinates (about 7 digits)
/// cannot place a camera a few radii away from its centre.
pub const MODEL_RADIUS_PER_DISTANCE: f32 = 1e-5;

/// Whether a mesh with this bounding sphere can be framed and lit in f32, or why not, in terms of the mesh.
fn check_extent(centre: glam::DVec3, radius: f64) -> Result<(), String> {
    let (least, most) = (f64::from(MODEL_RADIUS.0), f64::from(MODEL_RADIUS.1));
    // Three significant digits, in f64: a size past f32's largest is still a number.
    let across = format!("{:.2e}", 2.0 * radius);
    if !radius.is_finite() || !centre.is_finite() {
        return Err("its vertices reach beyond f32's range (a coordinate is infinite)".into());
    }
    if radius == 0.0 {
        return Err("the mesh has no extent (all its vertices are one point)".into());
    }
    let fix = "scale its coordinates (or write a scene file with `scale =` for the object and a camera of your own)";
    if radius < least || radius > most {
        return Err(format!(
            "the mesh is {across} units across; a model opened as it is must be {:e} to {:e} units across, so that \
             the lighting's squared distances stay within what its f32 equation takes — {fix}",
            2.0 * least as f32,
            2.0 * most as f32
        ));
    }
    if radius < centre.length() * f64::from(MODEL_RADIUS_PER_DISTANCE) {
        return Err(format!(
            "the mesh is {across} units across but {:e} units from the origin; f32 coordinates place a camera near a \
             model only when it is at least {MODEL_RADIUS_PER_DISTANCE:e} of its distance across — move its \
             vertices nearer the origin or {fix}",
            centre.length() as f32
        ));
    }
    Ok(())
}

/// A TOML number that reads back as exactly `v`.
fn number(v: f32) -> String {
    format!("{v:?}")
}

fn triple(v: Vec3) -> String {
    format!("[{}, {}, {}]", number(v.x), number(v.y), number(v.z))
}

/// What an opened model holds, in one line for the user.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ModelSummary {
    /// The file's name.
    pub file: String,
    /// Triangles in all parts.
    pub triangles: u64,
    /// Parts (an object, or one material of an object).
    pub parts: usize,
    /// Parts with a material from the MTL file.
    pub materials: usize,
    /// Parts with a texture that loaded.
    pub textures: usize,
    /// Parts drawn as cut-outs (alpha-tested).
    pub cutouts: usize,
    /// Parts whose normals were computed (the file had none).
    pub computed_normals: usize,
    /// The up axis the model was seen with.
    pub up: super::Axis,
    /// Lights the file places (they light the scene instead of the default scene's).
    pub lights: usize,
    /// Perspective cameras the file places (`--view camera:N`).
    pub cameras: usize,
}

impl std::fmt::Display for ModelSummary {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let count = |n: usize, one: &str, many: &str| format!("{n} {}", if n == 1 { one } else { many });
        write!(
            f,
            "{}: {} triangles in {}, {}, {}",
            self.file,
            self.triangles,
            count(self.parts, "part", "parts"),
            count(self.materials, "with a material", "with materials"),
            count(self.textures, "textured", "textured"),
        )?;
        if self.cutouts > 0 {
            write!(f, " ({} cut out)", self.cutouts)?;
        }
        if self.computed_normals > 0 {
            write!(f, ", normals computed for {}", count(self.computed_normals, "part", "parts"))?;
        }
        if self.lights > 0 {
            write!(f, ", lit by its {}", count(self.lights, "light", "lights"))?;
        }
        if self.cameras > 0 {
            write!(f, ", {} (--view camera:0…)", count(self.cameras, "camera", "cameras"))?;
        }
        write!(f, "; up {}", self.up)
    }
}

/// The scene file text that frames the model file at `path`, and what the model holds. The last one made is kept (keyed
/// by the file's path, size and modification time), so a command that prints the summary and then opens the scene
/// frames it once.
pub fn scene_text_for_model(path: &Path) -> Result<(String, ModelSummary), SceneError> {
    type Key = (std::path::PathBuf, u64, Option<std::time::SystemTime>, ModelView);
    static LAST: std::sync::Mutex<Option<(Key, String, ModelSummary)>> = std::sync::Mutex::new(None);
    let view = model_view();
    let key = std::fs::metadata(path).ok().map(|m| (path.to_path_buf(), m.len(), m.modified().ok(), view));
    let mut last = LAST.lock().unwrap_or_else(|p| p.into_inner());
    if let (Some(key), Some((k, text, summary))) = (&key, last.as_ref())
        && key == k
    {
        return Ok((text.clone(), summary.clone()));
    }
    let (text, summary) = frame(path, &view)?;
    *last = key.map(|k| (k, text.clone(), summary.clone()));
    Ok((text, summary))
}

/// The scene that frames the model file at `path` as `view` says, whatever view the command line set for the
/// process ([`set_model_view`]): for a library user, or a test running beside others.
pub fn open_model_as(path: &Path, view: &ModelView) -> Result<super::Scene, SceneError> {
    let (text, _) = frame(path, view)?;
    super::parse_scene(&text, &path.with_extension("obj.toml"))
}

/// The file's camera `n` as a scene camera aimed along its view (its target where the view passes the model's
/// centre, at least a radius ahead), its far plane beyond the model where the file gives none.
fn file_camera(
    cameras: &[model_file::FileCamera],
    n: usize,
    centre: Vec3,
    radius: f32,
) -> Result<super::Camera, String> {
    let c = cameras.get(n).ok_or_else(|| match cameras.len() {
        0 => "--view camera:N: the file places no perspective camera — choose a side (front, back, left, right, \
              top, bottom) or leave --view out"
            .to_string(),
        1 => format!("--view camera:{n}: the file has one perspective camera, camera:0"),
        k => format!("--view camera:{n}: the file has {k} perspective cameras, camera:0 to camera:{}", k - 1),
    })?;
    let ahead = (centre - c.position).dot(c.forward).max(radius);
    let reach = (centre - c.position).length() + radius;
    let near = c.near.max(reach * 1e-6);
    let camera = super::Camera {
        position: c.position,
        target: c.position + c.forward * ahead,
        up: c.up,
        fov_y_degrees: c.fov_y_degrees,
        fov_axis: super::FovAxis::Vertical,
        near,
        far: c.far.unwrap_or(reach * 1.5).max(near * 2.0),
    };
    camera.validate().map(|()| camera).map_err(|e| format!("--view camera:{n}: {e}"))
}

fn frame(path: &Path, view: &ModelView) -> Result<(String, ModelSummary), SceneError> {
    let loaded = model_file::load(path, None)?;
    let summary = ModelSummary {
        file: path.file_name().map_or_else(|| path.display().to_string(), |n| n.to_string_lossy().into_owned()),
        triangles: loaded.parts.iter().map(|p| p.mesh.triangle_count() as u64).sum(),
        parts: loaded.parts.len(),
        materials: loaded.parts.iter().filter(|p| p.material != crate::model::shading::Material::default()).count(),
        textures: loaded.parts.iter().filter(|p| p.texture.is_some()).count(),
        cutouts: loaded.parts.iter().filter(|p| p.material.is_cutout()).count(),
        computed_normals: loaded.parts.iter().filter(|p| !p.had_normals).count(),
        up: view.up,
        lights: loaded.lights.len().min(super::MAX_LIGHTS),
        cameras: loaded.cameras.len(),
    };
    // In f64, so that a size past f32's squares (1e20) or below them (1e-30) is measured, not overflowed.
    let points = || {
        loaded.parts.iter().flat_map(|p| p.mesh.vertices.iter().map(|v| glam::DVec3::from(v.position.map(f64::from))))
    };
    let (lo, hi) =
        points().fold((glam::DVec3::INFINITY, glam::DVec3::NEG_INFINITY), |(lo, hi), p| (lo.min(p), hi.max(p)));
    // The box's centre, and the sphere about it that holds every vertex (tighter than the box's half diagonal).
    let centre = (lo + hi) / 2.0;
    let radius = points().map(|p| (p - centre).length()).fold(0.0, f64::max);
    check_extent(centre, radius).map_err(|e| SceneError::at(path, None, e))?;
    let (centre, radius) = (centre.as_vec3(), radius as f32);
    // The bounding sphere fits the field of view with a margin, which spans the image's shorter side, so it fits
    // both ways whatever the aspect; near and far bracket it.
    let distance = radius / (FOV_DEGREES.to_radians() / 2.0).sin() * 1.15;
    let (direction, up) = view.direction_and_up();
    let framed = super::Camera {
        position: centre + direction * distance,
        target: centre,
        up,
        fov_y_degrees: FOV_DEGREES,
        fov_axis: super::FovAxis::Shorter,
        near: (distance - radius) * 0.5,
        far: (distance + radius) * 1.5,
    };
    let camera = match view.camera {
        None => framed,
        Some(n) => file_camera(&loaded.cameras, n, centre, radius).map_err(|e| SceneError::at(path, None, e))?,
    };
    let defaults = Scene::default_scene();
    let absolute = std::path::absolute(path).unwrap_or_else(|_| path.to_path_buf());
    let file = toml::Value::String(absolute.display().to_string()).to_string();
    let lit =
        if loaded.lights.is_empty() { "the default scene's lights placed for its size" } else { "the file's lights" };
    let mut text = format!(
        "# The scene `shadelab --scene {name}{flags}` uses: the camera frames the mesh's bounds (centre {c}, radius \
         {r}){seen}, {lit}. Edit and pass this file as --scene.\n\
         name = {stem}\nambient = {ambient}\nbackground = {background}\n\n[camera]\nposition = {eye}\n\
         target = {target}\nup = {up}\nfov = {fov}\nfov_axis = \"{axis}\"\nnear = {near}\nfar = {far}\n",
        name = path.display().to_string().escape_debug(),
        flags = Some(view.flags()).filter(|f| !f.is_empty()).map_or(String::new(), |f| format!(" {f}")),
        seen = view.camera.map_or(String::new(), |n| format!(", seen from the file's camera {n}")),
        up = triple(camera.up),
        c = triple(centre),
        r = number(radius),
        stem = toml::Value::String(crate::util::file_stem(&path.file_stem().unwrap_or_default().to_string_lossy())),
        ambient = triple(defaults.ambient),
        background = triple(defaults.background),
        eye = triple(camera.position),
        target = triple(camera.target),
        fov = number(camera.fov_y_degrees),
        axis = if camera.fov_axis == super::FovAxis::Shorter { "shorter" } else { "vertical" },
        near = number(camera.near),
        far = number(camera.far),
    );
    let write_light = |text: &mut String, kind: LightKind, diffuse: Vec3, specular: Vec3| {
        let place = match kind {
            LightKind::Point { position } => format!("type = \"point\"\nposition = {}", triple(position)),
            LightKind::Directional { direction } => {
                format!("type = \"directional\"\ndirection = {}", triple(direction))
            }
            LightKind::Spot { position, direction, inner, outer } => format!(
                "type = \"spot\"\nposition = {}\ndirection = {}\ninner = {}\nouter = {}",
                triple(position),
                triple(direction),
                number(inner.to_degrees()),
                number(outer.to_degrees())
            ),
        };
        *text += &format!("\n[[light]]\n{place}\ndiffuse = {}\nspecular = {}\n", triple(diffuse), triple(specular));
    };
    if loaded.lights.is_empty() {
        // The default scene's lights sit about two of its units from what its camera looks at; here, two radii.
        let reach = radius / 2.0;
        for light in &defaults.lights {
            let kind = match light.kind {
                LightKind::Point { position } => {
                    LightKind::Point { position: centre + view.place(position - defaults.camera.target) * reach }
                }
                LightKind::Directional { direction } => LightKind::Directional { direction: view.place(direction) },
                LightKind::Spot { position, direction, inner, outer } => LightKind::Spot {
                    position: centre + view.place(position - defaults.camera.target) * reach,
                    direction: view.place(direction),
                    inner,
                    outer,
                },
            };
            write_light(&mut text, kind, light.diffuse, light.specular);
        }
    } else {
        // The file's lights as it places them, their intensity the lecture's colour where the model is.
        for light in loaded.lights.iter().take(super::MAX_LIGHTS) {
            let colour = light.colour_at(centre, radius);
            write_light(&mut text, light.kind, colour, colour);
        }
    }
    text += &format!("\n[[object]]\nmesh = {file}\n");
    // The scene this text makes opens the same file with the same normals: it takes this read.
    model_file::keep(path, None, loaded);
    Ok((text, summary))
}
