//! FLIP by tiles, on every core: the image is cut into tiles, each measured with a margin of its neighbours
//! around it, and the tiles' own pixels put together. FLIP's filters (the contrast sensitivity functions and the
//! edge and point detectors) reach a number of pixels that grows with the pixels per degree — under [`margin`] —
//! so a pixel at least
//! that far from a tile's cut sees the same neighbours as in the whole image, and the map is the whole image's,
//! value for value (`tests` below). Tiles run in parallel on the calling rayon pool, and a tile whose pixels
//! (margin included) are those of the last measurement of the same view in both images keeps its map.

use rayon::prelude::*;

use crate::model::image::Rgba8Image;

/// Pixels of neighbours measured around a tile at FLIP's default 67 pixels per degree: more than the widest of its
/// filters there (the blue-yellow CSF's Gaussian, about 10 pixels to three deviations).
pub const MARGIN: u32 = 24;

/// The margin at `ppd` pixels per degree: the filters' widths are in degrees, so their pixels grow with it.
pub fn margin(ppd: f64) -> u32 {
    (f64::from(MARGIN) * ppd / super::bound::DEFAULT_PPD).ceil().max(4.0) as u32
}

/// A tile's side (at least four margins at high pixels per degree, so a tile measures mostly its own pixels).
fn tile(ppd: f64) -> u32 {
    192.max(4 * margin(ppd))
}

/// The last measurement of a view: both images and their FLIP map, for [`flip_map_reusing`].
pub struct FlipMemory {
    reference: Rgba8Image,
    test: Rgba8Image,
    map: Vec<f32>,
    ppd: f64,
}

impl FlipMemory {
    /// Remembers a measurement (`map` is the FLIP map of `test` against `reference` at `ppd`).
    pub fn new(reference: Rgba8Image, test: Rgba8Image, map: Vec<f32>, ppd: f64) -> Self {
        Self { reference, test, map, ppd }
    }
}

/// The FLIP map of `test` against `reference` (same size) at `ppd` pixels per degree, by tiles in parallel.
pub fn flip_map(reference: &Rgba8Image, test: &Rgba8Image, ppd: f64) -> Vec<f32> {
    flip_map_reusing(reference, test, None, ppd).0
}

/// [`flip_map`] in one piece on the calling thread: for callers that measure many pairs in parallel themselves
/// (tiles would repeat their margins' work for cores that are busy already).
pub fn flip_map_untiled(reference: &Rgba8Image, test: &Rgba8Image, ppd: f64) -> Vec<f32> {
    assert_eq!((reference.width, reference.height), (test.width, test.height), "FLIP compares equal sizes");
    whole(reference, test, [0, 0, reference.width, reference.height], ppd)
}

/// [`flip_map`], taking from `memory` (a measurement of the same size and viewing condition) the tiles whose
/// measured pixels are the same in both images; also returns how many tiles it took.
pub fn flip_map_reusing(
    reference: &Rgba8Image,
    test: &Rgba8Image,
    memory: Option<&FlipMemory>,
    ppd: f64,
) -> (Vec<f32>, usize) {
    assert_eq!((reference.width, reference.height), (test.width, test.height), "FLIP compares equal sizes");
    let (w, h) = (reference.width, reference.height);
    let memory = memory.filter(|m| (m.reference.width, m.reference.height) == (w, h) && m.ppd == ppd);
    let (tile, margin) = (tile(ppd), margin(ppd));
    if w <= 2 * tile && h <= 2 * tile && memory.is_none() {
        return (whole(reference, test, [0, 0, w, h], ppd), 0);
    }
    let tiles: Vec<[u32; 4]> = (0..h.div_ceil(tile))
        .flat_map(|ty| {
            (0..w.div_ceil(tile))
                .map(move |tx| [tx * tile, ty * tile, tile.min(w - tx * tile), tile.min(h - ty * tile)])
        })
        .collect();
    // Per tile: its measured area (its pixels and a margin, within the image) and that area's map, or `None`
    // where the memory's map holds it.
    let maps: Vec<([u32; 4], Option<Vec<f32>>)> = tiles
        .par_iter()
        .map(|&[x, y, tw, th]| {
            let (x0, y0) = (x.saturating_sub(margin), y.saturating_sub(margin));
            let (x1, y1) = ((x + tw + margin).min(w), (y + th + margin).min(h));
            let area = [x0, y0, x1 - x0, y1 - y0];
            let kept = memory.is_some_and(|m| same(&m.reference, reference, area) && same(&m.test, test, area));
            (area, (!kept).then(|| whole(reference, test, area, ppd)))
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

/// nv-flip's map of the `area` (x, y, width, height) of both images at `ppd` pixels per degree.
fn whole(reference: &Rgba8Image, test: &Rgba8Image, area: [u32; 4], ppd: f64) -> Vec<f32> {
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
    nv_flip::flip(rgb(reference), rgb(test), ppd as f32).to_vec()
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
        // At the default viewing condition, and at a viewer three times as far, whose filters reach three times
        // as many pixels.
        for (w, h, ppd) in [(517, 431, 67.0), (1000, 90, 67.0), (120, 700, 67.0), (1300, 700, 201.0)] {
            let (a, b) = (pattern(w, h, 1), pattern(w, h, 2));
            let tiled = flip_map(&a, &b, ppd);
            let whole = whole(&a, &b, [0, 0, w, h], ppd);
            let differing = tiled.iter().zip(&whole).filter(|(t, o)| t != o).count();
            assert_eq!(differing, 0, "{w}x{h} at {ppd}: {differing} of {} values differ", whole.len());
            assert!(whole.iter().any(|&v| v > 0.1), "{w}x{h}: the pattern differs somewhere");
        }
        let (a, b) = (pattern(300, 200, 1), pattern(300, 200, 2));
        let mean = |m: Vec<f32>| m.iter().map(|&v| f64::from(v)).sum::<f64>() / m.len() as f64;
        assert!(mean(flip_map(&a, &b, 201.0)) < mean(flip_map(&a, &b, 67.0)), "a viewer farther away sees less");
    }

    #[test]
    fn a_measurement_again_after_a_small_change_keeps_the_unchanged_tiles_and_is_exact() {
        let (w, h) = (800, 600);
        let (reference, mut test) = (pattern(w, h, 3), pattern(w, h, 4));
        let ppd = 67.0;
        let memory = FlipMemory::new(reference.clone(), test.clone(), flip_map(&reference, &test, ppd), ppd);
        // A small change near the middle: the tiles whose measured area holds it are measured again.
        for y in 290..300 {
            for x in 395..405 {
                test.pixels[((y * w + x) * 4) as usize] ^= 0x80;
            }
        }
        let (again, reused) = flip_map_reusing(&reference, &test, Some(&memory), ppd);
        let total = (w.div_ceil(tile(ppd)) * h.div_ceil(tile(ppd))) as usize;
        assert!(reused > 0 && reused < total, "{reused} of {total} tiles kept");
        assert!(again == flip_map(&reference, &test, ppd), "the map with kept tiles is the map measured whole");
        assert!(again != memory.map, "the change shows in the map");
        let (same_again, all) = flip_map_reusing(
            &reference,
            &test,
            Some(&FlipMemory::new(reference.clone(), test.clone(), again.clone(), ppd)),
            ppd,
        );
        assert_eq!((all, same_again == again), (total, true), "nothing changed: every tile kept");
    }
}
