//! Image error metrics between a reference and a test image: RMSE in linear light (unclamped), PSNR on 8-bit
//! sRGB, the largest and the 99th-percentile absolute error (linear, the worst channel of each pixel), and the
//! mean and 99th percentile of NVIDIA's FLIP (LDR, on the sRGB images, at a viewing condition in pixels per
//! degree), each over any subset of pixels.

use anyhow::bail;

use super::ObjectMap;
use super::bound::{DEFAULT_PPD, ObjectError, percentile};
use crate::model::image::{FloatImage, Rgba8Image};

/// The errors of one set of pixels.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Metrics {
    /// How many pixels were measured.
    pub pixels: usize,
    /// Root mean square error over the RGB channels, linear light.
    pub rmse: f64,
    /// Peak signal-to-noise ratio of the 8-bit sRGB images, dB: infinite when they are equal, which JSON
    /// writes as `null` (the text table as `inf`).
    pub psnr: f64,
    /// Largest absolute channel error, linear.
    pub max_abs: f64,
    /// 99th percentile of each pixel's largest absolute channel error, linear.
    pub p99: f64,
    /// Mean FLIP error in [0, 1].
    pub flip: f64,
    /// 99th percentile of the pixels' FLIP (the tail of [`super::bound`]).
    pub flip_tail: f64,
}

impl Metrics {
    /// The errors of no pixels: all zero.
    pub const EMPTY: Self =
        Self { pixels: 0, rmse: 0.0, psnr: f64::INFINITY, max_abs: 0.0, p99: 0.0, flip: 0.0, flip_tail: 0.0 };

    /// The FLIP mean and tail, as [`super::bound`] judges an object.
    pub fn object_error(&self) -> ObjectError {
        ObjectError { mean: self.flip, tail: self.flip_tail }
    }

    /// One metric by name.
    pub fn get(&self, metric: Metric) -> f64 {
        match metric {
            Metric::Flip => self.flip,
            Metric::Rmse => self.rmse,
        }
    }
}

/// The metrics `auto` and `chart` can rank by.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Metric {
    /// Mean FLIP (perceptual, in [0, 1]).
    Flip,
    /// RMSE in linear light.
    Rmse,
}

impl std::fmt::Display for Metric {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            Self::Flip => "flip",
            Self::Rmse => "rmse",
        })
    }
}

/// Which encoding two images are measured in.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Measure {
    /// The float images as they are (an 8-bit file decoded to linear light): RMSE, max and p99 of the floats,
    /// PSNR and FLIP of their exact 8-bit encodings (FLIP is defined on display values in [0, 1]).
    Float,
    /// What a display shows: both images encoded to exact 8-bit sRGB first (values above 1 clip), every metric
    /// of those codes. What shadelab's PNGs and windows hold.
    Srgb8,
}

impl Measure {
    /// `image` as this measure sees it: unchanged, or its exact 8-bit encoding decoded to linear light.
    pub fn prepare(self, image: &FloatImage) -> std::borrow::Cow<'_, FloatImage> {
        match self {
            Self::Float => std::borrow::Cow::Borrowed(image),
            Self::Srgb8 => std::borrow::Cow::Owned(FloatImage::from_srgb8(&image.to_srgb8())),
        }
    }

    /// The colour format a render of this measure's output is timed into with `samples`: the 8-bit target a PNG
    /// is drawn into (exactly encoded; float where multisampled, encoded after the resolve), or the float target
    /// an EXR is read from.
    pub fn target_format(self, samples: crate::model::Samples) -> ash::vk::Format {
        use crate::gpu::capture::TargetKind;
        match self {
            Self::Float => TargetKind::Float,
            Self::Srgb8 => TargetKind::Srgb8,
        }
        .format(samples, crate::model::shading::Encode::Exact)
    }

    /// What it means, for reports.
    pub fn describe(self) -> &'static str {
        match self {
            Self::Float => "float (the images' linear values; FLIP and PSNR of their exact 8-bit encodings)",
            Self::Srgb8 => "srgb8 (both images as exact 8-bit sRGB codes, as a PNG or a window holds them)",
        }
    }
}

impl std::fmt::Display for Measure {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            Self::Float => "float",
            Self::Srgb8 => "srgb8",
        })
    }
}

/// The 8-bit floor of a reference: its float values against their own exact 8-bit encoding, over the pixels
/// `keep` selects — the error exact quantisation alone leaves. An 8-bit image measured against the float
/// reference cannot get below it (its FLIP part is 0, FLIP being taken of 8-bit encodings anyway).
pub fn quantisation_floor(reference: &FloatImage, keep: Option<&dyn Fn(usize) -> bool>) -> Metrics {
    let quantised = Measure::Srgb8.prepare(reference);
    Difference::new(reference, &quantised).expect("an image and its encoding have one size").measure(keep)
}

/// Two images prepared for measuring: their sRGB bytes and the FLIP error map.
pub struct Difference<'a> {
    reference: &'a FloatImage,
    test: &'a FloatImage,
    reference8: Rgba8Image,
    test8: Rgba8Image,
    /// Per-pixel FLIP error.
    pub flip: Vec<f32>,
    ppd: f64,
}

impl<'a> Difference<'a> {
    /// Compares `test` with `reference` (the same size) at FLIP's default viewing condition.
    pub fn new(reference: &'a FloatImage, test: &'a FloatImage) -> anyhow::Result<Self> {
        Self::seen_at(reference, test, DEFAULT_PPD)
    }

    /// [`Difference::new`] seen at `ppd` pixels per degree.
    pub fn seen_at(reference: &'a FloatImage, test: &'a FloatImage, ppd: f64) -> anyhow::Result<Self> {
        Ok(Self::reusing(reference, test, None, ppd)?.0)
    }

    /// [`Difference::seen_at`] measured in one piece on the calling thread, for callers that compare many pairs
    /// in parallel (the same map: `flip_tiles`).
    pub fn untiled(reference: &'a FloatImage, test: &'a FloatImage, ppd: f64) -> anyhow::Result<Self> {
        Self::check_sizes(reference, test)?;
        let (reference8, test8) = (reference.to_srgb8(), test.to_srgb8());
        let flip = super::flip_tiles::flip_map_untiled(&reference8, &test8, ppd);
        Ok(Self { reference, test, reference8, test8, flip, ppd })
    }

    fn check_sizes(reference: &FloatImage, test: &FloatImage) -> anyhow::Result<()> {
        if (reference.width, reference.height) != (test.width, test.height) {
            bail!(
                "the images differ in size: {}x{} and {}x{} — render both at the same --size",
                reference.width,
                reference.height,
                test.width,
                test.height
            );
        }
        Ok(())
    }

    /// [`Difference::seen_at`], taking from `memory` (the last measurement of the same view) the FLIP of the
    /// tiles that did not change; also returns how many tiles it took.
    pub fn reusing(
        reference: &'a FloatImage,
        test: &'a FloatImage,
        memory: Option<&super::flip_tiles::FlipMemory>,
        ppd: f64,
    ) -> anyhow::Result<(Self, usize)> {
        Self::check_sizes(reference, test)?;
        let (reference8, test8) = (reference.to_srgb8(), test.to_srgb8());
        // By tiles on every core of the calling pool: the whole image's map, value for value (flip_tiles.rs).
        let (flip, reused) = super::flip_tiles::flip_map_reusing(&reference8, &test8, memory, ppd);
        Ok((Self { reference, test, reference8, test8, flip, ppd }, reused))
    }

    /// What a later measurement of the same view can reuse.
    pub fn memory(&self) -> super::flip_tiles::FlipMemory {
        super::flip_tiles::FlipMemory::new(self.reference8.clone(), self.test8.clone(), self.flip.clone(), self.ppd)
    }

    /// The metrics over the pixels `keep` selects (all pixels when `None`).
    pub fn measure(&self, keep: Option<&dyn Fn(usize) -> bool>) -> Metrics {
        let mut n = 0usize;
        let (mut sq, mut sq8, mut flip, mut max_abs) = (0.0f64, 0.0f64, 0.0f64, 0.0f64);
        let mut worst = Vec::new();
        let mut flips = Vec::new();
        for i in 0..self.reference.pixels.len() {
            if keep.is_some_and(|k| !k(i)) {
                continue;
            }
            n += 1;
            let (a, b) = (self.reference.pixels[i], self.test.pixels[i]);
            let mut pixel_worst = 0.0f64;
            for c in 0..3 {
                let d = f64::from(a[c]) - f64::from(b[c]);
                let d = if d.is_nan() { f64::INFINITY } else { d };
                sq += d * d;
                pixel_worst = pixel_worst.max(d.abs());
                let d8 = f64::from(self.reference8.pixels[4 * i + c]) - f64::from(self.test8.pixels[4 * i + c]);
                sq8 += d8 * d8;
            }
            max_abs = max_abs.max(pixel_worst);
            worst.push(pixel_worst);
            flip += f64::from(self.flip[i]);
            flips.push(f64::from(self.flip[i]));
        }
        if n == 0 {
            return Metrics::EMPTY;
        }
        let mse8 = sq8 / (3 * n) as f64;
        Metrics {
            pixels: n,
            rmse: (sq / (3 * n) as f64).sqrt(),
            psnr: if mse8 == 0.0 { f64::INFINITY } else { 10.0 * (255.0f64 * 255.0 / mse8).log10() },
            max_abs,
            p99: percentile(&mut worst, 0.99),
            flip: flip / n as f64,
            flip_tail: ObjectError::of(&mut flips).tail,
        }
    }

    /// The FLIP error map coloured with the magma scale (black: no error, yellow-white: 1).
    pub fn flip_map_png(&self) -> Rgba8Image {
        let (w, h) = (self.reference.width, self.reference.height);
        let map = nv_flip::FlipImageFloat::with_data(w, h, &self.flip);
        let rgb = map.apply_color_lut(&nv_flip::magma_lut()).to_vec();
        Rgba8Image { width: w, height: h, pixels: rgb.chunks_exact(3).flat_map(|p| [p[0], p[1], p[2], 255]).collect() }
    }
}

/// Metrics over the whole image and, with an object map, over interior and silhouette pixels and per object.
#[derive(Debug, Clone, serde::Serialize)]
pub struct Comparison {
    /// Every pixel.
    pub all: Metrics,
    /// Pixels whose neighbourhood sees one object (or only background).
    pub interior: Option<Metrics>,
    /// Pixels on an edge between objects or against the background.
    pub silhouette: Option<Metrics>,
    /// Per object (its name): all, interior and silhouette pixels of the object.
    pub objects: Vec<ObjectMetrics>,
}

/// The metrics of one object's pixels.
#[derive(Debug, Clone, serde::Serialize)]
pub struct ObjectMetrics {
    /// The object's name.
    pub name: String,
    /// All its pixels.
    pub all: Metrics,
    /// Its interior pixels.
    pub interior: Metrics,
    /// Its silhouette pixels.
    pub silhouette: Metrics,
}

impl Comparison {
    /// Measures `difference` over the whole image and the regions of `map` (objects named by `names`; only
    /// those whose index `objects` accepts).
    pub fn new(
        difference: &Difference<'_>,
        map: Option<(&ObjectMap, &[String])>,
        objects: &dyn Fn(usize) -> bool,
    ) -> Self {
        let all = difference.measure(None);
        let Some((map, names)) = map else {
            return Self { all, interior: None, silhouette: None, objects: Vec::new() };
        };
        let region = |object: Option<usize>, edge: Option<bool>| {
            difference.measure(Some(&|i: usize| {
                object.is_none_or(|o| map.object(i) == Some(o)) && edge.is_none_or(|e| map.silhouette[i] == e)
            }))
        };
        let objects = (0..names.len())
            .filter(|&o| objects(o))
            .map(|o| ObjectMetrics {
                name: names[o].clone(),
                all: region(Some(o), None),
                interior: region(Some(o), Some(false)),
                silhouette: region(Some(o), Some(true)),
            })
            .collect();
        Self { all, interior: Some(region(None, Some(false))), silhouette: Some(region(None, Some(true))), objects }
    }

    /// A plain-text table, one row per region.
    pub fn table(&self) -> String {
        let mut out = format!(
            "{:<28} {:>8} {:>11} {:>9} {:>10} {:>10} {:>9} {:>9}\n",
            "region", "pixels", "RMSE", "PSNR dB", "max", "p99", "FLIP", "FLIP p99"
        );
        let mut row = |name: &str, m: &Metrics| {
            let psnr = if m.psnr.is_finite() { format!("{:.2}", m.psnr) } else { "inf".into() };
            out += &format!(
                "{name:<28} {:>8} {:>11.6} {psnr:>9} {:>10.6} {:>10.6} {:>9.6} {:>9.6}\n",
                m.pixels, m.rmse, m.max_abs, m.p99, m.flip, m.flip_tail
            );
        };
        row("all", &self.all);
        if let (Some(i), Some(s)) = (&self.interior, &self.silhouette) {
            row("interior", i);
            row("silhouette", s);
        }
        for o in &self.objects {
            row(&format!("{} (all)", o.name), &o.all);
            row(&format!("{} (interior)", o.name), &o.interior);
            row(&format!("{} (silhouette)", o.name), &o.silhouette);
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn image(pixels: Vec<[f32; 4]>, width: u32) -> FloatImage {
        let height = pixels.len() as u32 / width;
        FloatImage { width, height, pixels }
    }

    #[test]
    fn an_image_against_itself_is_error_free() {
        let a = image((0..64).map(|i| [i as f32 / 64.0, 0.5, 2.0, 1.0]).collect(), 8);
        let m = Difference::new(&a, &a).unwrap().measure(None);
        assert_eq!((m.pixels, m.rmse, m.max_abs, m.p99, m.flip), (64, 0.0, 0.0, 0.0, 0.0));
        assert!(m.psnr.is_infinite());
    }

    #[test]
    fn known_images_give_the_hand_computed_numbers() {
        // Differences per pixel (one channel each): 0.3, 0, 0, 0.4 → RMSE = sqrt((0.09 + 0.16) / 12) = 0.1443…
        let a = image(vec![[0.0, 0.0, 0.0, 1.0]; 4], 2);
        let mut b = a.clone();
        b.pixels[0][0] = 0.3;
        b.pixels[3][2] = -0.4;
        let d = Difference::new(&a, &b).unwrap();
        let m = d.measure(None);
        assert!((m.rmse - (0.25f64 / 12.0).sqrt()).abs() < 1e-7, "{}", m.rmse);
        assert!((m.max_abs - 0.4).abs() < 1e-7);
        assert!((m.p99 - 0.4).abs() < 1e-7);
        // Only the first pixel: one channel of three differs by 0.3.
        let first = d.measure(Some(&|i| i == 0));
        assert!((first.rmse - (0.09f64 / 3.0).sqrt()).abs() < 1e-7);
        // sRGB: 0.3 encodes to 149; the negative value clamps to 0 → one byte of twelve differs by 149.
        let expected = 10.0 * (255.0f64.powi(2) / (149.0f64.powi(2) / 12.0)).log10();
        assert!((m.psnr - expected).abs() < 1e-9, "{} vs {expected}", m.psnr);
        assert!(m.flip > 0.0 && d.flip[1] < d.flip[0]);
    }

    #[test]
    fn different_sizes_are_an_error_naming_both() {
        let (a, b) = (image(vec![[0.0; 4]; 4], 2), image(vec![[0.0; 4]; 4], 4));
        let e = Difference::new(&a, &b).err().expect("sizes differ").to_string();
        assert!(e.contains("2x2") && e.contains("4x1"), "{e}");
    }
}
