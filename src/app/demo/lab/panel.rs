//! The side panel: views (interpolation, reflection, terms, what each shows), the selected object's material and
//! tessellation, the lights and S_amb, the camera, a plot of the last seconds of GPU time per view, and save.
//! Widgets edit copies of the values; a change becomes an [`Edit`] by name, applied by the demo.

use egui::{Color32, Pos2, Rect, Sense, Stroke, Ui, Vec2};
use glam::Vec3;

use super::widgets::{colour_edit, combo, vec3_edit};
use super::{Edit, HISTORY_SECONDS, LabInput, LabState};
use crate::app::demo::controls::{Action, Shows};
use crate::model::scene::{Given, LightKind, MAX_LIGHTS, MAX_TESSELLATION};
use crate::model::shading::{Interpolation, Reflection, Terms};

/// Colours of the views' lines in the plot.
const VIEW_COLOURS: [Color32; 4] = [
    Color32::from_rgb(240, 200, 80),
    Color32::from_rgb(100, 180, 255),
    Color32::from_rgb(120, 220, 120),
    Color32::from_rgb(240, 110, 160),
];

fn set(edits: &mut Vec<Edit>, path: impl Into<String>, values: Vec<String>) {
    edits.push(Edit::Set(path.into(), values));
}

fn numbers(v: Vec3) -> Vec<String> {
    v.to_array().iter().map(|x| x.to_string()).collect()
}

/// Shows the panel on the right; returns its rectangle.
pub fn show(ui: &mut Ui, lab: &mut LabState, input: &LabInput<'_>, edits: &mut Vec<Edit>) -> Rect {
    egui::Panel::right("lab panel")
        .resizable(true)
        .default_size(330.0)
        .show(ui, |ui| {
            egui::ScrollArea::vertical().show(ui, |ui| {
                ui.heading("shadelab lab");
                ui.label("F1 hides this panel; the keys keep working (H lists them).");
                views(ui, input, edits);
                planning(ui, input, edits);
                object(ui, lab, input, edits);
                lights(ui, input, edits);
                camera(ui, input, edits);
                timing(ui, lab, input);
                egui::CollapsingHeader::new("Keys and mouse").default_open(false).show(ui, |ui| {
                    ui.label(egui::RichText::new(crate::app::demo::controls::HELP).monospace().size(11.0));
                });
                ui.separator();
                ui.horizontal(|ui| {
                    if ui.button("save scene (W)").clicked() {
                        edits.push(Edit::Act(Action::SaveScene));
                    }
                    if ui.button("screenshot (P)").clicked() {
                        edits.push(Edit::Act(Action::Screenshot));
                    }
                });
                if !input.status.is_empty() {
                    ui.label(input.status);
                }
            });
        })
        .response
        .rect
}

fn views(ui: &mut Ui, input: &LabInput<'_>, edits: &mut Vec<Edit>) {
    egui::CollapsingHeader::new("Views").default_open(true).show(ui, |ui| {
        let controls = input.controls;
        ui.horizontal(|ui| {
            ui.label("views");
            let count = controls.layout.count();
            for n in 1..=4 {
                if ui.selectable_label(count == n, n.to_string()).clicked() && count != n {
                    set(edits, "views", vec![n.to_string()]);
                }
            }
            let mut screen = controls.space == crate::model::shading::InterpSpace::Screen;
            if ui.checkbox(&mut screen, "screen-space (N)").changed() {
                set(edits, "space", vec![if screen { "screen" } else { "perspective" }.into()]);
            }
        });
        ui.horizontal(|ui| {
            let mut spectral = controls.truth == crate::studies::truth::ColourModel::Spectral;
            let tip = "measure the views against the spectral reference: light carried per wavelength, so the \
                       error includes what RGB costs";
            if ui.checkbox(&mut spectral, "spectral truth (T)").on_hover_text(tip).changed() {
                set(edits, "truth", vec![if spectral { "spectral" } else { "rgb" }.into()]);
            }
        });
        let count = controls.visible().len();
        for (i, view) in controls.visible().iter().enumerate() {
            ui.horizontal(|ui| {
                ui.label(format!("{i}"));
                if let Some(v) = combo(ui, ("interp", i), Interpolation::ALL, view.variant.interpolation) {
                    set(edits, format!("view.{i}.interp"), vec![v.to_string()]);
                }
                if let Some(v) = combo(ui, ("reflect", i), Reflection::ALL, view.variant.reflection) {
                    set(edits, format!("view.{i}.reflect"), vec![v.to_string()]);
                }
            });
            ui.horizontal(|ui| {
                ui.add_space(14.0);
                let mut terms = view.terms;
                for (name, t) in [("amb", Terms::AMBIENT), ("diff", Terms::DIFFUSE), ("spec", Terms::SPECULAR)] {
                    let mut on = terms.contains(t);
                    if ui.checkbox(&mut on, name).changed() {
                        terms = Terms::from_bits(terms.bits() ^ t.bits());
                    }
                }
                if terms != view.terms {
                    set(edits, format!("view.{i}.terms"), vec![terms.to_string()]);
                }
                let text = |s: Shows| match s {
                    Shows::Image => "render".to_string(),
                    Shows::ErrorOf(j) => format!("error of {j}"),
                };
                let mut shows = view.shows;
                egui::ComboBox::from_id_salt(("shows", i)).selected_text(text(shows)).show_ui(ui, |ui| {
                    ui.selectable_value(&mut shows, Shows::Image, text(Shows::Image));
                    for j in 0..count {
                        ui.selectable_value(&mut shows, Shows::ErrorOf(j), text(Shows::ErrorOf(j)));
                    }
                });
                if shows != view.shows {
                    let values = match shows {
                        Shows::Image => vec!["image".into()],
                        Shows::ErrorOf(j) => vec!["error".into(), j.to_string()],
                    };
                    set(edits, format!("view.{i}.shows"), values);
                }
            });
        }
    });
}

fn object(ui: &mut Ui, lab: &mut LabState, input: &LabInput<'_>, edits: &mut Vec<Edit>) {
    let objects = &input.scene.objects;
    if objects.is_empty() {
        return;
    }
    lab.selected = lab.selected.min(objects.len() - 1);
    egui::CollapsingHeader::new("Material (click an object to select it)").default_open(true).show(ui, |ui| {
        egui::ComboBox::from_id_salt("object").selected_text(&objects[lab.selected].name).show_ui(ui, |ui| {
            for (i, o) in objects.iter().enumerate() {
                ui.selectable_value(&mut lab.selected, i, &o.name);
            }
        });
        let o = &objects[lab.selected];
        // By index: names need not be unique or free of dots.
        let path = |field: &str| format!("object.{}.{field}", lab.selected);
        let m = &o.material;
        let given = o.spectra.as_deref();
        let part = |f: fn(&crate::model::scene::SurfaceSpectra) -> Option<&Given>| given.and_then(f);
        let colours = [
            ("ambient", "m_amb", m.ambient, part(|g| g.ambient.as_ref())),
            ("diffuse", "m_diff", m.diffuse, part(|g| g.diffuse.as_ref())),
            ("specular", "m_spec", m.specular, part(|g| g.specular.as_ref())),
            ("emission", "m_emi", m.emission, part(|g| g.emission.as_ref())),
        ];
        for (field, label, c, given) in colours {
            if let Some(c) = colour_edit(ui, label, c, given) {
                set(edits, path(&format!("material.{field}")), numbers(c));
            }
        }
        if let Some(metal) = given.and_then(|g| g.metal.as_ref()).filter(|g| Some(g.rgb) == m.conductor) {
            let name = metal.source.as_deref().map_or("given n and k".into(), |s| {
                std::path::Path::new(s).file_name().map_or(s.to_string(), |f| f.to_string_lossy().into_owned())
            });
            ui.label(format!("metal: {name} (its Fresnel term, for Cook-Torrance and Schlick)"));
        }
        let mut slider =
            |ui: &mut Ui, field: &str, label: &str, value: f32, range: std::ops::RangeInclusive<f32>, log: bool| {
                let mut v = value;
                if ui.add(egui::Slider::new(&mut v, range).logarithmic(log).text(label)).changed() {
                    set(edits, path(&format!("material.{field}")), vec![v.to_string()]);
                }
            };
        slider(ui, "shininess", "m_shi", m.shininess, 0.0..=1.0e4, true);
        slider(ui, "roughness", "roughness", m.roughness, 0.0..=1.0, false);
        slider(ui, "ior", "ior", m.ior, 1.0..=10.0, false);
        slider(ui, "isotropy", "isotropy", m.isotropy, 0.0..=1.0, false);
        // The alpha test: 0 opaque (no test in its pipelines); a texture's alpha is what it cuts.
        slider(ui, "alpha_cutoff", "alpha cutoff (0 opaque)", m.alpha_cutoff, 0.0..=1.0, false);
        if m.is_cutout() {
            slider(ui, "opacity", "opacity", m.opacity, 0.0..=1.0, false);
        }
        if o.maps.normal.is_some() {
            slider(ui, "normal_scale", "normal map scale", m.normal_scale, -10.0..=10.0, false);
        }
        let mut normalized = m.normalized;
        if ui.checkbox(&mut normalized, "normalized (energy-conserving Phong / Blinn)").changed() {
            set(edits, path("material.normalized"), vec![normalized.to_string()]);
        }
        let mut physical = m.physical;
        if ui.checkbox(&mut physical, "physical (Phong / Blinn matched to roughness and Fresnel)").changed() {
            set(edits, path("material.physical"), vec![physical.to_string()]);
        }
        let mut double_sided = m.double_sided;
        if ui.checkbox(&mut double_sided, "double-sided (back faces drawn, not culled)").changed() {
            set(edits, path("material.double_sided"), vec![double_sided.to_string()]);
        }
        if let Some((shape, t)) = o.shape {
            ui.horizontal(|ui| {
                ui.label(format!("{} tessellation {t}", shape.name()));
                let most = shape.largest_tessellation_within(input.mesh_budget).min(MAX_TESSELLATION);
                for (text, wanted) in [("½", t / 2), ("×2", t.saturating_mul(2))] {
                    let wanted = wanted.clamp(1, most);
                    if ui.add_enabled(wanted != t, egui::Button::new(text)).clicked() {
                        set(edits, path("tessellation"), vec![wanted.to_string()]);
                    }
                }
                ui.label(format!("(1 to {most})"));
            });
        } else {
            ui.label("a mesh from a file: its tessellation is its own");
        }
        if let Some(i) = o.variant.interpolation {
            ui.label(format!("this object always uses {i} interpolation"));
        }
        if let Some(r) = o.variant.reflection {
            ui.label(format!("this object always uses the {r} model"));
        }
    });
}

fn lights(ui: &mut Ui, input: &LabInput<'_>, edits: &mut Vec<Edit>) {
    let scene = input.scene;
    egui::CollapsingHeader::new(format!("Lights ({} of at most {MAX_LIGHTS})", scene.lights.len()))
        .default_open(true)
        .show(ui, |ui| {
            if let Some(c) = colour_edit(ui, "S_amb", scene.ambient, scene.spectra.ambient.as_ref()) {
                set(edits, "ambient", numbers(c));
            }
            for (k, light) in scene.lights.iter().enumerate() {
                ui.separator();
                ui.horizontal(|ui| {
                    ui.label(format!("light {k}"));
                    let kind = |k: &LightKind| match k {
                        LightKind::Point { .. } => "point",
                        LightKind::Directional { .. } => "directional",
                        LightKind::Spot { .. } => "spot",
                    };
                    let current = kind(&light.kind);
                    let mut chosen = current;
                    for name in ["point", "directional", "spot"] {
                        ui.selectable_value(&mut chosen, name, name);
                    }
                    if chosen != current {
                        set(edits, format!("light.{k}.kind"), vec![chosen.into()]);
                    }
                    if ui.button("remove").clicked() {
                        set(edits, "lights.remove", vec![k.to_string()]);
                    }
                });
                let (position, direction, cone) = match light.kind {
                    LightKind::Point { position } => (Some(position), None, None),
                    LightKind::Directional { direction } => (None, Some(direction), None),
                    LightKind::Spot { position, direction, inner, outer } => {
                        (Some(position), Some(direction), Some((inner, outer)))
                    }
                };
                for (field, v) in [("position", position), ("direction", direction)] {
                    if let Some(v) = v.and_then(|v| vec3_edit(ui, field, v, 0.05)) {
                        set(edits, format!("light.{k}.{field}"), numbers(v));
                    }
                }
                if let Some((inner, outer)) = cone {
                    ui.horizontal(|ui| {
                        for (field, angle) in [("inner", inner), ("outer", outer)] {
                            let mut degrees = angle.to_degrees();
                            ui.label(format!("{field} °"));
                            if ui.add(egui::DragValue::new(&mut degrees).range(0.0..=90.0).speed(0.5)).changed() {
                                set(edits, format!("light.{k}.{field}"), vec![degrees.to_string()]);
                            }
                        }
                    });
                }
                let given = light.spectra.as_deref();
                if let Some(c) = colour_edit(ui, "S_diff", light.diffuse, given.and_then(|g| g.diffuse.as_ref())) {
                    set(edits, format!("light.{k}.diffuse"), numbers(c));
                }
                if let Some(c) = colour_edit(ui, "S_spec", light.specular, given.and_then(|g| g.specular.as_ref())) {
                    set(edits, format!("light.{k}.specular"), numbers(c));
                }
            }
            let room = scene.lights.len() < MAX_LIGHTS;
            if ui.add_enabled(room, egui::Button::new("add a point light at the eye")).clicked() {
                let mut values = vec!["point".to_string()];
                values.extend(numbers(scene.camera.position));
                set(edits, "lights.add", values);
            }
        });
}

fn camera(ui: &mut Ui, input: &LabInput<'_>, edits: &mut Vec<Edit>) {
    egui::CollapsingHeader::new("Camera and background").default_open(false).show(ui, |ui| {
        let c = &input.scene.camera;
        // Drag speeds in proportion to the scene's size, so a model in millimetres moves as one in metres.
        let scale = (c.target - c.position).length().max(1e-6) * 0.01;
        for (field, label, v) in [("position", "eye", c.position), ("target", "target", c.target)] {
            if let Some(v) = vec3_edit(ui, label, v, scale) {
                set(edits, format!("camera.{field}"), numbers(v));
            }
        }
        let mut fov = c.fov_y_degrees;
        let label = match c.fov_axis {
            crate::model::scene::FovAxis::Vertical => "vertical fov°",
            crate::model::scene::FovAxis::Shorter => "fov° (shorter side)",
        };
        if ui.add(egui::Slider::new(&mut fov, 1.0..=170.0).text(label)).changed() {
            set(edits, "camera.fov", vec![fov.to_string()]);
        }
        ui.horizontal(|ui| {
            let (mut near, mut far) = (c.near, c.far);
            ui.label("near");
            let speed = near.max(1e-6) * 0.01;
            if ui.add(egui::DragValue::new(&mut near).speed(speed).range(1e-6..=far * 0.999)).changed() {
                set(edits, "camera.near", vec![near.to_string()]);
            }
            ui.label("far");
            let (speed, least) = (far * 0.01, near * 1.001);
            if ui.add(egui::DragValue::new(&mut far).speed(speed).range(least..=f32::MAX)).changed() {
                set(edits, "camera.far", vec![far.to_string()]);
            }
        });
        if ui.button("reset the camera (C)").clicked() {
            edits.push(Edit::Act(Action::ResetCamera));
        }
        if let Some(c) = colour_edit(ui, "background", input.scene.background, input.scene.spectra.background.as_ref())
        {
            set(edits, "background", numbers(c));
        }
    });
}

/// Live planning: on or off, the tolerance of a view's FLIP, and per object its choice and a pin.
fn planning(ui: &mut Ui, input: &LabInput<'_>, edits: &mut Vec<Edit>) {
    egui::CollapsingHeader::new("Live planning").default_open(input.planning.is_some()).show(ui, |ui| {
        let (on, tolerance) = input.planning.unwrap_or((false, crate::app::demo::planning::DEFAULT_TOLERANCE));
        let mut wanted = on;
        ui.checkbox(&mut wanted, "plan each object's variant and tessellation for its size on screen");
        if wanted != on {
            set(edits, "plan", vec![if wanted { "on" } else { "off" }.into()]);
        }
        let mut t = tolerance;
        let what = match input.weight {
            crate::studies::truth::bound::Weight::Object => "each object's FLIP mean at most (p99: 10x)",
            crate::studies::truth::bound::Weight::Image => "view FLIP at most",
        };
        let slider = egui::Slider::new(&mut t, 0.002..=0.2).logarithmic(true).text(what);
        if ui.add(slider).changed() {
            set(edits, "plan.tolerance", vec![t.to_string()]);
        }
        if on && ui.button("save the plan as a scene").clicked() {
            edits.push(Edit::Act(Action::SavePlan));
        }
        for u in input.units {
            ui.horizontal(|ui| {
                let mut pinned = u.pinned;
                if ui.checkbox(&mut pinned, "pin").changed() {
                    set(edits, "plan.pin", vec![u.name.clone(), if pinned { "on" } else { "off" }.into()]);
                }
                let choice = match (&u.model, u.decision) {
                    (Some(m), Some(d)) => {
                        let c = &m.curves[d.curve];
                        let t = c.tessellation.map_or(String::new(), |t| format!(" {t}"));
                        let size = crate::app::demo::planning::size_text(u.size);
                        let check = u
                            .verified
                            .map_or(String::new(), |v| format!(", measured {} {}", v.measured.text(), v.verdict()));
                        format!("{}: {}{t} at {size}{check}", u.name, c.variant)
                    }
                    (_, _) if u.failed.is_some() => format!("{}: no error model", u.name),
                    _ => format!("{}: fitting its error model…", u.name),
                };
                ui.label(choice);
            });
        }
    });
}

fn timing(ui: &mut Ui, lab: &LabState, input: &LabInput<'_>) {
    egui::CollapsingHeader::new("GPU time").default_open(true).show(ui, |ui| {
        // A clip rectangle of its own (the panel's, less what lies above): egui keeps what changes every refresh
        // here (the plot, the times) in meshes of their own, so the UI is drawn again only where they lie
        // (ui_cache.rs), not the whole panel.
        let own = ui.clip_rect().intersect(ui.max_rect().with_max_y(ui.clip_rect().max.y));
        ui.set_clip_rect(own);
        let s = input.stats;
        let views = input.controls.visible().len();
        if s.gpu_ms.is_none() {
            ui.label("this device has no timestamps");
            return;
        }
        let (rect, _) = ui.allocate_exact_size(Vec2::new(ui.available_width(), 90.0), Sense::hover());
        let painter = ui.painter_at(rect);
        painter.rect_filled(rect, 2.0, Color32::from_gray(20));
        // The plot moves on when the labels do (a few times a second), not every frame: a UI that stays the same
        // is not drawn again (ui_cache.rs).
        let now = lab.label_ms.1;
        let shown = |history: &'_ std::collections::VecDeque<(f64, f64)>| {
            history.iter().copied().filter(move |&(t, _)| t <= now && now - t <= HISTORY_SECONDS).collect::<Vec<_>>()
        };
        // Under live planning, its all-finest baseline (timed in view 0's area) beside view 0's planned time.
        let planning = input.planning.is_some_and(|(on, _)| on);
        let baseline = if planning { shown(&lab.baseline) } else { Vec::new() };
        let top = (lab.history[..views].iter().flat_map(shown).chain(baseline.iter().copied()))
            .map(|p| p.1)
            .fold(0.0f64, f64::max)
            .max(1e-3)
            * 1.15;
        let place = |(t, ms): (f64, f64)| {
            let x = rect.max.x - ((now - t) / HISTORY_SECONDS) as f32 * rect.width();
            Pos2::new(x, rect.max.y - (ms / top) as f32 * rect.height())
        };
        for (i, history) in lab.history[..views].iter().enumerate() {
            painter.line(shown(history).into_iter().map(place).collect(), Stroke::new(1.5, VIEW_COLOURS[i]));
        }
        let finest_colour = Color32::from_gray(200);
        painter.line(baseline.iter().copied().map(place).collect(), Stroke::new(1.0, finest_colour));
        for &p in &baseline {
            painter.circle_filled(place(p), 2.5, finest_colour);
        }
        painter.text(
            rect.min + Vec2::new(4.0, 2.0),
            egui::Align2::LEFT_TOP,
            format!("{top:.2} ms · last {HISTORY_SECONDS:.0} s"),
            egui::FontId::monospace(11.0),
            Color32::GRAY,
        );
        for (i, colour) in VIEW_COLOURS.iter().enumerate().take(views) {
            let ms = lab.label_ms(i).map_or("—".into(), |ms| format!("{ms:.2} ms"));
            ui.colored_label(*colour, format!("view {i}: {ms}"));
        }
        if planning {
            let mean =
                (!baseline.is_empty()).then(|| baseline.iter().map(|p| p.1).sum::<f64>() / baseline.len() as f64);
            let ms = mean.map_or("—".into(), |ms| format!("{ms:.2} ms"));
            ui.colored_label(finest_colour, format!("all-finest in view 0 (planning's baseline): {ms}"));
        }
        let ui_ms = lab.ui_ms.map_or("—".into(), |ms| format!("{ms:.2} ms"));
        ui.label(format!("UI overlay: {ui_ms} (not in the views' times)"));
        match &lab.measured {
            Some((generation, seconds)) => ui.label(format!(
                "FLIP measured in {seconds:.1} s{}",
                if *generation == input.generation { "" } else { " — measuring the new state…" }
            )),
            None => ui.label("FLIP: measuring…"),
        };
    });
}

#[cfg(test)]
mod tests {
    use egui_kittest::Harness;
    use egui_kittest::kittest::Queryable;

    use super::*;
    use crate::app::demo::controls::Controls;
    use crate::app::demo::stats::Stats;
    use crate::model::scene::Scene;
    use crate::model::shading::Variant;

    /// What the panel shows of `scene`, with live planning as `planning` says.
    fn input<'a>(
        scene: &'a Scene,
        controls: &'a Controls,
        rects: &'a [[u32; 4]],
        stats: &'a Stats,
        planning: Option<(bool, f64)>,
    ) -> LabInput<'a> {
        LabInput {
            scene,
            controls,
            rects,
            stats,
            samples: crate::model::Samples::default(),
            mesh_budget: crate::model::scene::MAX_MESH_BYTES,
            generation: 0,
            status: "",
            plan: &[],
            tolerance: planning.map(|p| p.1),
            planning,
            units: &[],
            weight: crate::studies::truth::bound::Weight::Object,
        }
    }

    /// Clicks the `nth` widget labelled `label` in the panel of `scene` (after opening the section `open_first`)
    /// and returns the edits made.
    fn click(scene: &Scene, label: &str, nth: usize, open_first: Option<&str>) -> Vec<Edit> {
        let controls = Controls::new(Variant::default(), &[]);
        let stats = Stats { gpu_ms: Some(1.0), ..Stats::default() };
        let rects = [[0, 0, 800, 600]];
        let input = input(scene, &controls, &rects, &stats, None);
        let mut harness = Harness::builder().with_size(egui::Vec2::new(900.0, 1400.0)).build_ui_state(
            |ui, state: &mut (LabState, Vec<Edit>)| {
                show(ui, &mut state.0, &input, &mut state.1);
            },
            (LabState::default(), Vec::new()),
        );
        harness.run();
        if let Some(header) = open_first {
            harness.get_by_label(header).click();
            harness.run();
        }
        assert!(harness.state().1.is_empty(), "showing the panel edited: {:?}", harness.state().1);
        harness.get_all_by_label(label).nth(nth).unwrap_or_else(|| panic!("no {label:?} #{nth}")).click();
        harness.run();
        harness.state().1.clone()
    }

    fn set(path: &str, values: &[&str]) -> Edit {
        Edit::Set(path.into(), values.iter().map(|v| v.to_string()).collect())
    }

    #[test]
    fn each_widget_makes_the_edit_by_name_a_script_would() {
        let scene = Scene::default_scene();
        let eye = scene.camera.position;
        let cases: Vec<(&str, usize, Option<&str>, Vec<Edit>)> = vec![
            ("2", 0, None, vec![set("views", &["2"])]),
            ("spec", 0, None, vec![set("view.0.terms", &["ambient,diffuse,emission"])]),
            ("×2", 0, None, vec![set("object.0.tessellation", &["96"])]),
            ("½", 0, None, vec![set("object.0.tessellation", &["24"])]),
            (
                "normalized (energy-conserving Phong / Blinn)",
                0,
                None,
                vec![set("object.0.material.normalized", &["true"])],
            ),
            ("directional", 0, None, vec![set("light.0.kind", &["directional"])]),
            ("point", 1, None, vec![set("light.1.kind", &["point"])]),
            ("remove", 1, None, vec![set("lights.remove", &["1"])]),
            (
                "add a point light at the eye",
                0,
                None,
                vec![set("lights.add", &["point", &eye.x.to_string(), &eye.y.to_string(), &eye.z.to_string()])],
            ),
            ("reset the camera (C)", 0, Some("Camera and background"), vec![Edit::Act(Action::ResetCamera)]),
            ("save scene (W)", 0, None, vec![Edit::Act(Action::SaveScene)]),
        ];
        for (label, nth, open, expected) in cases {
            let edits = click(&scene, label, nth, open);
            assert_eq!(edits, expected, "clicking {label:?}");
            // Every edit the panel makes is one the demo's setting names accept.
            for edit in edits {
                if let Edit::Set(path, values) = edit {
                    let values: Vec<&str> = values.iter().map(String::as_str).collect();
                    if Controls::is_view_setting(&path) {
                        Controls::new(Variant::default(), &[]).set(&path, &values).unwrap();
                    } else {
                        crate::model::scene::edit::apply(&mut scene.clone(), &path, &values).unwrap();
                    }
                }
            }
        }
    }

    #[test]
    fn a_full_scene_offers_no_light_to_add() {
        let mut scene = Scene::default_scene();
        while scene.lights.len() < MAX_LIGHTS {
            scene.lights.push(scene.lights[0].clone());
        }
        assert_eq!(click(&scene, "add a point light at the eye", 0, None), []);
    }

    #[test]
    fn under_live_planning_the_plot_shows_the_all_finest_baseline_beside_view_0() {
        let scene = Scene::default_scene();
        let controls = Controls::new(Variant::default(), &[]);
        let stats = Stats { gpu_ms: Some(4.0), baseline_ms: Some((4.0, 9.0)), baseline_frames: 1, ..Stats::default() };
        let rects = [[0, 0, 800, 600]];
        let panel_with = |planning: Option<(bool, f64)>| {
            let input = input(&scene, &controls, &rects, &stats, planning);
            let mut lab = LabState::default();
            // Two frames' times recorded as the window records them; the baseline once (its frame counter).
            lab.history[0].extend([(0.0, 4.0), (0.5, 4.0)]);
            lab.baseline.push_back((0.5, 9.0));
            lab.label_ms = ([Some(4.0), None, None, None], 0.5);
            let mut harness = Harness::builder().with_size(egui::Vec2::new(900.0, 1400.0)).build_ui_state(
                |ui, state: &mut (LabState, Vec<Edit>)| {
                    show(ui, &mut state.0, &input, &mut state.1);
                },
                (lab, Vec::new()),
            );
            harness.run();
            harness.query_by_label("all-finest in view 0 (planning's baseline): 9.00 ms").is_some()
        };
        assert!(panel_with(Some((true, 0.02))), "planning on: the baseline's time is shown");
        assert!(!panel_with(Some((false, 0.02))), "planning off: nothing is timed against it");
        assert!(!panel_with(None));
    }
}
