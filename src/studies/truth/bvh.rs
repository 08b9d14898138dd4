//! Ray casting of triangle meshes in f64: a bounding-volume hierarchy split at the median of the longest axis
//! of the triangles' centroids, and the Möller-Trumbore test. Hits carry barycentric coordinates, so normals,
//! tangents and UVs are interpolated exactly where the ray meets the triangle.

use glam::DVec3;

use crate::model::scene::Mesh;

/// A bounding-volume hierarchy over boxes: split at the median of the longest axis of the boxes' centres, walked
/// nearest box first. The meshes' triangles and the reference's objects are each held in one.
pub struct BoxTree {
    nodes: Vec<Node>,
    order: Vec<u32>,
}

/// The triangles of one mesh in f64 with their hierarchy; a triangle that repeats an earlier one corner for corner
/// is left out (it could only tie with it: a file of one triangle repeated is cast as one).
pub struct MeshBvh {
    corners: Vec<[DVec3; 3]>,
    /// Each kept triangle's index in the mesh.
    triangles: Vec<u32>,
    tree: BoxTree,
}

/// A triangle hit.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TriangleHit {
    /// Ray parameter.
    pub t: f64,
    /// Triangle index in the mesh.
    pub triangle: usize,
    /// Weights of the triangle's three vertices.
    pub weights: DVec3,
}

struct Node {
    min: DVec3,
    max: DVec3,
    /// Leaf: first index into `order`; inner: index of the first child (the second follows it).
    start: u32,
    /// Leaf: item count; inner: 0.
    count: u32,
}

const LEAF_SIZE: usize = 4;

impl BoxTree {
    /// The hierarchy of `boxes`, each `[min, max]`; an item is its index there.
    pub fn new(boxes: &[[DVec3; 2]]) -> Self {
        let centre = |i: u32| (boxes[i as usize][0] + boxes[i as usize][1]) * 0.5;
        let mut order: Vec<u32> = (0..boxes.len() as u32).collect();
        let mut nodes = Vec::with_capacity(2 * boxes.len() / LEAF_SIZE + 1);
        nodes.push(Node { min: DVec3::ZERO, max: DVec3::ZERO, start: 0, count: 0 });
        let mut stack = vec![(0usize, 0usize, order.len())];
        while let Some((node, lo, hi)) = stack.pop() {
            let (mut min, mut max) = (DVec3::INFINITY, DVec3::NEG_INFINITY);
            let (mut cmin, mut cmax) = (DVec3::INFINITY, DVec3::NEG_INFINITY);
            for &i in &order[lo..hi] {
                let [a, b] = boxes[i as usize];
                min = min.min(a);
                max = max.max(b);
                cmin = cmin.min(centre(i));
                cmax = cmax.max(centre(i));
            }
            let extent = cmax - cmin;
            if hi - lo <= LEAF_SIZE || extent.max_element().is_nan() || extent.max_element() <= 0.0 {
                nodes[node] = Node { min, max, start: lo as u32, count: (hi - lo) as u32 };
                continue;
            }
            let axis = if extent.x >= extent.y && extent.x >= extent.z {
                0
            } else if extent.y >= extent.z {
                1
            } else {
                2
            };
            let mid = lo + (hi - lo) / 2;
            order[lo..hi].select_nth_unstable_by(mid - lo, |&a, &b| centre(a)[axis].total_cmp(&centre(b)[axis]));
            let first = nodes.len();
            nodes.push(Node { min: DVec3::ZERO, max: DVec3::ZERO, start: 0, count: 0 });
            nodes.push(Node { min: DVec3::ZERO, max: DVec3::ZERO, start: 0, count: 0 });
            nodes[node] = Node { min, max, start: first as u32, count: 0 };
            stack.push((first, lo, mid));
            stack.push((first + 1, mid, hi));
        }
        Self { nodes, order }
    }

    /// The nearest hit of `origin + t · direction` for t in `[t_min, t_max]`: `test(item, far)` is asked, nearest
    /// box first, for each item whose box the ray meets before the nearest hit so far, and returns its hit nearer
    /// than `far` (t and what the caller keeps) or `None`.
    pub fn nearest<H>(
        &self,
        origin: DVec3,
        direction: DVec3,
        (t_min, t_max): (f64, f64),
        mut test: impl FnMut(usize, f64) -> Option<(f64, H)>,
    ) -> Option<(f64, H)> {
        if self.order.is_empty() {
            return None;
        }
        let inverse = direction.recip();
        let mut best: Option<(f64, H)> = None;
        let entry = slab(self.nodes[0].min, self.nodes[0].max, origin, inverse, t_min, t_max)?;
        let mut stack = vec![(0usize, entry)];
        while let Some((i, entry)) = stack.pop() {
            let far = best.as_ref().map_or(t_max, |b| b.0);
            if entry > far {
                continue;
            }
            let node = &self.nodes[i];
            if node.count == 0 {
                let first = node.start as usize;
                let enter = |k: usize| slab(self.nodes[k].min, self.nodes[k].max, origin, inverse, t_min, far);
                match (enter(first), enter(first + 1)) {
                    (Some(a), Some(b)) if a <= b => stack.extend([(first + 1, b), (first, a)]),
                    (Some(a), Some(b)) => stack.extend([(first, a), (first + 1, b)]),
                    (Some(a), None) => stack.push((first, a)),
                    (None, Some(b)) => stack.push((first + 1, b)),
                    (None, None) => {}
                }
                continue;
            }
            for &item in &self.order[node.start as usize..(node.start + node.count) as usize] {
                let far = best.as_ref().map_or(t_max, |b| b.0);
                if let Some(hit) = test(item as usize, far) {
                    best = Some(hit);
                }
            }
        }
        best
    }
}

impl MeshBvh {
    /// Builds the hierarchy of `mesh`'s triangles (object space).
    pub fn new(mesh: &Mesh) -> Self {
        let mut seen = std::collections::HashSet::new();
        let (mut corners, mut triangles) = (Vec::new(), Vec::new());
        for t in 0..mesh.triangle_count() {
            let positions = mesh.triangle(t).map(|v| v.position);
            if seen.insert(positions.map(|p| p.map(f32::to_bits))) {
                corners.push(positions.map(|p| DVec3::from(p.map(f64::from))));
                triangles.push(t as u32);
            }
        }
        let boxes: Vec<[DVec3; 2]> = corners.iter().map(|[a, b, c]| [a.min(*b).min(*c), a.max(*b).max(*c)]).collect();
        Self { tree: BoxTree::new(&boxes), corners, triangles }
    }

    /// The nearest hit of `origin + t · direction` for t in `[t_min, t_max]` that `accept`s, given the
    /// triangle's geometric normal (P2 − P1) × (P3 − P1) and the hit (the caller culls back faces with the first
    /// and cut-out texels with the second).
    pub fn intersect(
        &self,
        origin: DVec3,
        direction: DVec3,
        t_min: f64,
        t_max: f64,
        accept: impl Fn(DVec3, &TriangleHit) -> bool,
    ) -> Option<TriangleHit> {
        let test = |item: usize, far: f64| {
            let [a, b, c] = self.corners[item];
            let (hit_t, weights) = triangle(origin, direction, a, b, c, t_min, far)?;
            let hit = TriangleHit { t: hit_t, triangle: self.triangles[item] as usize, weights };
            accept((b - a).cross(c - a), &hit).then_some((hit_t, hit))
        };
        self.tree.nearest(origin, direction, (t_min, t_max), test).map(|(_, hit)| hit)
    }
}

/// Where the ray enters the box within `[t_min, t_max]`, if it meets it there.
fn slab(min: DVec3, max: DVec3, origin: DVec3, inverse: DVec3, t_min: f64, t_max: f64) -> Option<f64> {
    let (mut lo, mut hi) = (t_min, t_max);
    for axis in 0..3 {
        if inverse[axis].is_infinite() {
            // Parallel to this slab: inside it for every t or for none.
            if origin[axis] < min[axis] || origin[axis] > max[axis] {
                return None;
            }
            continue;
        }
        let (a, b) = ((min[axis] - origin[axis]) * inverse[axis], (max[axis] - origin[axis]) * inverse[axis]);
        let (a, b) = if a <= b { (a, b) } else { (b, a) };
        lo = lo.max(a);
        hi = hi.min(b);
        if lo > hi * (1.0 + 4.0 * f64::EPSILON) {
            return None;
        }
    }
    Some(lo)
}

/// Möller-Trumbore: the parameter and the vertex weights, edges included.
fn triangle(o: DVec3, d: DVec3, a: DVec3, b: DVec3, c: DVec3, t_min: f64, t_max: f64) -> Option<(f64, DVec3)> {
    let (e1, e2) = (b - a, c - a);
    let p = d.cross(e2);
    let det = e1.dot(p);
    if det == 0.0 || !det.is_finite() {
        return None;
    }
    let s = o - a;
    let u = s.dot(p) / det;
    if !(0.0..=1.0).contains(&u) {
        return None;
    }
    let q = s.cross(e1);
    let v = d.dot(q) / det;
    if v < 0.0 || u + v > 1.0 {
        return None;
    }
    let t = e2.dot(q) / det;
    (t >= t_min && t <= t_max).then(|| (t, DVec3::new(1.0 - u - v, u, v)))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::scene::Shape;

    #[test]
    fn agrees_with_testing_every_triangle() {
        let mesh = Shape::Torus.mesh(Some(24));
        let bvh = MeshBvh::new(&mesh);
        let mut hits = 0;
        for i in 0..400 {
            let a = f64::from(i) * 0.173;
            let o = DVec3::new(3.0 * a.cos(), 1.5 * (a * 0.7).sin(), 3.0 * a.sin());
            let d = DVec3::new(0.5 * (a * 2.1).cos(), 0.2 * (a * 1.9).sin(), 0.5 * (a * 1.3).sin()) - o;
            let brute = (0..mesh.triangle_count())
                .filter_map(|t| {
                    let [p, q, r] = bvh.corners[t];
                    triangle(o, d, p, q, r, 0.0, 1e9).map(|(hit, _)| hit)
                })
                .min_by(f64::total_cmp);
            // Compared by distance: a ray through a shared edge hits two triangles at the same t.
            let fast = bvh.intersect(o, d, 0.0, 1e9, |_, _| true);
            assert_eq!(brute, fast.map(|f| f.t), "ray {i}");
            hits += usize::from(fast.is_some());
        }
        assert!(hits > 100);
    }

    #[test]
    fn weights_reproduce_the_hit_point() {
        let mesh = Shape::Sphere.mesh(Some(16));
        let bvh = MeshBvh::new(&mesh);
        let (o, d) = (DVec3::new(0.1, 0.2, 5.0), DVec3::new(0.0, 0.0, -1.0));
        let hit = bvh.intersect(o, d, 0.0, 100.0, |n, _| n.dot(d) < 0.0).expect("hits the sphere");
        let [a, b, c] = bvh.corners[hit.triangle];
        let p = a * hit.weights.x + b * hit.weights.y + c * hit.weights.z;
        assert!((p - (o + hit.t * d)).length() < 1e-12);
        assert!(p.z > 0.9, "the front face, not the back");
    }
}
