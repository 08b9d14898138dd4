//! `--save-scene`: the scene made for an OBJ model, checked as an output before the command runs and written
//! only after it succeeded.

use std::path::{Path, PathBuf};

use anyhow::Context as _;

use super::args::ModelArgs;
use crate::model::scene::Scene;
use crate::model::scene::model_file::{MODEL_EXTENSIONS, ModelFormat};
use crate::util::check_writable;

/// With a model file as `scene`: says on stderr what the model holds in one line (with `verbose`, the whole scene
/// made for it, for the user to edit from; where the up axis is the default and the format has none of its own,
/// how to turn it), and with `--save-scene` checks that path as an output — a `.toml`, writable, not one of the
/// run's inputs (the model itself) and none of `outputs`, the files the command itself writes — and returns it with
/// the scene, for [`save_scene`] to write once the command succeeded: a run that fails writes nothing.
/// `--save-scene` without a model as the scene is an error.
pub fn scene_for_model(
    scene: Option<&str>,
    model: &ModelArgs,
    outputs: &[PathBuf],
    verbose: bool,
) -> anyhow::Result<Option<(PathBuf, String)>> {
    let save = model.save_scene.as_deref();
    let Some(obj) = scene.filter(|s| crate::model::scene::is_model(Path::new(s))) else {
        if save.is_some() {
            anyhow::bail!(
                "--save-scene needs a model file ({MODEL_EXTENSIONS}) as --scene (a scene file is already one)"
            );
        }
        return Ok(None);
    };
    let example = || Path::new(obj).with_extension("toml").display().to_string();
    if let Some(path) = save.filter(|p| p.extension().is_none_or(|e| !e.eq_ignore_ascii_case("toml"))) {
        anyhow::bail!("--save-scene {} must end in .toml: it is a scene file (e.g. {})", path.display(), example());
    }
    let opening = crate::util::spinner(format!("opening {obj}"));
    let (_, text) = Scene::source(obj)?;
    opening.finish_and_clear();
    if verbose {
        eprintln!("{text}");
    }
    // glTF is Y-up by its specification; OBJ, PLY and STL say nothing, and scans and CAD models are often Z-up.
    let gltf = ModelFormat::of(Path::new(obj)) == Some(ModelFormat::Gltf);
    let hints: Vec<&str> = [
        (save.is_none() && !verbose).then_some("-v prints the scene made for it"),
        (model.up.is_none() && !gltf).then_some("--up z if it lies on its side"),
    ]
    .into_iter()
    .flatten()
    .collect();
    let hint = if hints.is_empty() { String::new() } else { format!(" ({})", hints.join("; ")) };
    eprintln!("{}{hint}", Scene::model_summary(Path::new(obj))?);
    let Some(path) = save else { return Ok(None) };
    check_writable(path).with_context(|| format!("--save-scene {}", path.display()))?;
    if let Some(out) = outputs.iter().find(|o| crate::util::same_file(o, path)) {
        anyhow::bail!(
            "--save-scene {} is also where this command writes {}: give the scene its own name (e.g. {})",
            path.display(),
            out.display(),
            example()
        );
    }
    Ok(Some((path.to_path_buf(), text)))
}

/// Writes the scene [`scene_for_model`] returned.
pub fn save_scene((path, text): &(PathBuf, String)) -> anyhow::Result<()> {
    crate::util::write_atomic(path, text.as_bytes()).with_context(|| format!("cannot write {}", path.display()))?;
    eprintln!("wrote the scene to {}", path.display());
    Ok(())
}
