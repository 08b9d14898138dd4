//! Exact ray intersections with the procedural shapes in object space (`scene::primitives` describes them):
//! the analytic surfaces the meshes approximate, with their exact normals, tangents and texture coordinates
//! laid out as the meshes lay theirs. Only front faces count, as the rasteriser culls back faces, but for
//! double-sided surfaces.

use std::f64::consts::PI;

use glam::{DVec2, DVec3};

use super::polynomial;
use crate::model::scene::Shape;

/// The torus's centre-circle and tube radii (`primitives::torus` as `Shape::Torus` builds it).
pub const TORUS_RADII: (f64, f64) = (0.7, 0.3);

/// A hit in object space.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LocalHit {
    /// Ray parameter: the hit is at `origin + t * direction`.
    pub t: f64,
    /// Outward unit normal.
    pub normal: DVec3,
    /// Unit tangent along increasing u (the meshes' tangent convention).
    pub tangent: DVec3,
    /// Texture coordinates as the mesh generator assigns them.
    pub uv: DVec2,
    /// The sign w of the bitangent w (n × t), which runs along increasing v: the meshes' tangent w.
    pub handedness: f64,
}

/// The nearest front-facing hit of `origin + t * direction` with `shape` for t in `[t_min, t_max]` that
/// `accept`s (the caller skips cut-out texels with it).
/// `direction` need not be unit length; `t` is in its units.
pub fn intersect(
    shape: Shape,
    origin: DVec3,
    direction: DVec3,
    range: (f64, f64),
    accept: impl Fn(&LocalHit) -> bool,
) -> Option<LocalHit> {
    intersect_both_sides(shape, origin, direction, range, |h| h.normal.dot(direction) < 0.0 && accept(h))
}

/// [`intersect`] with back faces too (a double-sided surface): the hit's normal is still the outward one.
pub fn intersect_both_sides(
    shape: Shape,
    origin: DVec3,
    direction: DVec3,
    (t_min, t_max): (f64, f64),
    accept: impl Fn(&LocalHit) -> bool,
) -> Option<LocalHit> {
    let mut candidates = match shape {
        Shape::Sphere => sphere(origin, direction),
        Shape::Plane => plane(origin, direction),
        Shape::Cube => cube(origin, direction),
        Shape::Cylinder => cylinder(origin, direction),
        Shape::Torus => torus(origin, direction),
    };
    candidates.retain(|h| h.t >= t_min && h.t <= t_max && accept(h));
    candidates.into_iter().min_by(|a, b| a.t.total_cmp(&b.t))
}

/// Roots of `a t² + 2 b t + c` without cancellation.
fn quadratic(a: f64, b: f64, c: f64) -> Vec<f64> {
    let disc = b * b - a * c;
    if disc < 0.0 || a == 0.0 {
        return Vec::new();
    }
    let q = -(b + b.signum() * disc.sqrt());
    if q == 0.0 {
        return vec![0.0];
    }
    vec![q / a, c / q]
}

fn longitude(p: DVec3) -> f64 {
    let phi = p.z.atan2(p.x);
    if phi < 0.0 { phi + 2.0 * PI } else { phi }
}

fn around_y_tangent(phi: f64) -> DVec3 {
    DVec3::new(-phi.sin(), 0.0, phi.cos())
}

fn sphere(o: DVec3, d: DVec3) -> Vec<LocalHit> {
    quadratic(d.length_squared(), o.dot(d), o.length_squared() - 1.0)
        .into_iter()
        .map(|t| {
            let n = (o + t * d).normalize();
            let phi = longitude(n);
            let theta = n.y.clamp(-1.0, 1.0).acos();
            let uv = DVec2::new(phi / (2.0 * PI), theta / PI);
            LocalHit { t, normal: n, tangent: around_y_tangent(phi), uv, handedness: 1.0 }
        })
        .collect()
}

fn plane(o: DVec3, d: DVec3) -> Vec<LocalHit> {
    if d.y == 0.0 {
        return Vec::new();
    }
    let t = -o.y / d.y;
    let p = o + t * d;
    if p.x.abs() > 1.0 || p.z.abs() > 1.0 {
        return Vec::new();
    }
    let uv = DVec2::new(0.5 * p.x + 0.5, 0.5 * p.z + 0.5);
    vec![LocalHit { t, normal: DVec3::Y, tangent: DVec3::X, uv, handedness: -1.0 }]
}

/// The cube's faces as `primitives::cube` lays them out: (normal, tangent); the bitangent is tangent × normal.
const CUBE_FACES: [(DVec3, DVec3); 6] = [
    (DVec3::X, DVec3::NEG_Z),
    (DVec3::NEG_X, DVec3::Z),
    (DVec3::Y, DVec3::X),
    (DVec3::NEG_Y, DVec3::X),
    (DVec3::Z, DVec3::X),
    (DVec3::NEG_Z, DVec3::NEG_X),
];

fn cube(o: DVec3, d: DVec3) -> Vec<LocalHit> {
    let mut hits = Vec::new();
    for (n, tangent) in CUBE_FACES {
        let (dn, on) = (d.dot(n), o.dot(n));
        if dn == 0.0 {
            continue;
        }
        let t = (1.0 - on) / dn;
        let p = o + t * d;
        let b = tangent.cross(n);
        let (u, v) = (p.dot(tangent), p.dot(b));
        if u.abs() <= 1.0 && v.abs() <= 1.0 {
            hits.push(LocalHit {
                t,
                normal: n,
                tangent,
                uv: DVec2::new(0.5 * u + 0.5, 0.5 * v + 0.5),
                handedness: -1.0,
            });
        }
    }
    hits
}

fn cylinder(o: DVec3, d: DVec3) -> Vec<LocalHit> {
    let mut hits = Vec::new();
    for t in quadratic(d.x * d.x + d.z * d.z, o.x * d.x + o.z * d.z, o.x * o.x + o.z * o.z - 1.0) {
        let p = o + t * d;
        if p.y.abs() <= 1.0 {
            let n = DVec3::new(p.x, 0.0, p.z).normalize();
            let phi = longitude(n);
            let uv = DVec2::new(phi / (2.0 * PI), 0.5 * p.y + 0.5);
            hits.push(LocalHit { t, normal: n, tangent: around_y_tangent(phi), uv, handedness: -1.0 });
        }
    }
    if d.y != 0.0 {
        for y in [1.0, -1.0] {
            let t = (y - o.y) / d.y;
            let p = o + t * d;
            if p.x * p.x + p.z * p.z <= 1.0 {
                let uv = DVec2::new(0.5 + 0.5 * p.x, 0.5 + 0.5 * p.z);
                hits.push(LocalHit { t, normal: DVec3::new(0.0, y, 0.0), tangent: DVec3::X, uv, handedness: -y });
            }
        }
    }
    hits
}

/// The torus (|p|² + R² − r²)² = 4R²(x² + z²) as a quartic in the distance along the unit direction, measured
/// from the ray's closest approach to the centre so the coefficients stay well scaled.
fn torus(o: DVec3, d: DVec3) -> Vec<LocalHit> {
    let (big, small) = TORUS_RADII;
    let len = d.length();
    if len == 0.0 {
        return Vec::new();
    }
    let u = d / len;
    let shift = -o.dot(u);
    let q = o + shift * u;
    let bound = big + small;
    let reach = bound * bound - q.length_squared();
    if reach < 0.0 {
        return Vec::new();
    }
    let reach = reach.sqrt() * (1.0 + 1e-9) + 1e-12;
    // p(s) = q + s u with q ⊥ u: |p|² = s² + |q|², x² + z² = a s² + 2 b s + c.
    let k = q.length_squared() + big * big - small * small;
    let (a, b, c) = (u.x * u.x + u.z * u.z, q.x * u.x + q.z * u.z, q.x * q.x + q.z * q.z);
    let r2 = 4.0 * big * big;
    // (s² + k)² − r2 (a s² + 2 b s + c)
    let coefficients = [k * k - r2 * c, -2.0 * r2 * b, 2.0 * k - r2 * a, 0.0, 1.0];
    polynomial::roots_in(&coefficients, -reach, reach)
        .into_iter()
        .map(|s| {
            let p = q + s * u;
            let ring = DVec3::new(p.x, 0.0, p.z).normalize_or(DVec3::X);
            let n = (p - big * ring).normalize();
            let phi = longitude(ring);
            let theta = n.y.atan2(n.dot(ring));
            let theta = if theta < 0.0 { theta + 2.0 * PI } else { theta };
            let uv = DVec2::new(phi / (2.0 * PI), theta / (2.0 * PI));
            LocalHit { t: (s + shift) / len, normal: n, tangent: around_y_tangent(phi), uv, handedness: -1.0 }
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn each_surfaces_handedness_is_its_meshs_tangent_w() {
        for shape in Shape::ALL {
            let mesh = shape.mesh(Some(12));
            let mut checked = 0;
            for v in &mesh.vertices {
                let (p, n) = (DVec3::from(v.position.map(f64::from)), DVec3::from(v.normal.map(f64::from)));
                // From just outside the vertex, inwards: the analytic surface at (nearly) the same point.
                let Some(hit) = intersect(shape, p + n * 1e-3, -n, (0.0, 1e-2), |_| true) else { continue };
                assert_eq!(hit.handedness, f64::from(v.tangent[3]), "{shape:?} at {p}");
                checked += 1;
            }
            assert!(checked > 20, "{shape:?}: {checked}");
        }
    }

    fn close(a: DVec3, b: DVec3) -> bool {
        (a - b).length() < 1e-12
    }

    #[test]
    fn known_rays_hit_known_points_and_normals() {
        let down = |x: f64, z: f64| (DVec3::new(x, 5.0, z), DVec3::NEG_Y);
        let cases = [
            (Shape::Sphere, (DVec3::new(0.0, 0.0, 5.0), DVec3::NEG_Z), 4.0, DVec3::Z),
            (Shape::Sphere, down(0.6, 0.0), 5.0 - 0.8, DVec3::new(0.6, 0.8, 0.0)),
            (Shape::Plane, down(0.3, -0.4), 5.0, DVec3::Y),
            (Shape::Cube, (DVec3::new(3.0, 0.2, 0.1), DVec3::NEG_X), 2.0, DVec3::X),
            (Shape::Cube, down(0.9, 0.9), 4.0, DVec3::Y),
            (Shape::Cylinder, (DVec3::new(0.0, 0.5, -4.0), DVec3::Z), 3.0, DVec3::NEG_Z),
            (Shape::Cylinder, down(0.5, 0.5), 4.0, DVec3::Y),
            (Shape::Torus, (DVec3::new(3.0, 0.0, 0.0), DVec3::NEG_X), 2.0, DVec3::X),
            (Shape::Torus, down(0.7, 0.0), 4.7, DVec3::Y),
            (Shape::Torus, down(0.0, -0.9), 5.0 - (0.09f64 - 0.04).sqrt(), DVec3::new(0.0, 0.05f64.sqrt(), -0.2) / 0.3),
        ];
        for (shape, (o, d), t, n) in cases {
            let hit =
                intersect(shape, o, d, (0.0, 100.0), |_| true).unwrap_or_else(|| panic!("{shape:?} from {o} misses"));
            assert!((hit.t - t).abs() < 1e-12, "{shape:?} from {o}: t = {} (expected {t})", hit.t);
            assert!(close(hit.normal, n), "{shape:?} from {o}: normal {} (expected {n})", hit.normal);
        }
    }

    #[test]
    fn rays_through_the_hole_and_back_faces_miss() {
        assert!(intersect(Shape::Torus, DVec3::new(0.0, 5.0, 0.0), DVec3::NEG_Y, (0.0, 100.0), |_| true).is_none());
        assert!(
            intersect(Shape::Plane, DVec3::new(0.0, -5.0, 0.0), DVec3::Y, (0.0, 100.0), |_| true).is_none(),
            "back face"
        );
        assert!(intersect(Shape::Sphere, DVec3::ZERO, DVec3::X, (0.0, 100.0), |_| true).is_none(), "inside a sphere");
        assert!(
            intersect(Shape::Sphere, DVec3::new(0.0, 0.0, 5.0), DVec3::NEG_Z, (0.0, 3.9), |_| true).is_none(),
            "beyond far"
        );
        assert!(intersect(Shape::Cube, DVec3::new(3.0, 1.5, 0.0), DVec3::NEG_X, (0.0, 100.0), |_| true).is_none());
    }

    #[test]
    fn torus_hits_lie_on_the_surface_to_rounding_even_at_grazing_angles() {
        let (big, small) = TORUS_RADII;
        let mut hits = 0;
        for i in 0..2000 {
            let a = i as f64 * 0.7368;
            let o = DVec3::new(4.0 * a.cos(), 0.31 * (a * 3.1).sin(), 4.0 * a.sin());
            let target = DVec3::new(0.9 * (a * 1.7).cos(), 0.29 * (a * 2.3).cos(), 0.9 * (a * 1.3).sin());
            if let Some(h) = intersect(Shape::Torus, o, (target - o) * 0.37, (0.0, 1e9), |_| true) {
                let p = o + h.t * (target - o) * 0.37;
                let ring = DVec3::new(p.x, 0.0, p.z).normalize();
                assert!(((p - big * ring).length() - small).abs() < 1e-12, "off the surface at {p}");
                hits += 1;
            }
        }
        assert!(hits > 500, "{hits} hits");
    }

    #[test]
    fn uvs_and_tangents_follow_the_mesh_layout() {
        let mesh = Shape::Torus.mesh(Some(64));
        for v in mesh.vertices.iter().step_by(37) {
            let p = DVec3::from(v.position.map(f64::from));
            let n = DVec3::from(v.normal.map(f64::from));
            let Some(hit) = intersect(Shape::Torus, p + n * 0.01, -n, (0.0, 10.0), |_| true) else { continue };
            let uv = DVec2::new(v.uv[0].into(), v.uv[1].into());
            let wrapped = (hit.uv - uv).abs().fract();
            let off = wrapped.min(DVec2::ONE - wrapped);
            assert!(off.max_element() < 1e-5, "uv {} vs mesh {uv}", hit.uv);
            let t = DVec3::from([v.tangent[0], v.tangent[1], v.tangent[2]].map(f64::from));
            assert!(hit.tangent.dot(t) > 0.999);
        }
        let sphere = intersect(Shape::Sphere, DVec3::new(0.0, 0.0, 5.0), DVec3::NEG_Z, (0.0, 10.0), |_| true).unwrap();
        assert!((sphere.uv - DVec2::new(0.25, 0.5)).length() < 1e-12);
    }
}
