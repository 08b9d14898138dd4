//! Diffuse textures on the CPU: from PNG, JPEG, TGA or BMP files, or generated (the checker used by tests). 8-bit
//! files keep their sRGB codes; 16-bit PNGs keep their precision as linear half floats.

use std::path::Path;
use std::sync::Arc;

use crate::model::image::srgb_to_linear;

/// The largest texture side accepted (the GPU's own limit is checked at upload).
pub const MAX_TEXTURE_SIDE: u32 = 16384;

/// How a texture's bytes hold its texels (RGBA, rows top to bottom).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum TexelEncoding {
    /// 4 bytes a texel: sRGB colour codes, linear alpha (8-bit files; the GPU decodes sRGB when it samples).
    Srgb8,
    /// 8 bytes a texel: linear colour and alpha as little-endian half floats (16-bit files: 11 significant bits
    /// in linear light, finer than any 8-bit code wherever it matters), or a 16-bit data map's values.
    LinearHalf,
    /// 4 bytes a texel: values, not colours (a normal map's codes, read as code / 255).
    Unorm8,
}

impl TexelEncoding {
    /// Bytes a texel.
    pub fn bytes(self) -> usize {
        match self {
            Self::Srgb8 | Self::Unorm8 => 4,
            Self::LinearHalf => 8,
        }
    }
}

/// An object's maps besides its diffuse texture: of the equation's terms that are constant over it, each
/// scaling its term per texel (where the diffuse texture would scale the ambient term, and nothing the
/// emission), and of its normals.
#[derive(Debug, Clone, Default)]
pub struct TermMaps {
    /// Scales i_amb = m_amb S_amb instead of the diffuse texture: an MTL's `map_Ka` (where it differs from its
    /// `map_Kd`), a scene's `ambient_texture`.
    pub ambient: Option<Arc<Texture>>,
    /// Scales m_emi: an MTL's `map_Ke`, glTF's emissive texture, a scene's `emission_texture`.
    pub emission: Option<Arc<Texture>>,
    /// A tangent-space normal map (data, OpenGL's convention: +y up the image), bending the normal per pixel
    /// under Phong interpolation: an MTL's `norm` or a `map_Bump` that is not a grey height map, glTF's normal
    /// texture, a scene's `normal_texture`.
    pub normal: Option<Arc<Texture>>,
    /// glTF's metallic-roughness texture (data: metallic in B, perceptual roughness in G), scaled by the
    /// material's [`crate::model::shading::Pbr`] factors: the point's F0, roughness and share of the diffuse term
    /// per texel. Its object also has an ambient map (what each texel reflects of uniform light).
    pub metal_rough: Option<Arc<Texture>>,
}

impl TermMaps {
    /// The MAPS specialization constant's bits: 1 an ambient map, 2 an emission map, 4 a normal map, 8 a
    /// metallic-roughness map.
    pub fn bits(&self) -> u32 {
        u32::from(self.ambient.is_some())
            | (u32::from(self.emission.is_some()) << 1)
            | (u32::from(self.normal.is_some()) << 2)
            | (u32::from(self.metal_rough.is_some()) << 3)
    }

    /// The maps in binding order (ambient, emission, normal, metallic-roughness), `None` where absent.
    pub fn each(&self) -> [Option<&Arc<Texture>>; 4] {
        [self.ambient.as_ref(), self.emission.as_ref(), self.normal.as_ref(), self.metal_rough.as_ref()]
    }
}

/// What a texture file's texels are: colours (sRGB, decoded to linear light) or data (a normal map's vectors).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Texels {
    /// sRGB colour, linear alpha.
    Colour,
    /// Values as the file stores them, / 255 (or / 65535).
    Data,
}

/// An image used as a diffuse map (rows top to bottom, v = 0 at the top).
#[derive(Debug, Clone, PartialEq)]
pub struct Texture {
    /// File name or generator name, for messages and debug labels.
    pub name: String,
    /// Width in texels.
    pub width: u32,
    /// Height in texels.
    pub height: u32,
    /// `width * height` texels in `encoding`.
    pub pixels: Vec<u8>,
    /// How `pixels` holds them.
    pub encoding: TexelEncoding,
}

/// Why a texture did not load: a file that cannot be read or decoded (the object falls back to m_diff, with a
/// warning), or one too large to use (an error: it would not fit the budget or the device).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum TextureError {
    /// Missing, unreadable or in no format this reads.
    #[error("{0}")]
    Unreadable(String),
    /// Larger than [`MAX_TEXTURE_SIDE`] or [`MAX_TEXTURE_PIXELS`].
    #[error("{0}")]
    TooLarge(String),
}

/// Whether a JPEG's last scan is followed by its end-of-image marker: in the entropy-coded data a 0xFF is always
/// followed by 0x00 or a restart marker, so the last start-of-scan (FF DA) found is the main image's (an Exif
/// thumbnail, with its own markers, comes before it), and FF D9 after it says the file holds the whole image.
fn jpeg_complete(bytes: &[u8]) -> bool {
    let Some(scan) = bytes.windows(2).rposition(|w| w == [0xFF, 0xDA]) else { return false };
    bytes[scan..].windows(2).any(|w| w == [0xFF, 0xD9])
}

/// The most texels a texture may have: 8192², 256 MiB as RGBA8 before its mip chain — checked from the file's
/// header, before any pixel is decoded.
pub const MAX_TEXTURE_PIXELS: u64 = 8192 * 8192;

impl Texture {
    /// Loads a PNG (8 or 16 bits, grey, palette, alpha), JPEG, TGA or BMP file, by its content (a TGA, which has no
    /// signature, by its extension), converted to RGBA8; colour is taken as sRGB, alpha as linear. Its size is
    /// checked from the header before any pixel is decoded, and the decoder's memory is bounded by the same limit.
    pub fn load(path: &Path) -> Result<Self, TextureError> {
        Self::load_as(path, Texels::Colour)
    }

    /// [`Texture::load`] of a colour map or of a data map (a normal map: its codes are values, not sRGB).
    pub fn load_as(path: &Path, texels: Texels) -> Result<Self, TextureError> {
        let bytes = crate::util::read_limited(path, crate::util::limits::IMAGE, "texture")
            .map_err(|e| TextureError::Unreadable(format!("cannot read texture {}: {e}", path.display())))?;
        Self::decode_as(&bytes, path, texels)
    }

    /// [`Texture::load`] of a file's bytes already read (or an image a model file embeds); `path` names it in
    /// messages and gives the format by extension where the content does not.
    pub fn decode(bytes: &[u8], path: &Path) -> Result<Self, TextureError> {
        Self::decode_as(bytes, path, Texels::Colour)
    }

    /// [`Texture::decode`] of a colour map or of a data map.
    pub fn decode_as(bytes: &[u8], path: &Path, texels: Texels) -> Result<Self, TextureError> {
        let unreadable = |e: String| TextureError::Unreadable(e);
        let not_an_image = |e: &dyn std::fmt::Display| {
            unreadable(format!("texture {} is not a readable PNG, JPEG, TGA or BMP image: {e}", path.display()))
        };
        let reader = || {
            let mut reader = image::ImageReader::new(std::io::Cursor::new(bytes))
                .with_guessed_format()
                .map_err(|e| not_an_image(&e))?;
            if reader.format().is_none() {
                let by_name = image::ImageFormat::from_path(path).ok();
                reader
                    .set_format(by_name.ok_or_else(|| not_an_image(&"its content and its extension name no format"))?);
            }
            let mut limits = image::Limits::default();
            limits.max_image_width = Some(MAX_TEXTURE_SIDE);
            limits.max_image_height = Some(MAX_TEXTURE_SIDE);
            // The decoded image at 16 bits a channel, and as much again for the conversion to RGBA8.
            limits.max_alloc = Some(MAX_TEXTURE_PIXELS * 8 * 2);
            reader.limits(limits);
            Ok::<_, TextureError>(reader)
        };
        // A JPEG cut short decodes without an error, the rest of it grey: refused, as a PNG cut short is.
        if bytes.starts_with(&[0xFF, 0xD8]) && !jpeg_complete(bytes) {
            return Err(unreadable(format!(
                "texture {} is a JPEG cut short: its data ends before the image does (no end-of-image marker after \
                 its last scan)",
                path.display()
            )));
        }
        let (width, height) = reader()?.into_dimensions().map_err(|e| not_an_image(&e))?;
        let pixels = u64::from(width) * u64::from(height);
        if width == 0 || height == 0 || width.max(height) > MAX_TEXTURE_SIDE || pixels > MAX_TEXTURE_PIXELS {
            return Err(TextureError::TooLarge(format!(
                "texture {} is {width}x{height}; each side must be 1 to {MAX_TEXTURE_SIDE} and the whole at most \
                 {} Mpixel (8192²) — scale it down",
                path.display(),
                MAX_TEXTURE_PIXELS >> 20
            )));
        }
        // A photo's Exif orientation says how to turn the stored pixels upright (a phone's portrait shot is
        // stored sideways): applied, so the texture is the picture its viewer shows.
        let mut decoder = reader()?.into_decoder().map_err(|e| not_an_image(&e))?;
        let orientation =
            image::ImageDecoder::orientation(&mut decoder).unwrap_or(image::metadata::Orientation::NoTransforms);
        let mut image = image::DynamicImage::from_decoder(decoder).map_err(|e| not_an_image(&e))?;
        image.apply_orientation(orientation);
        let name = path.file_name().map_or_else(|| path.display().to_string(), |n| n.to_string_lossy().into_owned());
        let (width, height) = (image.width(), image.height());
        let wide = matches!(
            image.color(),
            image::ColorType::L16 | image::ColorType::La16 | image::ColorType::Rgb16 | image::ColorType::Rgba16
        );
        if !wide {
            let pixels = image.into_rgba8().into_raw();
            let encoding = if texels == Texels::Data { TexelEncoding::Unorm8 } else { TexelEncoding::Srgb8 };
            return Ok(Self { name, width, height, pixels, encoding });
        }
        // 16 bits a channel: colour decoded from sRGB in f64, kept as linear half floats (a data map's values as
        // they are); alpha as it is.
        let decode = |v: u16| match texels {
            Texels::Colour => crate::model::image::srgb_to_linear_f64(f64::from(v) / 65535.0),
            Texels::Data => f64::from(v) / 65535.0,
        };
        let pixels = image
            .into_rgba16()
            .pixels()
            .flat_map(|p| {
                let [r, g, b, a] = p.0;
                [decode(r), decode(g), decode(b), f64::from(a) / 65535.0]
            })
            .flat_map(|c| half::f16::from_f64(c).to_le_bytes())
            .collect();
        Ok(Self { name, width, height, pixels, encoding: TexelEncoding::LinearHalf })
    }

    /// Texel `i` (row-major) in linear light: RGB and alpha (a data map's values).
    pub fn linear(&self, i: usize) -> [f32; 4] {
        let n = self.encoding.bytes();
        let t = &self.pixels[i * n..(i + 1) * n];
        match self.encoding {
            TexelEncoding::Unorm8 => std::array::from_fn(|c| f32::from(t[c]) / 255.0),
            TexelEncoding::Srgb8 => {
                [srgb_to_linear(t[0]), srgb_to_linear(t[1]), srgb_to_linear(t[2]), f32::from(t[3]) / 255.0]
            }
            TexelEncoding::LinearHalf => {
                std::array::from_fn(|c| half::f16::from_le_bytes([t[2 * c], t[2 * c + 1]]).to_f32())
            }
        }
    }

    /// Whether any texel is less than opaque: a colour map with such an alpha cuts its object out.
    pub fn has_alpha(&self) -> bool {
        match self.encoding {
            TexelEncoding::Srgb8 | TexelEncoding::Unorm8 => self.pixels.chunks_exact(4).any(|t| t[3] < 255),
            TexelEncoding::LinearHalf => (0..self.texel_count()).any(|i| self.linear(i)[3] < 1.0),
        }
    }

    /// Whether every texel is a grey (its three colour codes equal): a `map_Bump` that is a height map, not a
    /// normal map.
    pub fn is_grey(&self) -> bool {
        (0..self.texel_count()).all(|i| {
            let [r, g, b, _] = self.linear(i);
            r == g && g == b
        })
    }

    fn texel_count(&self) -> usize {
        self.width as usize * self.height as usize
    }

    /// The values of this image read as a mask (MTL's `map_d`), one a texel in [0, 1]: its alpha where it has
    /// one, else its grey level — the mean of its colour channels as the file stores them (a mask is data, not
    /// colour, so an 8-bit grey of 128 is 128 / 255).
    fn mask(&self) -> Vec<f32> {
        let alpha = self.has_alpha();
        (0..self.texel_count())
            .map(|i| match (alpha, self.encoding) {
                (true, _) => self.linear(i)[3],
                (false, TexelEncoding::Srgb8 | TexelEncoding::Unorm8) => {
                    let t = &self.pixels[4 * i..4 * i + 3];
                    t.iter().map(|&c| f32::from(c)).sum::<f32>() / (3.0 * 255.0)
                }
                (false, TexelEncoding::LinearHalf) => {
                    let [r, g, b, _] = self.linear(i);
                    [r, g, b].map(crate::model::image::linear_to_srgb).iter().sum::<f32>() / 3.0
                }
            })
            .collect()
    }

    /// This texture with its alpha taken from `mask` read as [`Self::mask`] does, at the nearest texel where the
    /// two sizes differ: a colour map joined with its MTL `map_d`.
    pub fn with_alpha_from(&self, mask: &Texture) -> Texture {
        let values = mask.mask();
        let mut out = Texture { name: format!("{} + {}", self.name, mask.name), ..self.clone() };
        for i in 0..self.texel_count() {
            let (x, y) = ((i % self.width as usize) as u64, (i / self.width as usize) as u64);
            let mx = (x * u64::from(mask.width) / u64::from(self.width)) as usize;
            let my = (y * u64::from(mask.height) / u64::from(self.height)) as usize;
            set_alpha(self.encoding, &mut out.pixels, i, values[my * mask.width as usize + mx]);
        }
        out
    }

    /// A white texture of `mask`'s size with `mask`'s values as its alpha: a mask (`map_d`) without a colour map.
    pub fn white_with_alpha(mask: &Texture) -> Texture {
        let texels = mask.texel_count();
        let white = Texture {
            name: "white".into(),
            width: mask.width,
            height: mask.height,
            pixels: vec![255; 4 * texels],
            encoding: TexelEncoding::Srgb8,
        };
        Texture { name: mask.name.clone(), ..white.with_alpha_from(mask) }
    }

    /// The checker scene files name as `texture = "checker"`, also saved as `assets/textures/checker.png`:
    /// 256² texels, 8 × 8 squares of light and dark grey.
    pub fn builtin_checker() -> Self {
        Self { name: "checker".into(), ..Self::checker(256, 8, [230, 230, 230], [40, 40, 40]) }
    }

    /// A `size`² checkerboard of `squares`² squares alternating sRGB colours `a` and `b`.
    pub fn checker(size: u32, squares: u32, a: [u8; 3], b: [u8; 3]) -> Self {
        let cell = (size / squares.max(1)).max(1);
        let pixels = (0..size * size)
            .flat_map(|i| {
                let (x, y) = (i % size, i / size);
                let c = if (x / cell + y / cell).is_multiple_of(2) { a } else { b };
                [c[0], c[1], c[2], 255]
            })
            .collect();
        Self {
            name: format!("checker-{size}-{squares}"),
            width: size,
            height: size,
            pixels,
            encoding: TexelEncoding::Srgb8,
        }
    }
}

/// One level of a mip chain.
#[derive(Debug, Clone, PartialEq)]
pub struct MipLevel {
    /// Width in texels.
    pub width: u32,
    /// Height in texels.
    pub height: u32,
    /// Texels in the texture's encoding.
    pub pixels: Vec<u8>,
}

impl Texture {
    /// The full mip chain down to 1×1: each level averages 2×2 texels of the one above in linear light (colour
    /// decoded from sRGB, averaged, re-encoded; alpha averaged directly). Odd sizes clamp at the edge.
    pub fn mip_chain(&self) -> Vec<MipLevel> {
        let mut levels = vec![MipLevel { width: self.width, height: self.height, pixels: self.pixels.clone() }];
        while let Some(last) = levels.last().filter(|l| l.width > 1 || l.height > 1) {
            levels.push(match self.encoding {
                TexelEncoding::Srgb8 => downsample(last),
                TexelEncoding::LinearHalf => downsample_half(last),
                TexelEncoding::Unorm8 => downsample_codes(last),
            });
        }
        levels
    }
}

impl Texture {
    /// [`Self::mip_chain`] for a cut-out alpha-tested at `cutoff`: each level's alpha is scaled so that the share
    /// of its texels at or above the cutoff is the full-resolution level's (Castaño 2010). Averaged alone, thin
    /// features (leaves, chain links, grass) fade below the cutoff level by level and vanish with distance.
    pub fn mip_chain_for_cutoff(&self, cutoff: f32) -> Vec<MipLevel> {
        let mut chain = self.mip_chain();
        let encoding = self.encoding;
        let alphas = |l: &MipLevel| -> Vec<f32> {
            (0..(l.width * l.height) as usize).map(|i| alpha_of(encoding, &l.pixels, i)).collect()
        };
        let full = alphas(&chain[0]);
        let share = full.iter().filter(|&&a| a >= cutoff).count() as f64 / full.len() as f64;
        for level in &mut chain[1..] {
            let values = alphas(level);
            let Some(threshold) = coverage_threshold(&values, share) else { continue };
            let scale = f64::from(cutoff) / f64::from(threshold);
            for (i, a) in values.into_iter().enumerate() {
                set_alpha(encoding, &mut level.pixels, i, (f64::from(a) * scale).min(1.0) as f32);
            }
        }
        chain
    }
}

/// The alpha value that as many of `values` as `share` of them reach: of the two values around that rank,
/// the one whose count of values at or above it is nearer the share (ties make a count jump). `None` when no
/// positive value would do (nothing to scale).
fn coverage_threshold(values: &[f32], share: f64) -> Option<f32> {
    let mut sorted = values.to_vec();
    sorted.sort_by(|a, b| b.total_cmp(a)); // largest first
    let wanted = (share * sorted.len() as f64).round() as usize;
    if wanted == 0 {
        return None;
    }
    let at = sorted[wanted.min(sorted.len()) - 1];
    let reaching = |t: f32| sorted.iter().filter(|&&a| a >= t).count();
    // The next larger distinct value, where ties at `at` would let too many through.
    let above = sorted.iter().rev().copied().find(|&a| a > at);
    let best = match above {
        Some(b) if reaching(b).abs_diff(wanted) < reaching(at).abs_diff(wanted) => b,
        _ => at,
    };
    (best > 0.0).then_some(best)
}

fn alpha_of(encoding: TexelEncoding, pixels: &[u8], i: usize) -> f32 {
    match encoding {
        TexelEncoding::Srgb8 | TexelEncoding::Unorm8 => f32::from(pixels[4 * i + 3]) / 255.0,
        TexelEncoding::LinearHalf => half::f16::from_le_bytes([pixels[8 * i + 6], pixels[8 * i + 7]]).to_f32(),
    }
}

fn set_alpha(encoding: TexelEncoding, pixels: &mut [u8], i: usize, a: f32) {
    match encoding {
        TexelEncoding::Srgb8 | TexelEncoding::Unorm8 => pixels[4 * i + 3] = crate::model::image::encode_linear(a),
        TexelEncoding::LinearHalf => {
            pixels[8 * i + 6..8 * i + 8].copy_from_slice(&half::f16::from_f32(a).to_le_bytes())
        }
    }
}

fn downsample(src: &MipLevel) -> MipLevel {
    let (w, h) = ((src.width / 2).max(1), (src.height / 2).max(1));
    let decode = srgb_decode_table();
    let mut pixels = Vec::with_capacity((4 * w * h) as usize);
    for y in 0..h {
        for x in 0..w {
            let mut sum = [0.0f32; 4];
            for (dx, dy) in [(0, 0), (1, 0), (0, 1), (1, 1)] {
                let sx = (2 * x + dx).min(src.width - 1);
                let sy = (2 * y + dy).min(src.height - 1);
                let i = (4 * (sy * src.width + sx)) as usize;
                for c in 0..3 {
                    sum[c] += decode[src.pixels[i + c] as usize];
                }
                sum[3] += f32::from(src.pixels[i + 3]) / 255.0;
            }
            for linear in &sum[..3] {
                pixels.push(crate::model::image::encode_srgb(linear / 4.0));
            }
            pixels.push(crate::model::image::encode_linear(sum[3] / 4.0));
        }
    }
    MipLevel { width: w, height: h, pixels }
}

/// [`downsample`] of a data map's codes: the four averaged as they are, rounded.
fn downsample_codes(src: &MipLevel) -> MipLevel {
    let (w, h) = ((src.width / 2).max(1), (src.height / 2).max(1));
    let mut pixels = Vec::with_capacity((4 * w * h) as usize);
    for y in 0..h {
        for x in 0..w {
            for c in 0..4 {
                let mut sum = 0u32;
                for (dx, dy) in [(0, 0), (1, 0), (0, 1), (1, 1)] {
                    let (sx, sy) = ((2 * x + dx).min(src.width - 1), (2 * y + dy).min(src.height - 1));
                    sum += u32::from(src.pixels[(4 * (sy * src.width + sx)) as usize + c]);
                }
                pixels.push(((sum + 2) / 4) as u8);
            }
        }
    }
    MipLevel { width: w, height: h, pixels }
}

/// [`downsample`] of linear half-float texels: the four averaged as they are.
fn downsample_half(src: &MipLevel) -> MipLevel {
    let (w, h) = ((src.width / 2).max(1), (src.height / 2).max(1));
    let at = |x: u32, y: u32, c: usize| {
        let i = (8 * (y * src.width + x)) as usize + 2 * c;
        half::f16::from_le_bytes([src.pixels[i], src.pixels[i + 1]]).to_f32()
    };
    let mut pixels = Vec::with_capacity((8 * w * h) as usize);
    for y in 0..h {
        for x in 0..w {
            for c in 0..4 {
                let mut sum = 0.0;
                for (dx, dy) in [(0, 0), (1, 0), (0, 1), (1, 1)] {
                    sum += at((2 * x + dx).min(src.width - 1), (2 * y + dy).min(src.height - 1), c);
                }
                pixels.extend(half::f16::from_f32(sum / 4.0).to_le_bytes());
            }
        }
    }
    MipLevel { width: w, height: h, pixels }
}

fn srgb_decode_table() -> [f32; 256] {
    std::array::from_fn(|i| srgb_to_linear(i as u8))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_jpeg_cut_short_is_refused_and_a_whole_one_read() {
        let mut jpeg = Vec::new();
        let picture = image::RgbImage::from_fn(64, 64, |x, y| image::Rgb([(x * 4) as u8, (y * 4) as u8, 90]));
        picture.write_to(&mut std::io::Cursor::new(&mut jpeg), image::ImageFormat::Jpeg).unwrap();
        let path = Path::new("t.jpg");
        assert!(Texture::decode(&jpeg, path).is_ok());
        let Err(TextureError::Unreadable(e)) = Texture::decode(&jpeg[..jpeg.len() / 2], path) else {
            panic!("half a JPEG was read")
        };
        assert!(e.contains("cut short"), "{e}");
    }

    #[test]
    fn a_cut_outs_mip_chain_keeps_its_coverage_where_plain_averaging_loses_it() {
        // Blobs of 3 × 5 texels, 30 % of them opaque: averaged, most mixed texels fall below 0.5.
        let pixels = (0..64 * 64)
            .flat_map(|i: u32| {
                let cell = (i % 64 / 3).wrapping_mul(2_654_435_761) ^ (i / 64 / 5).wrapping_mul(40_503);
                [200, 180, 90, if cell.wrapping_mul(2_246_822_519) >> 16 & 0xFF < 77 { 255 } else { 0 }]
            })
            .collect();
        let t = Texture { name: "blobs".into(), width: 64, height: 64, pixels, encoding: TexelEncoding::Srgb8 };
        let share = |l: &MipLevel| {
            (0..(l.width * l.height) as usize).filter(|&i| alpha_of(t.encoding, &l.pixels, i) >= 0.5).count() as f64
                / f64::from(l.width * l.height)
        };
        let (plain, kept) = (t.mip_chain(), t.mip_chain_for_cutoff(0.5));
        let full = share(&kept[0]);
        assert!((0.2..0.4).contains(&full), "{full}");
        // Measured: plain 0.29, 0.38, 0.32, 0.16, 0, 0 for levels 0 to 5; kept 0.29, 0.38, 0.32, 0.30, 0.31, 0.25.
        // Level 1's texels take five values only (the mean of four 0s and 1s): no scale splits them finer.
        for (level, mip) in kept.iter().enumerate().take(6).skip(2) {
            assert!((share(mip) - full).abs() < 0.05, "level {level}: {} of {full}", share(mip));
        }
        assert_eq!(share(&kept[1]), share(&plain[1]));
        assert_eq!(share(&plain[4]), 0.0, "plain averaging loses the blobs");
        // The colour is the plain chain's: only alpha is scaled.
        assert!(
            plain.iter().zip(&kept).all(|(p, k)| p
                .pixels
                .chunks(4)
                .zip(k.pixels.chunks(4))
                .all(|(a, b)| a[..3] == b[..3]))
        );
    }

    #[test]
    fn mip_chain_halves_down_to_one_texel_and_averages_in_linear_light() {
        let t = Texture::checker(16, 2, [255, 255, 255], [0, 0, 0]);
        let chain = t.mip_chain();
        assert_eq!(
            chain.iter().map(|l| (l.width, l.height)).collect::<Vec<_>>(),
            [(16, 16), (8, 8), (4, 4), (2, 2), (1, 1)]
        );
        // Half white, half black in linear light is 0.5, which sRGB encodes as 188.
        assert_eq!(&chain[4].pixels[..], &[188, 188, 188, 255]);
        let odd = Texture::checker(5, 5, [10, 20, 30], [10, 20, 30]).mip_chain();
        assert_eq!(odd.iter().map(|l| (l.width, l.height)).collect::<Vec<_>>(), [(5, 5), (2, 2), (1, 1)]);
        assert!(odd.iter().all(|l| l.pixels.chunks(4).all(|p| p == [10, 20, 30, 255])), "a flat colour stays flat");
    }
}
