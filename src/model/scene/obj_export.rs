//! Writes meshes as OBJ text (positions, UVs, normals; one `v/vt/vn` index per corner). Numbers use Rust's
//! shortest round-trip formatting, so loading the file gives back the same positions and normals.

use std::fmt::Write as _;

use super::mesh::Mesh;

/// The OBJ text of `mesh` as object `name`, with a comment line `header`.
pub fn to_obj(mesh: &Mesh, name: &str, header: &str) -> String {
    let mut out = String::with_capacity(mesh.vertices.len() * 80 + mesh.indices.len() * 12);
    let _ = writeln!(out, "# {header}");
    let _ =
        writeln!(out, "# {} vertices, {} triangles; written by shadelab", mesh.vertices.len(), mesh.triangle_count());
    let _ = writeln!(out, "o {name}");
    for v in &mesh.vertices {
        let [x, y, z] = v.position;
        let _ = writeln!(out, "v {x} {y} {z}");
    }
    for v in &mesh.vertices {
        // OBJ's v runs upwards; shadelab's (like image rows) downwards.
        let _ = writeln!(out, "vt {} {}", v.uv[0], 1.0 - v.uv[1]);
    }
    for v in &mesh.vertices {
        let [x, y, z] = v.normal;
        let _ = writeln!(out, "vn {x} {y} {z}");
    }
    for t in mesh.indices.chunks_exact(3) {
        let [a, b, c] = [t[0] + 1, t[1] + 1, t[2] + 1];
        let _ = writeln!(out, "f {a}/{a}/{a} {b}/{b}/{b} {c}/{c}/{c}");
    }
    out
}
