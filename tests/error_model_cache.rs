//! The error-model cache is untrusted input: an entry that is a FIFO, a link, a device or too large is not read;
//! one whose values no fit can produce (a tessellation the shape cannot have, an error or correction out of range,
//! lists of the wrong length, no times) is not used; each is said in a notice and the model fitted again. A cache
//! folder that cannot be one is refused before any fitting.

use crate::common;
use common::shadelab;

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use serde_json::Value;
use shadelab::model::scene::Scene;
use shadelab::studies::live::cache;

const SCENE: &str = r#"name = "one"
[camera]
position = [0, 0, 4]
target = [0, 0, 0]
[[light]]
type = "point"
position = [3, 3, 3]
[[object]]
shape = "sphere"
"#;

fn text(o: &Output) -> (String, String) {
    (String::from_utf8_lossy(&o.stdout).into_owned(), String::from_utf8_lossy(&o.stderr).into_owned())
}

/// A folder with the scene and its model fitted into `cache/`: (folder, the entry's path, its JSON).
fn fitted(name: &str) -> (PathBuf, PathBuf, Value) {
    let dir = common::temp_dir(name);
    std::fs::write(dir.join("s.toml"), SCENE).unwrap();
    let o = shadelab(&dir, &["error-model", "--scene", "s.toml", "--quick", "--cache", "cache"]);
    assert!(o.status.success(), "{:?}", text(&o));
    let entry = std::fs::read_dir(dir.join("cache")).unwrap().next().expect("one entry").unwrap().path();
    let json = serde_json::from_str(&std::fs::read_to_string(&entry).unwrap()).unwrap();
    (dir, entry, json)
}

/// What a test does to an entry's JSON, and in words.
type Tamper = (&'static str, fn(&mut Value));

/// What a test puts where an entry was, and in words.
type Maker = (&'static str, &'static dyn Fn(&Path));

#[test]
fn values_no_fit_can_produce_are_not_used() {
    let (dir, entry, json) = fitted("cache-values");
    let scene = Scene::open(dir.join("s.toml").to_str().unwrap()).unwrap();
    let key = entry.file_stem().unwrap().to_str().unwrap().to_string();
    let folder = dir.join("cache");
    assert!(cache::load(&folder, &key, &scene, 0).is_some(), "the fitted entry is used");
    let tampers: [Tamper; 10] = [
        ("tessellation 0", |m| m["curves"][0]["tessellation"] = 0.into()),
        ("tessellation 4e9", |m| m["curves"][0]["tessellation"] = 4_000_000_000u64.into()),
        ("triangles", |m| m["curves"][0]["triangles"] = 7.into()),
        ("error -1", |m| m["curves"][3]["error"][1] = (-1.0).into()),
        ("correction -1", |m| m["correction"] = (-1.0).into()),
        ("tail correction 0", |m| m["tail_correction"] = 0.0.into()),
        ("empty sizes", |m| m["sizes"] = Value::Array(vec![])),
        ("no times", |m| {
            for c in m["curves"].as_array_mut().unwrap() {
                c["gpu_ms"] = Value::Array(vec![Value::Null; 3]);
            }
        }),
        ("negative time", |m| m["curves"][2]["gpu_ms"][0] = (-0.5).into()),
        ("sizes descending", |m| m["sizes"] = serde_json::json!([384.0, 128.0, 32.0])),
    ];
    for (what, tamper) in tampers {
        let mut bad = json.clone();
        tamper(&mut bad);
        std::fs::write(&entry, serde_json::to_string(&bad).unwrap()).unwrap();
        shadelab::util::take_notices();
        assert!(cache::load(&folder, &key, &scene, 0).is_none(), "{what}: used");
        let notices = shadelab::util::take_notices();
        assert!(notices.iter().any(|n| n.contains("is not used") && n.contains(&key)), "{what}: {notices:?}");
    }
    // End to end: the command says it, fits again and keeps the good model.
    let o = shadelab(&dir, &["error-model", "--scene", "s.toml", "--quick", "--cache", "cache"]);
    let (stdout, stderr) = text(&o);
    assert!(o.status.success() && stdout.contains("fitted in") && stderr.contains("is not used"), "{stdout}{stderr}");
    assert!(cache::load(&folder, &key, &scene, 0).is_some(), "the refitted entry is kept");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn entries_that_are_not_small_regular_files_are_not_read() {
    let (dir, entry, _) = fitted("cache-files");
    let scene = Scene::open(dir.join("s.toml").to_str().unwrap()).unwrap();
    let key = entry.file_stem().unwrap().to_str().unwrap().to_string();
    let folder = dir.join("cache");
    let make: [Maker; 3] = [
        ("a FIFO", &|p| assert!(Command::new("mkfifo").arg(p).status().unwrap().success())),
        ("a link to /dev/zero", &|p| std::os::unix::fs::symlink("/dev/zero", p).unwrap()),
        ("a 1 GiB file", &|p| std::fs::File::create(p).unwrap().set_len(1 << 30).unwrap()),
    ];
    for (what, make) in make {
        std::fs::remove_file(&entry).unwrap();
        make(&entry);
        // In a thread, so a read that blocks fails the test instead of hanging it.
        let (folder, key, scene) = (folder.clone(), key.clone(), scene.clone());
        let (send, receive) = std::sync::mpsc::channel();
        std::thread::spawn(move || send.send(cache::load(&folder, &key, &scene, 0).is_none()).unwrap());
        let refused =
            receive.recv_timeout(std::time::Duration::from_secs(10)).unwrap_or_else(|_| panic!("{what}: hangs"));
        assert!(refused, "{what}: used");
    }
    // The command with the FIFO in place: fits again, does not hang, and replaces nothing that is not a file.
    std::fs::remove_file(&entry).unwrap();
    assert!(Command::new("mkfifo").arg(&entry).status().unwrap().success());
    let o = shadelab(&dir, &["error-model", "--scene", "s.toml", "--quick", "--cache", "cache"]);
    let (stdout, stderr) = text(&o);
    assert!(
        o.status.success() && stdout.contains("fitted in") && stderr.contains("not a regular file"),
        "{stdout}{stderr}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_cache_folder_that_cannot_be_one_is_refused_before_any_fitting() {
    let dir = common::temp_dir("cache-folder");
    std::fs::write(dir.join("s.toml"), SCENE).unwrap();
    std::fs::write(dir.join("file"), "x").unwrap();
    assert!(Command::new("mkfifo").arg(dir.join("fifo")).status().unwrap().success());
    std::os::unix::fs::symlink(dir.join("nowhere"), dir.join("dangling")).unwrap();
    for (folder, says) in
        [("file", "is a file"), ("fifo", "not a folder"), ("dangling", "link to nothing"), ("file/sub", "below a file")]
    {
        let o = shadelab(&dir, &["error-model", "--scene", "s.toml", "--quick", "--cache", folder]);
        let (stdout, stderr) = text(&o);
        assert!(!o.status.success() && stderr.contains(says) && stderr.contains("--cache"), "{folder}: {stderr}");
        assert!(!stdout.contains("fitted"), "{folder}: refused only after fitting: {stdout}");
    }
    let _ = std::fs::remove_dir_all(&dir);
}
