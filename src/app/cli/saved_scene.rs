//! `--save-scene`: the scene made for an OBJ model, checked as an output before the command runs and written
//! only after it succeeded.

use std::path::PathBuf;

use anyhow::Context as _;

use crate::model::scene::Scene;
use crate::util::check_writable;

/// With an OBJ model as `scene`, the scene made for it: printed on stderr when `save` is `None` (so the user can
/// edit from there), else checked as an output — writable, not one of the run's inputs (the model itself) and
/// none of `outputs`, the files the command itself writes — and returned, for [`save_scene`] to write once the
/// command succeeded: a run that fails writes nothing. `--save-scene` without an OBJ scene is an error.
pub fn scene_for_model(
    scene: Option<&str>,
    save: Option<&std::path::Path>,
    outputs: &[PathBuf],
) -> anyhow::Result<Option<(PathBuf, String)>> {
    let obj = scene.filter(|s| crate::model::scene::is_obj(std::path::Path::new(s)));
    match (obj, save) {
        (None, None) => Ok(None),
        (None, Some(_)) => anyhow::bail!("--save-scene needs an .obj model as --scene (a scene file is already one)"),
        (Some(obj), None) => {
            eprintln!("{}", Scene::source(obj)?.1);
            Ok(None)
        }
        (Some(obj), Some(path)) => {
            if path.extension().is_none_or(|e| !e.eq_ignore_ascii_case("toml")) {
                anyhow::bail!(
                    "--save-scene {} must end in .toml: it is a scene file (e.g. {})",
                    path.display(),
                    std::path::Path::new(obj).with_extension("toml").display()
                );
            }
            let (_, text) = Scene::source(obj)?;
            check_writable(path).with_context(|| format!("--save-scene {}", path.display()))?;
            if let Some(out) = outputs.iter().find(|o| crate::util::same_file(o, path)) {
                anyhow::bail!(
                    "--save-scene {} is also where this command writes {}: give the scene its own name (e.g. {})",
                    path.display(),
                    out.display(),
                    std::path::Path::new(obj).with_extension("toml").display()
                );
            }
            Ok(Some((path.to_path_buf(), text)))
        }
    }
}

/// Writes the scene [`scene_for_model`] returned.
pub fn save_scene((path, text): &(PathBuf, String)) -> anyhow::Result<()> {
    crate::util::write_atomic(path, text.as_bytes()).with_context(|| format!("cannot write {}", path.display()))?;
    eprintln!("wrote the scene to {}", path.display());
    Ok(())
}
