//! Images on the CPU and their encodings, a leaf module everything may use: RGBA32F for exact checks, 8-bit
//! sRGB for PNG files, the sRGB ↔ linear conversions and the exact 8-bit encoding (`srgb.rs`), PNG decoding (textures, goldens,
//! `compare`) and image files by extension (`files.rs`: PNG and OpenEXR).

mod files;
mod srgb;

pub use files::{ImageFile, ImageKind, MAX_IMAGE_FILE_BYTES, MAX_IMAGE_PIXELS, MAX_IMAGE_SIDE};
pub use srgb::{
    bayer8, encode_linear, encode_srgb, encode_srgb_dithered, linear_to_srgb, srgb_thresholds, srgb_to_linear,
    srgb_to_linear_f64,
};

use std::path::Path;

/// A linear RGBA float image, rows top to bottom.
#[derive(Debug, Clone, PartialEq)]
pub struct FloatImage {
    /// Width in pixels.
    pub width: u32,
    /// Height in pixels.
    pub height: u32,
    /// `width * height` pixels.
    pub pixels: Vec<[f32; 4]>,
}

impl FloatImage {
    /// The pixel at column `x`, row `y`.
    pub fn get(&self, x: u32, y: u32) -> [f32; 4] {
        self.pixels[(y * self.width + x) as usize]
    }

    /// The rectangle (x, y, width, height) of this image, which must lie inside it.
    pub fn crop(&self, [x, y, w, h]: [u32; 4]) -> FloatImage {
        let pixels = (y..y + h).flat_map(|row| (x..x + w).map(move |col| self.get(col, row))).collect();
        FloatImage { width: w, height: h, pixels }
    }

    /// Whether every channel of every pixel is finite.
    pub fn all_finite(&self) -> bool {
        self.pixels.iter().flatten().all(|c| c.is_finite())
    }

    /// The pixels with a NaN or infinite channel: how many, and the first one's column and row.
    pub fn non_finite(&self) -> Option<(usize, (u32, u32))> {
        let bad = |p: &&[f32; 4]| !p.iter().all(|c| c.is_finite());
        let first = self.pixels.iter().position(|p| bad(&p))?;
        let count = self.pixels[first..].iter().filter(bad).count();
        Some((count, (first as u32 % self.width, first as u32 / self.width)))
    }

    /// The 8-bit sRGB encoding with ordered dithering ([`encode_srgb_dithered`]; alpha rounded): no banding in
    /// smooth gradients, at the cost of codes that are no longer each pixel's nearest.
    pub fn to_srgb8_dithered(&self) -> Rgba8Image {
        let width = self.width.max(1);
        let pixels = self
            .pixels
            .iter()
            .enumerate()
            .flat_map(|(i, p)| {
                let (x, y) = (i as u32 % width, i as u32 / width);
                let code = |c: f32| encode_srgb_dithered(c, x, y);
                [code(p[0]), code(p[1]), code(p[2]), encode_linear(p[3])]
            })
            .collect();
        Rgba8Image { width: self.width, height: self.height, pixels }
    }

    /// The exactly rounded 8-bit sRGB encoding (colour clamped to [0, 1], NaN as 0; alpha stored linearly):
    /// what every 8-bit image shadelab writes is.
    pub fn to_srgb8(&self) -> Rgba8Image {
        let pixels = self
            .pixels
            .iter()
            .flat_map(|p| [encode_srgb(p[0]), encode_srgb(p[1]), encode_srgb(p[2]), encode_linear(p[3])])
            .collect();
        Rgba8Image { width: self.width, height: self.height, pixels }
    }
}

/// An 8-bit RGBA image with sRGB-encoded colour, rows top to bottom.
#[derive(Debug, Clone, PartialEq)]
pub struct Rgba8Image {
    /// Width in pixels.
    pub width: u32,
    /// Height in pixels.
    pub height: u32,
    /// `4 * width * height` bytes.
    pub pixels: Vec<u8>,
}

impl Rgba8Image {
    /// The RGBA bytes at column `x`, row `y`.
    pub fn get(&self, x: u32, y: u32) -> [u8; 4] {
        let i = 4 * (y * self.width + x) as usize;
        self.pixels[i..i + 4].try_into().expect("4 bytes")
    }

    /// The rectangle (x, y, width, height) of this image, which must lie inside it.
    pub fn crop(&self, [x, y, w, h]: [u32; 4]) -> Rgba8Image {
        let pixels = (y..y + h).flat_map(|row| (x..x + w).flat_map(move |col| self.get(col, row))).collect();
        Rgba8Image { width: w, height: h, pixels }
    }

    /// Encodes a PNG (with the sRGB chunk) in memory.
    pub fn encode_png(&self) -> Result<Vec<u8>, png::EncodingError> {
        let mut out = Vec::new();
        let mut encoder = png::Encoder::new(&mut out, self.width, self.height);
        encoder.set_color(png::ColorType::Rgba);
        encoder.set_depth(png::BitDepth::Eight);
        encoder.set_source_srgb(png::SrgbRenderingIntent::Perceptual);
        let mut writer = encoder.write_header()?;
        writer.write_image_data(&self.pixels)?;
        writer.finish()?;
        Ok(out)
    }

    /// Writes a PNG to `path` atomically: a failure leaves no partial file.
    pub fn write_png(&self, path: &Path) -> anyhow::Result<()> {
        use anyhow::Context as _;
        let bytes = self.encode_png().context("PNG encoding failed")?;
        crate::util::write_atomic(path, &bytes)
            .with_context(|| format!("cannot write {} — check that the folder exists and is writable", path.display()))
    }
}

/// The width and height a PNG's header declares, read without decoding any pixel.
pub fn png_size(bytes: &[u8]) -> Result<(u32, u32), png::DecodingError> {
    let reader = png::Decoder::new(std::io::Cursor::new(bytes)).read_info()?;
    let info = reader.info();
    Ok((info.width, info.height))
}

/// Decodes PNG bytes to 8-bit RGBA: palettes expanded, 16-bit stripped, grey and grey-alpha widened.
pub fn decode_png(bytes: &[u8]) -> Result<Rgba8Image, png::DecodingError> {
    let mut decoder = png::Decoder::new(std::io::Cursor::new(bytes));
    decoder.set_transformations(png::Transformations::EXPAND | png::Transformations::STRIP_16);
    let mut reader = decoder.read_info()?;
    let size = reader.output_buffer_size().ok_or(png::DecodingError::LimitsExceeded)?;
    let mut buf = vec![0; size];
    let info = reader.next_frame(&mut buf)?;
    let data = &buf[..info.buffer_size()];
    let pixels = match info.color_type {
        png::ColorType::Rgba => data.to_vec(),
        png::ColorType::Rgb => data.chunks_exact(3).flat_map(|c| [c[0], c[1], c[2], 255]).collect(),
        png::ColorType::GrayscaleAlpha => data.chunks_exact(2).flat_map(|c| [c[0], c[0], c[0], c[1]]).collect(),
        png::ColorType::Grayscale => data.iter().flat_map(|&g| [g, g, g, 255]).collect(),
        png::ColorType::Indexed => unreachable!("EXPAND turns palettes into RGB(A)"),
    };
    Ok(Rgba8Image { width: info.width, height: info.height, pixels })
}
