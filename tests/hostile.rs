//! Data safety against hostile paths, as a user (or a script) could pass them: outputs that are not regular
//! files are refused and left as they were, a scene's name never leads outside the working folder, and devices
//! or oversized files as inputs are errors rather than endless reads.

mod common;

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn shadelab(dir: &Path, args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_shadelab")).args(args).current_dir(dir).output().expect("the binary runs")
}

/// Runs the binary with its address space capped at 2 GiB, so that a regression that reads an endless file fails
/// fast instead of filling the machine's memory. (Only for commands that fail before Vulkan starts: a driver may
/// reserve more address space than that on a machine with many cores.)
fn capped(dir: &Path, args: &[&str]) -> Output {
    Command::new("sh")
        .arg("-c")
        .arg("ulimit -v 2097152; exec \"$0\" \"$@\"")
        .arg(env!("CARGO_BIN_EXE_shadelab"))
        .args(args)
        .current_dir(dir)
        .output()
        .expect("the binary runs")
}

fn temp_dir(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("shadelab-hostile-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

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
    refused(&capped(&dir, &["render", "--scene", "obj.toml", "--size", "8x8"]), "not a regular file");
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
    let _ = std::fs::remove_dir_all(&dir);
}
