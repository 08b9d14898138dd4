//! Data safety against hostile paths, as a user (or a script) could pass them: outputs that are not regular
//! files are refused and left as they were, a scene's name never leads outside the working folder, and devices
//! or oversized files as inputs are errors rather than endless reads.

use crate::common;
use common::{capped, shadelab};

use common::temp_dir;

use std::path::Path;
use std::process::{Command, Output};

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

fn refused(o: &Output, says: &str) {
    assert!(!o.status.success(), "accepted; stderr: {}", stderr(o));
    assert!(stderr(o).contains(says), "the error does not say {says:?}: {}", stderr(o));
}

#[test]
fn outputs_that_are_not_regular_files_are_refused_and_left_as_they_were() {
    let dir = temp_dir("outputs");
    let fifo = dir.join("fifo.png");
    assert!(Command::new("mkfifo").arg(&fifo).status().expect("mkfifo runs").success());
    let target = dir.join("target.obj");
    std::fs::write(&target, "precious").unwrap();
    let link = dir.join("link.obj");
    std::os::unix::fs::symlink(&target, &link).unwrap();
    let folder = dir.join("folder.obj");
    std::fs::create_dir(&folder).unwrap();
    for (out, says) in [(&fifo, "not a regular file"), (&link, "symbolic link"), (&folder, "folder")] {
        let o = shadelab(&dir, &["export-mesh", "sphere", "--out", out.to_str().unwrap()]);
        refused(&o, says);
        let o = shadelab(&dir, &["render", "--size", "8x8", "--out", out.to_str().unwrap()]);
        refused(&o, says);
    }
    assert!(!std::fs::symlink_metadata(&fifo).unwrap().file_type().is_file(), "the FIFO was replaced");
    assert!(std::fs::symlink_metadata(&link).unwrap().file_type().is_symlink(), "the link was replaced");
    assert_eq!(std::fs::read_to_string(&target).unwrap(), "precious", "the link's target was written");
    assert!(folder.is_dir());
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_scene_name_never_leads_outside_the_working_folder() {
    let dir = temp_dir("names");
    let work = dir.join("a").join("b");
    std::fs::create_dir_all(&work).unwrap();
    if !shadelab(&work, &["devices"]).status.success() {
        assert!(!common::under_ci(), "CI=true but no Vulkan device");
        return;
    }
    for name in ["../../escaped", "/tmp/abs-x"] {
        let scene = work.join("named.toml");
        let text = format!(
            "name = {name:?}\n[camera]\nposition = [0.0, 0.0, 5.0]\ntarget = [0.0, 0.0, 0.0]\n[[object]]\nshape = \"sphere\"\n"
        );
        std::fs::write(&scene, text).unwrap();
        let o = shadelab(&work, &["render", "--scene", "named.toml", "--size", "8x8"]);
        assert!(o.status.success(), "{}", stderr(&o));
        let printed = String::from_utf8_lossy(&o.stdout).trim().to_string();
        let written = work.join(&printed);
        assert!(written.is_file() && !printed.contains('/'), "{name:?} wrote {printed:?}");
        std::fs::remove_file(written).unwrap();
    }
    assert!(
        !dir.join("escaped-phong-blinn-phong.png").exists() && !Path::new("/tmp/abs-x-phong-blinn-phong.png").exists()
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn devices_and_oversized_files_are_refused_as_inputs() {
    let dir = temp_dir("inputs");
    refused(&capped(&dir, &["render", "--scene", "/dev/zero", "--size", "8x8"]), "not a regular file");
    let obj_scene = dir.join("obj.toml");
    let text = "[camera]\nposition = [0.0, 0.0, 5.0]\ntarget = [0.0, 0.0, 0.0]\n[[object]]\nobj = \"/dev/zero\"\n";
    std::fs::write(&obj_scene, text).unwrap();
    refused(&capped(&dir, &["render", "--scene", "obj.toml", "--size", "8x8"]), "the extension must be one of");
    // A device behind a model file's name: refused without being read.
    std::os::unix::fs::symlink("/dev/zero", dir.join("zero.obj")).unwrap();
    std::fs::write(&obj_scene, text.replace("/dev/zero", "zero.obj")).unwrap();
    refused(&capped(&dir, &["render", "--scene", "obj.toml", "--size", "8x8"]), "not a regular file");
    refused(&capped(&dir, &["render", "--scene", "zero.obj", "--size", "8x8"]), "not a regular file");
    // A FIFO named like an image: opening it would block for ever; it is refused without being opened.
    let fifo = dir.join("fifo.png");
    assert!(Command::new("mkfifo").arg(&fifo).status().expect("mkfifo runs").success());
    refused(&capped(&dir, &["compare", "fifo.png", "fifo.png"]), "not a regular file");
    refused(&capped(&dir, &["demo", "--script", "/dev/zero", "--frames", "1"]), "not a regular file");
    // A sparse 5 MiB scene file: larger than any scene, refused without reading it.
    let big = std::fs::File::create(dir.join("big.toml")).unwrap();
    big.set_len(5 << 20).unwrap();
    refused(&capped(&dir, &["render", "--scene", "big.toml", "--size", "8x8"]), "larger than the 4 MiB");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_run_never_writes_onto_its_own_inputs_and_a_failed_run_writes_no_scene() {
    let dir = temp_dir("inputs-kept");
    let o = shadelab(&dir, &["export-mesh", "sphere", "--tessellation", "8", "--out", "v.obj"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let model = std::fs::read(dir.join("v.obj")).unwrap();
    let kept = |what: &str| assert_eq!(std::fs::read(dir.join("v.obj")).unwrap(), model, "{what} changed the model");
    // --save-scene onto the model it opens: not a .toml, and as a hard link under a .toml name, one of the inputs.
    refused(
        &shadelab(&dir, &["render", "--scene", "v.obj", "--save-scene", "v.obj", "--size", "8x8"]),
        "must end in .toml",
    );
    kept("--save-scene v.obj");
    std::fs::hard_link(dir.join("v.obj"), dir.join("linked.toml")).unwrap();
    let o = shadelab(&dir, &["reference", "--scene", "v.obj", "--save-scene", "linked.toml", "--size", "8x8"]);
    refused(&o, "a file this run reads");
    kept("--save-scene onto a hard link of the model");
    // --save-scene where the command writes: refused before any work, nothing written.
    let o = shadelab(
        &dir,
        &["auto", "--scene", "v.obj", "--tolerance", "0.1", "--out", "p.toml", "--save-scene", "p.toml"],
    );
    refused(&o, "also where this command writes");
    assert!(!dir.join("p.toml").exists() && !dir.join("p.md").exists());
    // A command that fails (here on its --out) writes no scene either.
    let o =
        shadelab(&dir, &["render", "--scene", "v.obj", "--save-scene", "s.toml", "--out", "x.jpg", "--size", "8x8"]);
    refused(&o, ".png");
    assert!(!dir.join("s.toml").exists(), "a failed run wrote its scene");
    // And one that succeeds writes it after its image.
    let o =
        shadelab(&dir, &["render", "--scene", "v.obj", "--save-scene", "s.toml", "--out", "x.png", "--size", "8x8"]);
    if o.status.success() {
        assert!(dir.join("s.toml").exists() && dir.join("x.png").exists(), "{}", stderr(&o));
    } else {
        assert!(!common::under_ci(), "{}", stderr(&o));
    }
    // --out onto a texture the scene reads, or compare's --map onto an image it compares: refused before any work.
    let textures = dir.join("textures");
    std::fs::create_dir(&textures).unwrap();
    let checker = std::fs::read(Path::new(env!("CARGO_MANIFEST_DIR")).join("assets/textures/checker.png")).unwrap();
    std::fs::write(textures.join("checker.png"), &checker).unwrap();
    let scene = "[camera]\nposition = [0.0, 0.0, 3.0]\ntarget = [0.0, 0.0, 0.0]\n[[light]]\ntype = \"point\"\n\
                 position = [1.0, 1.0, 3.0]\n[[object]]\nshape = \"plane\"\ntexture = \"textures/checker.png\"\n";
    std::fs::write(dir.join("t.toml"), scene).unwrap();
    let o = shadelab(&dir, &["render", "--scene", "t.toml", "--size", "8x8", "--out", "textures/checker.png"]);
    refused(&o, "a file this run reads");
    assert_eq!(std::fs::read(textures.join("checker.png")).unwrap(), checker, "the texture was replaced");
    let o =
        shadelab(&dir, &["compare", "textures/checker.png", "textures/./checker.png", "--map", "textures/checker.png"]);
    refused(&o, "a file this run reads");
    assert_eq!(std::fs::read(textures.join("checker.png")).unwrap(), checker, "compare's map replaced its input");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn output_folders_that_are_links_files_or_fifos_are_refused_before_any_work() {
    let dir = temp_dir("folders");
    let real = dir.join("real");
    std::fs::create_dir(&real).unwrap();
    std::os::unix::fs::symlink(&real, dir.join("link")).unwrap();
    std::fs::write(dir.join("file"), "precious").unwrap();
    assert!(Command::new("mkfifo").arg(dir.join("fifo")).status().expect("mkfifo runs").success());
    let commands: [&[&str]; 4] =
        [&["chart", "--quick"], &["stability", "--quick"], &["gallery"], &["bench", "--quick"]];
    for command in commands {
        for (out, says) in [("link", "symbolic link"), ("file", "a file, not a folder"), ("fifo", "not a folder")] {
            let start = std::time::Instant::now();
            refused(&capped(&dir, &[command, &["--out", out]].concat()), says);
            assert!(start.elapsed().as_secs() < 10, "{command:?} --out {out} was refused only after its work");
        }
    }
    assert_eq!(std::fs::read_dir(&real).unwrap().count(), 0, "something was written through the link");
    assert_eq!(std::fs::read_to_string(dir.join("file")).unwrap(), "precious");
    let _ = std::fs::remove_dir_all(&dir);
}

/// A PNG whose header declares `width` × `height` but whose one data chunk is an empty zlib stream: a few dozen
/// bytes.
fn png_header_only(path: &Path, width: u32, height: u32) {
    let mut bytes = Vec::new();
    {
        let mut encoder = png::Encoder::new(&mut bytes, width, height);
        encoder.set_color(png::ColorType::Rgba);
        let mut writer = encoder.write_header().expect("a header");
        writer.write_chunk(png::chunk::IDAT, &[0x78, 0x9c, 0x03, 0x00, 0x00, 0x00, 0x00, 0x01]).expect("a chunk");
        drop(writer);
    }
    std::fs::write(path, bytes).unwrap();
}

#[test]
fn image_headers_are_checked_before_any_pixel_is_decoded() {
    let dir = temp_dir("headers");
    // 100000² declared in a tiny file: refused from the header, under a 2 GiB address-space cap.
    png_header_only(&dir.join("huge.png"), 100_000, 100_000);
    png_header_only(&dir.join("small.png"), 64, 64);
    let o = capped(&dir, &["compare", "huge.png", "small.png"]);
    refused(&o, "declares 100000x100000");
    refused(&o, "at most 16384 pixels a side");
    // 16384² twice: within the side limit, over the pixel limit — refused before decoding either.
    png_header_only(&dir.join("wide-a.png"), 16384, 16384);
    png_header_only(&dir.join("wide-b.png"), 16384, 16384);
    refused(&capped(&dir, &["compare", "wide-a.png", "wide-b.png"]), "64 Mpixel");
    // Different sizes: found from the headers, before the pixels of either are decoded.
    png_header_only(&dir.join("other.png"), 8192, 8000);
    refused(&capped(&dir, &["compare", "small.png", "other.png"]), "small.png is 64x64");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn bench_baselines_are_read_as_bounded_files_with_positive_times() {
    let dir = temp_dir("baseline");
    // A FIFO and a device as --compare: refused before they are opened or read without end, before any work.
    let fifo = dir.join("fifo.json");
    assert!(Command::new("mkfifo").arg(&fifo).status().expect("mkfifo runs").success());
    refused(&capped(&dir, &["bench", "--quick", "--compare", "fifo.json"]), "not a regular file");
    refused(&capped(&dir, &["bench", "--quick", "--compare", "/dev/zero"]), "not a regular file");
    let o = shadelab(&dir, &["bench", "--quick", "--only", "draw", "--variants", "gouraud/phong", "--out", "base"]);
    if !o.status.success() && !common::under_ci() && stderr(&o).contains("no Vulkan device") {
        return eprintln!("skipping: no Vulkan device");
    }
    assert!(o.status.success(), "{}", stderr(&o));
    let text = std::fs::read_to_string(dir.join("base/bench.json")).unwrap();
    // A byte-order mark, as some editors save JSON, is read past.
    std::fs::write(dir.join("bom.json"), format!("\u{feff}{text}")).unwrap();
    let args = ["bench", "--quick", "--only", "draw", "--variants", "gouraud/phong", "--out", "again", "--compare"];
    let o = shadelab(&dir, &[&args[..], &["bom.json"]].concat());
    assert!(o.status.success() && String::from_utf8_lossy(&o.stdout).contains("now/base"), "{}", stderr(&o));
    // Zero or negative medians would make infinite or negative ratios: the file is refused, naming the row.
    let mut report: serde_json::Value = serde_json::from_str(&text).unwrap();
    for (name, ms) in [("zero.json", 0.0), ("negative.json", -2.5)] {
        report["rows"][0]["gpu_median_ms"] = serde_json::json!(ms);
        std::fs::write(dir.join(name), report.to_string()).unwrap();
        refused(&shadelab(&dir, &[&args[..], &[name]].concat()), "a baseline's times must be positive numbers");
    }
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn each_warning_is_printed_once_naming_the_tidied_file_and_line_that_holds_it() {
    let dir = temp_dir("warnings");
    let data = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/warn");
    std::fs::create_dir_all(dir.join("corpus")).unwrap();
    std::fs::create_dir_all(dir.join("scenes")).unwrap();
    for file in ["out_of_range_parameters.obj", "known.mtl"] {
        std::fs::copy(data.join(file), dir.join("corpus").join(file)).unwrap();
    }
    let scene = "[camera]\nposition = [0.0, 0.0, 5.0]\ntarget = [0.0, 0.0, 0.0]\n[[object]]\nobj = \"../corpus/out_of_range_parameters.obj\"\n";
    std::fs::write(dir.join("scenes/s.toml"), scene).unwrap();
    // Loading happens before the GPU is asked for, so the warnings appear with or without a device.
    let o = shadelab(&dir, &["render", "--scene", "scenes/s.toml", "--size", "8x8", "--out", "x.png"]);
    let err = stderr(&o);
    assert_eq!(err.matches("Ni 0.2 is outside").count(), 1, "{err}");
    assert!(err.contains("corpus/known.mtl:3: material \"plastic\": Ni 0.2"), "{err}");
    assert!(!err.contains("scenes/../"), "{err}");
    // Said together and counted when the command ends, after what the command printed.
    let tail = err.rsplit("in the files this run read, each worked around as it says:").next().unwrap();
    assert!(err.contains("problems in the files this run read") && tail.contains("Ni 0.2 is outside"), "{err}");
    let _ = std::fs::remove_dir_all(&dir);
}
