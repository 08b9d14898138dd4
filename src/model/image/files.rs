//! Image files by extension: `.png` is 8-bit sRGB (clamped), `.exr` is linear-light RGBA32F OpenEXR with values
//! above 1 kept. Both are written atomically; both are read back into linear floats for comparison.

use std::io::Cursor;
use std::path::Path;

use anyhow::{Context as _, bail};

use super::{FloatImage, Rgba8Image, srgb_to_linear};

/// The largest image file read (1 GiB): a bound on memory for any path a user names.
pub const MAX_IMAGE_FILE_BYTES: u64 = 1 << 30;
/// The largest side of an image read.
pub const MAX_IMAGE_SIDE: usize = 16384;
/// The most pixels an image read may have: 8192² (1 GiB as linear floats, which `compare` holds twice, with
/// FLIP's own images beside them).
pub const MAX_IMAGE_PIXELS: u64 = 8192 * 8192;

/// Refuses a size a header declares before any pixel is decoded: no pixels, a side over [`MAX_IMAGE_SIDE`] or more
/// than [`MAX_IMAGE_PIXELS`] (a tiny file can declare 100000 × 100000).
fn check_size(width: u64, height: u64) -> anyhow::Result<()> {
    if width == 0 || height == 0 {
        bail!("its header declares {width}x{height}: no pixels");
    }
    if width.max(height) > MAX_IMAGE_SIDE as u64 || width * height > MAX_IMAGE_PIXELS {
        bail!(
            "its header declares {width}x{height}; images read may have at most {MAX_IMAGE_SIDE} pixels a side and              {} Mpixel (8192²) in all — scale or crop it",
            MAX_IMAGE_PIXELS >> 20
        );
    }
    Ok(())
}

/// A `.png` or `.exr` file read (bounded) but not yet decoded: its size, from the header and checked against the
/// limits on images read, is known before any pixel is, so two images can be matched first.
pub struct ImageFile {
    path: std::path::PathBuf,
    kind: ImageKind,
    bytes: Vec<u8>,
    /// Width and height, as the header declares them.
    pub size: (u32, u32),
}

impl ImageFile {
    /// Reads the file at `path` and checks its header.
    pub fn open(path: &Path) -> anyhow::Result<Self> {
        let kind = ImageKind::of(path)?;
        let bytes = crate::util::read_limited(path, MAX_IMAGE_FILE_BYTES, "image")
            .with_context(|| format!("cannot read {}", path.display()))?;
        let size = header_size(kind, &bytes).with_context(|| format!("{}", path.display()))?;
        Ok(Self { path: path.to_path_buf(), kind, bytes, size })
    }

    /// Decodes it into linear floats: a PNG decoded from sRGB, an EXR's first RGBA layer.
    pub fn decode(&self) -> anyhow::Result<FloatImage> {
        let path = self.path.display();
        let image = match self.kind {
            ImageKind::Png => {
                let image = super::decode_png(&self.bytes).with_context(|| format!("{path} is not a readable PNG"))?;
                FloatImage::from_srgb8(&image)
            }
            ImageKind::Exr => {
                FloatImage::decode_exr(&self.bytes).with_context(|| format!("{path} is not a readable OpenEXR file"))?
            }
        };
        if image.width == 0 || image.height == 0 {
            bail!("{path} has no pixels");
        }
        Ok(image)
    }
}

/// The checked size of an image file's bytes, from its header.
pub(super) fn header_size(kind: ImageKind, bytes: &[u8]) -> anyhow::Result<(u32, u32)> {
    let (width, height) = match kind {
        ImageKind::Png => {
            let (w, h) = super::png_size(bytes).context("it is not a readable PNG")?;
            (u64::from(w), u64::from(h))
        }
        ImageKind::Exr => {
            let meta = exr::meta::MetaData::read_from_buffered(Cursor::new(bytes), false)
                .context("it is not a readable OpenEXR file")?;
            let size = meta.headers.first().context("the OpenEXR file has no layers")?.layer_size;
            (size.width() as u64, size.height() as u64)
        }
    };
    check_size(width, height)?;
    Ok((width as u32, height as u32))
}

/// The image file kinds.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ImageKind {
    /// 8-bit sRGB PNG.
    Png,
    /// Linear float OpenEXR.
    Exr,
}

impl ImageKind {
    /// The kind a path's extension names, or an error saying which ones exist.
    pub fn of(path: &Path) -> anyhow::Result<Self> {
        match path.extension().and_then(|e| e.to_str()).map(str::to_ascii_lowercase).as_deref() {
            Some("png") => Ok(Self::Png),
            Some("exr") => Ok(Self::Exr),
            _ => bail!("{}: the file name must end in .png (8-bit sRGB) or .exr (linear float)", path.display()),
        }
    }
}

impl FloatImage {
    /// Writes `.png` (sRGB, clamped) or `.exr` (linear, unclamped) by the path's extension.
    pub fn write(&self, path: &Path) -> anyhow::Result<()> {
        match ImageKind::of(path)? {
            ImageKind::Png => self.to_srgb8().write_png(path),
            ImageKind::Exr => {
                let bytes = self.encode_exr().context("OpenEXR encoding failed")?;
                crate::util::write_atomic(path, &bytes).with_context(|| {
                    format!("cannot write {} — check that the folder exists and is writable", path.display())
                })
            }
        }
    }

    /// Encodes a scanline RGBA f32 OpenEXR file in memory.
    pub fn encode_exr(&self) -> exr::error::Result<Vec<u8>> {
        use exr::prelude::*;
        let width = self.width as usize;
        let channels = SpecificChannels::rgba(|Vec2(x, y): Vec2<usize>| {
            let p: [f32; 4] = self.pixels[y * width + x];
            (p[0], p[1], p[2], p[3])
        });
        let mut bytes = Cursor::new(Vec::new());
        Image::from_channels((width, self.height as usize), channels).write().to_buffered(&mut bytes)?;
        Ok(bytes.into_inner())
    }

    /// Reads a `.png` (decoded from sRGB to linear) or `.exr` (its first RGBA layer) into linear floats.
    pub fn read(path: &Path) -> anyhow::Result<Self> {
        ImageFile::open(path)?.decode()
    }

    /// Decodes the first RGBA layer of an OpenEXR file (alpha 1 where it has none), refusing huge sizes before
    /// allocating.
    pub fn decode_exr(bytes: &[u8]) -> anyhow::Result<Self> {
        use exr::prelude::*;
        let meta = exr::meta::MetaData::read_from_buffered(Cursor::new(bytes), false)?;
        let header = meta.headers.first().context("the file has no layers")?;
        let size = header.layer_size;
        check_size(size.width() as u64, size.height() as u64)?;
        let image = read()
            .no_deep_data()
            .largest_resolution_level()
            .rgba_channels(
                |resolution, _| (resolution.width(), vec![[0.0f32; 4]; resolution.width() * resolution.height()]),
                |(width, pixels): &mut (usize, Vec<[f32; 4]>), p, (r, g, b, a): (f32, f32, f32, f32)| {
                    pixels[p.y() * *width + p.x()] = [r, g, b, a];
                },
            )
            .first_valid_layer()
            .all_attributes()
            .from_buffered(Cursor::new(bytes))?;
        let layer = image.layer_data;
        let (width, pixels) = layer.channel_data.pixels;
        let height = layer.size.height();
        Ok(Self { width: width as u32, height: height as u32, pixels })
    }

    /// The linear values of an 8-bit sRGB image (alpha scaled to [0, 1]).
    pub fn from_srgb8(image: &Rgba8Image) -> Self {
        let decode: [f32; 256] = std::array::from_fn(|i| srgb_to_linear(i as u8));
        let pixels = image
            .pixels
            .chunks_exact(4)
            .map(|p| [decode[p[0] as usize], decode[p[1] as usize], decode[p[2] as usize], f32::from(p[3]) / 255.0])
            .collect();
        Self { width: image.width, height: image.height, pixels }
    }
}

impl Rgba8Image {
    /// Reads a PNG of any colour type and bit depth, converted to 8-bit RGBA (its header's size checked first).
    pub fn read_png(path: &std::path::Path) -> anyhow::Result<Self> {
        let bytes = crate::util::read_limited(path, crate::util::limits::IMAGE, "PNG image")
            .with_context(|| format!("cannot read {}", path.display()))?;
        header_size(ImageKind::Png, &bytes).with_context(|| format!("{}", path.display()))?;
        super::decode_png(&bytes).with_context(|| format!("{} is not a readable PNG", path.display()))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn exr_round_trips_values_above_one_and_below_zero_exactly() {
        let pixels =
            vec![[0.0, 1.0, 2.5, 1.0], [-0.25, 1e-6, 123.0, 0.5], [3.0, 0.5, 0.25, 1.0], [f32::MAX, 0.0, 1.0, 1.0]];
        let image = FloatImage { width: 2, height: 2, pixels };
        let back = FloatImage::decode_exr(&image.encode_exr().unwrap()).unwrap();
        assert_eq!(back, image);
    }

    #[test]
    fn png_reads_back_as_the_linear_values_of_its_bytes() {
        let image = Rgba8Image { width: 2, height: 1, pixels: vec![0, 128, 255, 255, 188, 188, 188, 255] };
        let linear = FloatImage::from_srgb8(&image);
        assert_eq!(linear.pixels[0][0], 0.0);
        assert_eq!(linear.pixels[0][2], 1.0);
        assert!((linear.pixels[1][0] - 0.5).abs() < 0.003);
        assert_eq!(linear.to_srgb8(), image, "encoding the decoded bytes gives the bytes back");
    }

    #[test]
    fn unknown_extensions_and_garbage_are_errors() {
        assert!(ImageKind::of(Path::new("x.jpg")).unwrap_err().to_string().contains(".png"));
        assert!(FloatImage::decode_exr(b"not an exr file").is_err());
    }
}
