//! The encode choice (`--encode exact|driver`). Under `exact`, the default, every 8-bit image is the exact encoding
//! of its float image (`common::assert_exact_8bit` and the other modules' goldens hold it). Under `driver` the pass
//! writes linear colour into an sRGB target and the driver's encoder rounds it: within one code of the exact
//! encoding of the same floats, at one sample and resolved from four, on the device as it is and as one without
//! geometry shaders; the CLI refuses the combinations that mean nothing, and `bench` times both encodes side by
//! side and prices the exact one.

use crate::common;

use shadelab::gpu::capture::{DRIVER_SRGB8_FORMAT, HeadlessRenderer, RenderRequest, SRGB8_FORMAT, srgb8_format};
use shadelab::model::Samples;
use shadelab::model::image::Rgba8Image;
use shadelab::model::scene::Scene;
use shadelab::model::shading::{Encode, Interpolation, Reflection, Store, Variant};
use shadelab::studies::bench::report::Report;

/// The codes of `a` and `b` that differ, and by how much at most.
fn code_differences(a: &Rgba8Image, b: &Rgba8Image) -> (usize, u8) {
    assert_eq!((a.width, a.height), (b.width, b.height));
    let differ = a.pixels.iter().zip(&b.pixels).filter(|(x, y)| x != y).count();
    (differ, common::window::max_diff(a, b))
}

#[test]
fn the_drivers_encode_is_within_one_code_of_the_exact_encoding_of_the_same_floats() {
    let variants = [
        Variant::default(),
        Variant::new(Interpolation::Flat, Reflection::Lambert),
        Variant::new(Interpolation::Gouraud, Reflection::Phong),
        Variant::new(Interpolation::Phong, Reflection::CookTorrance),
    ];
    // The driver's path is its own: an sRGB target whatever the samples, written linear (STORE_LINEAR), so a
    // fall-back to the exact path cannot pass for it.
    for samples in [1, 4] {
        let samples = Samples::new(samples).unwrap();
        assert_eq!(srgb8_format(samples, Encode::Driver), DRIVER_SRGB8_FORMAT);
        assert_ne!(srgb8_format(samples, Encode::Exact), DRIVER_SRGB8_FORMAT);
    }
    assert_eq!(Store::for_target(DRIVER_SRGB8_FORMAT, Encode::Driver), Store::Linear);
    assert_eq!(Store::for_target(DRIVER_SRGB8_FORMAT, Encode::Exact), Store::SrgbCode);
    assert_eq!(
        Store::for_target(SRGB8_FORMAT, Encode::Driver),
        Store::UnormCode,
        "a UNORM target is never the driver's"
    );
    common::with_each_device(|ctx| {
        let mut r = HeadlessRenderer::new(ctx, Scene::default_scene()).unwrap();
        for variant in variants {
            for samples in [1, 4] {
                let samples = Samples::new(samples).unwrap();
                let exact = RenderRequest { samples, ..RenderRequest::new(variant, 160, 120) };
                let driver = RenderRequest { encode: Encode::Driver, ..exact };
                let floats = r.render_float(&exact).unwrap();
                let before = r.pass().pipeline_count();
                let by_driver = r.render_srgb8(&driver).unwrap();
                assert!(r.pass().pipeline_count() > before, "{variant} at {samples}: the driver's own pipelines");
                let (differ, most) = code_differences(&by_driver, &floats.to_srgb8());
                assert!(most <= 1, "{variant} at {samples}: the driver's codes differ by {most} from exact ({differ})");
                // The driver's image is the render, not a blank or a copy of the clear.
                let lit = by_driver.pixels.chunks_exact(4).filter(|p| p[..3] != by_driver.pixels[..3]).count();
                assert!(lit > 160 * 120 / 10, "{variant} at {samples}: only {lit} pixels differ from the corner");
                assert!(by_driver.pixels.chunks_exact(4).all(|p| p[3] == 255), "{variant}: alpha is opaque");
                // The default is still exact, code for code.
                common::assert_exact_8bit(&mut r, &exact, &format!("{variant} at {samples}, exact"));
            }
        }
    });
}

#[test]
fn render_writes_the_drivers_codes_and_refuses_what_has_none() {
    let dir = common::temp_dir("encode-cli");
    let out = common::shadelab(&dir, &["render", "--size", "96x72", "--out", "exact.png"]);
    if !out.status.success() && !common::under_ci() && String::from_utf8_lossy(&out.stderr).contains("Vulkan") {
        return eprintln!("skipping: no Vulkan device");
    }
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    for msaa in ["1", "4"] {
        let name = format!("driver-{msaa}.png");
        let out = common::shadelab(
            &dir,
            &["render", "--size", "96x72", "--encode", "driver", "--msaa", msaa, "--out", &name],
        );
        assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
        let exact_name = format!("exact-{msaa}.png");
        let out = common::shadelab(&dir, &["render", "--size", "96x72", "--msaa", msaa, "--out", &exact_name]);
        assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
        let driver = Rgba8Image::read_png(&dir.join(&name)).unwrap();
        let exact = Rgba8Image::read_png(&dir.join(&exact_name)).unwrap();
        let (_, most) = code_differences(&driver, &exact);
        assert!(most <= 1, "--msaa {msaa}: render --encode driver differs by {most} codes from exact");
    }
    let refused = [
        (&["render", "--encode", "driver", "--out", "x.exr"][..], "--encode driver makes 8-bit codes"),
        (&["render", "--encode", "driver", "--dither", "--out", "x.png"][..], "--dither is shadelab's own encode"),
        (&["render", "--encode", "fast", "--out", "x.png"][..], "invalid value 'fast'"),
        (&["demo", "--encode", "driver", "--dither", "--frames", "1"][..], "--dither is shadelab's own encode"),
        (&["bench", "--quick", "--target", "float", "--encode", "driver"][..], "--target float has none"),
    ];
    for (args, says) in refused {
        let out = common::shadelab(&dir, args);
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert!(!out.status.success() && stderr.contains(says), "{args:?}: {stderr}");
        assert!(!stderr.contains("panicked"), "{args:?}: {stderr}");
    }
    assert!(!dir.join("x.exr").exists() && !dir.join("x.png").exists(), "a refused render wrote nothing");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn bench_times_both_encodes_side_by_side_and_prices_the_exact_one() {
    let dir = common::temp_dir("encode-bench");
    let args =
        ["bench", "--quick", "--only", "draw", "--builds", "spec,floor", "--encode", "exact,driver", "--out", "b"];
    let out = common::shadelab(&dir, &args);
    if !out.status.success() && !common::under_ci() && String::from_utf8_lossy(&out.stderr).contains("Vulkan") {
        return eprintln!("skipping: no Vulkan device");
    }
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(out.status.success(), "{stdout}\n{}", String::from_utf8_lossy(&out.stderr));
    let report: Report = serde_json::from_str(&std::fs::read_to_string(dir.join("b/bench.json")).unwrap()).unwrap();
    assert_eq!(report.meta.encodes, [Encode::Exact, Encode::Driver]);
    // --quick times two variants; each build and the floor under each encode.
    for encode in [Encode::Exact, Encode::Driver] {
        let rows: Vec<_> = report.rows.iter().filter(|r| r.encode == encode).collect();
        assert_eq!(rows.len(), 3, "{encode}: {rows:?}");
        assert!(rows.iter().all(|r| r.gpu_median_ms.is_finite() && r.gpu_median_ms > 0.0));
    }
    let priced: Vec<_> = report.ratios.iter().filter(|r| r.encode == Encode::Exact).collect();
    assert_eq!(priced.len(), 2);
    assert!(priced.iter().all(|r| r.exact_over_driver.is_some_and(|x| x.is_finite() && x > 0.0)), "{priced:?}");
    assert!(report.ratios.iter().filter(|r| r.encode == Encode::Driver).all(|r| r.exact_over_driver.is_none()));
    let markdown = std::fs::read_to_string(dir.join("b/bench.md")).unwrap();
    assert!(markdown.contains("exact / driver |") && markdown.contains("spec / pulled |"), "{markdown}");
    assert!(markdown.contains(", exact codes:") && markdown.contains(", the driver's encode:"), "{markdown}");
    let csv = std::fs::read_to_string(dir.join("b/bench.csv")).unwrap();
    assert!(csv.starts_with("variant,build,encode,") && csv.contains(",spec,driver,"), "{csv}");
    // A baseline from before encodes were recorded reads as exact, and compares row for row.
    let mut old: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("b/bench.json")).unwrap()).unwrap();
    for row in old["rows"].as_array_mut().unwrap() {
        row.as_object_mut().unwrap().remove("encode");
    }
    old["meta"].as_object_mut().unwrap().remove("encodes");
    std::fs::write(dir.join("old.json"), old.to_string()).unwrap();
    let args = [
        "bench",
        "--quick",
        "--only",
        "draw",
        "--builds",
        "spec",
        "--encode",
        "exact",
        "--compare",
        "old.json",
        "--out",
        "c",
    ];
    let out = common::shadelab(&dir, &args);
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(out.status.success(), "{stdout}\n{}", String::from_utf8_lossy(&out.stderr));
    assert!(stdout.contains("now/base") && stdout.contains(" exact "), "{stdout}");
    assert!(!stdout.contains("no row of this run matches"), "{stdout}");
    let _ = std::fs::remove_dir_all(&dir);
}
