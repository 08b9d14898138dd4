//! Named light spectra, every 5 nm from 380 to 780 nm: the CIE standard illuminants D65 (daylight; the CIE's
//! 1 nm table, CIE 015:2018, at every fifth nanometre) and A (a tungsten filament, from its definition).

use super::{Spectrum, VISIBLE, cie::STEP_NM};

/// The names [`named`] knows, as a scene file gives them.
pub const NAMES: [&str; 2] = ["D65", "A"];

/// The light spectrum called `name` (any case), relative power; an unknown name is an error listing the known.
pub fn named(name: &str) -> Result<Spectrum, String> {
    let table = |values: &[f64; 81]| {
        let samples = values.iter().enumerate().map(|(i, &v)| (VISIBLE.0 + STEP_NM * i as f64, v)).collect();
        Spectrum::new(samples).expect("the tables are spectra")
    };
    match name.to_ascii_uppercase().as_str() {
        "D65" => Ok(table(&D65)),
        "A" => Ok(illuminant_a()),
        _ => Err(format!("no light spectrum is named {name:?}: the names are {}", NAMES.join(", "))),
    }
}

/// CIE illuminant A by its definition (CIE 015:2018): 100 (560/λ)^5 (e^(c2/(2848·560)) − 1)/(e^(c2/(2848 λ)) − 1)
/// with c2 = 1.435e7 nm K, so that it is 100 at 560 nm.
fn illuminant_a() -> Spectrum {
    let c2: f64 = 1.435e7;
    let at =
        |nm: f64| 100.0 * (560.0 / nm).powi(5) * ((c2 / (2848.0 * 560.0)).exp_m1() / (c2 / (2848.0 * nm)).exp_m1());
    let samples = (0..81).map(|i| VISIBLE.0 + STEP_NM * f64::from(i)).map(|nm| (nm, at(nm))).collect();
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
        // CIE 015:2018's chromaticities (1931 2°); ours sum over 380-780 nm at 5 nm, so a few 1e-4 off.
        for (name, published) in [("D65", (0.31272, 0.32903)), ("A", (0.44757, 0.40745))] {
            let (x, y) = chromaticity(&named(name).unwrap());
            assert!((x - published.0).abs() < 4e-4 && (y - published.1).abs() < 4e-4, "{name}: ({x}, {y})");
        }
        assert_eq!(named("a").unwrap().at(560.0), 100.0);
    }

    #[test]
    fn an_unknown_name_lists_the_known_ones() {
        let e = named("sunlight").unwrap_err();
        assert!(e.contains("\"sunlight\"") && e.contains("D65, A"), "{e}");
    }
}
