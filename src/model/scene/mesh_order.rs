//! Triangle and vertex order for the post-transform vertex cache.
//!
//! A GPU (and lavapipe's draw module) shades each vertex once per stay in a small cache of recently transformed
//! vertices, so the order of the triangles decides how often a shared vertex is shaded again. Lavapipe's cache
//! is direct-mapped on the vertex index (256 entries, emptied every segment of the draw): on a grid whose rows
//! are 513 vertices apart (a sphere at 512 segments) the vertex below always evicts the vertex beside it, and
//! every triangle shaded all three of its vertices (783,360 vertex invocations for 131,841 vertices). Reordering
//! the triangles for locality (Tipsify: Sander, Nehab & Barczak 2007, *Fast triangle reordering for vertex
//! locality and reduced overdraw*) and then numbering the vertices in the order the triangles first use them
//! makes nearby triangles use nearby indices, which suits a FIFO cache and a direct-mapped one alike.
//!
//! Only the order changes: the same triangles with the same corners in the same winding.

use super::mesh::Mesh;

/// The cache size the triangle order is tuned for: smaller than any cache it runs on (a FIFO of this size
/// keeps a fan's vertices), large enough to keep the previous row of a strip.
const CACHE_SIZE: u32 = 32;

/// `mesh` with its triangles reordered for vertex locality and its vertices renumbered in first-use order
/// (vertices no triangle uses keep their relative order after the used ones). Both are permuted in place: a
/// model of millions of triangles is not held twice.
pub fn optimize_vertex_order(mut mesh: Mesh) -> Mesh {
    let start = std::time::Instant::now();
    let order = tipsify(&mesh.indices, mesh.vertices.len(), CACHE_SIZE);
    let mut new_index = vec![u32::MAX; mesh.vertices.len()];
    let mut next = 0u32;
    for &t in &order {
        for &v in &mesh.indices[3 * t as usize..3 * t as usize + 3] {
            let slot = &mut new_index[v as usize];
            if *slot == u32::MAX {
                *slot = next;
                next += 1;
            }
        }
    }
    for slot in new_index.iter_mut().filter(|s| **s == u32::MAX) {
        *slot = next;
        next += 1;
    }
    for i in &mut mesh.indices {
        *i = new_index[*i as usize];
    }
    // Triangle t moves to the place it has in the order.
    let mut place = vec![0u32; order.len()];
    for (p, &t) in order.iter().enumerate() {
        place[t as usize] = p as u32;
    }
    drop(order);
    scatter(&mut place, |a, b| {
        for k in 0..3 {
            mesh.indices.swap(3 * a + k, 3 * b + k);
        }
    });
    scatter(&mut new_index, |a, b| mesh.vertices.swap(a, b));
    log::debug!(
        "{} triangles ordered for the vertex cache in {:.2} s",
        mesh.triangle_count(),
        start.elapsed().as_secs_f64()
    );
    mesh
}

/// Moves element i to `destination[i]` for every i, in place, by following the permutation's cycles with
/// `swap`; `destination` is used up (it ends as the identity).
pub(super) fn scatter(destination: &mut [u32], mut swap: impl FnMut(usize, usize)) {
    for i in 0..destination.len() {
        while destination[i] as usize != i {
            let j = destination[i] as usize;
            swap(i, j);
            destination.swap(i, j);
        }
    }
}

/// Tipsify's triangle order for a FIFO cache of `cache` vertices: fan out around one vertex at a time, next
/// choosing the candidate still in the cache that stays there longest with its remaining triangles, else the
/// most recently used vertex with triangles left, else the next such vertex in input order.
fn tipsify(indices: &[u32], vertex_count: usize, cache: u32) -> Vec<u32> {
    let triangles = indices.len() / 3;
    // Triangles around each vertex (compressed rows).
    let mut live = vec![0u32; vertex_count];
    for &v in indices {
        live[v as usize] += 1;
    }
    let mut start = vec![0usize; vertex_count + 1];
    for v in 0..vertex_count {
        start[v + 1] = start[v] + live[v] as usize;
    }
    let mut fill = start.clone();
    let mut around = vec![0u32; indices.len()];
    for (i, &v) in indices.iter().enumerate() {
        around[fill[v as usize]] = (i / 3) as u32;
        fill[v as usize] += 1;
    }

    let mut order = Vec::with_capacity(triangles);
    let mut emitted = vec![false; triangles];
    let mut cached_at = vec![0u32; vertex_count];
    let mut time = cache + 1;
    let mut dead_ends: Vec<u32> = Vec::new();
    let mut candidates: Vec<u32> = Vec::new();
    let mut cursor = 0usize;
    let mut fan = (0..vertex_count).find(|&v| live[v] > 0);
    while let Some(f) = fan {
        candidates.clear();
        for &t in &around[start[f]..start[f + 1]] {
            if std::mem::replace(&mut emitted[t as usize], true) {
                continue;
            }
            for &v in &indices[3 * t as usize..3 * t as usize + 3] {
                dead_ends.push(v);
                candidates.push(v);
                live[v as usize] -= 1;
                if time - cached_at[v as usize] > cache {
                    cached_at[v as usize] = time;
                    time += 1;
                }
            }
            order.push(t);
        }
        // The candidate that will still be cached after its remaining triangles are emitted, oldest first.
        let mut best: Option<(u32, u32)> = None;
        for &v in &candidates {
            let (age, left) = (time - cached_at[v as usize], live[v as usize]);
            if left == 0 {
                continue;
            }
            let priority = if age + 2 * left <= cache { age } else { 0 };
            if best.is_none_or(|(_, p)| priority > p) {
                best = Some((v, priority));
            }
        }
        fan = best.map(|(v, _)| v as usize).or_else(|| {
            while let Some(d) = dead_ends.pop() {
                if live[d as usize] > 0 {
                    return Some(d as usize);
                }
            }
            while cursor < vertex_count && live[cursor] == 0 {
                cursor += 1;
            }
            (cursor < vertex_count).then_some(cursor)
        });
    }
    order
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::scene::primitives;

    /// Vertex shader runs of lavapipe's draw module: a 256-entry cache indexed by `index % 256`, emptied every
    /// `segment` indices.
    fn direct_mapped_misses(indices: &[u32], segment: usize) -> usize {
        indices
            .chunks(segment)
            .map(|chunk| {
                let mut slots = [u32::MAX; 256];
                chunk.iter().filter(|&&i| std::mem::replace(&mut slots[i as usize % 256], i) != i).count()
            })
            .sum()
    }

    fn corners(mesh: &Mesh) -> Vec<[[u32; 3]; 3]> {
        let mut all: Vec<_> =
            (0..mesh.triangle_count()).map(|t| mesh.triangle(t).map(|v| v.position.map(f32::to_bits))).collect();
        all.sort();
        all
    }

    #[test]
    fn the_same_triangles_in_the_same_winding() {
        for mesh in [primitives::uv_sphere(1.0, 24, 12), primitives::torus(0.7, 0.3, 16, 8), primitives::cube(2.0, 3)] {
            let optimized = optimize_vertex_order(mesh.clone());
            assert_eq!(optimized.vertices.len(), mesh.vertices.len());
            assert_eq!(optimized.indices.len(), mesh.indices.len());
            // Each triangle keeps its corners in order (so its winding): compare corner positions as a multiset.
            assert_eq!(corners(&optimized), corners(&mesh));
            optimized.validate().unwrap();
        }
    }

    #[test]
    fn a_sphere_at_512_segments_shades_each_vertex_about_once() {
        let mesh = primitives::uv_sphere(1.0, 512, 256);
        let before = direct_mapped_misses(&mesh.indices, 1024) as f64 / mesh.triangle_count() as f64;
        let optimized = optimize_vertex_order(mesh.clone());
        let after = direct_mapped_misses(&optimized.indices, 1024) as f64 / optimized.triangle_count() as f64;
        assert!(before > 2.9, "the row stride of 513 defeats the cache: {before:.2} runs per triangle");
        assert!(after < 1.0, "{after:.2} vertex shader runs per triangle after reordering");
    }

    #[test]
    fn unused_vertices_are_kept_after_the_used_ones() {
        let mut mesh = primitives::plane(2.0, 1);
        let extra = mesh.vertices[0];
        mesh.vertices.insert(0, extra);
        for i in &mut mesh.indices {
            *i += 1;
        }
        let optimized = optimize_vertex_order(mesh.clone());
        assert_eq!(optimized.vertices.len(), mesh.vertices.len());
        assert_eq!(optimized.vertices.last(), Some(&extra));
        assert!(optimized.indices.iter().all(|&i| (i as usize) < mesh.vertices.len() - 1));
    }
}
