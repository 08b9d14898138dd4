//! What changes the demo's scene and views: settings by name (the script's `set` and the panel's edits), keys,
//! clicks (picking), opening and saving scene files, and uploading changed meshes (or restoring the scene the GPU
//! still holds when the device refuses them).

use std::path::{Path, PathBuf};

use anyhow::Context as _;
use glam::{Vec2, Vec3};
use winit::event_loop::ActiveEventLoop;

use super::app::App;
use super::controls::{Action, Controls, HELP, Orbit};
use super::lab::Edit;
use super::pick::PickAt;
use crate::model::scene::edit::Touched;
use crate::model::scene::{LightKind, Scene};

impl App {
    /// Applies a setting by name: a view setting (`view.N.…`, `views`, `space`) or a scene one
    /// (`scene::edit`). What the script's `set` and the panel do.
    pub fn set(&mut self, path: &str, values: &[&str]) -> anyhow::Result<()> {
        if path == "plan" || path.starts_with("plan.") {
            return self.set_plan(path, values);
        }
        if Controls::is_view_setting(path) {
            self.controls.set(path, values).map_err(anyhow::Error::msg)?;
        } else {
            self.scene.camera = self.orbit.camera();
            let before = self.scene.clone();
            // The edit applies to the scene as declared; the planner plans it again.
            let restored = self.planning.as_mut().is_some_and(|p| p.restore(&mut self.scene));
            let touched = crate::model::scene::edit::apply(&mut self.scene, path, values);
            let touched = match touched {
                Ok(t) => t,
                Err(e) => {
                    self.scene = before;
                    anyhow::bail!("{e}");
                }
            };
            match touched {
                Touched::Mesh => self.upload_or_restore(before)?,
                // The declared meshes are back: the GPU takes them too.
                _ if restored => self.upload_or_restore(before)?,
                _ => {}
            }
            if touched == Touched::Camera {
                self.orbit = Orbit::new(self.scene.camera);
            }
            // Materials, lights and colours are written into the uniforms every frame.
            if touched != Touched::Camera
                && let Some(p) = self.planning.as_mut()
            {
                p.restage(&self.scene);
            }
        }
        self.touch();
        Ok(())
    }

    pub fn act(&mut self, event_loop: &ActiveEventLoop, action: Action) -> anyhow::Result<()> {
        // What changes no view's pixels keeps the current measurement.
        let keeps = matches!(
            action,
            Action::Help
                | Action::Quit
                | Action::Screenshot
                | Action::SaveScene
                | Action::SavePlan
                | Action::TogglePanel
                | Action::ToggleLabels
        );
        if !keeps {
            self.touch();
        }
        if self.controls.apply(action) {
            return Ok(());
        }
        match action {
            Action::Quit => event_loop.exit(),
            Action::Help => println!("{HELP}"),
            Action::TogglePanel | Action::ToggleLabels => {
                if let Some(lab) = self.running.as_mut().map(|r| &mut r.lab) {
                    let flag = if action == Action::TogglePanel { &mut lab.panel } else { &mut lab.labels };
                    *flag = !*flag;
                }
            }
            Action::ResetCamera => {
                self.scene.camera = self.home;
                self.orbit = Orbit::new(self.home);
            }
            Action::SaveScene | Action::SavePlan => {
                let stem = crate::util::file_stem(&self.scene.name);
                let saved = if action == Action::SaveScene {
                    self.save(&PathBuf::from(format!("{stem}-edited.toml")))
                } else {
                    self.save_plan(&PathBuf::from(format!("{stem}-plan.toml")))
                };
                if let Err(e) = saved {
                    self.status = format!("cannot save: {e:#}");
                    eprintln!("{}", self.status);
                }
            }
            Action::Screenshot => {
                let path = PathBuf::from(format!(
                    "shadelab-demo-{}.png",
                    self.running.as_ref().map_or(0, |r| r.renderer.stats.frames)
                ));
                println!("screenshot: {}", path.display());
                self.status = format!("screenshot: {}", path.display());
                self.pending_screenshot = Some(path);
            }
            Action::Tessellation(step) => {
                if let Err(e) = self.retessellate(step) {
                    self.status = format!("{e:#}");
                    eprintln!("{}", self.status);
                }
            }
            Action::Shininess(factor) => {
                self.scene
                    .objects
                    .iter_mut()
                    .for_each(|o| o.material.shininess = (o.material.shininess * factor).clamp(0.0, 1e4));
            }
            Action::Roughness(delta) => {
                self.scene
                    .objects
                    .iter_mut()
                    .for_each(|o| o.material.roughness = (o.material.roughness + delta).clamp(0.0, 1.0));
            }
            Action::MoveLight { turn, lift } => {
                if let Some(light) = self.scene.lights.first_mut() {
                    light.kind = match light.kind {
                        LightKind::Point { position } => {
                            let p = glam::Quat::from_rotation_y(turn) * position + Vec3::Y * lift;
                            LightKind::Point { position: p }
                        }
                        LightKind::Directional { direction } => {
                            let d = glam::Quat::from_rotation_y(turn) * direction - Vec3::Y * lift * 0.2;
                            // A direction must not vanish (Light::validate; the shaders rely on it).
                            LightKind::Directional { direction: if d.length_squared() < 1e-12 { direction } else { d } }
                        }
                        // A spot light turns about the vertical with its aim, and rises.
                        LightKind::Spot { position, direction, inner, outer } => {
                            let turned = glam::Quat::from_rotation_y(turn);
                            LightKind::Spot {
                                position: turned * position + Vec3::Y * lift,
                                direction: turned * direction,
                                inner,
                                outer,
                            }
                        }
                    };
                }
            }
            _ => {}
        }
        Ok(())
    }

    /// Doubles (`step` > 0) or halves every procedural shape's tessellation, within
    /// [`super::LIVE_MESH_BYTES`] (and the device's mesh budget).
    fn retessellate(&mut self, step: i32) -> anyhow::Result<()> {
        let before = self.scene.clone();
        let mut changed = false;
        let budget = super::LIVE_MESH_BYTES.min(self.running.as_ref().map_or(u64::MAX, |r| r.ctx.limits.mesh_budget()));
        for o in &mut self.scene.objects {
            if let Some((shape, t)) = o.shape {
                let wanted = if step > 0 { t.saturating_mul(2) } else { t / 2 };
                let now = o.retessellate_within(wanted, budget);
                changed |= now != Some(t);
                if now.is_some_and(|n| n < wanted) {
                    self.status = format!(
                        "{}: tessellation stays at {} — a finer {} would take more than the {} MiB a mesh may take \
                         while the window redraws live (render, bench and chart take up to {} MiB)",
                        o.name,
                        now.unwrap_or(t),
                        shape.name(),
                        budget >> 20,
                        crate::model::scene::MAX_MESH_BYTES >> 20
                    );
                    println!("{}", self.status);
                }
            }
        }
        if changed {
            self.upload_or_restore(before)?;
        }
        Ok(())
    }

    /// Selects the object under window pixel `at` for the panel's material editor (nothing there: no change).
    pub fn click(&mut self, at: Vec2) {
        let Some((i, view)) = self.controls.layout.view_at(self.views_size[0], self.views_size[1], at) else { return };
        self.controls.focus = i;
        let Some(running) = self.running.as_mut() else { return };
        self.scene.camera = self.orbit.camera();
        let pick = PickAt {
            view,
            // Views have equal sizes: each one's aspect is the camera's.
            aspect: view[2] as f32 / view[3] as f32,
            variant: self.controls.visible()[i].variant,
            space: self.controls.space,
            pixel: [at.x as u32, at.y as u32],
        };
        match running.renderer.pick(&self.scene, &pick) {
            Ok(Some(object)) => {
                let name = &self.scene.objects[object].name;
                println!("selected object {object} ({name})");
                self.status = format!("selected {name}");
                running.lab.state.selected = object;
            }
            Ok(None) => {}
            Err(e) => {
                self.status = format!("cannot pick: {e}");
                eprintln!("{}", self.status);
            }
        }
    }

    /// Replaces the scene with the scene file or OBJ model at `path` (an OBJ framed as `--scene` frames it) and
    /// puts the camera where that scene's is.
    pub fn open(&mut self, path: &Path) -> anyhow::Result<()> {
        let source = Scene::source(&path.to_string_lossy())?;
        let scene = crate::model::scene::parse_scene(&source.1, &source.0)?;
        scene.validate().map_err(anyhow::Error::msg)?;
        let before = std::mem::replace(&mut self.scene, scene);
        self.upload_or_restore(before)?;
        println!("opened {} ({} objects)", path.display(), self.scene.objects.len());
        if let Some(p) = self.planning.as_mut() {
            p.forget();
            p.restage(&self.scene);
        }
        self.options.source = source;
        self.orbit = Orbit::new(self.scene.camera);
        self.home = self.scene.camera;
        if let Some(r) = self.running.as_mut() {
            r.lab.state.selected = 0;
        }
        Ok(())
    }

    /// Writes the scene as the user declared and edited it (camera included) as a scene file that reproduces it:
    /// each object's own variant, lights, mesh and tessellation, never live planning's choices (whose truth would
    /// be another scene).
    pub fn save(&mut self, path: &Path) -> anyhow::Result<()> {
        self.scene.camera = self.orbit.camera();
        let declared = match &self.planning {
            Some(p) => p.as_declared(&self.scene),
            None => self.scene.clone(),
        };
        self.write_scene(path, &declared, "the scene")
    }

    /// Writes live planning's plan — the scene as drawn now, each object at its planned variant, tessellation
    /// and lights — as a scene file (`render --scene` draws it as the window does).
    pub fn save_plan(&mut self, path: &Path) -> anyhow::Result<()> {
        if !self.planning.as_ref().is_some_and(|p| p.on) {
            anyhow::bail!("live planning is off: there is no plan to save (`set plan on`, or save the scene)");
        }
        if crate::util::same_file(path, &self.options.source.0) {
            anyhow::bail!(
                "{} is the scene being planned: the plan would replace it with another scene — give the plan another \
                 name",
                path.display()
            );
        }
        self.scene.camera = self.orbit.camera();
        let planned = self.scene.clone();
        self.write_scene(path, &planned, "live planning's plan")
    }

    fn write_scene(&mut self, path: &Path, scene: &Scene, what: &str) -> anyhow::Result<()> {
        crate::util::check_writable(path)?;
        let (source, text) = &self.options.source;
        let dir = source.parent().unwrap_or(Path::new("."));
        let saved = crate::model::scene::save::edited_scene_text(text, dir, scene).map_err(anyhow::Error::msg)?;
        crate::util::write_atomic(path, saved.as_bytes())
            .with_context(|| format!("cannot write {}", path.display()))?;
        println!("saved {what} as {}", path.display());
        self.status = format!("saved {}", path.display());
        Ok(())
    }

    /// Uploads the scene again after its meshes changed; when the device refuses it (a mesh over its limits),
    /// the scene goes back to `before`, which the GPU still holds, and the error says so.
    pub fn upload_or_restore(&mut self, before: Scene) -> anyhow::Result<()> {
        self.geometry += 1;
        self.touch();
        let Some(r) = self.running.as_mut() else { return Ok(()) };
        if let Err(e) = r.renderer.reupload(&self.scene) {
            self.scene = before;
            return Err(anyhow::Error::new(e).context("the device cannot take the change; the scene is as it was"));
        }
        Ok(())
    }

    /// Live planning's settings: `plan on|off`, `plan.tolerance T` (each object's FLIP mean over its own pixels, its
    /// tail bound tied to it; a view's mean under the image weight; above 0 and at most 1),
    /// `plan.pin NAME on|off` (the planner leaves a pinned object as it is).
    fn set_plan(&mut self, path: &str, values: &[&str]) -> anyhow::Result<()> {
        let on_off = |v: &str| match v {
            "on" | "true" => Ok(true),
            "off" | "false" => Ok(false),
            _ => Err(anyhow::anyhow!("{v:?} must be on or off")),
        };
        match (path, values) {
            ("plan", [v]) => self.set_planning(on_off(v)?),
            ("plan.tolerance", [v]) => {
                let t: f64 = v.parse().map_err(|_| anyhow::anyhow!("{v:?} is not a number"))?;
                crate::studies::live::check_tolerance(t).map_err(anyhow::Error::msg)?;
                if self.planning.is_none() {
                    self.set_planning(true);
                }
                if let Some(p) = self.planning.as_mut() {
                    p.tolerance = t;
                }
            }
            ("plan.pin", [name, v]) => {
                let pin = on_off(v)?;
                let p = self
                    .planning
                    .as_mut()
                    .ok_or_else(|| anyhow::anyhow!("live planning is off: `set plan on` first"))?;
                let unit =
                    p.units.iter_mut().find(|u| u.name == *name).ok_or_else(|| {
                        anyhow::anyhow!("no object {name:?} (the objects are named in the scene file)")
                    })?;
                unit.pinned = pin;
            }
            _ => {
                anyhow::bail!("live planning takes `plan on|off`, `plan.tolerance VALUE` and `plan.pin OBJECT on|off`")
            }
        }
        self.touch();
        Ok(())
    }

    /// Applies the panel's edits; a refused one is shown in the panel, not fatal.
    pub fn apply_edits(&mut self, event_loop: &ActiveEventLoop, edits: Vec<Edit>) -> anyhow::Result<()> {
        for edit in edits {
            match edit {
                Edit::Set(path, values) => {
                    let values: Vec<&str> = values.iter().map(String::as_str).collect();
                    if let Err(e) = self.set(&path, &values) {
                        self.status = format!("{e:#}");
                    }
                }
                Edit::Act(action) => self.act(event_loop, action)?,
            }
        }
        Ok(())
    }
}
