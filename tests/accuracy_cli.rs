//! `reference`, `compare`, `chart` and `auto` as a user runs them, including their bad input.

use crate::common;

use common::temp_dir;

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use shadelab::model::image::{FloatImage, Rgba8Image};
use shadelab::model::shading::Variant;

// The commands that time frames (chart, auto) run side by side with each other and every other test: what the
// tests assert of timings is only that a choice follows the rule on the run's own measurements, never which
// candidate is faster, so another process's load changes no outcome. (Run one at a time, they kept a test thread
// idle, waiting for the one timing.)

fn shadelab(dir: &Path, args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_shadelab")).args(args).current_dir(dir).output().expect("the binary runs")
}

fn text(bytes: &[u8]) -> String {
    String::from_utf8_lossy(bytes).into_owned()
}

fn has_device(dir: &Path) -> bool {
    let ok = shadelab(dir, &["devices"]).status.success();
    assert!(ok || !common::under_ci(), "CI=true but `shadelab devices` finds no Vulkan device");
    ok
}

fn assets() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("assets/scenes")
}

#[test]
fn reference_writes_png_and_exr_and_compare_of_an_image_with_itself_is_zero() {
    let dir = temp_dir("reference");
    for out in ["r.png", "r.exr"] {
        let o = shadelab(&dir, &["reference", "--size", "160x120", "--samples", "4", "--out", out]);
        assert!(o.status.success(), "{}", text(&o.stderr));
        // The cost is said before the work starts: rays, threads and an estimate of the time.
        let said = text(&o.stderr);
        assert!(
            said.contains("ray casting 160x120 at 4 samples a pixel: 0.1 million rays") && said.contains(" s\n"),
            "{said}"
        );
    }
    let exr = FloatImage::read(&dir.join("r.exr")).unwrap();
    assert_eq!((exr.width, exr.height), (160, 120));
    assert!(exr.pixels.iter().any(|p| p[0] > 1.0), "the default scene's highlight stays above 1 in the EXR");
    let png = Rgba8Image::read_png(&dir.join("r.png")).unwrap();
    assert_eq!(exr.to_srgb8(), png, "the PNG is the EXR encoded to sRGB");
    let o = shadelab(&dir, &["compare", "r.exr", "r.exr", "--scene", "default", "--map", "map.png", "--json"]);
    assert!(o.status.success(), "{}", text(&o.stderr));
    let report: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(report["all"]["rmse"], 0.0);
    assert_eq!(report["all"]["flip"], 0.0);
    assert_eq!((report["delta_e"]["mean"].as_f64(), report["delta_e"]["max"].as_f64()), (Some(0.0), Some(0.0)));
    assert_eq!(report["objects"].as_array().unwrap().len(), 2);
    assert!(Rgba8Image::read_png(&dir.join("map.png")).is_ok());
    // The PNG against the EXR: only the 8-bit rounding and the clamped highlight differ.
    let o = shadelab(&dir, &["compare", "r.exr", "r.png", "--max-flip", "0.01"]);
    assert!(o.status.success(), "{}{}", text(&o.stdout), text(&o.stderr));
}

#[test]
fn a_bound_with_a_scene_holds_for_each_object_over_its_own_pixels() {
    let dir = temp_dir("compare-objects");
    if !has_device(&dir) {
        return eprintln!("skipping: no Vulkan device");
    }
    for (model, out) in [("blinn-phong", "a.png"), ("lambert", "b.png")] {
        let o = shadelab(&dir, &["render", "--reflect", model, "--size", "200x150", "--out", out]);
        assert!(o.status.success(), "{}", text(&o.stderr));
    }
    // Without its highlight the sphere is far off over its own pixels, the whole image much less so: the image's
    // mean is diluted by the background and the floor.
    let whole = shadelab(&dir, &["compare", "a.png", "b.png", "--max-flip", "0.1"]);
    assert!(whole.status.success(), "{}", text(&whole.stderr));
    let each = shadelab(&dir, &["compare", "a.png", "b.png", "--scene", "default", "--max-flip", "0.1"]);
    assert!(!each.status.success());
    assert!(text(&each.stderr).contains("of object \"sphere\" is above --max-flip 0.1"), "{}", text(&each.stderr));
}

#[test]
fn compare_bad_input_gets_clear_errors() {
    let dir = temp_dir("compare-bad");
    let small = FloatImage { width: 2, height: 2, pixels: vec![[0.5, 0.5, 0.5, 1.0]; 4] };
    let wide = FloatImage { width: 4, height: 1, pixels: vec![[0.5, 0.5, 0.5, 1.0]; 4] };
    small.write(&dir.join("a.png")).unwrap();
    wide.write(&dir.join("b.exr")).unwrap();
    std::fs::write(dir.join("garbage.png"), b"not a png").unwrap();
    let cases: [(&[&str], &str); 6] = [
        (&["compare", "a.png", "b.exr"], "differ in size"),
        (&["compare", "a.png", "missing.png"], "cannot read"),
        (&["compare", "a.png", "garbage.png"], "not a readable PNG"),
        (&["compare", "a.png", "a.jpg"], ".png"),
        (&["compare", "a.png", "a.png", "--object", "ball"], "needs --scene"),
        (&["compare", "a.png", "a.png", "--max-flip", "NaN"], "finite"),
    ];
    for (args, expected) in cases {
        let o = shadelab(&dir, args);
        assert_eq!(o.status.code(), Some(1), "{args:?} should fail: {}", text(&o.stdout));
        let e = text(&o.stderr);
        assert!(e.contains(expected), "{args:?}: {e}");
        assert!(!e.contains("panicked"), "{args:?}: {e}");
    }
    let o = shadelab(&dir, &["compare", "a.png", "a.png", "--scene", "default", "--object", "ball"]);
    assert!(text(&o.stderr).contains("no object \"ball\"") && text(&o.stderr).contains("sphere"));
    let o = shadelab(&dir, &["reference", "--samples", "5"]);
    assert!(text(&o.stderr).contains("square number"), "{}", text(&o.stderr));
}

#[test]
fn compare_fails_images_with_nan_or_infinite_pixels_whatever_the_bounds() {
    let dir = temp_dir("compare-nan");
    let golden = FloatImage { width: 800, height: 600, pixels: vec![[0.0, 0.0, 0.0, 1.0]; 800 * 600] };
    golden.write(&dir.join("golden.exr")).unwrap();
    golden.write(&dir.join("golden.png")).unwrap();
    FloatImage { pixels: vec![[f32::NAN; 4]; 800 * 600], ..golden.clone() }.write(&dir.join("nan.exr")).unwrap();
    let mut mixed = FloatImage { width: 4, height: 4, pixels: vec![[0.5, 0.5, 0.5, 1.0]; 16] };
    mixed.pixels[6][1] = f32::INFINITY;
    mixed.pixels[9][0] = f32::NAN;
    mixed.write(&dir.join("mixed.exr")).unwrap();
    let small = FloatImage { pixels: vec![[0.5, 0.5, 0.5, 1.0]; 16], ..mixed.clone() };
    small.write(&dir.join("small.exr")).unwrap();
    let cases: [(&[&str], &str); 4] = [
        (&["compare", "golden.exr", "nan.exr", "--max-flip", "1"], "nan.exr has 480000 of 480000 pixels"),
        (&["compare", "golden.png", "nan.exr", "--max-rmse", "1e9"], "the first at x = 0, y = 0"),
        (&["compare", "small.exr", "mixed.exr", "--max-flip", "1", "--max-rmse", "1e9"], "2 of 16 pixels"),
        (&["compare", "mixed.exr", "small.exr", "--json"], "the first at x = 2, y = 1"),
    ];
    for (args, expected) in cases {
        let o = shadelab(&dir, args);
        assert_eq!(o.status.code(), Some(1), "{args:?} must fail: {}", text(&o.stdout));
        assert!(text(&o.stderr).contains(expected), "{args:?}: {}", text(&o.stderr));
        assert!(o.stdout.is_empty(), "{args:?} prints no report: {}", text(&o.stdout));
    }
}

#[test]
fn compare_says_which_encodings_it_compares_and_prints_an_infinite_psnr_as_inf_or_null() {
    let dir = temp_dir("compare-kinds");
    let image = FloatImage { width: 4, height: 4, pixels: vec![[0.25, 0.5, 0.75, 1.0]; 16] };
    image.write(&dir.join("a.exr")).unwrap();
    image.write(&dir.join("a.png")).unwrap();
    let o = shadelab(&dir, &["compare", "a.exr", "a.png"]);
    assert!(o.status.success(), "{}", text(&o.stderr));
    let e = text(&o.stderr);
    assert!(e.contains("warning: comparing an 8-bit sRGB PNG (a.png) with a linear float EXR (a.exr)"), "{e}");
    let o = shadelab(&dir, &["compare", "a.png", "a.png"]);
    assert!(o.stderr.is_empty(), "two PNGs need no warning: {}", text(&o.stderr));
    let all = text(&o.stdout).lines().find(|l| l.starts_with("all")).map(str::to_owned).expect("an 'all' row");
    assert_eq!(all.split_whitespace().nth(3), Some("inf"), "{all}");
    let o = shadelab(&dir, &["compare", "a.exr", "a.exr", "--json"]);
    let report: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert!(report["all"]["psnr"].is_null(), "{report}");
    assert_eq!(report["all"]["rmse"], 0.0);
}

#[test]
fn compare_measures_in_the_encoding_asked_for_and_reports_the_8_bit_floor() {
    let dir = temp_dir("compare-measure");
    // A smooth ramp with values above 1: its PNG differs from it by the 8-bit rounding and the clipping alone.
    let pixels = (0..64 * 16).map(|i| [i as f32 / 700.0, 0.3, (i % 64) as f32 / 63.0, 1.0]).collect();
    let image = FloatImage { width: 64, height: 16, pixels };
    image.write(&dir.join("ramp.exr")).unwrap();
    image.write(&dir.join("ramp.png")).unwrap();
    let json = |args: &[&str]| -> serde_json::Value {
        let o = shadelab(&dir, &[&["compare", "ramp.exr", "ramp.png", "--json"], args].concat());
        assert!(o.status.success(), "{}", text(&o.stderr));
        serde_json::from_slice(&o.stdout).unwrap()
    };
    let float = json(&["--measure", "float"]);
    let (rmse, floor) = (float["all"]["rmse"].as_f64().unwrap(), float["floor"]["rmse"].as_f64().unwrap());
    assert_eq!(float["measure"], "float");
    assert!(rmse > 0.0 && (rmse - floor).abs() < 1e-12, "a perfect PNG is exactly at the floor: {rmse} vs {floor}");
    let srgb8 = json(&[]);
    assert_eq!(srgb8["measure"], "srgb8", "a PNG is measured as 8-bit unless asked otherwise");
    assert_eq!((srgb8["all"]["rmse"].as_f64(), srgb8["all"]["flip"].as_f64()), (Some(0.0), Some(0.0)));
    let o = shadelab(&dir, &["compare", "ramp.exr", "ramp.png", "--measure", "float", "--max-rmse", "1e-6"]);
    let e = text(&o.stderr);
    assert!(e.contains("--max-rmse 0.000001 is below the 8-bit floor"), "an unreachable bound is flagged: {e}");
    assert_eq!(o.status.code(), Some(1), "and still fails");
    let table = text(&o.stdout);
    assert!(table.contains("measured: float") && table.contains("8-bit floor"), "{table}");
}

#[test]
fn auto_rejects_a_tolerance_that_is_not_positive() {
    let dir = temp_dir("auto-bad");
    for t in ["0", "-1", "NaN", "inf"] {
        let o = shadelab(&dir, &["auto", &format!("--tolerance={t}")]);
        assert_eq!(o.status.code(), Some(1), "{t}");
        assert!(text(&o.stderr).contains("--tolerance"), "{t}: {}", text(&o.stderr));
    }
    let o = shadelab(&dir, &["auto", "--tolerance", "0.02", "--out", "plan.txt"]);
    assert!(text(&o.stderr).contains(".toml"), "{}", text(&o.stderr));
    // The plan never replaces the scene it plans (here reached by another spelling of its path).
    let scene = std::fs::read_to_string(assets().join("auto-fixture.toml")).unwrap();
    std::fs::write(dir.join("mine.toml"), &scene).unwrap();
    let o = shadelab(&dir, &["auto", "--scene", "mine.toml", "--tolerance", "0.02", "--out", "./mine.toml"]);
    assert_eq!(o.status.code(), Some(1));
    assert!(text(&o.stderr).contains("is the scene being planned"), "{}", text(&o.stderr));
    assert_eq!(std::fs::read_to_string(dir.join("mine.toml")).unwrap(), scene, "the scene is left as it was");
    assert!(!dir.join("mine.md").exists(), "nothing is written");
}

#[test]
fn chart_quick_runs_end_to_end_and_writes_its_files() {
    let dir = temp_dir("chart");
    if !has_device(&dir) {
        return eprintln!("skipping: no Vulkan device");
    }
    let o = shadelab(&dir, &["chart", "--quick", "--out", "out"]);
    assert!(o.status.success(), "{}", text(&o.stderr));
    for f in ["chart.json", "chart.csv", "summary.md", "chart.svg", "chart.png", "triangles.svg", "triangles.png"] {
        let meta = std::fs::metadata(dir.join("out").join(f)).unwrap_or_else(|e| panic!("{f}: {e}"));
        assert!(meta.len() > 100, "{f} is nearly empty");
    }
    let report: serde_json::Value =
        serde_json::from_slice(&std::fs::read(dir.join("out/chart.json")).unwrap()).unwrap();
    let points = report["points"].as_array().unwrap();
    // lavapipe offers 4 samples, so the sweep has 1 and 4 per pixel.
    assert_eq!(points.len(), 3 * Variant::all().count() * 2, "3 tessellations × every variant × 2 sample counts");
    assert!(points.iter().any(|p| p["frontier"] == true));
    let flip = |variant: &str, tess: &str, samples: u64| {
        points.iter().find(|p| p["variant"] == variant && p["tessellation"] == tess && p["samples"] == samples).unwrap()
            ["error"]["flip"]
            .as_f64()
            .unwrap()
    };
    assert!(flip("phong/blinn-phong", "128", 1) < flip("phong/blinn-phong", "8", 1));
    // Against the antialiased reference, 4 samples per pixel are closer than 1 once the shape is smooth.
    assert!(flip("phong/blinn-phong", "128", 4) < flip("phong/blinn-phong", "128", 1));
    // Matching the parameters brings Blinn-Phong closer to Cook-Torrance.
    let model = report["model_error"].as_array().unwrap();
    let blinn = model.iter().find(|m| m["reflection"] == "blinn-phong").unwrap();
    assert!(blinn["matched"]["rmse"].as_f64().unwrap() < blinn["unmatched"]["rmse"].as_f64().unwrap());
    assert!(text(&o.stdout).contains("Pareto frontier"));
}

/// `auto` on the fixture with `extra` arguments: its JSON report and the plan file it wrote.
fn plan(dir: &Path, weight: &str, tolerance: &str, extra: &[&str]) -> (serde_json::Value, String) {
    let scene = assets().join("auto-fixture.toml");
    let mut args = vec![
        "auto",
        "--scene",
        scene.to_str().unwrap(),
        "--tolerance",
        tolerance,
        "--weight",
        weight,
        "--size",
        "400x300",
        "--frames",
        "8",
        "--out",
        "plan.toml",
        "--json",
    ];
    args.extend_from_slice(extra);
    let o = shadelab(dir, &args);
    assert!(o.status.success(), "{}", text(&o.stderr));
    let json = serde_json::from_slice(&o.stdout).expect("JSON on stdout");
    (json, std::fs::read_to_string(dir.join("plan.toml")).unwrap())
}

fn choice<'a>(plan: &'a serde_json::Value, name: &str) -> &'a serde_json::Value {
    plan["choices"].as_array().unwrap().iter().find(|c| c["name"] == name).unwrap()
}

#[test]
fn auto_gives_each_object_of_the_fixture_what_it_needs_and_the_plan_renders() {
    let dir = temp_dir("auto");
    if !has_device(&dir) {
        return eprintln!("skipping: no Vulkan device");
    }
    let (p, file) = plan(&dir, "object", "0.02", &[]);
    for c in p["choices"].as_array().unwrap() {
        assert_eq!(c["within_tolerance"], true, "{c}");
        assert!(c["error"].as_f64().unwrap() <= 0.02, "{c}");
    }
    // What accuracy decides is asserted on the candidates within tolerance (deterministic); what timing decides,
    // only that the choice follows the rule (the fastest, or a simpler one within its noise).
    let feasible = |name: &str| -> Vec<String> {
        let timed = choice(&p, name)["timed"].as_array().unwrap().clone();
        timed.iter().map(|t| t["variant"].as_str().unwrap().to_string()).collect()
    };
    for name in ["matte cube", "matte sphere", "glossy sphere", "distant sphere"] {
        follows_the_rule(choice(&p, name));
    }
    // The coarsest tessellation level at which any of `name`'s candidates whose variant starts with `prefix` (or,
    // with `!`, does not) meets the tolerance.
    let coarsest = |name: &str, prefix: &str| {
        let (prefix, wanted) = prefix.strip_prefix('!').map_or((prefix, true), |p| (p, false));
        let timed = choice(&p, name)["timed"].as_array().unwrap().clone();
        let of = timed.into_iter().filter(|t| t["variant"].as_str().unwrap().starts_with(prefix) == wanted);
        of.map(|t| t["level"].as_u64().unwrap()).min().unwrap_or(u64::MAX)
    };
    assert!(
        coarsest("glossy sphere", "phong/") < coarsest("glossy sphere", "!phong/"),
        "per-pixel shading keeps the glossy highlight on fewer triangles than per-vertex shading can: {p}"
    );
    // Flat shading is exact on the cube's faces, at the coarsest level (one subdivision).
    assert_eq!(coarsest("matte cube", "flat/"), 0, "{p}");
    assert!(
        coarsest("matte sphere", "!flat/") < coarsest("matte sphere", "flat/"),
        "flat shading of a smooth sphere is faceted until its triangles are small: {p}"
    );
    for name in ["matte cube", "matte sphere"] {
        let v = feasible(name);
        assert!(v.iter().any(|v| v.ends_with("/lambert")), "{name} has no specular term, so Lambert is exact: {v:?}");
    }
    assert_eq!(p["samples"], 1, "against pixel centres MSAA is no candidate");
    assert!(!file.contains("msaa"), "{file}");
    // Timing decides nothing here (the machine is shared): a plan no faster than the baseline must say so.
    let slower = p["plan_ms"].as_f64().unwrap() >= p["baseline_ms"].as_f64().unwrap();
    assert_eq!(slower, !p["warnings"].as_array().unwrap().is_empty(), "{p}");
    assert!(file.contains("interp = ") && file.contains("reflect = "), "{file}");
    let o = shadelab(&dir, &["render", "--scene", "plan.toml", "--size", "160x120", "--out", "plan.png"]);
    assert!(o.status.success(), "the plan is a scene file render accepts: {}", text(&o.stderr));

    let (p, _) = plan(&dir, "image", "0.004", &[]);
    // Weighted by its share of the image, the small distant sphere meets the tolerance at a coarser level.
    let coarsest = |name: &str| {
        let timed = choice(&p, name)["timed"].as_array().unwrap().clone();
        timed.iter().map(|t| t["level"].as_u64().unwrap()).min().unwrap()
    };
    assert!(coarsest("distant sphere") < coarsest("matte sphere"), "{p}");
    follows_the_rule(choice(&p, "distant sphere"));
}

/// `auto`'s choice among its timed candidates: within the fastest's noise (its spread, clamped), and among those
/// within it none at a coarser tessellation level.
fn follows_the_rule(c: &serde_json::Value) {
    let timed = c["timed"].as_array().unwrap();
    let ms = |t: &serde_json::Value| t["gpu_ms"].as_f64().unwrap();
    let fastest = timed.iter().min_by(|a, b| ms(a).total_cmp(&ms(b))).unwrap();
    let (tie, retime) = (shadelab::studies::auto::TIE_MARGIN, shadelab::studies::auto::RETIME_MARGIN);
    let margin = 1.0 + fastest["spread"].as_f64().unwrap().clamp(tie, retime);
    let chosen = c["gpu_ms"].as_f64().unwrap();
    assert!(chosen <= ms(fastest) * margin, "chose {chosen} ms, the fastest {fastest}: {c}");
    let level = c["timed"].as_array().unwrap().iter().find(|t| t["variant"] == c["variant"] && ms(t) == chosen);
    let level = level.expect("the choice is one of the timed candidates")["level"].as_u64().unwrap();
    let ties = timed.iter().filter(|t| ms(t) <= ms(fastest) * margin);
    assert!(ties.map(|t| t["level"].as_u64().unwrap()).all(|l| l >= level), "a coarser level tied: {c}");
}

#[test]
fn auto_plans_4x_msaa_when_one_sample_cannot_meet_the_tolerance_against_the_antialiased_truth() {
    let dir = temp_dir("auto-msaa");
    if !has_device(&dir) {
        return eprintln!("skipping: no Vulkan device");
    }
    // At 400x300 the distant sphere's silhouette keeps its 1-sample FLIP above 0.03 against a 16-sample
    // reference whatever its tessellation; 4 samples bring it near 0.02.
    let (p, file) = plan(&dir, "object", "0.025", &["--samples", "16", "--msaa", "1,4"]);
    let alternatives = p["alternatives"].as_array().unwrap();
    assert_eq!(alternatives.len(), 2, "{p}");
    let at = |n: u64| alternatives.iter().find(|a| a["samples"] == n).unwrap();
    assert_eq!(at(1)["within_tolerance"], false, "{p}");
    assert_eq!(at(4)["within_tolerance"], true, "{p}");
    assert_eq!(p["samples"], 4, "{p}");
    for c in p["choices"].as_array().unwrap() {
        assert!(c["error"].as_f64().unwrap() <= 0.025, "{c}");
    }
    assert!(file.contains("msaa = 4"), "the plan file asks render for 4 samples: {file}");
    let o = shadelab(&dir, &["render", "--scene", "plan.toml", "--size", "160x120", "--out", "plan.png"]);
    assert!(o.status.success(), "{}", text(&o.stderr));
}

#[test]
fn auto_never_takes_a_candidate_measured_slower_for_being_simpler_on_a_fine_mesh() {
    let dir = temp_dir("auto-fine");
    if !has_device(&dir) {
        return eprintln!("skipping: no Vulkan device");
    }
    // 160,000 triangles of one OBJ (no tessellation ladder): lavapipe runs flat's geometry stage per triangle,
    // so flat shading, the simplest variant, measures among the slowest.
    let o = shadelab(&dir, &["export-mesh", "sphere", "--tessellation", "400", "--out", "fine.obj"]);
    assert!(o.status.success(), "{}", text(&o.stderr));
    let scene = "[camera]\nposition = [0.0, 0.0, 3.2]\ntarget = [0.0, 0.0, 0.0]\n\n[[light]]\ntype = \"point\"\n\
                 position = [2.0, 3.0, 4.0]\n\n[[object]]\nname = \"fine\"\nobj = \"fine.obj\"\n";
    std::fs::write(dir.join("fine.toml"), scene).unwrap();
    let args = ["auto", "--scene", "fine.toml", "--tolerance", "0.5", "--size", "200x150", "--frames", "4", "--json"];
    let o = shadelab(&dir, &args);
    assert!(o.status.success(), "{}", text(&o.stderr));
    let p: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let c = choice(&p, "fine");
    let timed = c["timed"].as_array().unwrap();
    assert_eq!(timed.len(), Variant::all().count(), "every variant meets FLIP 0.5 and is timed: {c}");
    // Never a candidate measured slower than the fastest's noise, however simple (flat is the slowest here).
    follows_the_rule(c);
    let ms = |t: &serde_json::Value| t["gpu_ms"].as_f64().unwrap();
    let fastest = timed.iter().min_by(|a, b| ms(a).total_cmp(&ms(b))).unwrap();
    let retime = shadelab::studies::auto::RETIME_MARGIN;
    let close: Vec<_> = timed.iter().filter(|t| ms(t) <= ms(fastest) * (1.0 + retime)).collect();
    if close.len() > 1 {
        for t in close {
            assert!(t["rounds"].as_u64().unwrap() > 2, "a candidate close to the fastest is timed again: {t}: {c}");
        }
    }
    let flat = timed.iter().filter(|t| t["variant"].as_str().unwrap().starts_with("flat/")).map(ms);
    eprintln!("flat shading measured {:.2}× the fastest candidate", flat.fold(0.0, f64::max) / ms(fastest));
}

#[test]
fn auto_drops_a_light_that_cannot_reach_an_object_from_its_plan() {
    let dir = temp_dir("auto-lights");
    if !has_device(&dir) {
        return eprintln!("skipping: no Vulkan device");
    }
    // A floor and a sphere above it; light 1 shines from under the floor, so it reaches the sphere only.
    let scene = "name = \"under\"\n[camera]\nposition = [0, 2, 5]\ntarget = [0, 0.5, 0]\n\
                 [[light]]\ntype = \"point\"\nposition = [2, 4, 3]\n\
                 [[light]]\ntype = \"point\"\nposition = [0.5, -3, 0.5]\n\
                 [[object]]\nname = \"floor\"\nshape = \"plane\"\nscale = 3.0\n\
                 [[object]]\nname = \"ball\"\nshape = \"sphere\"\ntranslate = [0, 1, 0]\nscale = 0.6\n";
    std::fs::write(dir.join("under.toml"), scene).unwrap();
    let args = [
        "auto",
        "--scene",
        "under.toml",
        "--tolerance",
        "0.05",
        "--size",
        "160x120",
        "--frames",
        "3",
        "--out",
        "plan.toml",
        "--json",
    ];
    let o = shadelab(&dir, &args);
    assert!(o.status.success(), "{}", text(&o.stderr));
    let p: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(choice(&p, "floor")["lights"], 1, "{p}");
    assert_eq!(choice(&p, "ball")["lights"], 2, "{p}");
    let plan = std::fs::read_to_string(dir.join("plan.toml")).unwrap();
    let floor = plan.split("[[object]]").find(|t| t.contains("\"floor\"")).unwrap();
    assert!(floor.contains("lights = [0]"), "{plan}");
    let ball = plan.split("[[object]]").find(|t| t.contains("\"ball\"")).unwrap();
    assert!(!ball.contains("lights ="), "every light: no key: {plan}");
    let o = shadelab(&dir, &["render", "--scene", "plan.toml", "--size", "160x120", "--out", "plan.png"]);
    assert!(o.status.success(), "the plan renders: {}", text(&o.stderr));
}

#[test]
fn spectral_reference_and_auto_say_where_rgb_is_not_enough() {
    let dir = temp_dir("spectral");
    let o = shadelab(&dir, &["reference", "--size", "80x60", "--spectral"]);
    assert!(o.status.success(), "{}", text(&o.stderr));
    let written = dir.join("default-reference-blinn-phong-spectral.png");
    assert!(written.exists(), "{}", text(&o.stdout));
    // The default scene's blue light on its red sphere: RGB and spectra differ, visibly only a little.
    let o = shadelab(&dir, &["reference", "--size", "80x60", "--out", "rgb.png"]);
    assert!(o.status.success(), "{}", text(&o.stderr));
    let o = shadelab(&dir, &["compare", "rgb.png", "default-reference-blinn-phong-spectral.png"]);
    let said = text(&o.stdout);
    let mean: f64 =
        said.split("whole image): mean ").nth(1).and_then(|r| r.split(',').next()).unwrap().parse().unwrap();
    assert!(mean > 0.0 && mean < 1.0, "{said}");
    if !has_device(&dir) {
        return eprintln!("skipping: no Vulkan device");
    }
    // Under a sodium lamp: a patch, which RGB renders in the patch's hue, and a grey ball, which it renders exactly
    // (a flat reflectance keeps any light's colour, in RGB as in spectra).
    std::fs::write(
        dir.join("lamps.toml"),
        r#"
        [camera]
        position = [0.0, 0.0, 4.0]
        target = [0.0, 0.0, 0.0]
        [[light]]
        type = "directional"
        direction = [0.0, 0.0, -1.0]
        diffuse = "sodium"
        specular = [0.0, 0.0, 0.0]
        [[object]]
        name = "patch"
        shape = "plane"
        scale = 0.6
        rotate = [90.0, 0.0, 0.0]
        translate = [-0.8, 0.0, 0.0]
        material.diffuse = "purplish blue"
        material.ambient = [0.0, 0.0, 0.0]
        [[object]]
        name = "ball"
        shape = "sphere"
        scale = 0.6
        translate = [0.8, 0.0, 0.0]
        material.diffuse = [0.5, 0.5, 0.5]
        material.ambient = [0.0, 0.0, 0.0]
        "#,
    )
    .unwrap();
    let args = ["auto", "--scene", "lamps.toml", "--tolerance", "0.05", "--size", "160x120", "--frames", "2"];
    let o = shadelab(&dir, &[&args[..], &["--spectral", "--json"]].concat());
    assert!(o.status.success(), "{}", text(&o.stderr));
    let plan: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(plan["colour"], "spectral");
    let warned = text(&o.stderr);
    assert!(warned.contains("patch: no RGB rendering meets the tolerance 0.05 against the spectral truth"), "{warned}");
    assert!(!warned.contains("ball:"), "{warned}");
    assert_eq!(choice(&plan, "patch")["within_tolerance"], false);
}
