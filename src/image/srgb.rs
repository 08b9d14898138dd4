//! The sRGB transfer function (IEC 61966-2-1) both ways, and the exactly rounded 8-bit encoding.
//!
//! A driver's sRGB attachment encodes with its own approximation (lavapipe's differs from exact rounding by one
//! code in ~14 % of pixels), so shadelab never lets a driver encode: every 8-bit image is [`encode_srgb`] of the float
//! image. The encoding is a count of thresholds, found once in f64: code k + 1 starts at the smallest f32 whose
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

/// Its inverse in f64, for a starting guess.
fn decode_f64(s: f64) -> f64 {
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
            let mut t = decode_f64(boundary) as f32;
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

/// The correctly rounded 8-bit sRGB code of a linear value (clamped to [0, 1]; NaN gives 0).
pub fn encode_srgb(c: f32) -> u8 {
    srgb_thresholds().partition_point(|&t| c >= t) as u8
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
    fn out_of_range_and_non_finite_values_clamp() {
        for (c, code) in
            [(-0.0, 0), (-1.0, 0), (f32::NAN, 0), (f32::NEG_INFINITY, 0), (1.0, 255), (7.5, 255), (f32::INFINITY, 255)]
        {
            assert_eq!(encode_srgb(c), code, "{c}");
        }
        assert_eq!([encode_linear(0.5), encode_linear(f32::NAN), encode_linear(2.0)], [128, 0, 255]);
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
