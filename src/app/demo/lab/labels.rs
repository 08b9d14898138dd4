//! In each view: a label with what it draws and how fast and how well, and in an error view the other view's
//! FLIP map. Everything is clipped to the part of the window the panel leaves free.

use egui::{Align2, Color32, FontId, Id, LayerId, Order, Pos2, Rect, Vec2};

use super::{LabInput, LabState};
use crate::app::demo::controls::Shows;
use crate::model::shading::Terms;

/// Margin between a view's corner and its label, points.
const INSET: f32 = 6.0;

/// The tessellation part of a label: each procedural object's, or how many file meshes there are.
fn tessellation(input: &LabInput<'_>) -> String {
    let mut parts: Vec<String> =
        input.scene.objects.iter().filter_map(|o| o.shape.map(|(_, t)| format!("{} {t}", o.name))).collect();
    let meshes = input.scene.objects.iter().filter(|o| o.shape.is_none()).count();
    if meshes > 0 {
        parts.push(format!("{meshes} mesh{}", if meshes == 1 { "" } else { "es" }));
    }
    if parts.len() > 3 {
        let n = parts.len();
        parts.truncate(2);
        parts.push(format!("+{} more", n - 2));
    }
    parts.join(", ")
}

fn to_points(rect: [u32; 4], ppp: f32) -> Rect {
    Rect::from_min_size(
        Pos2::new(rect[0] as f32, rect[1] as f32) / ppp,
        Vec2::new(rect[2] as f32, rect[3] as f32) / ppp,
    )
}

/// Draws the labels and error maps; returns the label boxes in physical pixels.
pub fn show(ctx: &egui::Context, lab: &LabState, labels: bool, input: &LabInput<'_>, free: Rect) -> Vec<[u32; 4]> {
    let ppp = ctx.pixels_per_point();
    let latest = |i: usize| lab.errors.get(i).and_then(Option::as_ref);
    let current = |i: usize| latest(i).filter(|e| e.generation == input.generation);
    let mut boxes = Vec::new();
    for (i, (view, &rect)) in input.controls.visible().iter().zip(input.rects).enumerate() {
        let area = to_points(rect, ppp);
        let clip = area.intersect(free);
        if clip.width() <= 0.0 || clip.height() <= 0.0 {
            continue;
        }
        let mut lines = Vec::new();
        match view.shows {
            Shows::Image => {
                let terms = if view.terms == Terms::ALL { String::new() } else { format!(" [{}]", view.terms) };
                // Under live planning the planned objects take their own variants (the plan's lines say which);
                // the view's applies to the others.
                let planned = if input.planning.is_some_and(|p| p.0) { " where not planned" } else { "" };
                lines.push(format!("view {i}: {}{terms}{planned}", view.variant));
                lines.push(format!("{} · {} spp", tessellation(input), input.samples));
                let gpu = lab.label_ms(i).map_or("GPU n/a".into(), |ms| format!("GPU {ms:.2} ms"));
                let flip = match current(i) {
                    Some(e) if input.tolerance.is_some_and(|t| e.flip > t) => {
                        format!("FLIP {:.4} (8-bit) OVER {}", e.flip, input.tolerance.unwrap_or_default())
                    }
                    Some(e) => format!("FLIP {:.4} (8-bit)", e.flip),
                    None => "FLIP …".into(),
                };
                lines.push(format!("{gpu} · {flip}"));
                if i == 0 {
                    lines.extend(input.plan.iter().cloned());
                }
            }
            Shows::ErrorOf(j) => {
                let painter = ctx.layer_painter(LayerId::new(Order::Background, Id::new(("error view", i))));
                let painter = painter.with_clip_rect(clip);
                painter.rect_filled(area, 0.0, Color32::BLACK);
                match latest(j) {
                    Some(e) => {
                        let uv = Rect::from_min_max(Pos2::ZERO, Pos2::new(1.0, 1.0));
                        painter.image(e.map, area, uv, Color32::WHITE);
                        let stale = if current(j).is_some() { "" } else { " (updating)" };
                        lines.push(format!("view {i}: FLIP error of view {j}{stale}"));
                        lines.push(format!("mean {:.4} · black 0, yellow 1", e.flip));
                    }
                    None => {
                        let why = match input.controls.visible().get(j).map(|v| v.shows) {
                            Some(Shows::ErrorOf(_)) => format!("view {j} shows an error map, not a render"),
                            _ => format!("measuring view {j} against the exact reference…"),
                        };
                        painter.text(
                            area.center(),
                            Align2::CENTER_CENTER,
                            why,
                            FontId::proportional(14.0),
                            Color32::GRAY,
                        );
                        lines.push(format!("view {i}: FLIP error of view {j}"));
                    }
                }
            }
        }
        if !labels {
            continue;
        }
        let response = egui::Area::new(Id::new(("view label", i)))
            .fixed_pos(area.min + Vec2::splat(INSET))
            .order(Order::Middle)
            .interactable(false)
            .show(ctx, |ui| {
                ui.set_clip_rect(clip);
                // Lines wrap to the view's width (less the inset and the frame's margins), so a narrow view's
                // label is taller, never cut off at its edge.
                ui.set_max_width((clip.max.x - area.min.x - 2.0 * INSET - 10.0).max(1.0));
                ui.style_mut().wrap_mode = Some(egui::TextWrapMode::Wrap);
                // No shadow or stroke: the label changes no pixel outside its box.
                let frame = egui::Frame::NONE
                    .fill(Color32::from_black_alpha(200))
                    .inner_margin(egui::Margin::same(5))
                    .corner_radius(3.0);
                frame.show(ui, |ui| {
                    for line in &lines {
                        ui.label(egui::RichText::new(line).monospace().size(12.0).color(Color32::from_gray(230)));
                    }
                });
            });
        // The whole label: a part cut off by its view would show as a box reaching out of the view.
        let r = response.response.rect;
        if r.width() > 0.0 && r.height() > 0.0 {
            boxes.push(to_pixels(r, ctx.content_rect(), ppp));
        }
    }
    boxes
}

/// A rectangle in points as physical pixels (x, y, width, height), rounded outwards by one more pixel so the
/// anti-aliased edges egui feathers are inside, and kept within the `screen` (points).
pub fn to_pixels(r: Rect, screen: Rect, ppp: f32) -> [u32; 4] {
    let r = r.expand(1.0 / ppp).intersect(screen);
    let (x0, y0) = ((r.min.x * ppp).floor().max(0.0), (r.min.y * ppp).floor().max(0.0));
    let (x1, y1) = ((r.max.x * ppp).ceil().max(x0), (r.max.y * ppp).ceil().max(y0));
    [x0 as u32, y0 as u32, (x1 - x0) as u32, (y1 - y0) as u32]
}

/// The pixels wholly inside `r` (points) and `screen`, less a pixel's border (where a filled shape's edge is
/// anti-aliased): (x, y, width, height).
pub fn inner_pixels(r: Rect, screen: Rect, ppp: f32) -> [u32; 4] {
    let r = r.shrink(1.0 / ppp).intersect(screen);
    let (x0, y0) = ((r.min.x * ppp).ceil().max(0.0), (r.min.y * ppp).ceil().max(0.0));
    let (x1, y1) = ((r.max.x * ppp).floor().max(x0), (r.max.y * ppp).floor().max(y0));
    [x0 as u32, y0 as u32, (x1 - x0) as u32, (y1 - y0) as u32]
}
