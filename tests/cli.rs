//! The binary as a user runs it: defaults, bad arguments, unwritable outputs, a machine without Vulkan.

use crate::common;

use common::temp_dir;

use std::path::Path;
use std::process::{Command, Output};

use shadelab::model::image::Rgba8Image;
use shadelab::model::shading::Reflection;

fn shadelab(dir: &Path, args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_shadelab")).args(args).current_dir(dir).output().expect("the binary runs")
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// Whether the machine has a Vulkan device (GPU-dependent checks are skipped without one outside CI).
fn has_device(dir: &Path) -> bool {
    let ok = shadelab(dir, &["devices"]).status.success();
    assert!(ok || !common::under_ci(), "CI=true but `shadelab devices` finds no Vulkan device");
    ok
}

#[test]
fn no_arguments_renders_the_default_scene_and_prints_its_path() {
    let dir = temp_dir("default");
    if !has_device(&dir) {
        return eprintln!("skipping: no Vulkan device");
    }
    let out = shadelab(&dir, &[]);
    assert!(out.status.success(), "{}", stderr(&out));
    let printed = String::from_utf8(out.stdout.clone()).unwrap();
    let path = dir.join(printed.trim());
    let image = Rgba8Image::read_png(&path).expect("a valid PNG at the printed path");
    assert_eq!((image.width, image.height), (800, 600));
    assert!(stderr(&out).is_empty(), "unexpected messages: {}", stderr(&out));
}

#[test]
fn render_writes_the_requested_size_and_variant() {
    let dir = temp_dir("render");
    if !has_device(&dir) {
        return eprintln!("skipping: no Vulkan device");
    }
    let run = |interp: &str, terms: &str, name: &str| {
        let args = [
            "render",
            "--interp",
            interp,
            "--reflect",
            "cook-torrance",
            "--terms",
            terms,
            "--size",
            "64x48",
            "--out",
            name,
        ];
        let out = shadelab(&dir, &args);
        assert!(out.status.success(), "{}", stderr(&out));
        Rgba8Image::read_png(&dir.join(name)).unwrap()
    };
    let full = run("gouraud", "ambient,diffuse,specular", "full.png");
    assert_eq!((full.width, full.height), (64, 48));
    let ambient = run("gouraud", "ambient", "ambient.png");
    assert_ne!(full, ambient, "the term mask changed nothing");
    let sum = |img: &Rgba8Image| img.pixels.iter().map(|&b| u64::from(b)).sum::<u64>();
    assert!(sum(&full) > sum(&ambient), "adding diffuse and specular light made the image darker");
}

/// The nearest 8-bit code to a linear value's sRGB encoding, evaluated in f64 here (not by the library).
fn exact_code(c: f32) -> u8 {
    let c = f64::from(c).clamp(0.0, 1.0);
    let s = if c <= 0.003_130_8 { 12.92 * c } else { 1.055 * c.powf(1.0 / 2.4) - 0.055 };
    (s * 255.0 + 0.5).floor() as u8
}

#[test]
fn every_variants_png_is_the_exact_encoding_of_its_exr_code_for_code() {
    let dir = temp_dir("exact-png");
    if !has_device(&dir) {
        return eprintln!("skipping: no Vulkan device");
    }
    let reflections: Vec<&str> = Reflection::ALL.iter().map(|r| r.name()).collect();
    let mut cases: Vec<(&str, &str, &str)> =
        ["flat", "gouraud", "phong"].into_iter().flat_map(|i| reflections.iter().map(move |r| (i, *r, "1"))).collect();
    cases.extend([("gouraud", "schlick", "4"), ("phong", "blinn-phong", "4"), ("flat", "lambert", "4")]);
    let mut boundary_pixels = 0;
    for (interp, reflect, msaa) in cases {
        let render = |out: &str| {
            let args =
                ["render", "--interp", interp, "--reflect", reflect, "--msaa", msaa, "--size", "120x90", "--out"];
            let o = shadelab(&dir, &[&args[..], &[out]].concat());
            assert!(o.status.success(), "{interp}/{reflect}: {}", stderr(&o));
        };
        render("v.png");
        render("v.exr");
        let png = Rgba8Image::read_png(&dir.join("v.png")).unwrap();
        let exr = shadelab::model::image::FloatImage::read(&dir.join("v.exr")).unwrap();
        for (i, (p, codes)) in exr.pixels.iter().zip(png.pixels.chunks_exact(4)).enumerate() {
            for c in 0..3 {
                let exact = exact_code(p[c]);
                assert_eq!(codes[c], exact, "{interp}/{reflect} ×{msaa}: pixel {i} channel {c}: {}", p[c]);
                // How often the f32 formula with round() lands on the other code: where a driver's encoder errs.
                let s = 255.0 * shadelab::model::image::linear_to_srgb(p[c]);
                boundary_pixels += usize::from((s - s.floor() - 0.5).abs() < 0.05);
            }
        }
    }
    assert!(boundary_pixels > 1000, "the renders exercise values near code boundaries ({boundary_pixels})");
}

#[test]
fn dither_moves_codes_by_at_most_one_and_only_applies_to_pngs() {
    let dir = temp_dir("dither");
    if !has_device(&dir) {
        return eprintln!("skipping: no Vulkan device");
    }
    let render = |extra: &[&str], out: &str| {
        let o = shadelab(&dir, &[&["render", "--size", "160x120", "--out", out], extra].concat());
        assert!(o.status.success(), "{}", stderr(&o));
        Rgba8Image::read_png(&dir.join(out)).unwrap()
    };
    let (exact, dithered) = (render(&[], "exact.png"), render(&["--dither"], "dithered.png"));
    let moved = exact.pixels.iter().zip(&dithered.pixels).filter(|(a, b)| a != b).count();
    let worst = exact.pixels.iter().zip(&dithered.pixels).map(|(a, b)| a.abs_diff(*b)).max().unwrap();
    assert!(worst == 1 && moved > 1000, "dithering moves many codes, each by one: {moved} moved, worst {worst}");
    let mean = |img: &Rgba8Image| img.pixels.iter().map(|&b| f64::from(b)).sum::<f64>() / img.pixels.len() as f64;
    assert!((mean(&exact) - mean(&dithered)).abs() < 0.05, "dithering keeps the mean level");
    let o = shadelab(&dir, &["render", "--dither", "--out", "x.exr"]);
    assert_eq!(o.status.code(), Some(1));
    assert!(stderr(&o).contains("--dither applies to 8-bit output"), "{}", stderr(&o));
    assert!(!dir.join("x.exr").exists(), "nothing is written");
}

#[test]
fn msaa_changes_only_edge_pixels_and_unoffered_counts_are_named() {
    let dir = temp_dir("msaa");
    if !has_device(&dir) {
        return eprintln!("skipping: no Vulkan device");
    }
    let run = |extra: &[&str], name: &str| {
        let mut args = vec!["render", "--validation", "on", "--size", "160x120", "--out", name];
        args.extend_from_slice(extra);
        let out = shadelab(&dir, &args);
        assert!(out.status.success(), "{}", stderr(&out));
        assert!(stderr(&out).is_empty(), "unexpected messages: {}", stderr(&out));
        Rgba8Image::read_png(&dir.join(name)).unwrap()
    };
    let one = run(&[], "one.png");
    let four = run(&["--msaa", "4"], "four.png");
    let changed: Vec<usize> =
        (0..one.pixels.len() / 4).filter(|&i| one.pixels[4 * i..][..3] != four.pixels[4 * i..][..3]).collect();
    assert!(!changed.is_empty(), "4 samples changed nothing");
    assert!(
        changed.len() * 20 < one.pixels.len() / 4,
        "MSAA changed {} of {} pixels, not just edges",
        changed.len(),
        one.pixels.len() / 4
    );
    // A scene file's msaa key is what render uses unless --msaa says otherwise.
    let scene =
        std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("assets/scenes/default.toml")).unwrap();
    std::fs::write(dir.join("msaa.toml"), format!("msaa = 4\n{scene}")).unwrap();
    assert_eq!(run(&["--scene", "msaa.toml"], "scene.png"), four);
    assert_eq!(run(&["--scene", "msaa.toml", "--msaa", "1"], "override.png"), one);
    let out = shadelab(&dir, &["render", "--msaa", "64", "--out", "never.png"]);
    assert!(!out.status.success());
    assert!(
        stderr(&out).contains("does not offer 64 samples") && stderr(&out).contains("offers 1"),
        "{}",
        stderr(&out)
    );
    assert!(!dir.join("never.png").exists());
    std::fs::write(dir.join("bad.toml"), format!("msaa = 3\n{scene}")).unwrap();
    let out = shadelab(&dir, &["render", "--scene", "bad.toml", "--out", "never.png"]);
    assert!(stderr(&out).contains("MSAA takes 1, 2, 4"), "{}", stderr(&out));
}

#[test]
fn unknown_values_are_rejected_with_the_valid_ones_listed() {
    let dir = temp_dir("bad-values");
    let cases: [(&[&str], &str); 9] = [
        (&["render", "--interp", "gooraud"], "flat, gouraud, phong"),
        (&["render", "--reflect", "ward"], "lambert, phong, blinn-phong, cook-torrance, schlick, gltf"),
        (&["render", "--terms", "ambient,glow"], "ambient, diffuse, specular"),
        (&["render", "--size", "800by600"], "WIDTHxHEIGHT"),
        (&["render", "--size", "0x600"], "from 1 to 16384"),
        (
            &["render", "--scene", "castle"],
            "neither a built-in scene (default), a scene file (.toml) nor a model file (.obj, .gltf",
        ),
        (&["render", "--msaa", "3"], "MSAA takes 1, 2, 4, 8, 16, 32 or 64"),
        (&["demo", "--quick-fit"], "--quick-fit applies to live planning: add --auto"),
        (&["demo", "--model-cache", "models"], "--model-cache applies to live planning: add --auto"),
    ];
    for (args, expected) in cases {
        let out = shadelab(&dir, args);
        assert!(!out.status.success(), "{args:?} succeeded");
        assert!(stderr(&out).contains(expected), "{args:?}: stderr lacks {expected:?}:\n{}", stderr(&out));
        assert!(!stderr(&out).contains("panicked"), "{args:?} panicked");
    }
    assert_eq!(std::fs::read_dir(&dir).unwrap().count(), 0, "a rejected command wrote a file");
}

#[test]
fn an_unwritable_output_is_a_clear_error_and_leaves_no_file() {
    let dir = temp_dir("unwritable");
    std::fs::write(dir.join("plain-file"), b"not a folder").unwrap();
    let cases = [("missing/out.png", "does not exist"), ("plain-file/out.png", "not a folder"), (".", "is a folder")];
    for (out_path, expected) in cases {
        let out = shadelab(&dir, &["render", "--size", "32x32", "--out", out_path]);
        assert_eq!(out.status.code(), Some(1), "{out_path}: {}", stderr(&out));
        assert!(stderr(&out).contains(expected), "{out_path}: stderr lacks {expected:?}: {}", stderr(&out));
    }
    let names: Vec<_> = std::fs::read_dir(&dir).unwrap().map(|e| e.unwrap().file_name()).collect();
    assert_eq!(names, vec![std::ffi::OsString::from("plain-file")], "stray files were left");
}

#[test]
fn no_vulkan_driver_exits_2_with_what_to_install() {
    let dir = temp_dir("no-driver");
    let missing = dir.join("no-such-icd.json");
    for args in [&["render", "--size", "16x16"][..], &["devices"]] {
        let out = Command::new(env!("CARGO_BIN_EXE_shadelab"))
            .args(args)
            .current_dir(&dir)
            .env("VK_ICD_FILENAMES", &missing)
            .env("VK_DRIVER_FILES", &missing)
            .output()
            .unwrap();
        assert_eq!(out.status.code(), Some(2), "{args:?}: {}", stderr(&out));
        assert!(
            stderr(&out).contains("no Vulkan device found — install mesa-vulkan-drivers or a GPU driver"),
            "{}",
            stderr(&out)
        );
    }
    assert!(!dir.join("default-phong-blinn-phong.png").exists());
}

#[test]
fn devices_lists_the_default_device() {
    let dir = temp_dir("devices");
    if !has_device(&dir) {
        return eprintln!("skipping: no Vulkan device");
    }
    let out = shadelab(&dir, &["devices"]);
    let text = String::from_utf8(out.stdout).unwrap();
    assert!(text.starts_with("0: ") && text.contains("(default)") && text.contains("Vulkan 1."), "{text}");
}

#[test]
fn a_device_that_is_not_there_is_named_in_the_error() {
    let dir = temp_dir("bad-device");
    if !has_device(&dir) {
        return eprintln!("skipping: no Vulkan device");
    }
    let out = shadelab(&dir, &["render", "--device", "7", "--size", "8x8"]);
    assert_eq!(out.status.code(), Some(1));
    assert!(
        stderr(&out).contains("no Vulkan device matches \"7\"") && stderr(&out).contains("shadelab devices"),
        "{}",
        stderr(&out)
    );
}

/// --device and --validation belong to the commands that draw on the GPU; the CPU-only ones (the reference, the
/// comparison of two images, writing a mesh, listing the devices) neither offer nor accept them.
#[test]
fn the_device_options_are_offered_by_the_commands_that_draw_and_refused_by_the_others() {
    let dir = temp_dir("device-options");
    let options = ["--device", "--validation"];
    for command in ["render", "demo", "bench", "chart", "auto", "error-model", "stability", "gallery"] {
        let out = shadelab(&dir, &[command, "--help"]);
        let text = String::from_utf8_lossy(&out.stdout);
        assert!(out.status.success() && options.iter().all(|o| text.contains(o)), "{command}: {text}");
    }
    let out = shadelab(&dir, &["--help"]);
    assert!(options.iter().all(|o| String::from_utf8_lossy(&out.stdout).contains(o)), "shadelab renders");
    for command in ["reference", "compare", "devices", "export-mesh"] {
        let out = shadelab(&dir, &[command, "--help"]);
        let text = String::from_utf8_lossy(&out.stdout);
        assert!(out.status.success() && options.iter().all(|o| !text.contains(o)), "{command}: {text}");
    }
    let out = shadelab(&dir, &["reference", "--device", "0", "--size", "8x8", "--out", "r.png"]);
    assert!(!out.status.success() && stderr(&out).contains("'--device'"), "{}", stderr(&out));
    assert!(!dir.join("r.png").exists(), "nothing written");
    // Before the command, where only render's options go (it is the default command): the fix is named.
    let out = shadelab(&dir, &["--device", "0", "bench", "--out", "b"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(stderr(&out).contains("`shadelab bench --help`"), "{}", stderr(&out));
    assert!(!dir.join("b").exists(), "nothing written");
}

#[test]
fn scene_files_render_and_bad_ones_are_located() {
    let dir = temp_dir("scene-files");
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let bad = root.join("tests/data/bad/unknown_key.toml");
    let out = shadelab(&dir, &["render", "--scene", bad.to_str().unwrap(), "--size", "8x8"]);
    assert_eq!(out.status.code(), Some(1));
    assert!(stderr(&out).contains("unknown_key.toml:8: unknown field `colour`"), "{}", stderr(&out));
    let out = shadelab(&dir, &["render", "--scene", "missing.toml"]);
    assert!(stderr(&out).contains("missing.toml: cannot read"), "{}", stderr(&out));
    assert_eq!(std::fs::read_dir(&dir).unwrap().count(), 0, "a failed render left a file");
    if !has_device(&dir) {
        return eprintln!("skipping the rendering half: no Vulkan device");
    }
    let scene = root.join("assets/scenes/textured.toml");
    let out = shadelab(&dir, &["render", "--scene", scene.to_str().unwrap(), "--size", "64x48"]);
    assert!(out.status.success(), "{}", stderr(&out));
    assert_eq!(String::from_utf8_lossy(&out.stdout).trim(), "textured-phong-blinn-phong.png");
    assert!(stderr(&out).is_empty(), "warnings for a valid scene: {}", stderr(&out));
}

#[test]
fn export_mesh_writes_an_obj_that_loads_back() {
    let dir = temp_dir("export");
    let out = shadelab(&dir, &["export-mesh", "torus", "--tessellation", "10", "--out", "t.obj"]);
    assert!(out.status.success(), "{}", stderr(&out));
    assert_eq!(String::from_utf8_lossy(&out.stdout).trim(), "t.obj: 66 vertices, 100 triangles");
    let loaded = shadelab::model::scene::obj::load_obj(&dir.join("t.obj"), None).unwrap();
    assert_eq!(loaded.parts[0].mesh.triangle_count(), 100);
    let out = shadelab(&dir, &["export-mesh", "teapot", "--out", "x.obj"]);
    assert!(stderr(&out).contains("valid: sphere, plane, cube, torus, cylinder"), "{}", stderr(&out));
    let out = shadelab(&dir, &["export-mesh", "sphere", "--tessellation", "0", "--out", "x.obj"]);
    assert!(stderr(&out).contains("tessellation 0 must be 1 to 4096"), "{}", stderr(&out));
    assert!(!dir.join("x.obj").exists());
}

#[test]
fn error_model_refuses_to_overwrite_its_scene_before_fitting() {
    let dir = temp_dir("error-model-out");
    let scene = Path::new(env!("CARGO_MANIFEST_DIR")).join("assets/scenes/default.toml");
    std::fs::copy(scene, dir.join("s.toml")).unwrap();
    let before = std::fs::read(dir.join("s.toml")).unwrap();
    let start = std::time::Instant::now();
    let out = shadelab(&dir, &["error-model", "--scene", "s.toml", "--out", "s.toml"]);
    assert_eq!(out.status.code(), Some(1));
    assert!(stderr(&out).contains("would overwrite the scene being fitted"), "{}", stderr(&out));
    assert!(start.elapsed().as_secs() < 5, "refused only after fitting");
    assert_eq!(std::fs::read(dir.join("s.toml")).unwrap(), before);
}

#[test]
fn a_sample_count_the_device_lacks_is_named_where_it_was_given() {
    let dir = temp_dir("msaa-origin");
    let scene =
        "name = \"m\"\nmsaa = 2\n[camera]\nposition = [0, 0, 4]\ntarget = [0, 0, 0]\n[[object]]\nshape = \"sphere\"\n";
    std::fs::write(dir.join("m.toml"), scene).unwrap();
    // lavapipe offers 1 and 4.
    let out = shadelab(&dir, &["render", "--scene", "m.toml", "--out", "m.png"]);
    assert!(stderr(&out).contains("m.toml:2: `msaa = 2`") && stderr(&out).contains("set `msaa`"), "{}", stderr(&out));
    let out = shadelab(&dir, &["render", "--msaa", "2", "--out", "m.png"]);
    assert!(stderr(&out).contains("use --msaa with one of them"), "{}", stderr(&out));
    // The scene's count overridden by one the device has: rendered.
    let out = shadelab(&dir, &["render", "--scene", "m.toml", "--msaa", "4", "--size", "32x32", "--out", "m.png"]);
    assert!(out.status.success(), "{}", stderr(&out));
}
