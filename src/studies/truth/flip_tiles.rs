//! FLIP by tiles, on every core: the image is cut into tiles, each measured with a margin of its neighbours
//! around it, and the tiles' own pixels put together. FLIP's filters (the contrast sensitivity functions and the
//! edge and point detectors at 67 pixels a degree) reach a few pixels — under [`MARGIN`] — so a pixel at least
//! that far from a tile's cut sees the same neighbours as in the whole image, and the map is the whole image's,
//! value for value (`tests` below). Tiles run in parallel on the calling rayon pool, and a tile whose pixels
//! (margin included) are those of the last measurement of the same view in both images keeps its map.

use rayon::prelude::*;

use crate::model::image::Rgba8Image;

/// Pixels of neighbours measured around a tile: more than the widest of FLIP's filters at its default pixels per
/// degree (the blue-yellow CSF's Gaussian, about 10 pixels to three deviations).
pub const MARGIN: u32 = 24;

/// A tile's side.
const TILE: u32 = 192;

/// The last measurement of a view: both images and their FLIP map, for [`flip_map_reusing`].
pub struct FlipMemory {
    reference: Rgba8Image,
    test: Rgba8Image,
    map: Vec<f32>,
}

impl FlipMemory {
    /// Remembers a measurement (`map` is the FLIP map of `test` against `reference`).
    pub fn new(reference: Rgba8Image, test: Rgba8Image, map: Vec<f32>) -> Self {
        Self { reference, test, map }
    }
}

/// The FLIP map of `test` against `reference` (same size), computed by tiles in parallel.
pub fn flip_map(reference: &Rgba8Image, test: &Rgba8Image) -> Vec<f32> {
    flip_map_reusing(reference, test, None).0
}

/// [`flip_map`], taking from `memory` (a measurement of the same size) the tiles whose measured pixels are the
/// same in both images; also returns how many tiles it took.
pub fn flip_map_reusing(reference: &Rgba8Image, test: &Rgba8Image, memory: Option<&FlipMemory>) -> (Vec<f32>, usize) {
    assert_eq!((reference.width, reference.height), (test.width, test.height), "FLIP compares equal sizes");
    let (w, h) = (reference.width, reference.height);
    let memory = memory.filter(|m| (m.reference.width, m.reference.height) == (w, h));
    if w <= 2 * TILE && h <= 2 * TILE && memory.is_none() {
        return (whole(reference, test, [0, 0, w, h]), 0);
    }
    let tiles: Vec<[u32; 4]> = (0..h.div_ceil(TILE))
        .flat_map(|ty| {
            (0..w.div_ceil(TILE))
                .map(move |tx| [tx * TILE, ty * TILE, TILE.min(w - tx * TILE), TILE.min(h - ty * TILE)])
        })
        .collect();
    // Per tile: its measured area (its pixels and a margin, within the image) and that area's map, or `None`
    // where the memory's map holds it.
    let maps: Vec<([u32; 4], Option<Vec<f32>>)> = tiles
        .par_iter()
        .map(|&[x, y, tw, th]| {
            let (x0, y0) = (x.saturating_sub(MARGIN), y.saturating_sub(MARGIN));
            let (x1, y1) = ((x + tw + MARGIN).min(w), (y + th + MARGIN).min(h));
            let area = [x0, y0, x1 - x0, y1 - y0];
            let kept = memory.is_some_and(|m| same(&m.reference, reference, area) && same(&m.test, test, area));
            (area, (!kept).then(|| whole(reference, test, area)))
        })
        .collect();
    let mut map = vec![0.0f32; (w * h) as usize];
    let mut reused = 0;
    for ((area, tile_map), &[x, y, tw, th]) in maps.iter().zip(&tiles) {
        for row in 0..th {
            let dst = ((y + row) * w + x) as usize;
            let src = match tile_map {
                Some(tile_map) => &tile_map[((y - area[1] + row) * area[2] + x - area[0]) as usize..],
                None => &memory.expect("kept from it").map[dst..],
            };
            map[dst..dst + tw as usize].copy_from_slice(&src[..tw as usize]);
        }
        reused += usize::from(tile_map.is_none());
    }
    (map, reused)
}

/// Whether images `a` and `b` (of one size) hold the same pixels in `area`.
fn same(a: &Rgba8Image, b: &Rgba8Image, area: [u32; 4]) -> bool {
    (area[1]..area[1] + area[3]).all(|y| {
        let row = (y * a.width + area[0]) as usize * 4..(y * a.width + area[0] + area[2]) as usize * 4;
        a.pixels[row.clone()] == b.pixels[row]
    })
}

/// nv-flip's map of the `area` (x, y, width, height) of both images.
fn whole(reference: &Rgba8Image, test: &Rgba8Image, area: [u32; 4]) -> Vec<f32> {
    let rgb = |image: &Rgba8Image| {
        let mut bytes = Vec::with_capacity((area[2] * area[3] * 3) as usize);
        for y in area[1]..area[1] + area[3] {
            let row = (y * image.width + area[0]) as usize * 4;
            for p in image.pixels[row..row + area[2] as usize * 4].chunks_exact(4) {
                bytes.extend_from_slice(&p[..3]);
            }
        }
        nv_flip::FlipImageRgb8::with_data(area[2], area[3], &bytes)
    };
    nv_flip::flip(rgb(reference), rgb(test), nv_flip::DEFAULT_PIXELS_PER_DEGREE).to_vec()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A test pattern with edges, gradients and noise in every tile (a deterministic hash, no RNG crate).
    fn pattern(width: u32, height: u32, seed: u32) -> Rgba8Image {
        let mut pixels = Vec::with_capacity((width * height * 4) as usize);
        for y in 0..height {
            for x in 0..width {
                let hash = (x.wrapping_mul(73_856_093) ^ y.wrapping_mul(19_349_663) ^ seed.wrapping_mul(83_492_791))
                    .wrapping_mul(2_654_435_761);
                let edge = if (x / 37 + y / 23) % 2 == 0 { 200 } else { 40 };
                pixels.extend_from_slice(&[
                    (edge + (hash >> 28)) as u8,
                    ((x * 255 / width) as u8).wrapping_add((hash >> 29) as u8),
                    ((y * 255 / height) ^ (hash >> 30)) as u8,
                    255,
                ]);
            }
        }
        Rgba8Image { width, height, pixels }
    }

    #[test]
    fn the_tiled_map_is_the_whole_images_map_value_for_value() {
        for (w, h) in [(517, 431), (1000, 90), (120, 700)] {
            let (a, b) = (pattern(w, h, 1), pattern(w, h, 2));
            let tiled = flip_map(&a, &b);
            let whole = whole(&a, &b, [0, 0, w, h]);
            let differing = tiled.iter().zip(&whole).filter(|(t, o)| t != o).count();
            assert_eq!(differing, 0, "{w}x{h}: {differing} of {} values differ", whole.len());
            assert!(whole.iter().any(|&v| v > 0.1), "{w}x{h}: the pattern differs somewhere");
        }
    }

    #[test]
    fn a_measurement_again_after_a_small_change_keeps_the_unchanged_tiles_and_is_exact() {
        let (w, h) = (800, 600);
        let (reference, mut test) = (pattern(w, h, 3), pattern(w, h, 4));
        let memory = FlipMemory::new(reference.clone(), test.clone(), flip_map(&reference, &test));
        // A small change near the middle: the tiles whose measured area holds it are measured again.
        for y in 290..300 {
            for x in 395..405 {
                test.pixels[((y * w + x) * 4) as usize] ^= 0x80;
            }
        }
        let (again, reused) = flip_map_reusing(&reference, &test, Some(&memory));
        let total = (w.div_ceil(TILE) * h.div_ceil(TILE)) as usize;
        assert!(reused > 0 && reused < total, "{reused} of {total} tiles kept");
        assert!(again == flip_map(&reference, &test), "the map with kept tiles is the map measured whole");
        assert!(again != memory.map, "the change shows in the map");
        let (same_again, all) =
            flip_map_reusing(&reference, &test, Some(&FlipMemory::new(reference.clone(), test.clone(), again.clone())));
        assert_eq!((all, same_again == again), (total, true), "nothing changed: every tile kept");
    }
}
