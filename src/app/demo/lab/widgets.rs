//! The panel's widgets: vectors and colours as drag values (a colour with a picker, and the name of the spectrum
//! it stands for), and a choice among a type's values.

use egui::Ui;
use glam::Vec3;

use crate::model::scene::Given;
use crate::model::shading::MAX_COLOUR;

/// Three drag values; the new vector when one changed.
pub(super) fn vec3_edit(ui: &mut Ui, label: &str, v: Vec3, speed: f32) -> Option<Vec3> {
    let mut a = v.to_array();
    let mut changed = false;
    ui.horizontal(|ui| {
        ui.label(label);
        for x in &mut a {
            changed |= ui.add(egui::DragValue::new(x).speed(speed).max_decimals(3)).changed();
        }
    });
    changed.then(|| Vec3::from(a))
}

/// A colour: a picker for colours within [0, 1] and drag values for any (up to the largest a scene may give);
/// where the scene gave it as a spectrum that still stands, the spectrum's name after them.
pub(super) fn colour_edit(ui: &mut Ui, label: &str, c: Vec3, given: Option<&Given>) -> Option<Vec3> {
    let mut a = c.to_array();
    let mut changed = false;
    ui.horizontal(|ui| {
        ui.label(label);
        if c.max_element() <= 1.0 {
            changed |= ui.color_edit_button_rgb(&mut a).changed();
        }
        for x in &mut a {
            changed |= ui.add(egui::DragValue::new(x).speed(0.005).range(0.0..=MAX_COLOUR).max_decimals(3)).changed();
        }
        if let Some(name) = spectrum_name(given, c) {
            ui.label(egui::RichText::new(format!("≈ {name}")).italics()).on_hover_text(
                "a spectrum: the rasteriser takes these RGB numbers for it, the spectral truth the spectrum itself; \
                 an edit replaces it by the RGB set",
            );
        }
    });
    changed.then(|| Vec3::from(a))
}

/// How the panel names a spectrum the scene gave for colour `rgb`, while it stands: its name or file name, and its
/// scale where that is not 1.
fn spectrum_name(given: Option<&Given>, rgb: Vec3) -> Option<String> {
    let (source, scale) = Given::standing(given, rgb)?.source.as_ref()?;
    let name = std::path::Path::new(source).file_name().map_or(source.clone(), |f| f.to_string_lossy().into_owned());
    Some(if *scale == 1.0 { name } else { format!("{name} × {scale}") })
}

pub(super) fn combo<T: Copy + PartialEq + std::fmt::Display>(
    ui: &mut Ui,
    id: (&str, usize),
    all: &[T],
    now: T,
) -> Option<T> {
    let mut chosen = now;
    egui::ComboBox::from_id_salt(id).selected_text(now.to_string()).show_ui(ui, |ui| {
        for &v in all {
            ui.selectable_value(&mut chosen, v, v.to_string());
        }
    });
    (chosen != now).then_some(chosen)
}
