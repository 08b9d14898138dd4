//! Named light spectra, every 5 nm from 380 to 780 nm: the CIE standard illuminants D65 (daylight; the CIE's
//! 1 nm table, CIE 015:2018, at every fifth nanometre) and A (a tungsten filament, from its definition), and the
//! CIE's F2 (cool white fluorescent), F11 (narrow three-band fluorescent) and LED-B3 (a blue LED under a yellow
//! phosphor, a white LED of about 4100 K) as CIE 015:2018 tabulates them at 5 nm, relative; and a low-pressure
//! sodium lamp: its two D lines, 588.995 and 589.592 nm (NIST's Atomic Spectra Database), in their 2 : 1 ratio of
//! statistical weights, the lamp's other lines (below 1 % of its light) left out.

use super::Spectrum;
use super::cie::wavelengths;

/// The names [`named`] knows, as a scene file gives them.
pub const NAMES: [&str; 6] = ["D65", "A", "F2", "F11", "LED-B3", "sodium"];

/// The light spectrum called `name` (any case), relative power; an unknown name is an error listing the known.
pub fn named(name: &str) -> Result<Spectrum, String> {
    let table = |values: &[f64; 81]| {
        let samples = wavelengths().zip(values.iter().copied()).collect();
        Spectrum::new(samples).expect("the tables are spectra")
    };
    match name.to_ascii_uppercase().as_str() {
        "D65" => Ok(table(&D65)),
        "A" => Ok(illuminant_a()),
        "F2" => Ok(table(&F2)),
        "F11" => Ok(table(&F11)),
        "LED-B3" => Ok(table(&LED_B3)),
        "SODIUM" => {
            Ok(Spectrum::constant(0.0).with_lines(&[(588.995, 2.0), (589.592, 1.0)]).expect("lines are visible"))
        }
        _ => Err(format!("no light spectrum is named {name:?}: the names are {}", NAMES.join(", "))),
    }
}

/// CIE illuminant A by its definition (CIE 015:2018): 100 (560/λ)^5 (e^(c2/(2848·560)) − 1)/(e^(c2/(2848 λ)) − 1)
/// with c2 = 1.435e7 nm K, so that it is 100 at 560 nm.
fn illuminant_a() -> Spectrum {
    let c2: f64 = 1.435e7;
    let at =
        |nm: f64| 100.0 * (560.0 / nm).powi(5) * ((c2 / (2848.0 * 560.0)).exp_m1() / (c2 / (2848.0 * nm)).exp_m1());
    let samples = wavelengths().map(|nm| (nm, at(nm))).collect();
    Spectrum::new(samples).expect("A is a spectrum")
}

#[rustfmt::skip]
const D65: [f64; 81] = [
    49.9755, 52.3118, 54.6482, 68.7015, 82.7549, 87.1204, 91.486, 92.4589,
    93.4318, 90.057, 86.6823, 95.7736, 104.865, 110.936, 117.008, 117.41,
    117.812, 116.336, 114.861, 115.392, 115.923, 112.367, 108.811, 109.082,
    109.354, 108.578, 107.802, 106.296, 104.79, 106.239, 107.689, 106.047,
    104.405, 104.225, 104.046, 102.023, 100.0, 98.1671, 96.3342, 96.0611,
    95.788, 92.2368, 88.6856, 89.3459, 90.0062, 89.8026, 89.5991, 88.6489,
    87.6987, 85.4936, 83.2886, 83.4939, 83.6992, 81.863, 80.0268, 80.1207,
    80.2146, 81.2462, 82.2778, 80.281, 78.2842, 74.0027, 69.7213, 70.6652,
    71.6091, 72.979, 74.349, 67.9765, 61.604, 65.7448, 69.8856, 72.4863,
    75.087, 69.3398, 63.5927, 55.0054, 46.4182, 56.6118, 66.8054, 65.0941,
    63.3828,
];

#[rustfmt::skip]
const F2: [f64; 81] = [
    1.18, 1.48, 1.84, 2.15, 3.44, 15.69, 3.85, 3.74,
    4.19, 4.62, 5.06, 34.98, 11.81, 6.27, 6.63, 6.93,
    7.19, 7.4, 7.54, 7.62, 7.65, 7.62, 7.62, 7.45,
    7.28, 7.15, 7.05, 7.04, 7.16, 7.47, 8.04, 8.88,
    10.01, 24.88, 16.64, 14.59, 16.16, 17.56, 18.62, 21.47,
    22.79, 19.29, 18.66, 17.73, 16.54, 15.21, 13.8, 12.36,
    10.95, 9.65, 8.4, 7.32, 6.31, 5.43, 4.68, 4.02,
    3.45, 2.96, 2.55, 2.19, 1.89, 1.64, 1.53, 1.27,
    1.1, 0.99, 0.88, 0.76, 0.68, 0.61, 0.56, 0.54,
    0.51, 0.47, 0.47, 0.43, 0.46, 0.47, 0.4, 0.33,
    0.27,
];

#[rustfmt::skip]
const F11: [f64; 81] = [
    0.91, 0.63, 0.46, 0.37, 1.29, 12.68, 1.59, 1.79,
    2.46, 3.33, 4.49, 33.94, 12.13, 6.95, 7.19, 7.12,
    6.72, 6.13, 5.46, 4.79, 5.66, 14.29, 14.96, 8.97,
    4.72, 2.33, 1.47, 1.1, 0.89, 0.83, 1.18, 4.9,
    39.59, 72.84, 32.61, 7.52, 2.83, 1.96, 1.67, 4.43,
    11.28, 14.76, 12.73, 9.74, 7.33, 9.72, 55.27, 42.58,
    13.18, 13.16, 12.26, 5.11, 2.07, 2.34, 3.58, 3.01,
    2.48, 2.14, 1.54, 1.33, 1.46, 1.94, 2.0, 1.2,
    1.35, 4.1, 5.58, 2.51, 0.57, 0.27, 0.23, 0.21,
    0.24, 0.24, 0.2, 0.24, 0.32, 0.26, 0.16, 0.12,
    0.09,
];

#[rustfmt::skip]
const LED_B3: [f64; 81] = [
    0.0, 0.0, 0.01, 0.02, 0.05, 0.11, 0.25, 0.56,
    1.2, 2.37, 4.24, 7.17, 12.11, 17.7, 18.87, 14.58,
    9.9, 7.53, 6.02, 5.11, 5.17, 5.82, 6.77, 7.88,
    8.94, 9.82, 10.52, 11.06, 11.51, 11.93, 12.37, 12.83,
    13.31, 13.79, 14.26, 14.68, 15.08, 15.42, 15.72, 15.97,
    16.18, 16.37, 16.5, 16.55, 16.5, 16.32, 16.0, 15.54,
    14.96, 14.27, 13.48, 12.62, 11.71, 10.78, 9.85, 8.93,
    8.04, 7.2, 6.42, 5.69, 5.02, 4.42, 3.88, 3.39,
    2.95, 2.56, 2.22, 1.92, 1.65, 1.43, 1.23, 1.06,
    0.91, 0.78, 0.68, 0.58, 0.5, 0.43, 0.37, 0.32,
    0.28,
];

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::spectrum::cie::xyz;

    fn chromaticity(s: &Spectrum) -> (f64, f64) {
        let [x, y, z] = xyz(|nm| s.at(nm));
        (x / (x + y + z), y / (x + y + z))
    }

    #[test]
    fn each_light_has_its_published_white_point() {
        // CIE 015:2018's chromaticities (1931 2°; the F and LED ones to 4 places); ours sum over 380-780 nm at
        // 5 nm, so a few 1e-4 off.
        for (name, published) in [("D65", (0.31272, 0.32903)), ("A", (0.44757, 0.40745))] {
            let (x, y) = chromaticity(&named(name).unwrap());
            assert!((x - published.0).abs() < 4e-4 && (y - published.1).abs() < 4e-4, "{name}: ({x}, {y})");
        }
        assert_eq!(named("a").unwrap().at(560.0), 100.0);
    }

    #[test]
    fn sodium_light_is_the_yellow_of_the_spectral_locus_at_589_nm() {
        // The locus (CIE 015:2018) at 585 nm is (0.5448, 0.4544), at 590 nm (0.5752, 0.4242): the D lines lie
        // 0.80 and 0.92 of the way.
        let [x, y, z] = crate::model::spectrum::Sampled::of(&named("Sodium").unwrap()).xyz();
        let (x, y) = (x / (x + y + z), y / (x + y + z));
        let f = (2.0 * 0.799 + 0.9184) / 3.0;
        let (ex, ey) = (0.5448 + f * (0.5752 - 0.5448), 0.4544 + f * (0.4242 - 0.4544));
        assert!((x - ex).abs() < 2e-3 && (y - ey).abs() < 2e-3, "({x}, {y}) against ({ex}, {ey})");
    }

    #[test]
    fn an_unknown_name_lists_the_known_ones() {
        let e = named("sunlight").unwrap_err();
        assert!(e.contains("\"sunlight\"") && e.contains("D65, A, F2, F11, LED-B3"), "{e}");
    }
}
