//! The benchmark's report: rows per (variant, build, tessellation, size), the ratios the targets are stated in,
//! pipeline-creation and capture costs, and the metadata needed to compare runs. Written as JSON and CSV and
//! printed as tables; `--compare` divides by an older report.

use crate::gpu::capture::TargetKind;
use crate::model::shading::Encode;
use std::fmt::Write as _;

use serde::{Deserialize, Serialize};

use super::load::Load;
use crate::gpu::vk::PipelineStats;

/// The JSON schema name; bumped when fields change meaning.
pub const SCHEMA: &str = "shadelab-bench/1";

/// Where and how the run was made.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
pub struct Meta {
    /// shadelab's version.
    pub shadelab: String,
    /// The git revision it was built from ("unknown" outside a checkout).
    pub git_revision: String,
    /// Vulkan device name.
    pub device: String,
    /// Driver name and version.
    pub driver: String,
    /// Device API version.
    pub vulkan: String,
    /// CPU model (from /proc/cpuinfo where available).
    pub cpu: String,
    /// LP_NUM_THREADS (lavapipe's rasteriser threads), when set.
    pub lp_num_threads: Option<String>,
    /// Scene name.
    pub scene: String,
    /// Frames measured per row.
    pub frames: u32,
    /// Frames rendered first and not measured.
    pub warmup: u32,
    /// Whether GPU timestamps were available (else times are wall-clock per frame).
    pub timestamps: bool,
    /// Seconds since the Unix epoch when the run started.
    pub started_unix: u64,
    /// What the draws were timed into (`None` in files from before it was recorded).
    #[serde(default)]
    pub target: Option<crate::gpu::capture::TargetKind>,
    /// Who made the 8-bit target's codes, each encode's rows apart (empty in files from before: exact).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub encodes: Vec<Encode>,
}

impl Meta {
    /// LP_NUM_THREADS as reported.
    fn threads(&self) -> &str {
        self.lp_num_threads.as_deref().unwrap_or("unset")
    }

    /// What the times are, and of what.
    fn timing(&self) -> String {
        let times = if self.timestamps { "GPU timestamps" } else { "wall-clock times (no timestamps)" };
        let codes = match self.encodes.as_slice() {
            [] | [Encode::Exact] => "the pass writing exact codes",
            [Encode::Driver] => "the driver's sRGB encode",
            _ => "the pass writing exact codes, or the driver's sRGB encode, as each row says",
        };
        match self.target {
            Some(TargetKind::Srgb8) => format!("{times} of draws into the 8-bit target ({codes})"),
            Some(TargetKind::Float) => format!("{times} of draws into the RGBA32F target"),
            None => times.to_string(),
        }
    }
}

/// One measured configuration.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
pub struct Row {
    /// `interpolation/reflection`, or `-` for the floor.
    pub variant: String,
    /// `spec`, `pulled`, `uber`, `separate` or `floor`.
    pub build: String,
    /// Who made the codes (exact in files from before it was recorded).
    #[serde(default)]
    pub encode: Encode,
    /// `scene` (the scene's own) or the shapes' tessellation.
    pub tessellation: String,
    /// Image width.
    pub width: u32,
    /// Image height.
    pub height: u32,
    /// Triangles drawn per frame.
    pub triangles: u64,
    /// Median GPU time, ms (wall time when timestamps are missing).
    pub gpu_median_ms: f64,
    /// 95th-percentile GPU time, ms.
    pub gpu_p95_ms: f64,
    /// Median CPU time to record and submit, ms.
    pub cpu_median_ms: f64,
    /// 95th-percentile CPU record + submit time, ms.
    pub cpu_p95_ms: f64,
    /// Pipeline statistics of one frame, where supported.
    pub stats: Option<PipelineStats>,
}

impl Row {
    /// What identifies the row across runs.
    pub fn key(&self) -> (String, String, Encode, String, u32, u32) {
        (self.variant.clone(), self.build.clone(), self.encode, self.tessellation.clone(), self.width, self.height)
    }

    /// Whether `other` was measured at the same place: tessellation, size and encode.
    fn same_place(&self, other: &Self) -> bool {
        self.tessellation == other.tessellation
            && (self.width, self.height) == (other.width, other.height)
            && self.encode == other.encode
    }
}

/// The ratios the targets are stated in, per variant, tessellation and size.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
pub struct Ratio {
    /// `interpolation/reflection`.
    pub variant: String,
    /// As in [`Row::encode`].
    #[serde(default)]
    pub encode: Encode,
    /// As in [`Row::tessellation`].
    pub tessellation: String,
    /// Image width.
    pub width: u32,
    /// Image height.
    pub height: u32,
    /// time(spec) / time(separate); the target is 0.98–1.02.
    pub spec_over_separate: Option<f64>,
    /// time(spec) / time(uber); the target is ≤ 1 (≤ 0.95 for the heaviest variant).
    pub spec_over_uber: Option<f64>,
    /// time(spec) / time(floor); the target for flat and Gouraud is ≤ 1.15.
    pub spec_over_floor: Option<f64>,
    /// time(spec) / time(pulled): flat's geometry stage against its vertex-pulling path, where both exist.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub spec_over_pulled: Option<f64>,
    /// On an exact row: time(spec, exact) / time(spec, driver), what the exact codes cost, where both were timed.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub exact_over_driver: Option<f64>,
}

/// Building all 18 spec pipelines with an empty and with a warm pipeline cache.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
pub struct Creation {
    /// Pipelines built each time.
    pub pipelines: usize,
    /// With an empty cache, ms.
    pub cold_ms: f64,
    /// With the cache saved by the cold run loaded from disk, ms.
    pub warm_ms: f64,
    /// warm / cold; the target is ≤ 0.2.
    pub warm_over_cold: f64,
    /// Size of the saved cache file.
    pub cache_bytes: u64,
}

/// Frames per second of getting pixels to the CPU, at one size.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
pub struct CaptureRow {
    /// Image width.
    pub width: u32,
    /// Image height.
    pub height: u32,
    /// Render only (wall clock to the fence).
    pub render_fps: f64,
    /// Render + copy to a host-visible buffer + map.
    pub readback_fps: f64,
    /// Render + readback + PNG encode (in memory).
    pub png_fps: f64,
    /// Share of the readback in render + readback time.
    pub readback_share: f64,
}

/// A whole run.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
pub struct Report {
    /// [`SCHEMA`].
    pub schema: String,
    /// Where and how.
    pub meta: Meta,
    /// Every measured configuration.
    pub rows: Vec<Row>,
    /// The targets' ratios.
    pub ratios: Vec<Ratio>,
    /// Pipeline creation cost.
    pub creation: Option<Creation>,
    /// Capture cost.
    pub capture: Vec<CaptureRow>,
    /// Opening a model (`--only load`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub load: Option<Load>,
}

/// The ratio rows of `rows`: every spec row against the separate, uber and floor rows of the same place.
pub fn ratios(rows: &[Row]) -> Vec<Ratio> {
    let over = |spec: &Row, other: &Row| spec.gpu_median_ms / other.gpu_median_ms;
    let find = |variant: &str, build: &str, spec: &Row| {
        rows.iter().find(|r| r.variant == variant && r.build == build && r.same_place(spec)).map(|r| over(spec, r))
    };
    let driver = |spec: &Row| {
        let at = Row { encode: Encode::Driver, ..spec.clone() };
        rows.iter().find(|r| r.variant == spec.variant && r.build == "spec" && r.same_place(&at)).map(|r| over(spec, r))
    };
    rows.iter()
        .filter(|r| r.build == "spec")
        .map(|spec| Ratio {
            variant: spec.variant.clone(),
            encode: spec.encode,
            tessellation: spec.tessellation.clone(),
            width: spec.width,
            height: spec.height,
            spec_over_separate: find(&spec.variant, "separate", spec),
            spec_over_uber: find(&spec.variant, "uber", spec),
            spec_over_floor: find("-", "floor", spec),
            spec_over_pulled: find(&spec.variant, "pulled", spec),
            exact_over_driver: if spec.encode == Encode::Exact { driver(spec) } else { None },
        })
        .collect()
}

fn opt(v: Option<f64>) -> String {
    v.map_or("-".into(), |v| format!("{v:.3}"))
}

impl Report {
    /// The tables printed on stdout.
    pub fn tables(&self) -> String {
        let m = &self.meta;
        let mut out = format!(
            "{} ({}, Vulkan {}), CPU {}, LP_NUM_THREADS={}, scene {}, {} frames after {} warm-up, {}\n\n",
            m.device,
            m.driver,
            m.vulkan,
            m.cpu,
            m.threads(),
            m.scene,
            m.frames,
            m.warmup,
            m.timing()
        );
        let _ = writeln!(
            out,
            "{:<26} {:<9} {:<7} {:>6} {:>10} {:>8} {:>9} {:>9} {:>9} {:>10} {:>10}",
            "variant", "build", "encode", "tess", "size", "tris", "GPU ms", "GPU p95", "CPU ms", "VS inv", "FS inv"
        );
        for r in &self.rows {
            let (vs, fs) = r.stats.map_or(("-".into(), "-".into()), |s| {
                (s.vertex_invocations.to_string(), s.fragment_invocations.to_string())
            });
            let _ = writeln!(
                out,
                "{:<26} {:<9} {:<7} {:>6} {:>10} {:>8} {:>9.3} {:>9.3} {:>9.3} {:>10} {:>10}",
                r.variant,
                r.build,
                r.encode.name(),
                r.tessellation,
                format!("{}x{}", r.width, r.height),
                r.triangles,
                r.gpu_median_ms,
                r.gpu_p95_ms,
                r.cpu_median_ms,
                vs,
                fs
            );
        }
        if !self.ratios.is_empty() {
            let _ = writeln!(
                out,
                "\n{:<26} {:<7} {:>6} {:>10} {:>13} {:>12} {:>12} {:>12} {:>13}",
                "variant",
                "encode",
                "tess",
                "size",
                "spec/separate",
                "spec/uber",
                "spec/floor",
                "spec/pulled",
                "exact/driver"
            );
            for r in &self.ratios {
                let _ = writeln!(
                    out,
                    "{:<26} {:<7} {:>6} {:>10} {:>13} {:>12} {:>12} {:>12} {:>13}",
                    r.variant,
                    r.encode.name(),
                    r.tessellation,
                    format!("{}x{}", r.width, r.height),
                    opt(r.spec_over_separate),
                    opt(r.spec_over_uber),
                    opt(r.spec_over_floor),
                    opt(r.spec_over_pulled),
                    opt(r.exact_over_driver)
                );
            }
        }
        if let Some(c) = &self.creation {
            let _ = writeln!(
                out,
                "\npipeline creation, {} pipelines: cold {:.1} ms, warm cache {:.1} ms, warm/cold {:.3} (cache file {} bytes)",
                c.pipelines, c.cold_ms, c.warm_ms, c.warm_over_cold, c.cache_bytes
            );
        }
        if !self.capture.is_empty() {
            let _ = writeln!(
                out,
                "\n{:>10} {:>11} {:>13} {:>11} {:>15}",
                "size", "render fps", "+readback fps", "+PNG fps", "readback share"
            );
            for c in &self.capture {
                let _ = writeln!(
                    out,
                    "{:>10} {:>11.1} {:>13.1} {:>11.1} {:>14.0}%",
                    format!("{}x{}", c.width, c.height),
                    c.render_fps,
                    c.readback_fps,
                    c.png_fps,
                    c.readback_share * 100.0
                );
            }
        }
        if let Some(load) = &self.load {
            let _ = writeln!(out, "\n{}", load.summary());
        }
        out
    }

    /// The run as Markdown tables (`bench.md`, which docs/benchmarks.md includes as it is): per tessellation and size,
    /// each variant's spec time and its ratios to the other builds, then the floor, pipeline creation and capture.
    pub fn markdown(&self) -> String {
        let m = &self.meta;
        let mut out = format!(
            "`shadelab bench` on the {} scene: {} ({}), CPU {}, LP_NUM_THREADS {}, revision {}, {} frames after {} \
             warm-up, {}; times are medians in ms, ratios of medians from this run.\n",
            m.scene,
            m.device,
            m.driver,
            m.cpu,
            m.threads(),
            m.git_revision,
            m.frames,
            m.warmup,
            m.timing()
        );
        let mut places: Vec<(String, u32, u32, Encode)> =
            self.ratios.iter().map(|r| (r.tessellation.clone(), r.width, r.height, r.encode)).collect();
        places.dedup();
        let encodes = {
            let mut e: Vec<Encode> = places.iter().map(|p| p.3).collect();
            e.sort_by_key(|e| e.name());
            e.dedup();
            e.len()
        };
        let costed = self.ratios.iter().any(|r| r.exact_over_driver.is_some());
        for (tess, w, h, encode) in places {
            let here = |r: &&Row| r.tessellation == tess && (r.width, r.height) == (w, h) && r.encode == encode;
            let spec =
                |variant: &str| self.rows.iter().filter(here).find(|r| r.variant == variant && r.build == "spec");
            let codes = match encode {
                _ if encodes < 2 => String::new(),
                Encode::Exact => ", exact codes".into(),
                Encode::Driver => ", the driver's encode".into(),
            };
            let (cost, rule) = if costed { (" exact / driver |", "---|") } else { ("", "") };
            let _ = write!(
                out,
                "\nTessellation {tess}, {w} × {h}{codes}:\n\n| variant | triangles | spec ms | spec / separate | spec / uber | \
                 spec / floor | spec / pulled |{cost}\n|---|---|---|---|---|---|---|{rule}\n"
            );
            let ratios = self
                .ratios
                .iter()
                .filter(|r| r.tessellation == tess && (r.width, r.height) == (w, h) && r.encode == encode);
            for r in ratios {
                let Some(row) = spec(&r.variant) else { continue };
                let cost = if costed { format!(" {} |", opt(r.exact_over_driver)) } else { String::new() };
                let _ = writeln!(
                    out,
                    "| {} | {} | {:.2} | {} | {} | {} | {} |{cost}",
                    r.variant,
                    row.triangles,
                    row.gpu_median_ms,
                    opt(r.spec_over_separate),
                    opt(r.spec_over_uber),
                    opt(r.spec_over_floor),
                    opt(r.spec_over_pulled)
                );
            }
            if let Some(f) = self.rows.iter().filter(here).find(|r| r.build == "floor") {
                let _ = writeln!(
                    out,
                    "\nThe floor (the same geometry unshaded, its colour stored as the pass stores colours) took {:.2} ms.",
                    f.gpu_median_ms
                );
            }
        }
        if let Some(c) = &self.creation {
            let _ = writeln!(
                out,
                "\nBuilding the {} pipelines: {:.0} ms with an empty cache, {:.0} ms with the cache file loaded (warm / \
                 cold {:.2}; the cache file holds {} bytes).",
                c.pipelines, c.cold_ms, c.warm_ms, c.warm_over_cold, c.cache_bytes
            );
        }
        if !self.capture.is_empty() {
            out += "\n| capture | render fps | + readback fps | + PNG fps |\n|---|---|---|---|\n";
            for c in &self.capture {
                let _ = writeln!(
                    out,
                    "| {} × {} | {:.0} | {:.0} | {:.0} |",
                    c.width, c.height, c.render_fps, c.readback_fps, c.png_fps
                );
            }
        }
        if let Some(load) = &self.load {
            let _ = writeln!(out, "\n{}", load.summary());
        }
        out
    }

    /// The rows as CSV (one line per row, with a header).
    pub fn csv(&self) -> String {
        let mut out = String::from(
            "variant,build,encode,tessellation,width,height,triangles,gpu_median_ms,gpu_p95_ms,cpu_median_ms,cpu_p95_ms,\
             input_primitives,vertex_invocations,geometry_invocations,clipping_invocations,clipping_primitives,\
             fragment_invocations,device,driver,git_revision\n",
        );
        for r in &self.rows {
            let s = r.stats.map_or(vec![String::new(); 6], |s| {
                [
                    s.input_primitives,
                    s.vertex_invocations,
                    s.geometry_invocations,
                    s.clipping_invocations,
                    s.clipping_primitives,
                    s.fragment_invocations,
                ]
                .map(|v| v.to_string())
                .to_vec()
            });
            let _ = writeln!(
                out,
                "{},{},{},{},{},{},{},{:.6},{:.6},{:.6},{:.6},{},\"{}\",\"{}\",{}",
                r.variant,
                r.build,
                r.encode.name(),
                r.tessellation,
                r.width,
                r.height,
                r.triangles,
                r.gpu_median_ms,
                r.gpu_p95_ms,
                r.cpu_median_ms,
                r.cpu_p95_ms,
                s.join(","),
                self.meta.device.replace('"', "'"),
                self.meta.driver.replace('"', "'"),
                self.meta.git_revision
            );
        }
        out
    }

    /// Median GPU time of this run over `baseline`'s for every row both have.
    pub fn compare(&self, baseline: &Report) -> String {
        let mut out = String::new();
        if baseline.meta.target != self.meta.target {
            let name =
                |t: Option<TargetKind>| t.map_or("an unrecorded target".to_string(), |t| format!("--target {t}"));
            let _ = writeln!(
                out,
                "note: the baseline timed {}, this run {}: the ratios include that difference",
                name(baseline.meta.target),
                name(self.meta.target)
            );
        }
        out += &format!(
            "against {} at {} ({}):\n{:<26} {:<9} {:<7} {:>6} {:>10} {:>10} {:>10} {:>8}\n",
            baseline.meta.device,
            baseline.meta.git_revision,
            baseline.meta.driver,
            "variant",
            "build",
            "encode",
            "tess",
            "size",
            "base ms",
            "now ms",
            "now/base"
        );
        let mut matched = 0;
        for r in &self.rows {
            if let Some(b) = baseline.rows.iter().find(|b| b.key() == r.key()) {
                matched += 1;
                let _ = writeln!(
                    out,
                    "{:<26} {:<9} {:<7} {:>6} {:>10} {:>10.3} {:>10.3} {:>8.3}",
                    r.variant,
                    r.build,
                    r.encode.name(),
                    r.tessellation,
                    format!("{}x{}", r.width, r.height),
                    b.gpu_median_ms,
                    r.gpu_median_ms,
                    r.gpu_median_ms / b.gpu_median_ms
                );
            }
        }
        if matched == 0 {
            out += "no row of this run matches the baseline (different variants, builds, encodes, tessellations or \
                    sizes)\n";
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn row(variant: &str, build: &str, ms: f64) -> Row {
        Row {
            variant: variant.into(),
            build: build.into(),
            encode: Encode::Exact,
            tessellation: "scene".into(),
            width: 10,
            height: 10,
            triangles: 1,
            gpu_median_ms: ms,
            gpu_p95_ms: ms,
            cpu_median_ms: 0.1,
            cpu_p95_ms: 0.1,
            stats: None,
        }
    }

    #[test]
    fn ratios_pair_each_spec_row_with_its_peers() {
        let rows =
            vec![row("-", "floor", 1.0), row("a/b", "spec", 2.0), row("a/b", "uber", 4.0), row("a/b", "separate", 2.0)];
        let r = ratios(&rows);
        assert_eq!(r.len(), 1);
        assert_eq!(
            (r[0].spec_over_separate, r[0].spec_over_uber, r[0].spec_over_floor),
            (Some(1.0), Some(0.5), Some(2.0))
        );
    }
}
