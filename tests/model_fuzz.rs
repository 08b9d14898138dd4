//! Hostile model files: valid PLY, STL and glTF files cut short, with bytes changed and with numbers
//! replaced by large, negative and zero ones; OBJ and MTL files with broken statements added. Every one either loads or is refused with an error naming the file
//! — never a panic. Deterministic (a fixed seed), so a failure names a case that can be run again.

use crate::common;

use common::temp_dir;

use std::path::Path;

use shadelab::model::scene::model_file;
use shadelab::model::scene::{Mesh, Shape};

/// A small linear congruential generator: the same cases on every run.
struct Lcg(u64);

impl Lcg {
    fn next(&mut self, below: usize) -> usize {
        self.0 = self.0.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        ((self.0 >> 33) as usize) % below.max(1)
    }
}

fn ply(mesh: &Mesh) -> Vec<u8> {
    let mut b = format!(
        "ply\nformat binary_little_endian 1.0\nelement vertex {}\nproperty float x\nproperty float y\n\
         property float z\nelement face {}\nproperty list uchar int vertex_indices\nend_header\n",
        mesh.vertices.len(),
        mesh.triangle_count()
    )
    .into_bytes();
    mesh.vertices.iter().for_each(|v| v.position.iter().for_each(|c| b.extend(c.to_le_bytes())));
    for t in mesh.indices.chunks_exact(3) {
        b.push(3);
        t.iter().for_each(|&i| b.extend((i as i32).to_le_bytes()));
    }
    b
}

fn stl(mesh: &Mesh) -> Vec<u8> {
    let mut b = vec![0u8; 80];
    b.extend((mesh.triangle_count() as u32).to_le_bytes());
    for t in mesh.indices.chunks_exact(3) {
        b.extend([0u8; 12]);
        t.iter().for_each(|&i| mesh.vertices[i as usize].position.iter().for_each(|c| b.extend(c.to_le_bytes())));
        b.extend([0u8; 2]);
    }
    b
}

fn gltf(mesh: &Mesh) -> String {
    use base64::Engine as _;
    let mut bin = Vec::new();
    mesh.vertices.iter().for_each(|v| v.position.iter().for_each(|c| bin.extend(c.to_le_bytes())));
    let at = bin.len();
    mesh.indices.iter().for_each(|i| bin.extend(i.to_le_bytes()));
    let uri =
        format!("data:application/octet-stream;base64,{}", base64::engine::general_purpose::STANDARD.encode(&bin));
    serde_json::json!({
        "asset": { "version": "2.0" }, "scene": 0, "scenes": [{ "nodes": [0] }],
        "nodes": [{ "mesh": 0, "translation": [1.0, 2.0, 3.0] }],
        "meshes": [{ "primitives": [{ "attributes": { "POSITION": 0 }, "indices": 1 }] }],
        "buffers": [{ "byteLength": bin.len(), "uri": uri }],
        "bufferViews": [{ "buffer": 0, "byteOffset": 0, "byteLength": at },
                        { "buffer": 0, "byteOffset": at, "byteLength": bin.len() - at }],
        "accessors": [
            { "bufferView": 0, "componentType": 5126, "count": mesh.vertices.len(), "type": "VEC3",
              "min": [-1.0, -1.0, -1.0], "max": [1.0, 1.0, 1.0] },
            { "bufferView": 1, "componentType": 5125, "count": mesh.indices.len(), "type": "SCALAR" }]
    })
    .to_string()
}

/// Loads `bytes` as `name` in `dir`: fine or an error that names the file, never a panic.
fn survives(dir: &Path, name: &str, bytes: &[u8], case: &str) {
    let path = dir.join(name);
    std::fs::write(&path, bytes).unwrap();
    let result = std::panic::catch_unwind(|| model_file::load(&path, None).map(|m| m.parts.len()));
    match result {
        Ok(Ok(_)) => {}
        Ok(Err(e)) => assert!(
            e.to_string().contains(name) || e.to_string().contains(".mtl"),
            "{case}: the error does not name the file: {e}"
        ),
        Err(_) => panic!("{case}: loading panicked (the bytes are in {})", path.display()),
    }
}

#[test]
fn cut_and_changed_model_files_load_or_are_refused_but_never_panic() {
    let dir = temp_dir("models");
    let mesh = Shape::Cube.mesh(Some(2));
    let mut rng = Lcg(0x5eed);
    for (name, valid) in [("m.ply", ply(&mesh)), ("m.stl", stl(&mesh)), ("m.gltf", gltf(&mesh).into_bytes())] {
        survives(&dir, name, &valid, &format!("{name} as written"));
        for k in 0..120 {
            let mut bytes = valid.clone();
            match k % 3 {
                0 => bytes.truncate(rng.next(valid.len())),
                1 => {
                    for _ in 0..1 + rng.next(4) {
                        let at = rng.next(bytes.len());
                        bytes[at] = rng.next(256) as u8;
                    }
                }
                _ => {
                    let at = rng.next(bytes.len());
                    let junk: &[u8] = [&b"4294967295"[..], b"-1", b"0", b"1e30", b"nan", b"999999999"][rng.next(6)];
                    bytes.splice(at..(at + junk.len()).min(bytes.len()), junk.iter().copied());
                }
            }
            survives(&dir, name, &bytes, &format!("{name} case {k}"));
        }
    }
    // OBJ statements with their MTL beside them: the OBJ and the MTL changed in turn (tobj parses both, after
    // shadelab's own line checks).
    let obj = shadelab::model::scene::obj_export::to_obj(&mesh, "cube", "fuzz")
        .replace("o cube", "mtllib m.mtl\no cube\nusemtl skin");
    let mtl = "newmtl skin\nKa 0.1 0.1 0.1\nKd 0.5\nKs 0.3 0.3 0.3\nKe 0.2 0.1 0\nNs 32\nNi 1.5\nd 1\nillum 2\n";
    std::fs::write(dir.join("m.mtl"), mtl).unwrap();
    survives(&dir, "m.obj", obj.as_bytes(), "m.obj as written");
    let statements = [
        "v 1 2",
        "vt",
        "vn 0 0",
        "f 1",
        "f 1/2/3/4 2 3",
        "f -99 1 2",
        "f 0 1 2",
        "usemtl",
        "mtllib",
        "o",
        "g",
        "s off",
        "l 1 2",
        "p 1",
    ];
    for (k, statement) in statements.iter().enumerate() {
        let at = rng.next(obj.lines().count());
        let mut lines: Vec<&str> = obj.lines().collect();
        lines.insert(at, statement);
        survives(&dir, "m.obj", (lines.join("\n") + "\n").as_bytes(), &format!("OBJ statement {k} {statement:?}"));
    }
    let mtl_statements = [
        "Kd",
        "Kd 1 2",
        "Ka 1 2 3 4",
        "Ns",
        "Ni x",
        "d",
        "map_Kd",
        "map_Kd -s 1",
        "newmtl",
        "Ke 1e40 0 0",
        "Tf 1",
        "illum",
    ];
    for (k, statement) in mtl_statements.iter().enumerate() {
        std::fs::write(dir.join("m.mtl"), format!("{mtl}{statement}\n")).unwrap();
        survives(&dir, "m.obj", obj.as_bytes(), &format!("MTL statement {k} {statement:?}"));
    }
    // glTF's numbers one at a time: every count, offset, length and index made large, zero or negative.
    let text = gltf(&mesh);
    let numbers: Vec<(usize, usize)> = {
        let mut spans = Vec::new();
        let b = text.as_bytes();
        let mut i = 0;
        while i < b.len() {
            if b[i].is_ascii_digit() && (i == 0 || !b[i - 1].is_ascii_alphanumeric() && b[i - 1] != b'.') {
                let start = i;
                while i < b.len() && (b[i].is_ascii_digit() || b[i] == b'.') {
                    i += 1;
                }
                spans.push((start, i));
            }
            i += 1;
        }
        spans
    };
    for (k, &(start, end)) in numbers.iter().enumerate() {
        for replacement in ["0", "4294967295", "-1", "18446744073709551615"] {
            let changed = format!("{}{replacement}{}", &text[..start], &text[end..]);
            survives(&dir, "n.gltf", changed.as_bytes(), &format!("number {k} of the glTF as {replacement}"));
        }
    }
    let _ = std::fs::remove_dir_all(&dir);
}
