//! Model files by extension — OBJ with its MTL (`obj.rs`, through tobj), glTF (`gltf_file.rs`, through the gltf
//! crate), PLY (`ply.rs`) and STL (`stl.rs`) — each loaded into parts with normals and tangents, the extension
//! checked before anything is parsed.

use std::path::{Path, PathBuf};

use super::geometry::NormalMode;
pub use super::part::{FileCamera, FileLight, LoadedModel, ModelPart};
use super::{SceneError, gltf_file, obj, ply, stl};

/// The model formats, by file extension.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ModelFormat {
    /// Wavefront OBJ (with MTL materials).
    Obj,
    /// glTF 2.0, JSON (`.gltf`) or binary (`.glb`).
    Gltf,
    /// Stanford PLY, ASCII or binary.
    Ply,
    /// STL, ASCII or binary.
    Stl,
}

/// The extensions [`ModelFormat::of`] knows, for messages.
pub const MODEL_EXTENSIONS: &str = ".obj, .gltf, .glb, .ply, .stl";

impl ModelFormat {
    /// The format `path`'s extension names (any case), if it names one.
    pub fn of(path: &Path) -> Option<Self> {
        let ext = path.extension()?.to_str()?.to_ascii_lowercase();
        match ext.as_str() {
            "obj" => Some(Self::Obj),
            "gltf" | "glb" => Some(Self::Gltf),
            "ply" => Some(Self::Ply),
            "stl" => Some(Self::Stl),
            _ => None,
        }
    }
}

/// Whether `path` names a model file ([`ModelFormat::of`]).
pub fn is_model(path: &Path) -> bool {
    ModelFormat::of(path).is_some()
}

/// Which file, as it is now, and which normals: what a kept model must match to be taken instead of a read.
type KeptKey = (PathBuf, u64, Option<std::time::SystemTime>, Option<NormalMode>);

/// The model framing read, kept for the scene that opens it next ([`keep`]).
static KEPT: std::sync::Mutex<Option<(KeptKey, LoadedModel)>> = std::sync::Mutex::new(None);

fn kept_key(path: &Path, normals: Option<NormalMode>) -> Option<KeptKey> {
    let meta = std::fs::metadata(path).ok()?;
    Some((std::fs::canonicalize(path).ok()?, meta.len(), meta.modified().ok(), normals))
}

/// Leaves `loaded`, what `load(path, normals)` returned, for the next such call to take instead of reading
/// and parsing the file again: opening a model frames it and then builds its scene, reading it once.
pub fn keep(path: &Path, normals: Option<NormalMode>, loaded: LoadedModel) {
    if let Some(key) = kept_key(path, normals) {
        *KEPT.lock().unwrap_or_else(|p| p.into_inner()) = Some((key, loaded));
    }
}

/// Loads the model file `path` by its extension (or takes what [`keep`] left for it). `normals` overrides the
/// normal source; `None` keeps the file's normals where it has them and computes [`NormalMode::AUTO`] normals
/// elsewhere.
pub fn load(path: &Path, normals: Option<NormalMode>) -> Result<LoadedModel, SceneError> {
    if let Some(key) = kept_key(path, normals) {
        let mut kept = KEPT.lock().unwrap_or_else(|p| p.into_inner());
        if kept.as_ref().is_some_and(|(k, _)| *k == key) {
            return Ok(kept.take().expect("matched above").1);
        }
    }
    let loaded = match ModelFormat::of(path) {
        Some(ModelFormat::Obj) => obj::load_obj(path, normals),
        Some(ModelFormat::Gltf) => gltf_file::load(path, normals),
        Some(ModelFormat::Ply) => ply::load(path, normals),
        Some(ModelFormat::Stl) => stl::load(path, normals),
        None => Err(SceneError::at(
            path,
            None,
            format!("not a model file shadelab reads: the extension must be one of {MODEL_EXTENSIONS}"),
        )),
    }?;
    super::part::bound_parts(path, loaded)
}
