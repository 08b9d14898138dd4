//! Colour and spectra, both ways. Down: a spectral radiance to linear sRGB through the CIE 1931 observer, with a
//! matrix derived from sRGB's primaries and the white of the D65 table itself, so that D65 is exactly (1, 1, 1).
//! Up: an RGB reflectance to a spectrum by Mallett & Yuksel's spectral primary decomposition ("Spectral Primary
//! Decomposition for Rendering with sRGB Reflectance", EGSR 2019): ρ(λ) = r B_r(λ) + g B_g(λ) + b B_b(λ), three
//! published basis reflectances that are positive and sum to 1 at every wavelength. So white (1, 1, 1) is flat,
//! a colour in [0, 1]³ is a reflectance in [0, 1], and, the map being linear, the round trip under D65 is exact
//! — here to float precision, the basis being multiplied by the inverse of its own round-trip matrix under this
//! observer table (that matrix differs from the identity by under 1e-3). RGB lights are D65 times the upsampled
//! colour, so white light is D65.

use std::sync::OnceLock;

use glam::{DMat3, DVec3};

use super::cie::CMF;
use super::{Sampled, illuminants};

/// The spectral tables and matrices colour conversion needs, derived once.
#[derive(Debug)]
pub struct Colorimetry {
    xyz_to_rgb: DMat3,
    /// The Y of the D65 table, which the down conversion divides by so that D65 has Y = 1.
    white_y: f64,
    /// D65, the light RGB white stands for.
    d65: Sampled,
    /// The basis reflectances, made exact under this observer.
    basis: [Sampled; 3],
    /// Each channel's weight over wavelength under D65: the positive part of its colour-matching function.
    bands: [Sampled; 3],
}

/// The conversions, derived on first use.
pub fn colorimetry() -> &'static Colorimetry {
    static ONCE: OnceLock<Colorimetry> = OnceLock::new();
    ONCE.get_or_init(Colorimetry::derive)
}

impl Colorimetry {
    fn derive() -> Self {
        let d65 = Sampled::of(&illuminants::named("D65").expect("D65 is named"));
        let white = DVec3::from(d65.xyz());
        let white_y = white.y;
        // sRGB's primaries (ITU-R BT.709) as XYZ of Y = 1, scaled so that they sum to the white.
        let primary = |x: f64, y: f64| DVec3::new(x / y, 1.0, (1.0 - x - y) / y);
        let p = DMat3::from_cols(primary(0.64, 0.33), primary(0.30, 0.60), primary(0.15, 0.06));
        let s = p.inverse() * (white / white_y);
        let rgb_to_xyz = p * DMat3::from_diagonal(s);
        let xyz_to_rgb = rgb_to_xyz.inverse();
        let bands = std::array::from_fn(|c| {
            Sampled(std::array::from_fn(|i| (xyz_to_rgb.row(c).dot(DVec3::from(CMF[i])) * d65.0[i]).max(0.0)))
        });
        let mut c = Self { xyz_to_rgb, white_y, d65, basis: [Sampled::splat(0.0); 3], bands };
        let published = std::array::from_fn(|j| Sampled(std::array::from_fn(|i| PUBLISHED[i][j])));
        // Column j: what basis j comes back as under D65; the exact basis is the published one times its inverse.
        let round_trip = DMat3::from_cols_array_2d(&published.map(|b| c.rgb(&(b * d65)).to_array()));
        let exact = round_trip.inverse();
        c.basis = std::array::from_fn(|j| {
            let column = exact.col(j);
            published[0] * column.x + published[1] * column.y + published[2] * column.z
        });
        c
    }

    /// The linear sRGB of a spectral radiance, in the units of the D65 table: D65 is (1, 1, 1).
    pub fn rgb(&self, radiance: &Sampled) -> DVec3 {
        self.xyz_to_rgb * (DVec3::from(radiance.xyz()) / self.white_y)
    }

    /// The CIE XYZ of a spectral radiance, Y = 1 for D65.
    pub fn xyz(&self, radiance: &Sampled) -> DVec3 {
        DVec3::from(radiance.xyz()) / self.white_y
    }

    /// The linear sRGB a reflectance (or any factor on light: a transmittance, an index of refraction) has under
    /// D65, as a real-time renderer's RGB stands for it.
    pub fn reflectance_rgb(&self, reflectance: &Sampled) -> DVec3 {
        self.rgb(&(*reflectance * self.d65))
    }

    /// Each channel's average of `s` over wavelength, weighed by the channel's sensitivity under D65 (the positive
    /// part of its colour-matching function): a quantity that is no colour — a metal's n or k — reduced to RGB
    /// within its own range (a flat spectrum gives its value).
    pub fn band_average(&self, s: &Sampled) -> DVec3 {
        DVec3::from_array(std::array::from_fn(|c| {
            let w = &self.bands[c];
            w.0.iter().zip(s.0).map(|(w, s)| w * s).sum::<f64>() / w.0.iter().sum::<f64>()
        }))
    }

    /// The spectrum of an RGB reflectance (or factor), exact under D65: its [`Self::reflectance_rgb`] is `rgb`.
    /// A grey is exactly flat (the basis sums to 1 within 1e-5 only), so white light stays D65 to the last bit.
    pub fn reflectance(&self, rgb: DVec3) -> Sampled {
        if rgb.x == rgb.y && rgb.y == rgb.z {
            return Sampled::splat(rgb.x);
        }
        self.basis[0] * rgb.x + self.basis[1] * rgb.y + self.basis[2] * rgb.z
    }

    /// The spectrum of an RGB light or emitted radiance: D65 times the upsampled colour, so that its
    /// [`Self::rgb`] is `rgb` and white is D65.
    pub fn light(&self, rgb: DVec3) -> Sampled {
        self.reflectance(rgb) * self.d65
    }

    /// `power`, a light's relative spectrum, scaled to the luminance of RGB white (Y = 1): a named light or a
    /// light from a file is as bright as white (1, 1, 1), whatever its table's units.
    pub fn normalised_light(&self, power: &Sampled) -> Result<Sampled, String> {
        let y = power.xyz()[1];
        if y.is_nan() || y <= 0.0 {
            return Err("the light's spectrum is dark (0 wherever the eye sees): give it power in 380-780 nm".into());
        }
        Ok(*power * (self.white_y / y))
    }
}

/// Mallett & Yuksel's three basis reflectances (red, green, blue) at 380, 385, …, 780 nm, as colour-science 0.4
/// carries them (`MSDS_BASIS_FUNCTIONS_sRGB_MALLETT2019`).
#[rustfmt::skip]
const PUBLISHED: [[f64; 3]; 81] = [
    [0.3274574138, 0.3318617131, 0.3406807915], // 380
    [0.3237505783, 0.3296881878, 0.3465611866], // 385
    [0.3134394613, 0.3278600216, 0.3587004931], // 390
    [0.2888793828, 0.3191735802, 0.3919470266], // 395
    [0.2392056812, 0.2943225837, 0.4664717306], // 400
    [0.1897020369, 0.2586970648, 0.5516008956], // 405
    [0.1217460680, 0.1888943193, 0.6893596109], // 410
    [0.0745782707, 0.1253883820, 0.8000333469], // 415
    [0.0444331586, 0.0786870603, 0.8768797809], // 420
    [0.0289286321, 0.0531432709, 0.9179280974], // 425
    [0.0223166535, 0.0422881460, 0.9353952007], // 430
    [0.0169113073, 0.0333183455, 0.9497703471], // 435
    [0.0141811071, 0.0297559482, 0.9560629448], // 440
    [0.0130531427, 0.0303312505, 0.9566156069], // 445
    [0.0119861636, 0.0309885719, 0.9570252649], // 450
    [0.0112887147, 0.0316863552, 0.9570249305], // 455
    [0.0109060665, 0.0346699615, 0.9544239727], // 460
    [0.0104007135, 0.0345519574, 0.9550473290], // 465
    [0.0106373603, 0.0406848062, 0.9486778331], // 470
    [0.0109076625, 0.0544600374, 0.9346322998], // 475
    [0.0110327124, 0.0809052874, 0.9080619999], // 480
    [0.0113106566, 0.1463483029, 0.8423410395], // 485
    [0.0111546421, 0.3796796433, 0.6091657154], // 490
    [0.0101487704, 0.7667442687, 0.2231069610], // 495
    [0.0089185821, 0.8762147476, 0.1148666703], // 500
    [0.0076855763, 0.9184916556, 0.0738227679], // 505
    [0.0067057083, 0.9406555625, 0.0526387288], // 510
    [0.0059958060, 0.9537318845, 0.0402723090], // 515
    [0.0055372566, 0.9616432798, 0.0328194627], // 520
    [0.0051937842, 0.9672000197, 0.0276061959], // 525
    [0.0050253623, 0.9709897464, 0.0239848911], // 530
    [0.0051363628, 0.9728523036, 0.0220113334], // 535
    [0.0054332003, 0.9731165941, 0.0214502053], // 540
    [0.0058199859, 0.9733510692, 0.0208289445], // 545
    [0.0064005728, 0.9733511155, 0.0202483114], // 550
    [0.0074495287, 0.9722610797, 0.0202893915], // 555
    [0.0085836358, 0.9733510217, 0.0180653423], // 560
    [0.0103957625, 0.9731484952, 0.0164557422], // 565
    [0.0135654335, 0.9710613063, 0.0153732601], // 570
    [0.0193845158, 0.9663713060, 0.0142441785], // 575
    [0.0320840712, 0.9549419675, 0.0129739616], // 580
    [0.0743560378, 0.9135789896, 0.0120649741], // 585
    [0.6243937242, 0.3643488039, 0.0112574782], // 590
    [0.9183100328, 0.0715072425, 0.0101827247], // 595
    [0.9492530302, 0.0412304345, 0.0095165354], // 600
    [0.9581878333, 0.0324238742, 0.0093882927], // 605
    [0.9581877513, 0.0319246298, 0.0098876191], // 610
    [0.9581876251, 0.0312760332, 0.0105363420], // 615
    [0.9556790608, 0.0326303704, 0.0116905688], // 620
    [0.9580061549, 0.0295308721, 0.0124629729], // 625
    [0.9541015735, 0.0315617612, 0.0143366652], // 630
    [0.9476076062, 0.0356742183, 0.0167181753], // 635
    [0.9386813284, 0.0414030054, 0.0199156661], // 640
    [0.9244666828, 0.0506042604, 0.0249290562], // 645
    [0.9046060253, 0.0634343004, 0.0319596736], // 650
    [0.8804121989, 0.0789182453, 0.0406695541], // 655
    [0.8477878732, 0.0995427427, 0.0526693824], // 660
    [0.8057791266, 0.1255957601, 0.0686251105], // 665
    [0.7525318539, 0.1575909104, 0.0898772323], // 670
    [0.6864393968, 0.1953982390, 0.1181623589], // 675
    [0.6186945709, 0.2314744748, 0.1498309474], // 680
    [0.5402644440, 0.2688521361, 0.1908834093], // 685
    [0.4729644163, 0.2960291642, 0.2310064030], // 690
    [0.4327015967, 0.3097549944, 0.2575433854], // 695
    [0.4053580455, 0.3178158834, 0.2768260387], // 700
    [0.3854918350, 0.3229903474, 0.2915177728], // 705
    [0.3709835846, 0.3263538479, 0.3026625061], // 710
    [0.3576087015, 0.3291439023, 0.3132473013], // 715
    [0.3487128001, 0.3308087268, 0.3204783251], // 720
    [0.3448801193, 0.3314826899, 0.3236369947], // 725
    [0.3419178773, 0.3319845504, 0.3260973088], // 730
    [0.3395310930, 0.3323411725, 0.3281273693], // 735
    [0.3371695038, 0.3329120094, 0.3299179760], // 740
    [0.3361720185, 0.3329192797, 0.3309079012], // 745
    [0.3351674434, 0.3330276726, 0.3318036331], // 750
    [0.3344216253, 0.3331797047, 0.3323966273], // 755
    [0.3340087604, 0.3332470310, 0.3327407807], // 760
    [0.3339157928, 0.3332593492, 0.3328208571], // 765
    [0.3338184549, 0.3332750503, 0.3329017313], // 770
    [0.3336727749, 0.3332943284, 0.3330259675], // 775
    [0.3335695134, 0.3333094250, 0.3331110831], // 780
];

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn white_is_d65_and_the_round_trip_is_exact() {
        let c = colorimetry();
        let white = c.rgb(&c.d65);
        assert!((white - DVec3::ONE).abs().max_element() < 1e-14, "{white}");
        for rgb in [DVec3::ONE, DVec3::X, DVec3::Y, DVec3::Z, DVec3::new(0.8, 0.3, 0.05), DVec3::new(2.0, 0.0, 7.5)] {
            let back = c.reflectance_rgb(&c.reflectance(rgb));
            assert!((back - rgb).abs().max_element() < 1e-13 * rgb.max_element().max(1.0), "{rgb} → {back}");
            let light = c.rgb(&c.light(rgb));
            assert!((light - rgb).abs().max_element() < 1e-13 * rgb.max_element().max(1.0), "{rgb} → {light}");
        }
        // White is flat; the primaries are reflectances: in [0, 1] everywhere.
        assert_eq!(c.reflectance(DVec3::splat(0.3)), Sampled::splat(0.3));
        let sum = c.basis[0] + c.basis[1] + c.basis[2];
        assert!((sum.max_element() - 1.0).abs() < 1e-4 && (sum.min_element() - 1.0).abs() < 1e-4);
        for b in c.basis {
            assert!(b.min_element() > 0.0 && b.max_element() < 1.0);
        }
    }

    #[test]
    fn a_band_average_stays_within_the_spectrum() {
        let c = colorimetry();
        assert!((c.band_average(&Sampled::splat(0.7)) - DVec3::splat(0.7)).abs().max_element() < 1e-12);
        // A rising spectrum: red averages the long wavelengths, blue the short.
        let ramp = Sampled(std::array::from_fn(|i| i as f64));
        let avg = c.band_average(&ramp);
        assert!(avg.x > avg.y && avg.y > avg.z && avg.z > 0.0 && avg.x < 80.0, "{avg}");
    }

    #[test]
    fn the_derived_matrix_is_iecs() {
        // IEC 61966-2-1's XYZ → sRGB to its four digits: the table's D65 white is the standard's.
        let c = colorimetry();
        let iec = [[3.2406, -1.5372, -0.4986], [-0.9689, 1.8758, 0.0415], [0.0557, -0.2040, 1.0570]];
        for (row, expected) in iec.iter().enumerate() {
            for (col, e) in expected.iter().enumerate() {
                let got = c.xyz_to_rgb.row(row)[col];
                assert!((got - e).abs() < 2e-3, "row {row} col {col}: {got} against {e}");
            }
        }
    }

    #[test]
    fn a_light_from_a_table_is_as_bright_as_white() {
        let c = colorimetry();
        let a = Sampled::of(&illuminants::named("A").unwrap());
        let y = c.xyz(&c.normalised_light(&a).unwrap()).y;
        assert!((y - 1.0).abs() < 1e-12, "{y}");
        assert!(c.normalised_light(&Sampled::splat(0.0)).unwrap_err().contains("dark"));
    }
}
