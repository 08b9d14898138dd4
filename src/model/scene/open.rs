//! Opening a scene by name or path: the built-in scene, a scene file, or a model file framed as it is.

use std::path::{Path, PathBuf};

use super::framing;
use super::model_file::{MODEL_EXTENSIONS, is_model};
use super::{Scene, SceneError, load_scene, parse_scene};

/// The text of the default scene, compiled into the binary.
const DEFAULT_SCENE: &str = include_str!("../../../assets/scenes/default.toml");

impl Scene {
    /// The embedded default scene (`assets/scenes/default.toml`): a glossy sphere on a plane under a point and
    /// a directional light.
    pub fn default_scene() -> Self {
        parse_scene(DEFAULT_SCENE, Path::new("assets/scenes/default.toml"))
            .expect("the embedded default scene is valid")
    }
    /// The path and text of a built-in scene (`default`), a scene file, or the scene that frames a model file
    /// ([`framing`]): what [`Scene::open`] parses.
    pub fn source(name_or_path: &str) -> Result<(PathBuf, String), SceneError> {
        if name_or_path == "default" {
            return Ok((PathBuf::from("assets/scenes/default.toml"), DEFAULT_SCENE.to_string()));
        }
        let path = Path::new(name_or_path);
        if is_model(path) {
            return Ok((path.with_extension("obj.toml"), framing::scene_text_for_model(path)?.0));
        }
        let text = crate::util::read_text_limited(path, crate::util::limits::SCENE, "scene file")
            .map_err(|e| SceneError::io(path, &e))?;
        Ok((path.to_path_buf(), text))
    }

    /// What the model file `path` holds, in one line ([`framing::ModelSummary`]).
    pub fn model_summary(path: &Path) -> Result<framing::ModelSummary, SceneError> {
        framing::scene_text_for_model(path).map(|(_, summary)| summary)
    }

    /// A built-in scene by name (`default`), a scene file by path (`.toml`, or no extension), or a model file
    /// framed as [`framing`] says; any other extension is an error that lists the ones read.
    pub fn open(name_or_path: &str) -> Result<Self, SceneError> {
        let path = Path::new(name_or_path);
        match name_or_path {
            "default" => Ok(Self::default_scene()),
            _ if is_model(path) => {
                let (scene_path, text) = Self::source(name_or_path)?;
                parse_scene(&text, &scene_path)
            }
            _ if path.extension().is_some_and(|e| e.eq_ignore_ascii_case("toml")) => load_scene(path),
            // A scene file may lack an extension; a name that is no file, or has another extension, is neither.
            _ if path.extension().is_none() && path.exists() => load_scene(path),
            _ => Err(SceneError::at(
                path,
                None,
                format!(
                    "neither a built-in scene (default), a scene file (.toml) nor a model file ({}) — give one of \
                     those",
                    MODEL_EXTENSIONS
                ),
            )),
        }
    }
}
