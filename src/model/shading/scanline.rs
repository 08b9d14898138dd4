//! The lecture's interpolation across a triangle, on the CPU: the scanline formulas C_A = α C3 + (1 − α) C2
//! along one edge, C_B = β C1 + (1 − β) C2 along another, C = φ C_A + (1 − φ) C_B across the span, and the two
//! ways a GPU interpolates — linearly in screen space (`--interp-space screen`) and perspective-correctly (the
//! default). Tests hold the GPU's screen-space varyings to the scanline formulas through these functions.

use glam::{DVec2, DVec3};

/// A triangle on the screen: pixel positions and the clip-space w of each vertex.
#[derive(Debug, Clone, Copy)]
pub struct ScreenTriangle {
    /// Vertex positions in pixels.
    pub points: [DVec2; 3],
    /// Clip w of each vertex (its view depth for a perspective camera).
    pub w: [f64; 3],
}

impl ScreenTriangle {
    /// Screen-space barycentric coordinates of `p` (edge functions), or `None` for a degenerate triangle.
    pub fn barycentric(&self, p: DVec2) -> Option<DVec3> {
        let [a, b, c] = self.points;
        let area = (b - a).perp_dot(c - a);
        if area.abs() < 1e-12 {
            return None;
        }
        let l1 = (c - b).perp_dot(p - b) / area;
        let l2 = (a - c).perp_dot(p - c) / area;
        Some(DVec3::new(l1, l2, 1.0 - l1 - l2))
    }

    /// Whether `p` lies inside or on the triangle.
    pub fn contains(&self, p: DVec2) -> bool {
        self.barycentric(p).is_some_and(|l| l.min_element() >= -1e-12)
    }

    /// A value interpolated linearly in screen space at `p` (GLSL `noperspective`).
    pub fn screen(&self, values: [DVec3; 3], p: DVec2) -> Option<DVec3> {
        let l = self.barycentric(p)?;
        Some(values[0] * l.x + values[1] * l.y + values[2] * l.z)
    }

    /// A value interpolated perspective-correctly at `p`: linear on the triangle in 3-D, through 1 / w.
    pub fn perspective(&self, values: [DVec3; 3], p: DVec2) -> Option<DVec3> {
        let l = self.barycentric(p)?;
        let q = DVec3::new(l.x / self.w[0], l.y / self.w[1], l.z / self.w[2]);
        let sum = q.x + q.y + q.z;
        Some((values[0] * q.x + values[1] * q.y + values[2] * q.z) / sum)
    }

    /// The lecture's scanline interpolation at `p`: along the horizontal line through `p`, the value where it
    /// crosses each of the two edges it meets (α and β: the fraction of each edge's height), then φ across the
    /// span between them. `None` outside the triangle or on a horizontal line that meets it in one point.
    pub fn scanline(&self, values: [DVec3; 3], p: DVec2) -> Option<DVec3> {
        if !self.contains(p) {
            return None;
        }
        // Each edge the line y = p.y crosses gives (x, value) by the edge's α.
        let mut crossings = [(0.0, DVec3::ZERO); 2];
        let mut found = 0;
        for (i, j) in [(1, 2), (1, 0), (0, 2)] {
            let (a, b) = (self.points[i], self.points[j]);
            let (lo, hi) = (a.y.min(b.y), a.y.max(b.y));
            if a.y == b.y || p.y < lo || p.y > hi || found == 2 {
                continue;
            }
            let alpha = (p.y - a.y) / (b.y - a.y);
            let x = a.x + alpha * (b.x - a.x);
            let value = values[j] * alpha + values[i] * (1.0 - alpha);
            // A line through a vertex meets two edges there: keep one crossing per point.
            if found == 1 && (x - crossings[0].0).abs() < 1e-12 && (alpha == 0.0 || alpha == 1.0) {
                continue;
            }
            crossings[found] = (x, value);
            found += 1;
        }
        if found < 2 {
            return None;
        }
        let [(xa, ca), (xb, cb)] = crossings;
        if (xa - xb).abs() < 1e-12 {
            return Some(ca);
        }
        let phi = (p.x - xb) / (xa - xb);
        Some(ca * phi + cb * (1.0 - phi))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn pseudo_random(seed: u64) -> impl FnMut() -> f64 {
        let mut state = seed;
        move || {
            state = state.wrapping_mul(6_364_136_223_846_793_005).wrapping_add(1_442_695_040_888_963_407);
            (state >> 11) as f64 / (1u64 << 53) as f64
        }
    }

    #[test]
    fn the_scanline_formulas_are_screen_space_interpolation() {
        let mut unit = pseudo_random(7);
        let mut checked = 0;
        for _ in 0..500 {
            let mut point = || DVec2::new(unit() * 200.0, unit() * 150.0);
            let tri = ScreenTriangle { points: [point(), point(), point()], w: [1.0; 3] };
            let values = [DVec3::new(1.0, 0.0, 0.2), DVec3::new(0.0, 1.0, 0.5), DVec3::new(0.3, 0.2, 1.0)];
            for _ in 0..40 {
                let p = DVec2::new(unit() * 200.0, unit() * 150.0);
                let Some(s) = tri.scanline(values, p) else { continue };
                let b = tri.screen(values, p).expect("inside");
                assert!((s - b).abs().max_element() < 1e-7, "{tri:?} at {p}: scanline {s}, barycentric {b}");
                checked += 1;
            }
        }
        assert!(checked > 1000, "only {checked} points inside");
    }

    #[test]
    fn perspective_interpolation_differs_from_screen_space_when_depths_differ() {
        let tri = ScreenTriangle { points: [DVec2::ZERO, DVec2::new(100.0, 0.0), DVec2::new(0.0, 100.0)], w: [1.0; 3] };
        let values = [DVec3::ZERO, DVec3::X, DVec3::Y];
        let p = DVec2::new(30.0, 30.0);
        assert_eq!(tri.perspective(values, p), tri.screen(values, p), "equal depths: the same");
        let deep = ScreenTriangle { w: [1.0, 10.0, 1.0], ..tri };
        let (persp, screen) = (deep.perspective(values, p).unwrap(), deep.screen(values, p).unwrap());
        assert!((screen.x - 0.3).abs() < 1e-12 && persp.x < 0.1, "the far vertex weighs less: {persp}");
    }

    #[test]
    fn points_outside_and_degenerate_triangles_have_no_value() {
        let tri = ScreenTriangle { points: [DVec2::ZERO, DVec2::new(10.0, 0.0), DVec2::new(0.0, 10.0)], w: [1.0; 3] };
        assert!(tri.scanline([DVec3::ONE; 3], DVec2::new(8.0, 8.0)).is_none());
        let flat = ScreenTriangle { points: [DVec2::ZERO, DVec2::X, DVec2::new(2.0, 0.0)], w: [1.0; 3] };
        assert!(flat.screen([DVec3::ONE; 3], DVec2::new(1.0, 0.0)).is_none());
    }
}
