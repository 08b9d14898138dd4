//! Diffuse textures on the CPU: 8-bit sRGB RGBA pixels from PNG files or generated (the checker used by tests).

use std::path::Path;

/// The largest texture side accepted (the GPU's own limit is checked at upload).
pub const MAX_TEXTURE_SIDE: u32 = 16384;

/// An sRGB-encoded RGBA8 image used as a diffuse map (rows top to bottom, v = 0 at the top).
#[derive(Debug, Clone, PartialEq)]
pub struct Texture {
    /// File name or generator name, for messages and debug labels.
    pub name: String,
    /// Width in texels.
    pub width: u32,
    /// Height in texels.
    pub height: u32,
    /// `4 * width * height` bytes, sRGB colour, linear alpha.
    pub pixels: Vec<u8>,
}

impl Texture {
    /// Loads a PNG (any colour type; converted to RGBA8, colour taken as sRGB).
    pub fn load_png(path: &Path) -> Result<Self, String> {
        let bytes = std::fs::read(path).map_err(|e| format!("cannot read texture {}: {e}", path.display()))?;
        let image = crate::capture::decode_png(&bytes)
            .map_err(|e| format!("texture {} is not a readable PNG: {e}", path.display()))?;
        if image.width == 0 || image.height == 0 || image.width.max(image.height) > MAX_TEXTURE_SIDE {
            return Err(format!(
                "texture {} is {}x{}; each side must be 1 to {MAX_TEXTURE_SIDE}",
                path.display(),
                image.width,
                image.height
            ));
        }
        let name = path.file_name().map_or_else(|| path.display().to_string(), |n| n.to_string_lossy().into_owned());
        Ok(Self { name, width: image.width, height: image.height, pixels: image.pixels })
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
                let c = if (x / cell + y / cell) % 2 == 0 { a } else { b };
                [c[0], c[1], c[2], 255]
            })
            .collect();
        Self { name: format!("checker-{size}-{squares}"), width: size, height: size, pixels }
    }
}
