//! The pixel boxes of the UI cache ([`super::ui_cache`]): what egui's triangles cover, boxes merged and cut, and
//! egui's primitives cut to boxes so that drawing them there draws every pixel as drawing them all does (under
//! the scissors egui-ash-renderer sets, whose arithmetic is repeated here).

use ash::vk;

use super::overlay::UiFrame;

/// Whether a box (x, y, width, height) holds no pixel.
pub fn empty(b: [u32; 4]) -> bool {
    b[2] == 0 || b[3] == 0
}

/// The smallest box holding both (an empty box holds nothing).
pub fn union(a: [u32; 4], b: [u32; 4]) -> [u32; 4] {
    if empty(a) {
        return b;
    }
    if empty(b) {
        return a;
    }
    let (x0, y0) = (a[0].min(b[0]), a[1].min(b[1]));
    let (x1, y1) = ((a[0] + a[2]).max(b[0] + b[2]), (a[1] + a[3]).max(b[1] + b[3]));
    [x0, y0, x1 - x0, y1 - y0]
}

/// The pixels two boxes share (an empty box where none).
pub fn intersect(a: [u32; 4], b: [u32; 4]) -> [u32; 4] {
    let (x0, y0) = (a[0].max(b[0]), a[1].max(b[1]));
    let (x1, y1) = ((a[0] + a[2]).min(b[0] + b[2]), (a[1] + a[3]).min(b[1] + b[3]));
    if x1 <= x0 || y1 <= y0 { [0; 4] } else { [x0, y0, x1 - x0, y1 - y0] }
}

/// A box as a Vulkan rectangle.
pub fn rect(b: [u32; 4]) -> vk::Rect2D {
    vk::Rect2D {
        offset: vk::Offset2D { x: b[0] as i32, y: b[1] as i32 },
        extent: vk::Extent2D { width: b[2], height: b[3] },
    }
}

/// The scissor (x, y, width, height, pixels) egui-ash-renderer sets for a primitive clipped to `clip` (points):
/// its arithmetic, truncations included.
fn renderer_scissor(clip: egui::Rect, ppp: f32, extent: vk::Extent2D) -> [u32; 4] {
    let (x, y) = (clip.min.x * ppp, clip.min.y * ppp);
    let (w, h) = (clip.max.x * ppp - x, clip.max.y * ppp - y);
    [
        (x as i32).max(0) as u32,
        (y as i32).max(0) as u32,
        w.min(extent.width as f32) as u32,
        h.min(extent.height as f32) as u32,
    ]
}

/// A clip rectangle (points) for which egui-ash-renderer sets the scissor `b` (pixels) exactly: its corners a
/// quarter of a pixel inside `b`'s first pixel and half a pixel beyond its last, so that no rounding of the
/// points' scale moves an edge.
fn clip_for(b: [u32; 4], ppp: f32) -> egui::Rect {
    let min = egui::pos2(b[0] as f32 + 0.25, b[1] as f32 + 0.25) / ppp;
    let max = egui::pos2((b[0] + b[2]) as f32 + 0.5, (b[1] + b[3]) as f32 + 0.5) / ppp;
    egui::Rect::from_min_max(min, max)
}

/// `ui`'s triangles drawn within `boxes` only: per box, in order, each primitive that reaches into it, under its
/// own scissor cut to the box (so every pixel in a box is drawn as a whole drawing draws it, none outside).
pub fn clipped_to(ui: &UiFrame, boxes: &[[u32; 4]], extent: vk::Extent2D) -> Vec<egui::ClippedPrimitive> {
    let ppp = ui.pixels_per_point;
    let mut out = Vec::new();
    for &b in boxes {
        for p in &ui.primitives {
            let reaches =
                covered(std::slice::from_ref(p), ppp, extent, [0; 4]).iter().any(|c| !empty(intersect(*c, b)));
            let scissor = intersect(renderer_scissor(p.clip_rect, ppp, extent), b);
            if reaches && !empty(scissor) {
                out.push(egui::ClippedPrimitive { clip_rect: clip_for(scissor, ppp), primitive: p.primitive.clone() });
            }
        }
    }
    out
}

/// Whether two boxes share a pixel.
fn overlap(a: [u32; 4], b: [u32; 4]) -> bool {
    !empty(a) && !empty(b) && a[0] < b[0] + b[2] && b[0] < a[0] + a[2] && a[1] < b[1] + b[3] && b[1] < a[1] + a[3]
}

/// `b` without `hole`: up to four boxes (the rows above and below the hole, then the columns beside it).
fn subtract(b: [u32; 4], hole: [u32; 4]) -> Vec<[u32; 4]> {
    if !overlap(b, hole) {
        return vec![b];
    }
    let (bx1, by1, hx1, hy1) = (b[0] + b[2], b[1] + b[3], hole[0] + hole[2], hole[1] + hole[3]);
    let (top, bottom) = (hole[1].max(b[1]), hy1.min(by1));
    let pieces = [
        [b[0], b[1], b[2], top - b[1]],
        [b[0], bottom, b[2], by1 - bottom],
        [b[0], top, hole[0].max(b[0]) - b[0], bottom - top],
        [hx1.min(bx1), top, bx1 - hx1.min(bx1), bottom - top],
    ];
    pieces.into_iter().filter(|p| !empty(*p)).collect()
}

/// Adds `b` to `boxes`, merging it with any it overlaps (and those with any they then overlap).
pub fn add_box(boxes: &mut Vec<[u32; 4]>, mut b: [u32; 4]) {
    while let Some(i) = boxes.iter().position(|o| overlap(*o, b)) {
        b = union(b, boxes.swap_remove(i));
    }
    boxes.push(b);
}

/// Whether two clipped primitives draw the same (a paint callback never counts as the same: what it draws is
/// not known here).
pub fn same(a: &egui::ClippedPrimitive, b: &egui::ClippedPrimitive) -> bool {
    use egui::epaint::Primitive;
    a.clip_rect == b.clip_rect
        && match (&a.primitive, &b.primitive) {
            (Primitive::Mesh(a), Primitive::Mesh(b)) => a == b,
            _ => false,
        }
}

/// The boxes (x, y, width, height, physical pixels, within `extent`) that `primitives` cover outside `hole`: each
/// mesh's bounds within its clip rectangle, rounded outwards to pixels, less the hole, overlapping ones merged.
pub fn covered(
    primitives: &[egui::ClippedPrimitive],
    pixels_per_point: f32,
    extent: vk::Extent2D,
    hole: [u32; 4],
) -> Vec<[u32; 4]> {
    let floor = |v: f32, limit: u32| ((v * pixels_per_point).floor().max(0.0) as u32).min(limit);
    let ceil = |v: f32, limit: u32| ((v * pixels_per_point).ceil().max(0.0) as u32).min(limit);
    let mut boxes = Vec::new();
    for p in primitives {
        let bounds = match &p.primitive {
            egui::epaint::Primitive::Mesh(mesh) => mesh.calc_bounds(),
            egui::epaint::Primitive::Callback(callback) => callback.rect,
        };
        let shown = bounds.intersect(p.clip_rect);
        if !shown.is_positive() {
            continue;
        }
        let (x0, y0) = (floor(shown.min.x, extent.width), floor(shown.min.y, extent.height));
        let (x1, y1) = (ceil(shown.max.x, extent.width), ceil(shown.max.y, extent.height));
        for piece in subtract([x0, y0, x1.saturating_sub(x0), y1.saturating_sub(y0)], hole) {
            add_box(&mut boxes, piece);
        }
    }
    boxes.retain(|b| !empty(*b));
    boxes
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_covered_box_holds_every_clipped_mesh_in_pixels() {
        let mut mesh = egui::epaint::Mesh::default();
        mesh.add_colored_rect(
            egui::Rect::from_min_max(egui::pos2(10.2, 20.0), egui::pos2(30.0, 40.7)),
            egui::Color32::RED,
        );
        let clipped = |clip: egui::Rect| egui::ClippedPrimitive {
            clip_rect: clip,
            primitive: egui::epaint::Primitive::Mesh(mesh.clone()),
        };
        let extent = vk::Extent2D { width: 100, height: 100 };
        let everywhere = egui::Rect::from_min_max(egui::pos2(0.0, 0.0), egui::pos2(1000.0, 1000.0));
        // At 2 pixels a point: x from 20.4 down to 20, to 60; y from 40 to 81.4 up to 82 (within 100).
        let none = [0; 4];
        assert_eq!(covered(&[clipped(everywhere)], 2.0, extent, none), vec![[20, 40, 40, 42]]);
        // Clipped to the left half of the mesh, and cut at the image's edge.
        let left = egui::Rect::from_min_max(egui::pos2(0.0, 0.0), egui::pos2(20.0, 1000.0));
        assert_eq!(covered(&[clipped(left)], 1.0, extent, none), vec![[10, 20, 10, 21]]);
        assert_eq!(covered(&[clipped(everywhere)], 4.0, extent, none), vec![[40, 80, 60, 20]]);
        assert!(covered(&[], 1.0, extent, none).is_empty());
        // The opaque (copied) box is left out: wholly, or as a hole cut from a mesh's box.
        assert!(covered(&[clipped(everywhere)], 1.0, extent, [0, 0, 50, 50]).is_empty());
        assert_eq!(covered(&[clipped(everywhere)], 1.0, extent, [0, 0, 20, 50]), vec![[20, 20, 10, 21]]);
        let mut ring = covered(&[clipped(everywhere)], 1.0, extent, [12, 22, 10, 10]);
        ring.sort();
        assert_eq!(ring, vec![[10, 20, 20, 2], [10, 22, 2, 10], [10, 32, 20, 9], [22, 22, 8, 10]]);
        assert_eq!(
            ring.iter().map(|b| b[2] * b[3]).sum::<u32>(),
            20 * 21 - 10 * 10,
            "the ring is the box less the hole"
        );
        assert_eq!(union([0, 0, 10, 10], [20, 5, 5, 10]), [0, 0, 25, 15]);
        assert_eq!(union(none, [20, 5, 5, 10]), [20, 5, 5, 10]);
        let mut boxes = vec![[0, 0, 10, 10], [50, 50, 5, 5]];
        add_box(&mut boxes, [8, 8, 50, 2]);
        boxes.sort();
        assert_eq!(boxes, vec![[0, 0, 58, 10], [50, 50, 5, 5]], "merged with what it overlaps, the rest kept");
        let a = clipped(everywhere);
        assert!(same(&a, &a.clone()) && !same(&a, &clipped(left)));
    }
}
