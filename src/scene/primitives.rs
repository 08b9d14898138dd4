//! Procedural meshes with a tessellation parameter: UV sphere, subdivided plane, cube with per-face normals.

use std::f32::consts::PI;

use glam::{Vec2, Vec3};

use super::mesh::{Mesh, Vertex};

/// A UV sphere of `radius` centred at the origin with `segments` around and `rings` from pole to pole.
/// Normals are analytic; the tangent follows increasing longitude; pole triangles are not degenerate.
pub fn uv_sphere(radius: f32, segments: u32, rings: u32) -> Mesh {
    let (segments, rings) = (segments.max(3), rings.max(2));
    let mut mesh = Mesh::default();
    for i in 0..=rings {
        let theta = PI * i as f32 / rings as f32;
        for j in 0..=segments {
            let phi = 2.0 * PI * j as f32 / segments as f32;
            let n = Vec3::new(theta.sin() * phi.cos(), theta.cos(), theta.sin() * phi.sin());
            let t = Vec3::new(-phi.sin(), 0.0, phi.cos());
            let uv = Vec2::new(j as f32 / segments as f32, i as f32 / rings as f32);
            mesh.vertices.push(Vertex::new(n * radius, n, uv, t.extend(1.0)));
        }
    }
    let at = |i: u32, j: u32| i * (segments + 1) + j;
    for i in 0..rings {
        for j in 0..segments {
            let (a, b, c, d) = (at(i, j), at(i + 1, j), at(i, j + 1), at(i + 1, j + 1));
            if i != 0 {
                mesh.indices.extend([a, c, b]);
            }
            if i != rings - 1 {
                mesh.indices.extend([c, d, b]);
            }
        }
    }
    mesh
}

/// A square in the XZ plane facing +Y, `size` wide, split into `subdivisions`² quads.
pub fn plane(size: f32, subdivisions: u32) -> Mesh {
    let n = subdivisions.max(1);
    let mut mesh = Mesh::default();
    for i in 0..=n {
        for j in 0..=n {
            let uv = Vec2::new(j as f32 / n as f32, i as f32 / n as f32);
            let p = Vec3::new((uv.x - 0.5) * size, 0.0, (uv.y - 0.5) * size);
            mesh.vertices.push(Vertex::new(p, Vec3::Y, uv, Vec3::X.extend(1.0)));
        }
    }
    let at = |i: u32, j: u32| i * (n + 1) + j;
    for i in 0..n {
        for j in 0..n {
            let (a, b, c, d) = (at(i, j), at(i + 1, j), at(i, j + 1), at(i + 1, j + 1));
            mesh.indices.extend([a, b, c, c, b, d]);
        }
    }
    mesh
}

/// An axis-aligned cube of edge `size` centred at the origin: 24 vertices, one normal per face.
pub fn cube(size: f32) -> Mesh {
    let h = size * 0.5;
    let faces = [
        (Vec3::X, Vec3::NEG_Z),
        (Vec3::NEG_X, Vec3::Z),
        (Vec3::Y, Vec3::X),
        (Vec3::NEG_Y, Vec3::X),
        (Vec3::Z, Vec3::X),
        (Vec3::NEG_Z, Vec3::NEG_X),
    ];
    let mut mesh = Mesh::default();
    for (n, t) in faces {
        let b = n.cross(t);
        let base = mesh.vertices.len() as u32;
        for (u, v) in [(0.0, 0.0), (1.0, 0.0), (1.0, 1.0), (0.0, 1.0)] {
            let p = (n + t * (2.0 * u - 1.0) + b * (2.0 * v - 1.0)) * h;
            mesh.vertices.push(Vertex::new(p, n, Vec2::new(u, v), t.extend(1.0)));
        }
        mesh.indices.extend([base, base + 1, base + 2, base, base + 2, base + 3]);
    }
    mesh
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every triangle's geometric normal (P2−P1)×(P3−P1) agrees with its vertex normals: the winding is
    /// counter-clockwise seen from outside, which back-face culling relies on.
    fn assert_outward(mesh: &Mesh) {
        mesh.validate().unwrap();
        for t in 0..mesh.triangle_count() {
            let [a, b, c] = mesh.triangle(t).map(|v| Vec3::from(v.position));
            let face = (b - a).cross(c - a);
            assert!(face.length() > 0.0, "triangle {t} is degenerate");
            let normal: Vec3 = mesh.triangle(t).iter().map(|v| Vec3::from(v.normal)).sum();
            assert!(face.dot(normal) > 0.0, "triangle {t} winds inward");
        }
    }

    #[test]
    fn sphere_is_closed_outward_and_unit_normal() {
        let s = uv_sphere(2.0, 16, 8);
        assert_outward(&s);
        assert_eq!(s.triangle_count(), 16 * (2 * 8 - 2));
        for v in &s.vertices {
            let p = Vec3::from(v.position);
            assert!((p.length() - 2.0).abs() < 1e-5);
            assert!((Vec3::from(v.normal) - p / 2.0).length() < 1e-5);
            assert!(Vec3::from(v.normal).dot(Vec3::from_slice(&v.tangent[..3])).abs() < 1e-5);
        }
    }

    #[test]
    fn plane_and_cube_wind_outward() {
        assert_outward(&plane(4.0, 3));
        assert_eq!(plane(4.0, 3).triangle_count(), 18);
        let c = cube(2.0);
        assert_outward(&c);
        assert_eq!((c.vertices.len(), c.triangle_count()), (24, 12));
        for v in &c.vertices {
            assert!(Vec3::from(v.position).abs().max_element() - 1.0 < 1e-6);
        }
    }
}
