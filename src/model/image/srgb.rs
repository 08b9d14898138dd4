//! The sRGB transfer function (IEC 61966-2-1) both ways, and the exactly rounded 8-bit encoding.
//!
//! A driver's sRGB attachment encodes with its own approximation (lavapipe's lands one code off exact rounding in
//! many pixels), so shadelab never lets a driver encode: every 8-bit image is [`encode_srgb`] of the float image. The encoding is a count of thresholds, found once in f64: code k + 1 starts at the smallest f32 whose
//! exact sRGB value is at least (k + ½) / 255. Comparisons are exact in IEEE arithmetic, so the same table gives the
//! same codes on any CPU and in any shader.

use std::sync::OnceLock;

/// The sRGB transfer function of a linear value in [0, 1] (clamped), in f32.
pub fn linear_to_srgb(c: f32) -> f32 {
    let c = c.clamp(0.0, 1.0);
    if c <= 0.003_130_8 { 12.92 * c } else { 1.055 * c.powf(1.0 / 2.4) - 0.055 }
}

/// sRGB byte → linear value (IEC 61966-2-1).
pub fn srgb_to_linear(byte: u8) -> f32 {
    let c = f32::from(byte) / 255.0;
    if c <= 0.040_45 { c / 12.92 } else { ((c + 0.055) / 1.055).powf(2.4) }
}

/// The transfer function in f64, the definition the thresholds are taken from.
fn encode_f64(c: f64) -> f64 {
    if c <= 0.003_130_8 { 12.92 * c } else { 1.055 * c.powf(1.0 / 2.4) - 0.055 }
}

/// The sRGB transfer function's inverse in f64: an sRGB value in [0, 1] to linear light (the thresholds' starting
/// guesses, and 16-bit textures' decoding).
pub fn srgb_to_linear_f64(s: f64) -> f64 {
    if s <= 0.040_45 { s / 12.92 } else { ((s + 0.055) / 1.055).powf(2.4) }
}

/// The 255 linear values at which the exact encoding steps up: a value `c` encodes to the number of entries
/// `t` with `c >= t` (NaN and everything below the first to 0, everything from the last on to 255).
pub fn srgb_thresholds() -> &'static [f32; 255] {
    static TABLE: OnceLock<[f32; 255]> = OnceLock::new();
    TABLE.get_or_init(|| {
        std::array::from_fn(|k| {
            let boundary = (k as f64 + 0.5) / 255.0;
            let reaches = |t: f32| encode_f64(f64::from(t)) >= boundary;
            let mut t = srgb_to_linear_f64(boundary) as f32;
            while !reaches(t) {
                t = t.next_up();
            }
            while reaches(t.next_down()) {
                t = t.next_down();
            }
            t
        })
    })
}

/// How many f32 bit prefixes (the top 16 bits) values in (0, 1) have.
const BUCKETS: usize = (0x3F80_0000 >> 16) as usize;

/// For each top-16-bit prefix of a value in (0, 1), the code of its smallest value: a start from which at most
/// two thresholds remain to compare (a prefix spans 2^-7 of relative range, under one code of the encoding).
fn bucket_codes() -> &'static [u8; BUCKETS] {
    static TABLE: OnceLock<Box<[u8; BUCKETS]>> = OnceLock::new();
    TABLE.get_or_init(|| {
        let thresholds = srgb_thresholds();
        let codes: Vec<u8> = (0..BUCKETS as u32)
            .map(|b| {
                let start = f32::from_bits(b << 16);
                thresholds.partition_point(|&t| start >= t) as u8
            })
            .collect();
        codes.into_boxed_slice().try_into().expect("BUCKETS entries")
    })
}

/// The correctly rounded 8-bit sRGB code of a linear value (clamped to [0, 1]; NaN gives 0): the number of
/// [`srgb_thresholds`] at or below it.
pub fn encode_srgb(c: f32) -> u8 {
    if c.is_nan() || c <= 0.0 {
        return 0;
    }
    if c >= 1.0 {
        return 255;
    }
    let thresholds = srgb_thresholds();
    let mut code = usize::from(bucket_codes()[(c.to_bits() >> 16) as usize]);
    while code < 255 && c >= thresholds[code] {
        code += 1;
    }
    code as u8
}

/// The ordered-dither offset of pixel (x, y): the 8 × 8 Bayer matrix's entry, as (entry + ½) / 64 in (0, 1).
pub fn bayer8(x: u32, y: u32) -> f64 {
    // Built by the recursion M(2n) = [[4M, 4M + 2], [4M + 3, 4M + 1]], one bit of x and y per level.
    let mut entry = 0u32;
    for level in 0..3 {
        let (bx, by) = ((x >> level) & 1, (y >> level) & 1);
        let quadrant = match (by, bx) {
            (0, 0) => 0,
            (0, 1) => 2,
            (1, 0) => 3,
            _ => 1,
        };
        entry += quadrant << (2 * (2 - level));
    }
    (f64::from(entry) + 0.5) / 64.0
}

/// The 8-bit sRGB code of a linear value with ordered dithering at pixel (x, y): ⌊255 · sRGB(c) + offset⌋.
/// An offset of ½ everywhere would be [`encode_srgb`]; the Bayer offsets keep a region's mean code at
/// 255 · sRGB(c) (to 1/64) and turn banding in smooth gradients into a fine, even pattern.
pub fn encode_srgb_dithered(c: f32, x: u32, y: u32) -> u8 {
    if c.is_nan() || c <= 0.0 {
        return 0;
    }
    (255.0 * encode_f64(f64::from(c).min(1.0)) + bayer8(x, y)).floor().min(255.0) as u8
}

/// An alpha (or any linear [0, 1] quantity stored without the transfer function) as a byte, correctly rounded.
pub fn encode_linear(a: f32) -> u8 {
    if a.is_nan() { 0 } else { (f64::from(a).clamp(0.0, 1.0) * 255.0).round() as u8 }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// What exact rounding means: the nearest code to 255 · sRGB(c), evaluated in f64.
    fn nearest(c: f32) -> u8 {
        (encode_f64(f64::from(c).clamp(0.0, 1.0)) * 255.0 + 0.5).floor() as u8
    }

    #[test]
    fn each_threshold_is_the_first_f32_of_its_code() {
        let table = srgb_thresholds();
        for (k, &t) in table.iter().enumerate() {
            assert_eq!(encode_srgb(t), k as u8 + 1, "threshold {k}");
            assert_eq!(encode_srgb(t.next_down()), k as u8, "just below threshold {k}");
            assert_eq!(nearest(t), k as u8 + 1);
            assert_eq!(nearest(t.next_down()), k as u8);
        }
        assert!(table.windows(2).all(|w| w[0] < w[1]), "increasing");
    }

    #[test]
    fn encoding_is_nearest_rounding_over_a_million_floats_in_range() {
        // Every 1021st f32 bit pattern from 0 to 1.0: about a million values spread evenly in exponent.
        for bits in (0..=1.0f32.to_bits()).step_by(1021) {
            let c = f32::from_bits(bits);
            assert_eq!(encode_srgb(c), nearest(c), "{c:e}");
        }
    }

    #[test]
    fn the_fast_path_counts_the_thresholds() {
        let table = srgb_thresholds();
        for bits in (0..=1.0f32.to_bits()).step_by(4099) {
            let c = f32::from_bits(bits);
            assert_eq!(usize::from(encode_srgb(c)), table.partition_point(|&t| c >= t), "{c:e}");
        }
    }

    #[test]
    fn out_of_range_and_non_finite_values_clamp() {
        for (c, code) in
            [(-0.0, 0), (-1.0, 0), (f32::NAN, 0), (f32::NEG_INFINITY, 0), (1.0, 255), (7.5, 255), (f32::INFINITY, 255)]
        {
            assert_eq!(encode_srgb(c), code, "{c}");
        }
        assert_eq!([encode_linear(0.5), encode_linear(f32::NAN), encode_linear(2.0)], [128, 0, 255]);
    }

    #[test]
    fn the_bayer_offsets_are_64_distinct_levels_and_dithering_keeps_the_mean() {
        let mut entries: Vec<u32> = (0..64).map(|i| (bayer8(i % 8, i / 8) * 64.0 - 0.5) as u32).collect();
        entries.sort_unstable();
        assert_eq!(entries, (0..64).collect::<Vec<_>>());
        // Neighbours differ by at least 16 levels in 2 × 2 (the matrix spreads its levels evenly).
        assert_eq!(
            (bayer8(0, 0), bayer8(1, 0), bayer8(0, 1), bayer8(1, 1)),
            (0.5 / 64.0, 32.5 / 64.0, 48.5 / 64.0, 16.5 / 64.0)
        );
        for c in [0.001f32, 0.02, 0.18, 0.5, 0.73, 0.999] {
            let mean = (0..64).map(|i| f64::from(encode_srgb_dithered(c, i % 8, i / 8))).sum::<f64>() / 64.0;
            let exact = 255.0 * encode_f64(f64::from(c));
            assert!((mean - exact).abs() <= 1.0 / 64.0 + 1e-9, "{c}: mean code {mean} vs {exact}");
        }
        assert_eq!([encode_srgb_dithered(f32::NAN, 3, 3), encode_srgb_dithered(2.0, 7, 7)], [0, 255]);
    }

    /// The numbers of a `const float NAME...` declaration in shaders/include/srgb_encode.glsl.
    fn shader_constants(name: &str) -> Vec<f32> {
        let source = include_str!("../../../shaders/include/srgb_encode.glsl");
        let start = source.find(&format!("const float {name}")).expect("the constant is declared");
        let declaration = &source[start..start + source[start..].find(';').expect("a declaration ends")];
        let values = declaration.split_once('=').expect("it has a value").1;
        let values = values.trim().trim_start_matches("float[](").trim_end_matches(')');
        values.split(',').map(|v| v.trim().parse().expect("a number")).collect()
    }

    /// srgb_encode.glsl's `srgb_code` in f32, its estimate moved by `shift` codes (a GPU's sqrt and arithmetic
    /// are not this machine's).
    fn shader_code(c: f32, shift: f32, fit: &[f32], margin: f32) -> u8 {
        if c.is_nan() || c <= 0.0 {
            return 0;
        }
        if c >= 1.0 {
            return 255;
        }
        let estimate = if c <= 0.0031308 {
            255.0 * 12.92 * c
        } else {
            let u = c.sqrt().sqrt();
            fit.iter().fold(0.0f32, |y, &k| y * u + k)
        } + shift;
        let mut code = (estimate + 0.5) as u32;
        if (estimate.fract() - 0.5).abs() < margin {
            let m = (estimate as u32).min(254) as usize;
            code = (m + usize::from(c >= srgb_thresholds()[m])) as u32;
        }
        code.min(255) as u8
    }

    #[test]
    fn the_shaders_encoding_is_exact_with_its_estimate_off_by_a_hundredth_of_a_code() {
        let (fit, margin) = (shader_constants("SRGB_FIT"), shader_constants("SRGB_MARGIN")[0]);
        assert_eq!(fit.len(), 5);
        // The estimate alone (no look-up) is within the fit's stated 0.013 of a code everywhere.
        let place = |c: f32| 255.0 * encode_f64(f64::from(c));
        let mut worst = 0.0f64;
        for bits in (0.0031309f32.to_bits()..1.0f32.to_bits()).step_by(257) {
            let c = f32::from_bits(bits);
            let u = c.sqrt().sqrt();
            worst = worst.max((f64::from(fit.iter().fold(0.0f32, |y, &k| y * u + k)) - place(c)).abs());
        }
        assert!(worst < 0.013 && 2.0 * worst < f64::from(margin), "the fit errs by {worst} codes");
        let near_thresholds = srgb_thresholds().iter().flat_map(|&t| {
            let mut around = vec![t];
            (0..4).for_each(|_| around.push(around.last().unwrap().next_up()));
            (0..4).fold(t, |x, _| {
                around.push(x.next_down());
                x.next_down()
            });
            around
        });
        let spread = (0..=1.0f32.to_bits()).step_by(1021).map(f32::from_bits);
        let mut looked_up = 0usize;
        let mut total = 0usize;
        for c in near_thresholds.chain(spread).chain([f32::NAN, -1.0, 0.0, 0.0031308, 1.0, 2.0, f32::INFINITY]) {
            for shift in [0.0, -0.01, 0.01] {
                assert_eq!(shader_code(c, shift, &fit, margin), encode_srgb(c), "{c:e} with the estimate {shift:+}");
            }
            if c > 0.0 && c < 1.0 {
                let estimate = place(c) as f32;
                looked_up += usize::from((estimate.fract() - 0.5).abs() < margin);
                total += 1;
            }
        }
        assert!(looked_up > 0 && looked_up < total / 2, "the table decides {looked_up} of {total}");
    }

    #[test]
    fn decoding_a_code_and_encoding_it_again_gives_the_code() {
        for byte in 0..=255u8 {
            assert_eq!(encode_srgb(srgb_to_linear(byte)), byte);
        }
    }

    #[test]
    fn the_f32_transfer_function_misses_exact_rounding_somewhere() {
        // Why the table exists: rounding the f32 formula is not the exact encoding for every value.
        let wrong = (0..=1.0f32.to_bits())
            .step_by(97)
            .map(f32::from_bits)
            .filter(|&c| (linear_to_srgb(c) * 255.0).round() as u8 != encode_srgb(c))
            .count();
        assert!(wrong > 0);
    }
}
