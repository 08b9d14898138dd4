//! Normals and tangents from geometry: flat normals N = (P2 − P1) × (P3 − P1) (the lecture's formula),
//! smooth angle-weighted vertex normals with an optional crease angle, renormalisation of file normals, and
//! tangents from UVs. Degenerate triangles never produce NaN: they contribute nothing, and a vertex that only
//! touches degenerate triangles keeps a zero normal, which the shader treats as "facing the viewer".

use std::collections::HashMap;

use glam::{Vec2, Vec3};

use super::mesh::{Mesh, Vertex};

/// Where a mesh's normals come from.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum NormalMode {
    /// The file's normals, renormalised (the default when a file has them).
    File,
    /// One normal per face, N = (P2 − P1) × (P3 − P1) normalised; vertices are split per face.
    Flat,
    /// Angle-weighted average of the face normals around each position; faces meeting at more than
    /// `crease_degrees` keep separate normals (180 smooths everything).
    Smooth {
        /// Faces whose normals differ by more than this many degrees are not averaged together.
        crease_degrees: f32,
    },
}

impl NormalMode {
    /// The default for meshes without normals: smooth, but edges sharper than 60° stay sharp (a cube stays a cube,
    /// a sphere becomes smooth).
    pub const AUTO: Self = Self::Smooth { crease_degrees: 60.0 };
}

/// The lecture's face normal of a triangle, normalised; zero for a degenerate triangle.
pub fn face_normal(p1: Vec3, p2: Vec3, p3: Vec3) -> Vec3 {
    (p2 - p1).cross(p3 - p1).normalize_or_zero()
}

/// Makes every triangle wind counter-clockwise seen from the side its vertex normals point to (the side the
/// renderer treats as the front): a triangle whose face normal N = (P2 − P1) × (P3 − P1) points away from the
/// sum of its vertex normals has two indices swapped. Returns how many were turned. Degenerate triangles and
/// triangles whose normals cancel are left as they are.
pub fn wind_as_normals(mesh: &mut Mesh) -> usize {
    let mut turned = 0;
    for t in 0..mesh.triangle_count() {
        let [a, b, c] = mesh.triangle(t);
        let face =
            (Vec3::from(b.position) - Vec3::from(a.position)).cross(Vec3::from(c.position) - Vec3::from(a.position));
        let normals = Vec3::from(a.normal) + Vec3::from(b.normal) + Vec3::from(c.normal);
        if face.dot(normals) < 0.0 {
            mesh.indices.swap(3 * t + 1, 3 * t + 2);
            turned += 1;
        }
    }
    turned
}

/// Recomputes or renormalises the normals of `mesh` as `mode` says.
pub fn apply_normals(mesh: &Mesh, mode: NormalMode) -> Mesh {
    match mode {
        NormalMode::File => {
            let mut out = mesh.clone();
            for v in &mut out.vertices {
                v.normal = Vec3::from(v.normal).normalize_or_zero().into();
            }
            out
        }
        NormalMode::Flat => flat_normals(mesh),
        NormalMode::Smooth { crease_degrees } => smooth_normals(mesh, crease_degrees),
    }
}

fn positions(mesh: &Mesh, t: usize) -> [Vec3; 3] {
    mesh.triangle(t).map(|v| Vec3::from(v.position))
}

fn flat_normals(mesh: &Mesh) -> Mesh {
    let mut out = Mesh { coloured: mesh.coloured, ..Mesh::default() };
    for t in 0..mesh.triangle_count() {
        let [a, b, c] = positions(mesh, t);
        let n = face_normal(a, b, c);
        for v in mesh.triangle(t) {
            out.indices.push(out.vertices.len() as u32);
            out.vertices.push(Vertex { normal: n.into(), ..*v });
        }
    }
    out
}

/// The angle of a triangle's corner at `at` (the weight of its face normal in the vertex normal).
fn corner_angle(at: Vec3, p: Vec3, q: Vec3) -> f32 {
    let (u, v) = ((p - at).normalize_or_zero(), (q - at).normalize_or_zero());
    u.dot(v).clamp(-1.0, 1.0).acos()
}

/// Smooth normals: each corner's is the angle-weighted sum of the face normals at its position (bitwise, −0 as +0,
/// so vertices a file splits for UVs still share one) within `crease_degrees` of its own face's; corners of one
/// vertex with one normal stay one vertex. The positions' corner lists are built once (counted, then filled in
/// corner order, so sums add in the same order whatever the thread count) and the groups are summed in parallel.
fn smooth_normals(mesh: &Mesh, crease_degrees: f32) -> Mesh {
    use rayon::prelude::*;
    let triangles = mesh.triangle_count();
    let corner_count = 3 * triangles;
    let corner_position = |c: usize| Vec3::from(mesh.vertices[mesh.indices[c] as usize].position);
    // Per face: its normal; per corner: its angle.
    let faces: Vec<Vec3> = (0..triangles)
        .into_par_iter()
        .map(|t| {
            let [a, b, c] = positions(mesh, t);
            face_normal(a, b, c)
        })
        .collect();
    let angles: Vec<f32> = (0..corner_count)
        .into_par_iter()
        .map(|c| {
            let (t, k) = (c / 3, c % 3);
            let p = positions(mesh, t);
            corner_angle(p[k], p[(k + 1) % 3], p[(k + 2) % 3])
        })
        .collect();
    // Each corner's position group, numbered in order of first appearance.
    let key = |c: usize| corner_position(c).to_array().map(|x| (x + 0.0).to_bits());
    let mut group_of_key: HashMap<[u32; 3], u32> = HashMap::with_capacity(mesh.vertices.len());
    let group: Vec<u32> = (0..corner_count)
        .map(|c| {
            let next = group_of_key.len() as u32;
            *group_of_key.entry(key(c)).or_insert(next)
        })
        .collect();
    let groups = group_of_key.len();
    drop(group_of_key);
    // The corners of each group, in corner order (compressed rows).
    let mut start = vec![0u32; groups + 1];
    for &g in &group {
        start[g as usize + 1] += 1;
    }
    for g in 0..groups {
        start[g + 1] += start[g];
    }
    let mut fill = start.clone();
    let mut members = vec![0u32; corner_count];
    for (c, &g) in group.iter().enumerate() {
        members[fill[g as usize] as usize] = c as u32;
        fill[g as usize] += 1;
    }
    drop((fill, group));
    // A corner's normal depends only on its group and its own face's normal: summed once per such pair, so a
    // position shared by many coplanar faces (the centre of a triangulated polygon) costs its corner count once,
    // not squared. A group of more than MANY_CORNERS corners (a cone's apex of distinct faces) is smoothed over
    // all of them, which bounds the work.
    const MANY_CORNERS: usize = 1024;
    let cos_crease = crease_degrees.clamp(0.0, 180.0).to_radians().cos();
    // Each group's corners are one run of `members`: their normals are written into the same runs of `normal`,
    // the groups in parallel, and then moved into corner order in place.
    let mut normal = vec![Vec3::ZERO; corner_count];
    let mut runs: Vec<&mut [Vec3]> = Vec::with_capacity(groups);
    let mut rest = normal.as_mut_slice();
    for g in 0..groups {
        let (run, tail) = std::mem::take(&mut rest).split_at_mut((start[g + 1] - start[g]) as usize);
        runs.push(run);
        rest = tail;
    }
    runs.into_par_iter().enumerate().for_each(|(g, run)| {
        let corners = &members[start[g] as usize..start[g + 1] as usize];
        let many = corners.len() > MANY_CORNERS;
        let mut memo: Vec<(Vec3, Vec3)> = Vec::new();
        for (slot, &c) in run.iter_mut().zip(corners) {
            let own = if many { Vec3::ZERO } else { faces[c as usize / 3] };
            *slot = match memo.iter().find(|(o, _)| o.to_array().map(f32::to_bits) == own.to_array().map(f32::to_bits))
            {
                Some(&(_, n)) => n,
                None => {
                    let n = corners
                        .iter()
                        .filter(|&&o| own == Vec3::ZERO || faces[o as usize / 3].dot(own) >= cos_crease - 1e-6)
                        .map(|&o| faces[o as usize / 3] * angles[o as usize])
                        .sum::<Vec3>()
                        .normalize_or_zero();
                    memo.push((own, n));
                    n
                }
            };
        }
    });
    drop((angles, start));
    super::mesh_order::scatter(&mut members, |a, b| normal.swap(a, b));
    drop(members);
    // One output vertex per (vertex, normal), in corner order; most vertices have one normal, looked up without
    // hashing.
    let mut out =
        Mesh { vertices: Vec::new(), indices: Vec::with_capacity(mesh.indices.len()), coloured: mesh.coloured };
    let mut first: Vec<Option<(u32, [u32; 3])>> = vec![None; mesh.vertices.len()];
    let mut more: HashMap<(u32, [u32; 3]), u32> = HashMap::new();
    for c in 0..corner_count {
        let index = mesh.indices[c];
        let v = &mesh.vertices[index as usize];
        let n = if normal[c] == Vec3::ZERO { faces[c / 3] } else { normal[c] };
        let bits = n.to_array().map(f32::to_bits);
        let id = match first[index as usize] {
            Some((id, b)) if b == bits => id,
            None => {
                out.vertices.push(Vertex { normal: n.into(), ..*v });
                let id = (out.vertices.len() - 1) as u32;
                first[index as usize] = Some((id, bits));
                id
            }
            Some(_) => *more.entry((index, bits)).or_insert_with(|| {
                out.vertices.push(Vertex { normal: n.into(), ..*v });
                (out.vertices.len() - 1) as u32
            }),
        };
        out.indices.push(id);
    }
    out
}

/// Tangents from UVs (the per-triangle ∂P/∂u, accumulated per vertex and made orthogonal to the normal), with
/// the bitangent's sign in w. Where UVs are missing or degenerate, any unit vector perpendicular to the normal
/// is used — the same fallback the shader applies, so the anisotropic model stays defined.
pub fn compute_tangents(mesh: &mut Mesh) {
    let mut tangent = vec![Vec3::ZERO; mesh.vertices.len()];
    let mut bitangent = vec![Vec3::ZERO; mesh.vertices.len()];
    for t in 0..mesh.triangle_count() {
        let idx = [0, 1, 2].map(|k| mesh.indices[3 * t + k] as usize);
        let [a, b, c] = idx.map(|i| &mesh.vertices[i]);
        let (e1, e2) =
            (Vec3::from(b.position) - Vec3::from(a.position), Vec3::from(c.position) - Vec3::from(a.position));
        let (d1, d2) = (Vec2::from(b.uv) - Vec2::from(a.uv), Vec2::from(c.uv) - Vec2::from(a.uv));
        let det = d1.x * d2.y - d2.x * d1.y;
        if det.abs() < 1e-12 || !det.is_finite() {
            continue;
        }
        let tu = (e1 * d2.y - e2 * d1.y) / det;
        let tv = (e2 * d1.x - e1 * d2.x) / det;
        for i in idx {
            tangent[i] += tu;
            bitangent[i] += tv;
        }
    }
    for (i, v) in mesh.vertices.iter_mut().enumerate() {
        let n = Vec3::from(v.normal).normalize_or_zero();
        let t = (tangent[i] - n * n.dot(tangent[i])).normalize_or_zero();
        let t = if t == Vec3::ZERO || !t.is_finite() { perpendicular(n) } else { t };
        let w = if n.cross(t).dot(bitangent[i]) < 0.0 { -1.0 } else { 1.0 };
        v.tangent = t.extend(w).into();
    }
}

/// A unit vector perpendicular to `n` (X for a zero `n`), chosen as the shader's `tangent_frame` does.
pub fn perpendicular(n: Vec3) -> Vec3 {
    let a = if n.x.abs() < 0.9 { Vec3::X } else { Vec3::Y };
    (a - n * n.dot(a)).normalize_or(Vec3::X)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The first implementation (hash maps, one thread): the one above must give the same bits.
    #[allow(clippy::type_complexity)]
    fn smooth_normals_by_maps(mesh: &Mesh, crease_degrees: f32) -> Mesh {
        let faces: Vec<Vec3> = (0..mesh.triangle_count())
            .map(|t| {
                let [a, b, c] = positions(mesh, t);
                face_normal(a, b, c)
            })
            .collect();
        // Corners grouped by position (bitwise, with −0 as +0), so vertices that a file splits for UVs but that
        // share one `v` line still share one smooth normal.
        let key = |v: &Vertex| v.position.map(|c| (c + 0.0).to_bits());
        let mut corners: HashMap<[u32; 3], Vec<(usize, f32)>> = HashMap::new();
        for t in 0..mesh.triangle_count() {
            let p = positions(mesh, t);
            for k in 0..3 {
                let angle = corner_angle(p[k], p[(k + 1) % 3], p[(k + 2) % 3]);
                corners.entry(key(mesh.triangle(t)[k])).or_default().push((t, angle));
            }
        }
        let cos_crease = crease_degrees.clamp(0.0, 180.0).to_radians().cos();
        let mut out =
            Mesh { vertices: Vec::new(), indices: Vec::with_capacity(mesh.indices.len()), coloured: mesh.coloured };
        let mut dedupe: HashMap<(u32, [u32; 3]), u32> = HashMap::new();
        // A corner's normal depends only on its position and its own face's normal: computed once per such pair, so
        // a position shared by many coplanar faces (the centre of a triangulated polygon) costs its corner count
        // once, not squared. A position shared by more than MANY_CORNERS corners (a cone's apex of distinct faces)
        // is smoothed over all of them, which bounds the work.
        const MANY_CORNERS: usize = 1024;
        let mut memo: HashMap<([u32; 3], [u32; 3]), Vec3> = HashMap::new();
        for t in 0..mesh.triangle_count() {
            for k in 0..3 {
                let index = mesh.indices[3 * t + k];
                let v = &mesh.vertices[index as usize];
                let group = &corners[&key(v)];
                let own = if group.len() > MANY_CORNERS { Vec3::ZERO } else { faces[t] };
                let n = *memo.entry((key(v), own.to_array().map(f32::to_bits))).or_insert_with(|| {
                    group
                        .iter()
                        .filter(|(f, _)| own == Vec3::ZERO || faces[*f].dot(own) >= cos_crease - 1e-6)
                        .map(|&(f, angle)| faces[f] * angle)
                        .sum::<Vec3>()
                        .normalize_or_zero()
                });
                let own = faces[t];
                let n = if n == Vec3::ZERO { own } else { n };
                let id = *dedupe.entry((index, n.to_array().map(f32::to_bits))).or_insert_with(|| {
                    out.vertices.push(Vertex { normal: n.into(), ..*v });
                    (out.vertices.len() - 1) as u32
                });
                out.indices.push(id);
            }
        }
        out
    }
    use crate::model::scene::primitives;

    fn strip_normals(mesh: &Mesh) -> Mesh {
        let mut m = mesh.clone();
        for v in &mut m.vertices {
            v.normal = [0.0; 3];
        }
        m
    }

    /// A fan of `n` triangles around the origin, its rim raised by `lift` (0: coplanar, like a polygon's centre;
    /// above 0: a cone's apex of distinct faces).
    fn fan(n: u32, lift: f32) -> Mesh {
        let mut vertices = vec![Vertex::new(Vec3::ZERO, Vec3::ZERO, Vec2::ZERO, glam::Vec4::ZERO)];
        for k in 0..n {
            let a = k as f32 / n as f32 * std::f32::consts::TAU;
            vertices.push(Vertex::new(Vec3::new(a.cos(), a.sin(), -lift), Vec3::ZERO, Vec2::ZERO, glam::Vec4::ZERO));
        }
        let indices = (0..n).flat_map(|k| [0, 1 + k, 1 + (k + 1) % n]).collect();
        Mesh::new(vertices, indices)
    }

    #[test]
    fn smooth_normals_are_the_bits_the_hash_map_version_gave() {
        let meshes = [
            strip_normals(&primitives::uv_sphere(1.0, 24, 12)),
            strip_normals(&primitives::cylinder(1.0, 2.0, 16)),
            strip_normals(&primitives::cube(1.0, 3)),
            strip_normals(&primitives::torus(1.0, 0.3, 12, 8)),
            fan(64, 0.0),
            fan(2000, 0.5),
            fan(300, 0.2),
        ];
        for (i, mesh) in meshes.iter().enumerate() {
            for crease in [60.0, 180.0, 0.0] {
                assert_eq!(smooth_normals(mesh, crease), smooth_normals_by_maps(mesh, crease), "mesh {i} at {crease}°");
            }
        }
    }

    #[test]
    fn flat_normals_are_the_cross_product_formula() {
        let mesh = apply_normals(&strip_normals(&primitives::torus(1.0, 0.3, 12, 8)), NormalMode::Flat);
        assert_eq!(mesh.vertices.len(), mesh.indices.len());
        for t in 0..mesh.triangle_count() {
            let [p1, p2, p3] = positions(&mesh, t);
            let n = (p2 - p1).cross(p3 - p1).normalize();
            for v in mesh.triangle(t) {
                assert!((Vec3::from(v.normal) - n).length() < 1e-6);
            }
        }
    }

    #[test]
    fn smooth_normals_of_a_sphere_are_the_analytic_normal() {
        let mut sphere = primitives::uv_sphere(1.0, 96, 48);
        // As written to an OBJ file: seam and pole vertices become the same position.
        for v in &mut sphere.vertices {
            v.position = v.position.map(|c| (c * 1e6).round() / 1e6);
        }
        let mesh = apply_normals(&strip_normals(&sphere), NormalMode::Smooth { crease_degrees: 180.0 });
        let worst =
            mesh.vertices.iter().map(|v| (Vec3::from(v.normal) - Vec3::from(v.position)).length()).fold(0.0, f32::max);
        assert!(worst < 1e-3, "smooth normal off the analytic one by {worst}");
    }

    #[test]
    fn the_crease_angle_keeps_a_cube_sharp() {
        let cube = primitives::cube(1.0, 1);
        let mesh = apply_normals(&strip_normals(&cube), NormalMode::AUTO);
        for (a, b) in mesh.vertices.iter().zip(&cube.vertices) {
            assert!((Vec3::from(a.normal) - Vec3::from(b.normal)).length() < 1e-6);
        }
        let rounded = apply_normals(&strip_normals(&cube), NormalMode::Smooth { crease_degrees: 180.0 });
        let corner = Vec3::from(rounded.vertices[0].normal);
        assert!((corner.abs() - Vec3::splat(1.0 / 3f32.sqrt())).length() < 1e-5, "corner normal {corner}");
    }

    #[test]
    fn degenerate_triangles_give_finite_normals() {
        let p = |x, y, z| Vertex::new(Vec3::new(x, y, z), Vec3::ZERO, Vec2::ZERO, glam::Vec4::ZERO);
        let mesh = Mesh::new(
            vec![p(0.0, 0.0, 0.0), p(1.0, 0.0, 0.0), p(2.0, 0.0, 0.0), p(0.0, 0.0, 0.0), p(0.0, 1.0, 0.0)],
            vec![0, 1, 2, 0, 3, 3, 0, 1, 4],
        );
        for mode in [NormalMode::Flat, NormalMode::AUTO, NormalMode::Smooth { crease_degrees: 180.0 }, NormalMode::File]
        {
            let mut out = apply_normals(&mesh, mode);
            compute_tangents(&mut out);
            for v in &out.vertices {
                assert!(v.normal.iter().chain(&v.tangent).all(|c| c.is_finite()), "{mode:?}: {v:?}");
                let t = Vec3::from_slice(&v.tangent[..3]);
                assert!((t.length() - 1.0).abs() < 1e-5, "{mode:?}: tangent {t}");
            }
        }
    }

    #[test]
    fn tangents_from_uvs_follow_u_and_file_normals_are_renormalised() {
        let mut plane = primitives::plane(2.0, 2);
        for v in &mut plane.vertices {
            v.normal = [0.0, 3.0, 0.0];
            v.tangent = [0.0; 4];
        }
        let mut plane = apply_normals(&plane, NormalMode::File);
        compute_tangents(&mut plane);
        for v in &plane.vertices {
            assert_eq!(v.normal, [0.0, 1.0, 0.0]);
            assert!((Vec3::from_slice(&v.tangent[..3]) - Vec3::X).length() < 1e-6);
            // n × t = y × x = −z, but v (the bitangent) grows along +z.
            assert_eq!(v.tangent[3], -1.0);
        }
    }
}
