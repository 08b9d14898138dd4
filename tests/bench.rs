//! `shadelab bench --quick` end to end: its JSON has the schema, one row per requested variant and build,
//! finite positive times, statistics where the device has them, creation and capture numbers; `--compare`
//! reads it back. Timing values themselves are not asserted.

use crate::common;

use std::path::Path;
use std::process::Command;

use shadelab::studies::bench::report::{Report, SCHEMA};

fn shadelab(dir: &Path, args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_shadelab")).args(args).current_dir(dir).output().expect("the binary runs")
}

#[test]
fn a_quick_bench_writes_a_complete_report_and_compares_against_it() {
    let dir = std::env::temp_dir().join(format!("shadelab-bench-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let devices = shadelab(&dir, &["devices"]);
    if !devices.status.success() {
        assert!(!common::under_ci(), "CI=true but there is no Vulkan device");
        return eprintln!("skipping: no Vulkan device");
    }
    let variants = "phong/cook-torrance,gouraud/phong,flat/schlick";
    let out = shadelab(
        &dir,
        &["bench", "--quick", "--validation", "on", "--variants", variants, "--tess", "scene,12", "--out", "run"],
    );
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(out.status.success(), "{stdout}\n{}", String::from_utf8_lossy(&out.stderr));
    assert!(stdout.contains("spec/separate") && stdout.contains("pipeline creation"), "{stdout}");

    let text = std::fs::read_to_string(dir.join("run/bench.json")).unwrap();
    let report: Report = serde_json::from_str(&text).unwrap();
    assert_eq!(report.schema, SCHEMA);
    assert!(!report.meta.device.is_empty() && !report.meta.driver.is_empty() && !report.meta.git_revision.is_empty());
    assert_eq!((report.meta.frames, report.meta.warmup), (3, 1));
    assert_eq!(report.meta.target, Some(shadelab::gpu::capture::TargetKind::Srgb8), "8-bit draws unless asked");
    assert!(markdown_header(&dir.join("run/bench.md")).contains("into the 8-bit target"));
    // 2 tessellations × (floor + 3 variants × 3 build ways + flat's pulled path).
    assert_eq!(report.rows.len(), 2 * (1 + 3 * 3 + 1));
    for variant in variants.split(',') {
        for build in ["spec", "uber", "separate"] {
            for tess in ["scene", "12"] {
                let n = report
                    .rows
                    .iter()
                    .filter(|r| r.variant == variant && r.build == build && r.tessellation == tess)
                    .count();
                assert_eq!(n, 1, "{variant} {build} tess {tess}");
            }
        }
    }
    let coarse = report.rows.iter().find(|r| r.tessellation == "12").unwrap().triangles;
    let scene = report.rows.iter().find(|r| r.tessellation == "scene").unwrap().triangles;
    assert!(coarse < scene, "tessellation 12 drew {coarse} triangles, the scene's own {scene}");
    for r in &report.rows {
        for t in [r.gpu_median_ms, r.gpu_p95_ms, r.cpu_median_ms, r.cpu_p95_ms] {
            assert!(t.is_finite() && t > 0.0, "{r:?}");
        }
        let stats = r.stats.expect("lavapipe supports pipeline statistics");
        assert!(
            stats.vertex_invocations > 0 && stats.fragment_invocations > 0 && stats.clipping_primitives > 0,
            "{r:?}"
        );
        if r.variant.starts_with("flat/") && r.build != "floor" {
            // The pulled path has no geometry stage: it lights three corners a vertex invocation instead.
            assert_eq!(stats.geometry_invocations > 0, r.build != "pulled", "flat's geometry shader: {r:?}");
        }
    }
    let pulled: Vec<_> =
        report.ratios.iter().filter_map(|r| r.spec_over_pulled.map(|x| (r.variant.as_str(), x))).collect();
    assert!(pulled.len() == 2 && pulled.iter().all(|(v, x)| *v == "flat/schlick" && x.is_finite()), "{pulled:?}");
    assert_eq!(report.ratios.len(), 2 * 3);
    assert!(report.ratios.iter().all(|r| {
        [r.spec_over_separate, r.spec_over_uber, r.spec_over_floor].iter().all(|x| x.is_some_and(f64::is_finite))
    }));
    let creation = report.creation.as_ref().unwrap();
    let variants = shadelab::model::shading::Variant::all().count();
    assert!(creation.pipelines == variants && creation.cold_ms > 0.0 && creation.warm_ms > 0.0);
    assert_eq!(report.capture.len(), 1);
    assert!(report.capture[0].readback_fps > 0.0 && (0.0..=1.0).contains(&report.capture[0].readback_share));
    let csv = std::fs::read_to_string(dir.join("run/bench.csv")).unwrap();
    assert_eq!(csv.lines().count(), 1 + report.rows.len());
    // bench.md, what the README includes: one table per tessellation with a row per variant, from the JSON.
    let markdown = std::fs::read_to_string(dir.join("run/bench.md")).unwrap();
    assert_eq!(markdown.matches("| spec ms |").count(), 2, "{markdown}");
    let cook = report.rows.iter().find(|r| r.variant == "phong/cook-torrance" && r.build == "spec").unwrap();
    assert!(markdown.contains(&format!("| phong/cook-torrance | {} | {:.2} |", cook.triangles, cook.gpu_median_ms)));

    // A run whose output would replace its own baseline is refused before it times anything, the baseline kept.
    let before = std::fs::read(dir.join("run/bench.json")).unwrap();
    let over = shadelab(&dir, &["bench", "--quick", "--compare", "run/bench.json", "--out", "./run"]);
    let stderr = String::from_utf8_lossy(&over.stderr);
    assert!(!over.status.success() && stderr.contains("over the --compare baseline run/bench.json"), "{stderr}");
    assert!(!stderr.contains("timing"), "refused before the run: {stderr}");
    assert_eq!(std::fs::read(dir.join("run/bench.json")).unwrap(), before);

    let again = shadelab(
        &dir,
        &[
            "bench",
            "--quick",
            "--variants",
            "gouraud/phong",
            "--builds",
            "spec",
            "--out",
            "run2",
            "--compare",
            "run/bench.json",
            "--target",
            "float",
        ],
    );
    let stdout = String::from_utf8_lossy(&again.stdout);
    assert!(again.status.success() && stdout.contains("now/base") && stdout.contains("gouraud/phong"), "{stdout}");
    // Against a baseline timed into another target, the comparison says so.
    assert!(stdout.contains("the baseline timed --target srgb8, this run --target float"), "{stdout}");
    let float: Report = serde_json::from_str(&std::fs::read_to_string(dir.join("run2/bench.json")).unwrap()).unwrap();
    assert_eq!(float.meta.target, Some(shadelab::gpu::capture::TargetKind::Float));
    assert!(markdown_header(&dir.join("run2/bench.md")).contains("into the RGBA32F target"));
}

fn markdown_header(path: &Path) -> String {
    std::fs::read_to_string(path).unwrap().lines().next().unwrap_or_default().to_string()
}

#[test]
fn bad_bench_arguments_are_named() {
    let dir = std::env::temp_dir();
    let cases: [(&[&str], &str); 8] = [
        (&["bench", "--variants", "phong"], "must be INTERPOLATION/REFLECTION"),
        (&["bench", "--builds", "jit"], "valid: spec, uber, separate, floor"),
        (&["bench", "--tess", "0"], "must be `scene` or 1 to 4096"),
        (&["bench", "--quick", "--compare", "/nonexistent/bench.json"], "cannot read baseline"),
        // --quick chooses frames and sizes itself: naming them too is refused, not silently overridden.
        (&["bench", "--quick", "--frames", "2000"], "'--quick' cannot be used with '--frames"),
        (&["chart", "--quick", "--size", "64x64"], "'--quick' cannot be used with '--size"),
        (&["demo", "--frames", "0"], "0 is not in 1.."),
        (&["bench", "--tess", "4096"], "more than the 1024 MiB a mesh may take"),
    ];
    for (args, expected) in cases {
        let out = shadelab(&dir, args);
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert!(!out.status.success() && stderr.contains(expected), "{args:?}: {stderr}");
    }
}

#[test]
fn the_load_section_times_opening_a_model_against_parsing_it() {
    let dir = std::env::temp_dir().join(format!("shadelab-bench-load-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let mesh = shadelab::model::scene::Shape::Torus.mesh(Some(48));
    std::fs::write(dir.join("ring.obj"), shadelab::model::scene::obj_export::to_obj(&mesh, "ring", "test")).unwrap();
    // A scene file has no model file to open: refused before any work.
    let out = shadelab(&dir, &["bench", "--only", "load", "--out", "refused"]);
    assert!(String::from_utf8_lossy(&out.stderr).contains("--only load times opening a model file"), "{out:?}");
    assert!(!dir.join("refused").exists());
    let out = shadelab(&dir, &["bench", "--only", "load", "--quick", "--scene", "ring.obj", "--out", "run"]);
    if !out.status.success() && !common::under_ci() {
        return eprintln!("skipping: {}", String::from_utf8_lossy(&out.stderr));
    }
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let report: Report = serde_json::from_str(&std::fs::read_to_string(dir.join("run/bench.json")).unwrap()).unwrap();
    let load = report.load.expect("a load section");
    assert_eq!((load.file.as_str(), load.triangles, load.repeats), ("ring.obj", mesh.triangle_count() as u64, 1));
    for t in [load.floor_ms, load.open_ms, load.first_frame_ms] {
        assert!(t.is_finite() && t > 0.0, "{load:?}");
    }
    assert!((load.frame_over_floor - load.first_frame_ms / load.floor_ms).abs() < 1e-9 * load.frame_over_floor);
    assert!(std::fs::read_to_string(dir.join("run/bench.md")).unwrap().contains("Opening ring.obj"));
    // An older report without the section still reads.
    let mut old: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("run/bench.json")).unwrap()).unwrap();
    old.as_object_mut().unwrap().remove("load");
    assert!(serde_json::from_value::<Report>(old).unwrap().load.is_none());
    let _ = std::fs::remove_dir_all(&dir);
}

/// The committed timings (docs/bench/, the peer's table in docs/peer/) were measured on the shaders, pass and
/// timing loop of this tree: a change to any of them comes with its timings measured again, old and new binaries
/// in one run (docs/bench/make.sh, docs/peer/make.sh), or this fails naming the files.
#[test]
fn the_committed_timings_were_measured_on_these_shaders_and_this_pass() {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
    let out = Command::new(root.join("scripts/bench-sources.sh")).output().expect("the digest script runs");
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let now = String::from_utf8(out.stdout).unwrap();
    assert!(now.lines().any(|l| l.ends_with("  shaders/forward.frag")), "{now}");
    for (recorded, script) in
        [("docs/bench/sources.txt", "docs/bench/make.sh"), ("docs/peer/sources.txt", "docs/peer/make.sh")]
    {
        let then = std::fs::read_to_string(root.join(recorded)).unwrap_or_default();
        let changed: Vec<&str> = now
            .lines()
            .chain(then.lines())
            .filter(|l| !(now.lines().any(|n| n == *l) && then.lines().any(|t| t == *l)))
            .filter_map(|l| l.split_once("  ").map(|(_, f)| f))
            .collect();
        assert!(
            changed.is_empty(),
            "{recorded}: the timings were measured on other sources ({}): run `{script}` and commit what it writes",
            changed.join(", ")
        );
    }
}
