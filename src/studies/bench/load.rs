//! `bench --only load`: what opening a model costs against the floor of merely parsing its file with the format's
//! crate (tobj for OBJ, gltf for glTF; reading the bytes for PLY and STL, which shadelab parses itself). Opening
//! is what `--scene model` does before the GPU: framing, loading, normals, tangents and the vertex order; the
//! first frame adds the upload and one render.

use std::path::Path;
use std::time::Instant;

use serde::{Deserialize, Serialize};

use super::stats::median_p95;
use crate::gpu::capture::{HeadlessRenderer, RenderRequest};
use crate::model::scene::Scene;
use crate::model::scene::model_file::ModelFormat;
use crate::model::shading::Variant;
use crate::studies::harness::Harness;

/// The load section's numbers (medians of `repeats` runs, ms).
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
pub struct Load {
    /// The model file's name.
    pub file: String,
    /// Its size in bytes.
    pub bytes: u64,
    /// Triangles in the opened scene.
    pub triangles: u64,
    /// Parts whose normals were computed (the file had none).
    pub computed_normals: usize,
    /// Reading and parsing with the format's crate.
    pub floor_ms: f64,
    /// `Scene::open`: framing, loading, normals, tangents, vertex order.
    pub open_ms: f64,
    /// Opening, uploading and rendering one frame at `size`.
    pub first_frame_ms: f64,
    /// The frame's size.
    pub size: (u32, u32),
    /// open / floor.
    pub open_over_floor: f64,
    /// first frame / floor; the targets are ≤ 2 with normals in the file, ≤ 3 without.
    pub frame_over_floor: f64,
    /// Runs each median is of.
    pub repeats: u32,
    /// How far the first parse raised the process's resident memory at its peak, in MB (Linux only): what the
    /// format's crate alone needs, against which opening's peak is judged.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub parse_peak_mb: Option<f64>,
}

impl Load {
    /// One paragraph for `bench.md` and the terminal.
    pub fn summary(&self) -> String {
        let normals = if self.computed_normals > 0 { "normals computed" } else { "normals from the file" };
        format!(
            "Opening {} ({:.0} MB, {} triangles, {normals}): parsing it with its format's crate took {:.0} ms, \
             opening it as a scene {:.0} ms ({:.2} × the parse), and opening, uploading and rendering one {}×{} \
             frame {:.0} ms ({:.2} × the parse); medians of {} runs.",
            self.file,
            self.bytes as f64 / 1e6,
            self.triangles,
            self.floor_ms,
            self.open_ms,
            self.open_over_floor,
            self.size.0,
            self.size.1,
            self.first_frame_ms,
            self.frame_over_floor,
            self.repeats
        ) + &self.parse_peak_mb.map_or(String::new(), |mb| {
            format!(" The first parse raised the resident memory by {mb:.0} MB at its peak.")
        })
    }
}

/// Reads and parses `path` with its format's crate, keeping nothing.
fn floor(path: &Path) -> anyhow::Result<()> {
    let limit = crate::util::limits::OBJ;
    match ModelFormat::of(path) {
        Some(ModelFormat::Obj) => {
            // Streamed from the file, as tobj's own `load_obj` reads it.
            let mut reader = crate::util::open_text_limited(path, limit, "OBJ file")?;
            let _parsed = tobj::load_obj_buf(&mut reader, &crate::model::scene::obj::LOAD_OPTIONS, |_| {
                Err(tobj::LoadError::OpenFileFailed)
            })?;
        }
        Some(ModelFormat::Gltf) => {
            ::gltf::Gltf::from_slice(&crate::util::read_limited(path, limit, "glTF file")?)?;
        }
        Some(ModelFormat::Ply | ModelFormat::Stl) => {
            crate::util::read_limited(path, limit, "model file")?;
        }
        None => anyhow::bail!("{} is not a model file", path.display()),
    }
    Ok(())
}

/// Times the floor, the opening and the first frame of the model at `path`, `repeats` times each.
pub fn measure(harness: &Harness, path: &Path, size: (u32, u32), repeats: u32) -> anyhow::Result<Load> {
    let ctx = harness.context()?;
    let name = path.to_str().ok_or_else(|| anyhow::anyhow!("{} is not a UTF-8 path", path.display()))?;
    let bar = harness.progress_bar(u64::from(3 * repeats), "steps");
    let time = |f: &mut dyn FnMut() -> anyhow::Result<()>| -> anyhow::Result<f64> {
        let start = Instant::now();
        f()?;
        bar.inc(1);
        Ok(start.elapsed().as_secs_f64() * 1e3)
    };
    let (mut floors, mut opens, mut frames) = (Vec::new(), Vec::new(), Vec::new());
    let mut triangles = 0;
    let mut parse_peak_mb = None;
    for _ in 0..repeats {
        bar.set_message("parsing with the format's crate");
        let before = resident::reset_peak();
        floors.push(time(&mut || floor(path))?);
        parse_peak_mb = parse_peak_mb.or(before.zip(resident::peak()).map(|(b, p)| p.saturating_sub(b) as f64 / 1e6));
        bar.set_message("opening");
        opens.push(time(&mut || {
            triangles = Scene::open(name)?.objects.iter().map(|o| o.mesh.triangle_count() as u64).sum();
            Ok(())
        })?);
        bar.set_message("opening and rendering");
        frames.push(time(&mut || {
            let mut renderer = HeadlessRenderer::new(&ctx, Scene::open(name)?)?;
            renderer.render_srgb8(&RenderRequest::new(Variant::default(), size.0, size.1))?;
            Ok(())
        })?);
    }
    bar.finish_and_clear();
    let median = |v: &[f64]| median_p95(v).map_or(f64::NAN, |m| m.0);
    let (floor_ms, open_ms, first_frame_ms) = (median(&floors), median(&opens), median(&frames));
    Ok(Load {
        file: path.file_name().map_or_else(|| name.to_string(), |n| n.to_string_lossy().into_owned()),
        bytes: std::fs::metadata(path).map_or(0, |m| m.len()),
        triangles,
        computed_normals: Scene::model_summary(path)?.computed_normals,
        floor_ms,
        open_ms,
        first_frame_ms,
        size,
        open_over_floor: open_ms / floor_ms,
        frame_over_floor: first_frame_ms / floor_ms,
        repeats,
        parse_peak_mb,
    })
}

/// The process's resident memory and its high-water mark, from Linux's /proc/self (`None` elsewhere).
mod resident {
    /// Resets the high-water mark to the resident memory now and returns that, in bytes.
    pub fn reset_peak() -> Option<u64> {
        // "5" resets the peak resident set size of the process (proc(5), clear_refs); nothing else changes.
        std::fs::write("/proc/self/clear_refs", "5").ok()?;
        field("VmRSS:")
    }

    /// The high-water mark of the resident memory since the last reset, in bytes.
    pub fn peak() -> Option<u64> {
        field("VmHWM:")
    }

    fn field(name: &str) -> Option<u64> {
        let status = std::fs::read_to_string("/proc/self/status").ok()?;
        let line = status.lines().find(|l| l.starts_with(name))?;
        let kb: u64 = line[name.len()..].trim().trim_end_matches("kB").trim().parse().ok()?;
        Some(kb * 1024)
    }
}
