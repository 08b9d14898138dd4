//! Nothing a file or an option declares can exhaust the machine: a glTF node tree is counted before it is walked,
//! a file of many parts is joined or refused, and a size or sample count whose memory the device or the host does
//! not have is refused before any work, with what it needs and the largest size that fits.

use crate::common;
use common::{capped, shadelab};

use std::path::Path;
use std::process::{Command, Output};

use shadelab::model::scene::model_file;

fn refused(o: &Output, says: &[&str]) -> String {
    let stderr = String::from_utf8_lossy(&o.stderr).into_owned();
    assert!(!o.status.success(), "accepted; stderr: {stderr}");
    for s in says {
        assert!(stderr.contains(s), "the error does not say {s:?}: {stderr}");
    }
    assert!(!stderr.contains("panicked"), "{stderr}");
    stderr
}

/// A glTF of one triangle, placed by `nodes` (JSON) under scene root 0, with `meshes` and `materials` as given.
fn gltf(dir: &Path, name: &str, nodes: &str, meshes: &str, materials: &str) -> std::path::PathBuf {
    // Three positions (36 bytes) and three u16 indices padded to 8.
    let mut bytes = Vec::new();
    for v in [0.0f32, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0] {
        bytes.extend_from_slice(&v.to_le_bytes());
    }
    bytes.extend_from_slice(&[0, 0, 1, 0, 2, 0, 0, 0]);
    std::fs::write(dir.join("tri.bin"), &bytes).unwrap();
    let json = format!(
        r#"{{"asset": {{"version": "2.0"}}, "scene": 0, "scenes": [{{"nodes": [0]}}],
        "buffers": [{{"uri": "tri.bin", "byteLength": 44}}],
        "bufferViews": [{{"buffer": 0, "byteLength": 36}}, {{"buffer": 0, "byteOffset": 36, "byteLength": 6}}],
        "accessors": [
            {{"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3", "min": [0, 0, 0], "max": [1, 1, 0]}},
            {{"bufferView": 1, "componentType": 5123, "count": 3, "type": "SCALAR"}}],
        "nodes": {nodes}, "meshes": {meshes}, "materials": {materials}}}"#
    );
    let path = dir.join(name);
    std::fs::write(&path, json).unwrap();
    path
}

fn primitive(material: Option<usize>) -> String {
    match material {
        Some(m) => format!(r#"{{"attributes": {{"POSITION": 0}}, "indices": 1, "material": {m}}}"#),
        None => r#"{"attributes": {"POSITION": 0}, "indices": 1}"#.to_string(),
    }
}

#[test]
fn a_gltf_node_tree_is_counted_before_it_is_walked() {
    let dir = common::temp_dir("declared-dag");
    // Each node lists the next twice: 2^41 instances of the last, within the depth limit.
    let chain = |n: usize| {
        let nodes: Vec<String> = (0..n)
            .map(|i| if i + 1 < n { format!(r#"{{"children": [{0}, {0}]}}"#, i + 1) } else { r#"{"mesh": 0}"#.into() })
            .collect();
        format!("[{}]", nodes.join(","))
    };
    let one = format!("[{{\"primitives\": [{}]}}]", primitive(None));
    let dag = gltf(&dir, "dag.gltf", &chain(41), &one, "[]");
    let start = std::time::Instant::now();
    let err = model_file::load(&dag, None).expect_err("2^41 instances are refused").to_string();
    assert!(err.contains("node instances") && err.contains("one parent"), "{err}");
    assert!(start.elapsed().as_secs() < 10, "the tree was walked, not counted: {:?}", start.elapsed());
    let o = capped(&dir, &["reference", "--scene", "dag.gltf", "--size", "8x8", "--out", "x.png"]);
    refused(&o, &["dag.gltf", "node instances"]);
    // 2^16 leaves place more primitives than a file may.
    let wide = gltf(&dir, "wide.gltf", &chain(18), &one, "[]");
    let err = model_file::load(&wide, None).expect_err("2^17 primitives are refused").to_string();
    assert!(err.contains("primitives") && err.contains("65536"), "{err}");
    // A cycle is named as one.
    let cycle = gltf(&dir, "cycle.gltf", r#"[{"children": [1]}, {"children": [0], "mesh": 0}]"#, &one, "[]");
    let err = model_file::load(&cycle, None).expect_err("a cycle is refused").to_string();
    assert!(err.contains("cycle"), "{err}");
    // A DAG of a few instances is drawn, each instance in its place.
    let small = gltf(&dir, "small.gltf", &chain(4), &one, "[]");
    let loaded = model_file::load(&small, None).expect("8 instances load");
    let triangles: usize = loaded.parts.iter().map(|p| p.mesh.triangle_count()).sum();
    assert_eq!(triangles, 8);
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn many_parts_alike_are_joined_and_many_unlike_are_refused() {
    let dir = common::temp_dir("declared-parts");
    // One mesh of 65,536 primitives of one material: one part, cast as one triangle.
    let prims: Vec<String> = (0..65536).map(|_| primitive(None)).collect();
    let meshes = format!("[{{\"primitives\": [{}]}}]", prims.join(","));
    let many = gltf(&dir, "many.gltf", r#"[{"mesh": 0}]"#, &meshes, "[]");
    let loaded = model_file::load(&many, None).expect("loads");
    assert_eq!(loaded.parts.len(), 1, "primitives of one material are one part");
    assert_eq!(loaded.parts[0].mesh.triangle_count(), 65536);
    let o = shadelab(&dir, &["reference", "--scene", "many.gltf", "--size", "160x120", "--out", "many.png"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    // 2,000 nodes of one mesh each, alike: past 1,024 parts they are joined, with a notice.
    let nodes: Vec<String> =
        (0..2000).map(|i| format!(r#"{{"mesh": 0, "translation": [{}, {}, 0]}}"#, i % 50, i / 50)).collect();
    let root = format!(
        "[{{\"children\": [{}]}}, {}]",
        (1..=2000).map(|i| i.to_string()).collect::<Vec<_>>().join(","),
        nodes.join(",")
    );
    let one = format!("[{{\"primitives\": [{}]}}]", primitive(None));
    let grid = gltf(&dir, "grid.gltf", &root, &one, "[]");
    let loaded = model_file::load(&grid, None).expect("loads");
    assert_eq!(loaded.parts.len(), 1);
    assert!(loaded.warnings.iter().any(|w| w.contains("2000 parts") && w.contains("joined")), "{:?}", loaded.warnings);
    // 5,000 parts of 5,000 materials: refused, naming the limit.
    let nodes: Vec<String> = (0..5000).map(|i| format!(r#"{{"mesh": {i}}}"#)).collect();
    let root = format!(
        "[{{\"children\": [{}]}}, {}]",
        (1..=5000).map(|i| i.to_string()).collect::<Vec<_>>().join(","),
        nodes.join(",")
    );
    let meshes: Vec<String> = (0..5000).map(|i| format!("{{\"primitives\": [{}]}}", primitive(Some(i)))).collect();
    let materials: Vec<String> = (0..5000)
        .map(|i| format!(r#"{{"pbrMetallicRoughness": {{"baseColorFactor": [{}, 0.5, 0.5, 1]}}}}"#, i as f64 / 5000.0))
        .collect();
    let unlike =
        gltf(&dir, "unlike.gltf", &root, &format!("[{}]", meshes.join(",")), &format!("[{}]", materials.join(",")));
    let err = model_file::load(&unlike, None).expect_err("refused").to_string();
    assert!(err.contains("unlike.gltf") && err.contains("4096"), "{err}");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_size_whose_memory_is_not_there_is_refused_before_any_work() {
    let dir = common::temp_dir("declared-memory");
    // Device memory (lavapipe's 2 GiB heap and allocations) and host memory (the 2 GiB cap), each named.
    for (args, says) in [
        (&["render", "--size", "16384x16384", "--out", "big.png"][..], &["16384x16384", "use a size of at most"][..]),
        (&["render", "--msaa", "4", "--size", "8192x8192", "--out", "big.exr"], &["--msaa 1", "use a size of at most"]),
    ] {
        // lavapipe's heap is 2 GiB and its largest allocation 2 GiB.
        refused(&shadelab(&dir, args), says);
    }
    let o = capped(&dir, &["reference", "--size", "16384x16384", "--out", "ref.png"]);
    let err = refused(&o, &["16384x16384 reference", "GiB", "use a size of at most"]);
    // The size it suggests is one it can do.
    let size = err.rsplit("at most ").next().unwrap().trim().to_string();
    let (w, h) = size.split_once('x').map(|(w, h)| (w.parse::<u32>().unwrap(), h.parse::<u32>().unwrap())).unwrap();
    assert!(w == h && w < 16384 && w > 1000, "{size}");
    assert!(std::fs::read_dir(&dir).unwrap().next().is_none(), "a refused run wrote a file");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_window_whose_memory_is_not_there_is_refused_before_it_opens() {
    let Some(display) = common::window::display() else { return };
    let dir = common::temp_dir("declared-window");
    std::fs::write(dir.join("settle.txt"), "settle\n").unwrap();
    let mut command = Command::new(env!("CARGO_BIN_EXE_shadelab"));
    display.apply(command.args(["demo", "--size", "16384x16384", "--script", "settle.txt"]).current_dir(&dir));
    let o = command.output().expect("the binary runs");
    refused(&o, &["16384x16384 window", "make it at most", "--size"]);
    let _ = std::fs::remove_dir_all(&dir);
}
