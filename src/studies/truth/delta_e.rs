//! CIEDE2000, the CIE's colour difference ΔE₀₀ (CIE 142-2001), as Sharma, Wu and Dalal set it out ("The CIEDE2000
//! color-difference formula: implementation notes, supplementary test data, and mathematical observations",
//! Color Research & Application 30(1), 2005), and CIELAB of linear sRGB under its D65 white. ΔE₀₀ ≈ 1 is about the
//! smallest difference an observer sees between two patches side by side.

use crate::model::image::FloatImage;

/// IEC 61966-2-1's linear sRGB → XYZ, rows X, Y, Z; its white (1, 1, 1) is the rows' sums.
const SRGB_TO_XYZ: [[f64; 3]; 3] = [[0.4124, 0.3576, 0.1805], [0.2126, 0.7152, 0.0722], [0.0193, 0.1192, 0.9505]];

/// CIELAB (L*, a*, b*) of a linear sRGB colour, white (1, 1, 1) at L* = 100.
pub fn lab(rgb: [f64; 3]) -> [f64; 3] {
    let xyz = SRGB_TO_XYZ.map(|row| row.iter().zip(rgb).map(|(m, c)| m * c).sum::<f64>());
    let white = SRGB_TO_XYZ.map(|row| row.iter().sum::<f64>());
    let f = |t: f64| {
        let d: f64 = 6.0 / 29.0;
        if t > d.powi(3) { t.cbrt() } else { t / (3.0 * d * d) + 4.0 / 29.0 }
    };
    let [fx, fy, fz] = [0, 1, 2].map(|i| f(xyz[i] / white[i]));
    [116.0 * fy - 16.0, 500.0 * (fx - fy), 200.0 * (fy - fz)]
}

/// ΔE₀₀ between two CIELAB colours (k_L = k_C = k_H = 1).
pub fn ciede2000([l1, a1, b1]: [f64; 3], [l2, a2, b2]: [f64; 3]) -> f64 {
    let pow7 = |x: f64| x.powi(7);
    let c_bar = ((a1 * a1 + b1 * b1).sqrt() + (a2 * a2 + b2 * b2).sqrt()) / 2.0;
    let g = 0.5 * (1.0 - (pow7(c_bar) / (pow7(c_bar) + pow7(25.0))).sqrt());
    let (a1p, a2p) = ((1.0 + g) * a1, (1.0 + g) * a2);
    let (c1p, c2p) = ((a1p * a1p + b1 * b1).sqrt(), (a2p * a2p + b2 * b2).sqrt());
    let hue = |b: f64, a: f64| if a == 0.0 && b == 0.0 { 0.0 } else { b.atan2(a).to_degrees().rem_euclid(360.0) };
    let (h1p, h2p) = (hue(b1, a1p), hue(b2, a2p));
    let chroma_product = c1p * c2p;
    let dh = match h2p - h1p {
        _ if chroma_product == 0.0 => 0.0,
        d if d > 180.0 => d - 360.0,
        d if d < -180.0 => d + 360.0,
        d => d,
    };
    let (dl, dc) = (l2 - l1, c2p - c1p);
    let big_dh = 2.0 * chroma_product.sqrt() * (dh / 2.0).to_radians().sin();
    let l_bar = (l1 + l2) / 2.0;
    let c_bar_p = (c1p + c2p) / 2.0;
    let h_bar = match (h1p + h2p, (h1p - h2p).abs()) {
        (sum, _) if chroma_product == 0.0 => sum,
        (sum, gap) if gap <= 180.0 => sum / 2.0,
        (sum, _) if sum < 360.0 => (sum + 360.0) / 2.0,
        (sum, _) => (sum - 360.0) / 2.0,
    };
    let cos = |deg: f64| deg.to_radians().cos();
    let t = 1.0 - 0.17 * cos(h_bar - 30.0) + 0.24 * cos(2.0 * h_bar) + 0.32 * cos(3.0 * h_bar + 6.0)
        - 0.20 * cos(4.0 * h_bar - 63.0);
    let d_theta = 30.0 * (-((h_bar - 275.0) / 25.0).powi(2)).exp();
    let r_c = 2.0 * (pow7(c_bar_p) / (pow7(c_bar_p) + pow7(25.0))).sqrt();
    let s_l = 1.0 + 0.015 * (l_bar - 50.0).powi(2) / (20.0 + (l_bar - 50.0).powi(2)).sqrt();
    let s_c = 1.0 + 0.045 * c_bar_p;
    let s_h = 1.0 + 0.015 * c_bar_p * t;
    let r_t = -(2.0 * d_theta).to_radians().sin() * r_c;
    let (l, c, h) = (dl / s_l, dc / s_c, big_dh / s_h);
    (l * l + c * c + h * h + r_t * c * h).max(0.0).sqrt()
}

/// ΔE₀₀ between two images' colours as a display shows them (each channel clamped to [0, 1]) at the pixels
/// `keep` keeps: the mean and the largest. `None` when it keeps none.
pub fn image_delta_e(a: &FloatImage, b: &FloatImage, keep: &dyn Fn(usize) -> bool) -> Option<(f64, f64)> {
    let shown = |p: [f32; 4]| [0, 1, 2].map(|c| f64::from(p[c]).clamp(0.0, 1.0));
    let (mut sum, mut most, mut n) = (0.0, 0.0f64, 0usize);
    for (_, (p, q)) in a.pixels.iter().zip(&b.pixels).enumerate().filter(|(i, _)| keep(*i)) {
        let d = ciede2000(lab(shown(*p)), lab(shown(*q)));
        sum += d;
        most = most.max(d);
        n += 1;
    }
    (n > 0).then(|| (sum / n as f64, most))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Sharma, Wu and Dalal's 34 test pairs (their Table 1) but the 14th, whose hues are 180° apart to within
    /// rounding: its ΔE depends on which side of 180° the last bit falls.
    #[rustfmt::skip]
    const PAIRS: [([f64; 3], [f64; 3], f64); 33] = [
        ([50.0000, 2.6772, -79.7751], [50.0000, 0.0000, -82.7485], 2.0425),
        ([50.0000, 3.1571, -77.2803], [50.0000, 0.0000, -82.7485], 2.8615),
        ([50.0000, 2.8361, -74.0200], [50.0000, 0.0000, -82.7485], 3.4412),
        ([50.0000, -1.3802, -84.2814], [50.0000, 0.0000, -82.7485], 1.0000),
        ([50.0000, -1.1848, -84.8006], [50.0000, 0.0000, -82.7485], 1.0000),
        ([50.0000, -0.9009, -85.5211], [50.0000, 0.0000, -82.7485], 1.0000),
        ([50.0000, 0.0000, 0.0000], [50.0000, -1.0000, 2.0000], 2.3669),
        ([50.0000, -1.0000, 2.0000], [50.0000, 0.0000, 0.0000], 2.3669),
        ([50.0000, 2.4900, -0.0010], [50.0000, -2.4900, 0.0009], 7.1792),
        ([50.0000, 2.4900, -0.0010], [50.0000, -2.4900, 0.0010], 7.1792),
        ([50.0000, 2.4900, -0.0010], [50.0000, -2.4900, 0.0011], 7.2195),
        ([50.0000, 2.4900, -0.0010], [50.0000, -2.4900, 0.0012], 7.2195),
        ([50.0000, -0.0010, 2.4900], [50.0000, 0.0009, -2.4900], 4.8045),
        ([50.0000, -0.0010, 2.4900], [50.0000, 0.0011, -2.4900], 4.7461),
        ([50.0000, 2.5000, 0.0000], [50.0000, 0.0000, -2.5000], 4.3065),
        ([50.0000, 2.5000, 0.0000], [73.0000, 25.0000, -18.0000], 27.1492),
        ([50.0000, 2.5000, 0.0000], [61.0000, -5.0000, 29.0000], 22.8977),
        ([50.0000, 2.5000, 0.0000], [56.0000, -27.0000, -3.0000], 31.9030),
        ([50.0000, 2.5000, 0.0000], [58.0000, 24.0000, 15.0000], 19.4535),
        ([50.0000, 2.5000, 0.0000], [50.0000, 3.1736, 0.5854], 1.0000),
        ([50.0000, 2.5000, 0.0000], [50.0000, 3.2972, 0.0000], 1.0000),
        ([50.0000, 2.5000, 0.0000], [50.0000, 1.8634, 0.5757], 1.0000),
        ([50.0000, 2.5000, 0.0000], [50.0000, 3.2592, 0.3350], 1.0000),
        ([60.2574, -34.0099, 36.2677], [60.4626, -34.1751, 39.4387], 1.2644),
        ([63.0109, -31.0961, -5.8663], [62.8187, -29.7946, -4.0864], 1.2630),
        ([61.2901, 3.7196, -5.3901], [61.4292, 2.2480, -4.9620], 1.8731),
        ([35.0831, -44.1164, 3.7933], [35.0232, -40.0716, 1.5901], 1.8645),
        ([22.7233, 20.0904, -46.6940], [23.0331, 14.9730, -42.5619], 2.0373),
        ([36.4612, 47.8580, 18.3852], [36.2715, 50.5065, 21.2231], 1.4146),
        ([90.8027, -2.0831, 1.4410], [91.1528, -1.6435, 0.0447], 1.4441),
        ([90.9257, -0.5406, -0.9208], [88.6381, -0.8985, -0.7239], 1.5381),
        ([6.7747, -0.2908, -2.4247], [5.8714, -0.0985, -2.2286], 0.6377),
        ([2.0776, 0.0795, -1.1350], [0.9033, -0.0636, -0.5514], 0.9082),
    ];

    #[test]
    fn ciede2000_matches_sharmas_test_data() {
        for (i, (a, b, expected)) in PAIRS.iter().enumerate() {
            let d = ciede2000(*a, *b);
            assert!((d - expected).abs() < 1e-4, "pair {}: {d} against {expected}", i + 1);
            assert!((ciede2000(*b, *a) - d).abs() < 1e-9, "pair {}: not symmetric", i + 1);
        }
    }

    #[test]
    fn white_black_and_grey_have_their_cielab_coordinates() {
        let [l, a, b] = lab([1.0, 1.0, 1.0]);
        assert!((l - 100.0).abs() < 1e-9 && a.abs() < 1e-9 && b.abs() < 1e-9);
        assert_eq!(lab([0.0; 3]), [0.0, 0.0, 0.0]);
        // Linear 0.18 is L* ≈ 49.5 (middle grey).
        assert!((lab([0.18; 3])[0] - 49.496).abs() < 1e-2);
        let image = |c: f32| FloatImage { width: 2, height: 1, pixels: vec![[c, c, c, 1.0]; 2] };
        assert_eq!(image_delta_e(&image(0.5), &image(0.5), &|_| true), Some((0.0, 0.0)));
        assert_eq!(image_delta_e(&image(0.5), &image(0.4), &|_| false), None);
    }
}
