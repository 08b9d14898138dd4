//! A stored error model is untrusted input: another process, a damaged disk or a hostile user may have written
//! it. It is read only as a regular file (not a link, FIFO or device) of at most [`MAX_ENTRY_BYTES`], and used
//! only when every value is one a fit can produce for the object it is for; anything else is said in a notice and
//! the model is fitted again.

use std::io::Read;
use std::path::Path;

use super::ErrorModel;
use crate::model::scene::{MAX_TESSELLATION, Scene};

/// The largest stored model read: a fit of every candidate at every size writes well under a tenth of this.
pub const MAX_ENTRY_BYTES: u64 = 4 << 20;

/// The text of the entry at `path`: `Ok(None)` where there is none, `Err` saying why it is not read.
pub fn read(path: &Path) -> Result<Option<String>, String> {
    let meta = match std::fs::symlink_metadata(path) {
        Ok(meta) => meta,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(None),
        Err(e) => return Err(e.to_string()),
    };
    let kind = meta.file_type();
    if kind.is_symlink() {
        return Err("it is a symbolic link (shadelab writes its cache as regular files)".into());
    }
    if !kind.is_file() {
        return Err("it is not a regular file (a folder, device, FIFO or socket)".into());
    }
    if meta.len() > MAX_ENTRY_BYTES {
        return Err(format!("it is larger than the {} MiB an error model may be", MAX_ENTRY_BYTES >> 20));
    }
    let mut text = String::new();
    let file = std::fs::File::open(path).map_err(|e| e.to_string())?;
    file.take(MAX_ENTRY_BYTES + 1).read_to_string(&mut text).map_err(|e| e.to_string())?;
    if text.len() as u64 > MAX_ENTRY_BYTES {
        return Err(format!("it is larger than the {} MiB an error model may be", MAX_ENTRY_BYTES >> 20));
    }
    Ok(Some(text))
}

/// Whether `model` is one a fit of `scene`'s `[[object]]` table `entry` can have made: sizes positive and
/// ascending, every per-size list as long, errors and coverage in range, times finite and not negative (some
/// timed), corrections at least 1, and each candidate's tessellation one the object's shape can have with the
/// triangles it makes (a mesh: none, and the mesh's triangles).
pub fn validate(model: &ErrorModel, scene: &Scene, entry: usize) -> Result<(), String> {
    let finite_in = |v: f64, lo: f64, hi: f64| v.is_finite() && v >= lo && v <= hi;
    if !finite_in(model.ppd, 1e-3, 1e6) {
        return Err(format!("its ppd {} is not a viewing condition", model.ppd));
    }
    let n = model.sizes.len();
    if n == 0 || model.sizes.iter().any(|&s| !finite_in(s, 1.0, 1e6)) || model.sizes.windows(2).any(|w| w[0] >= w[1]) {
        return Err("its sizes are not positive and ascending".into());
    }
    if model.coverage.len() != n || model.coverage.iter().any(|&c| !finite_in(c, 0.0, 2.0)) {
        return Err("its coverage is not one fraction a size".into());
    }
    if !finite_in(model.measured_up_to, 1e-6, 1.0) {
        return Err(format!("its measured_up_to {} is outside (0, 1]", model.measured_up_to));
    }
    for (what, c) in [("correction", model.correction), ("tail_correction", model.tail_correction)] {
        if !finite_in(c, 1.0, 1e6) {
            return Err(format!("its {what} {c} is not a factor of at least 1"));
        }
    }
    if !finite_in(model.seconds, 0.0, 1e9) {
        return Err(format!("its fit time {} s is not a time", model.seconds));
    }
    if model.curves.is_empty() {
        return Err("it has no candidates".into());
    }
    let objects: Vec<_> = scene.objects.iter().filter(|o| o.entry == entry).collect();
    let shape = objects.iter().find_map(|o| o.shape);
    let mesh_triangles: u64 = objects.iter().map(|o| o.mesh.triangle_count() as u64).sum();
    for curve in &model.curves {
        let name = format!("candidate {}", curve.variant);
        let lists = [&curve.error, &curve.tail, &curve.gpu_ms];
        if lists.iter().any(|l| l.len() != n) {
            return Err(format!("its {name} has not one value a size"));
        }
        if curve.error.iter().chain(&curve.tail).any(|&e| !finite_in(e, 0.0, 1.0)) {
            return Err(format!("its {name} has an error outside 0–1 (FLIP's range)"));
        }
        if curve.gpu_ms.iter().any(|&t| !t.is_nan() && !finite_in(t, 0.0, 1e6)) {
            return Err(format!("its {name} has a time that is negative or not finite"));
        }
        match (shape, curve.tessellation) {
            (Some((shape, own)), Some(t)) => {
                let possible = (1..=MAX_TESSELLATION).contains(&t)
                    && (shape.ladder().contains(&t) || t == own)
                    && shape.check_budget(t).is_ok();
                if !possible {
                    return Err(format!("its {name} has tessellation {t}, which a {} is not fitted at", shape.name()));
                }
                let triangles = shape.counts(Some(t)).1 / 3;
                if curve.triangles != triangles {
                    return Err(format!(
                        "its {name} has {} triangles; a {} of tessellation {t} has {triangles}",
                        curve.triangles,
                        shape.name()
                    ));
                }
            }
            (None, None) if curve.triangles == mesh_triangles => {}
            (None, None) => {
                return Err(format!("its {name} has {} triangles; the mesh has {mesh_triangles}", curve.triangles));
            }
            (Some(_), None) | (None, Some(_)) => return Err(format!("its {name} is not of this object's kind")),
        }
    }
    if model.curves.iter().all(|c| c.gpu_ms.iter().all(|t| t.is_nan())) {
        return Err("none of its candidates was timed".into());
    }
    Ok(())
}
