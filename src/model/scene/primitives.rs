//! Procedural meshes with a tessellation parameter: UV sphere, subdivided plane, cube with per-face normals,
//! torus and capped cylinder. Every mesh has analytic normals, UVs and tangents, and winds counter-clockwise
//! seen from outside.

use std::f32::consts::PI;

use glam::{Vec2, Vec3};

use super::mesh::{Mesh, Vertex};

/// The largest tessellation a procedural shape takes (a 4096-segment sphere has 16 million triangles).
pub const MAX_TESSELLATION: u32 = 4096;

/// The most a procedural mesh may take (vertices and indices, 1 GiB): checked from the tessellation before the
/// mesh is built, so a request for a 7 GB cube fails at once instead of after filling memory.
pub const MAX_MESH_BYTES: u64 = 1 << 30;

/// The procedural shapes scene files and `shadelab export-mesh` name. Each fits the cube [−1, 1]³.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Shape {
    /// UV sphere of radius 1: tessellation = segments around, half as many rings.
    Sphere,
    /// 2 × 2 square in XZ facing +Y: tessellation = subdivisions per side.
    Plane,
    /// Cube of edge 2: tessellation = subdivisions per face side.
    Cube,
    /// Torus around +Y, centre radius 0.7, tube radius 0.3: tessellation = segments around, half as many sides.
    Torus,
    /// Cylinder around +Y of radius 1 and height 2 with caps: tessellation = segments around.
    Cylinder,
}

impl Shape {
    /// Every shape.
    pub const ALL: [Self; 5] = [Self::Sphere, Self::Plane, Self::Cube, Self::Torus, Self::Cylinder];

    /// How many tessellations [`Shape::ladder`] holds.
    pub const LADDER: usize = 6;

    /// The tessellations `auto` and live planning choose from, coarsest first: segments around for round
    /// shapes (8 to 256), subdivisions per side for plane and cube (1 to 32).
    pub fn ladder(self) -> [u32; Self::LADDER] {
        match self {
            Self::Plane | Self::Cube => [1, 2, 4, 8, 16, 32],
            Self::Sphere | Self::Torus | Self::Cylinder => [8, 16, 32, 64, 128, 256],
        }
    }

    /// Its name in scene files and on the command line.
    pub fn name(self) -> &'static str {
        match self {
            Self::Sphere => "sphere",
            Self::Plane => "plane",
            Self::Cube => "cube",
            Self::Torus => "torus",
            Self::Cylinder => "cylinder",
        }
    }

    /// The tessellation used when none is given.
    pub fn default_tessellation(self) -> u32 {
        match self {
            Self::Plane | Self::Cube => 1,
            Self::Sphere | Self::Torus | Self::Cylinder => 32,
        }
    }

    /// How many vertices and indices [`Shape::mesh`] makes at `tessellation` (clamped alike), from the formulas
    /// alone: to check a size before any memory is spent on it.
    pub fn counts(self, tessellation: Option<u32>) -> (u64, u64) {
        let t = u64::from(tessellation.unwrap_or(self.default_tessellation()).clamp(1, MAX_TESSELLATION));
        let grid = |rows: u64, cols: u64| ((rows + 1) * (cols + 1), 6 * rows * cols);
        match self {
            Self::Sphere => {
                let (segments, rings) = (t.max(3), (t / 2).max(2));
                ((rings + 1) * (segments + 1), 3 * segments * (2 * rings - 2))
            }
            Self::Plane => grid(t, t),
            Self::Cube => {
                let (v, i) = grid(t, t);
                (6 * v, 6 * i)
            }
            Self::Torus => grid((t / 2).max(3), t.max(3)),
            Self::Cylinder => {
                let segments = t.max(3);
                let (v, i) = grid((segments / 4).max(1), segments);
                (v + 2 * (segments + 2), i + 6 * segments)
            }
        }
    }

    /// The bytes a mesh of these counts takes on the CPU and the GPU (vertices and 32-bit indices), saturating
    /// (a file may declare any count).
    pub fn mesh_bytes((vertices, indices): (u64, u64)) -> u64 {
        vertices.saturating_mul(std::mem::size_of::<Vertex>() as u64).saturating_add(indices.saturating_mul(4))
    }

    /// Fails, naming the largest tessellation that fits, when the mesh at `tessellation` would need more than
    /// [`MAX_MESH_BYTES`].
    pub fn check_budget(self, tessellation: u32) -> Result<(), String> {
        let bytes = Self::mesh_bytes(self.counts(Some(tessellation)));
        if bytes <= MAX_MESH_BYTES {
            return Ok(());
        }
        Err(format!(
            "a {} at tessellation {tessellation} needs {} MiB, more than the {} MiB a mesh may take — use at most \
             {}",
            self.name(),
            bytes >> 20,
            MAX_MESH_BYTES >> 20,
            self.largest_tessellation()
        ))
    }

    /// The largest tessellation whose mesh fits [`MAX_MESH_BYTES`].
    pub fn largest_tessellation(self) -> u32 {
        self.largest_tessellation_within(MAX_MESH_BYTES)
    }

    /// The largest tessellation whose mesh takes at most `bytes` (and [`MAX_MESH_BYTES`]); at least 1.
    pub fn largest_tessellation_within(self, bytes: u64) -> u32 {
        let budget = bytes.min(MAX_MESH_BYTES);
        let fits = |t: u32| Self::mesh_bytes(self.counts(Some(t))) <= budget;
        let (mut lo, mut hi) = (1, MAX_TESSELLATION);
        while lo < hi {
            let mid = (lo + hi).div_ceil(2);
            if fits(mid) { lo = mid } else { hi = mid - 1 }
        }
        lo
    }

    /// The mesh at `tessellation` (the default when `None`), clamped to 1..=[`MAX_TESSELLATION`].
    pub fn mesh(self, tessellation: Option<u32>) -> Mesh {
        let t = tessellation.unwrap_or(self.default_tessellation()).clamp(1, MAX_TESSELLATION);
        match self {
            Self::Sphere => uv_sphere(1.0, t, (t / 2).max(2)),
            Self::Plane => plane(2.0, t),
            Self::Cube => cube(2.0, t),
            Self::Torus => torus(0.7, 0.3, t, (t / 2).max(3)),
            Self::Cylinder => cylinder(1.0, 2.0, t),
        }
    }
}

impl std::str::FromStr for Shape {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        Self::ALL
            .into_iter()
            .find(|shape| shape.name() == s)
            .ok_or_else(|| format!("unknown shape {s:?}; valid: {}", Self::ALL.map(Self::name).join(", ")))
    }
}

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
    let mut mesh = Mesh::default();
    let n = subdivisions.max(1);
    grid(&mut mesh, n, n, |u, v| (Vec3::new((u - 0.5) * size, 0.0, (v - 0.5) * size), Vec3::Y, Vec3::X));
    mesh
}

/// An axis-aligned cube of edge `size` centred at the origin, each face split into `subdivisions`² quads with
/// the face's normal (4 vertices a face at 1).
pub fn cube(size: f32, subdivisions: u32) -> Mesh {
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
    let n = subdivisions.max(1);
    for (normal, t) in faces {
        let b = t.cross(normal);
        grid(&mut mesh, n, n, |u, v| ((normal + t * (2.0 * u - 1.0) + b * (2.0 * v - 1.0)) * h, normal, t));
    }
    mesh
}

/// A torus around +Y: the tube's centre circle has radius `major`, the tube radius `minor`; `segments` around
/// the centre circle, `sides` around the tube.
pub fn torus(major: f32, minor: f32, segments: u32, sides: u32) -> Mesh {
    let mut mesh = Mesh::default();
    grid(&mut mesh, sides.max(3), segments.max(3), |u, v| {
        let (phi, theta) = (2.0 * PI * u, 2.0 * PI * v);
        let normal = Vec3::new(theta.cos() * phi.cos(), theta.sin(), theta.cos() * phi.sin());
        let centre = Vec3::new(phi.cos(), 0.0, phi.sin()) * major;
        (centre + normal * minor, normal, Vec3::new(-phi.sin(), 0.0, phi.cos()))
    });
    mesh
}

/// A cylinder around +Y of `radius` and `height`, centred at the origin, with `segments` around and flat caps.
pub fn cylinder(radius: f32, height: f32, segments: u32) -> Mesh {
    let segments = segments.max(3);
    let mut mesh = Mesh::default();
    let rows = (segments / 4).max(1);
    grid(&mut mesh, rows, segments, |u, v| {
        let phi = 2.0 * PI * u;
        let normal = Vec3::new(phi.cos(), 0.0, phi.sin());
        (normal * radius + Vec3::Y * (v - 0.5) * height, normal, Vec3::new(-phi.sin(), 0.0, phi.cos()))
    });
    for (normal, y) in [(Vec3::Y, 0.5 * height), (Vec3::NEG_Y, -0.5 * height)] {
        let centre = mesh.vertices.len() as u32;
        // v grows along +z, so the bitangent sign is −normal.y.
        let tangent = Vec3::X.extend(-normal.y);
        mesh.vertices.push(Vertex::new(Vec3::Y * y, normal, Vec2::splat(0.5), tangent));
        for j in 0..=segments {
            let phi = 2.0 * PI * j as f32 / segments as f32;
            let (c, s) = (phi.cos(), phi.sin());
            let uv = Vec2::new(0.5 + 0.5 * c, 0.5 + 0.5 * s);
            mesh.vertices.push(Vertex::new(Vec3::new(c * radius, y, s * radius), normal, uv, tangent));
        }
        for j in 0..segments {
            let (a, b) = (centre + 1 + j, centre + 2 + j);
            mesh.indices.extend(if normal.y > 0.0 { [centre, b, a] } else { [centre, a, b] });
        }
    }
    mesh
}

/// A surface of revolution about the y axis (a vase, a bowl): `profile(v)` for v ∈ [0, 1] gives the radius and
/// height of the curve turned, `rows` steps along it and `segments` around. Normals are the profile's, from
/// its slope; the ends are left open.
pub fn lathe(rows: u32, segments: u32, profile: impl Fn(f32) -> (f32, f32)) -> Mesh {
    let mut mesh = Mesh::default();
    let dv = 1e-3;
    grid(&mut mesh, rows.max(1), segments.max(3), |u, v| {
        let phi = 2.0 * PI * u;
        let (radius, y) = profile(v);
        let (before, after) = (profile((v - dv).max(0.0)), profile((v + dv).min(1.0)));
        let (dr, dy) = (after.0 - before.0, after.1 - before.1);
        let out = Vec3::new(phi.cos(), 0.0, phi.sin());
        let normal = (out * dy - Vec3::Y * dr).normalize_or_zero();
        (out * radius + Vec3::Y * y, normal, Vec3::new(-phi.sin(), 0.0, phi.cos()))
    });
    mesh
}

/// Appends a (`cols` + 1) × (`rows` + 1) vertex grid over u, v ∈ [0, 1]: `at(u, v)` gives position, normal and
/// tangent, and ∂P/∂v × ∂P/∂u must point along the normal for the triangles to wind outward.
fn grid(mesh: &mut Mesh, rows: u32, cols: u32, at: impl Fn(f32, f32) -> (Vec3, Vec3, Vec3)) {
    let base = mesh.vertices.len() as u32;
    for i in 0..=rows {
        for j in 0..=cols {
            let (u, v) = (j as f32 / cols as f32, i as f32 / rows as f32);
            let (p, n, t) = at(u, v);
            // ∂P/∂v × ∂P/∂u = n makes the bitangent −(n × t): w = −1.
            mesh.vertices.push(Vertex::new(p, n, Vec2::new(u, v), t.extend(-1.0)));
        }
    }
    let index = |i: u32, j: u32| base + i * (cols + 1) + j;
    for i in 0..rows {
        for j in 0..cols {
            let (a, b, c, d) = (index(i, j), index(i + 1, j), index(i, j + 1), index(i + 1, j + 1));
            mesh.indices.extend([a, b, c, c, b, d]);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn counts_are_what_the_meshes_have_and_budgets_name_the_largest_that_fits() {
        for shape in Shape::ALL {
            for t in [1, 2, 3, 5, 8, 13, 32, 77] {
                let mesh = shape.mesh(Some(t));
                assert_eq!(
                    shape.counts(Some(t)),
                    (mesh.vertices.len() as u64, mesh.indices.len() as u64),
                    "{shape:?} {t}"
                );
            }
            let largest = shape.largest_tessellation();
            assert!(shape.check_budget(largest).is_ok());
            if largest < MAX_TESSELLATION {
                let e = shape.check_budget(largest + 1).unwrap_err();
                assert!(e.contains(&format!("use at most {largest}")), "{e}");
            }
        }
        assert!(Shape::Cube.check_budget(4096).is_err() && Shape::Plane.check_budget(4096).is_err());
        assert!(Shape::Sphere.check_budget(4096).is_ok(), "a 4096-segment sphere is 600 MB");
        // A smaller budget (a device's): the largest that fits it, and the next does not.
        for shape in Shape::ALL {
            for budget in [0u64, 1 << 20, 64 << 20] {
                let t = shape.largest_tessellation_within(budget);
                let bytes = |t| Shape::mesh_bytes(shape.counts(Some(t)));
                assert!(t == 1 || bytes(t) <= budget, "{shape:?} {t} over {budget}");
                assert!(t == MAX_TESSELLATION || bytes(t + 1) > budget, "{shape:?}: {} fits {budget} too", t + 1);
            }
            assert_eq!(shape.largest_tessellation_within(u64::MAX), shape.largest_tessellation());
        }
    }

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
    fn plane_cube_torus_and_cylinder_wind_outward() {
        assert_outward(&plane(4.0, 3));
        assert_eq!(plane(4.0, 3).triangle_count(), 18);
        let c = cube(2.0, 1);
        assert_outward(&c);
        assert_eq!((c.vertices.len(), c.triangle_count()), (24, 12));
        for v in &c.vertices {
            assert!((Vec3::from(v.position).abs().max_element() - 1.0).abs() < 1e-6);
        }
        assert_eq!(cube(1.0, 3).triangle_count(), 6 * 18);
        assert_outward(&cube(1.0, 3));
        let t = torus(1.0, 0.3, 24, 12);
        assert_outward(&t);
        for v in &t.vertices {
            let p = Vec3::from(v.position);
            let ring = Vec3::new(p.x, 0.0, p.z).normalize();
            assert!(((p - ring).length() - 0.3).abs() < 1e-5, "a torus vertex is off the tube");
        }
        assert_outward(&cylinder(0.5, 2.0, 16));
    }

    #[test]
    fn tangents_agree_with_the_ones_computed_from_uvs() {
        for mesh in [plane(1.0, 2), cube(1.0, 2), torus(1.0, 0.4, 96, 48), cylinder(1.0, 1.0, 96)] {
            let mut computed = mesh.clone();
            crate::model::scene::geometry::compute_tangents(&mut computed);
            for (a, b) in mesh.vertices.iter().zip(&computed.vertices) {
                let (ta, tb) = (Vec3::from_slice(&a.tangent[..3]), Vec3::from_slice(&b.tangent[..3]));
                assert!(ta.dot(tb) > 0.99 && a.tangent[3] == b.tangent[3], "{a:?} vs computed {b:?}");
            }
        }
    }

    #[test]
    fn tangents_are_unit_and_perpendicular_to_normals() {
        for mesh in [uv_sphere(1.0, 8, 4), plane(1.0, 2), cube(1.0, 2), torus(1.0, 0.4, 8, 6), cylinder(1.0, 1.0, 8)] {
            for v in &mesh.vertices {
                let (n, t) = (Vec3::from(v.normal), Vec3::from_slice(&v.tangent[..3]));
                assert!((n.length() - 1.0).abs() < 1e-5 && (t.length() - 1.0).abs() < 1e-5);
                assert!(n.dot(t).abs() < 1e-5);
            }
        }
    }
}
