//! Golden-image checks: an image against a committed PNG within a FLIP tolerance. A missing or unreadable
//! golden is a failure (never a pass); a failing comparison leaves `<name>-actual.png` and
//! `<name>-difference.png` (the FLIP map) in a folder for a person to look at.

use std::path::{Path, PathBuf};

use super::Difference;
use crate::model::image::{FloatImage, Rgba8Image};

/// Compares `actual` with the PNG at `golden`; mean FLIP must be at most `max_flip`. On failure writes
/// `<name>-actual.png` (and, when the sizes agree, `<name>-difference.png`) into `failures` and says what failed.
pub fn check(golden: &Path, actual: &Rgba8Image, max_flip: f64, failures: &Path) -> Result<f64, String> {
    let name = golden.file_stem().map_or("image".into(), |s| s.to_string_lossy().into_owned());
    let keep_actual = || -> String {
        let path = failures.join(format!("{name}-actual.png"));
        match actual.write_png(&path) {
            Ok(()) => format!("; the rendered image is {}", path.display()),
            Err(e) => format!("; could not keep the rendered image: {e:#}"),
        }
    };
    let expected = Rgba8Image::read_png(golden)
        .map_err(|e| format!("golden {} is missing or unreadable ({e:#}){}", golden.display(), keep_actual()))?;
    if (expected.width, expected.height) != (actual.width, actual.height) {
        return Err(format!(
            "{name}: rendered {}x{} but the golden {} is {}x{}{}",
            actual.width,
            actual.height,
            golden.display(),
            expected.width,
            expected.height,
            keep_actual()
        ));
    }
    let (expected_f, actual_f) = (FloatImage::from_srgb8(&expected), FloatImage::from_srgb8(actual));
    let difference = Difference::new(&expected_f, &actual_f).map_err(|e| format!("{name}: {e:#}"))?;
    let flip = difference.measure(None).flip;
    if flip <= max_flip {
        return Ok(flip);
    }
    let map: PathBuf = failures.join(format!("{name}-difference.png"));
    let kept = keep_actual();
    let map_note = match difference.flip_map_png().write_png(&map) {
        Ok(()) => format!(", FLIP map {}", map.display()),
        Err(e) => format!(", could not write the FLIP map: {e:#}"),
    };
    Err(format!("{name}: mean FLIP {flip:.4} against {} is above {max_flip}{kept}{map_note}", golden.display()))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn image(shade: u8) -> Rgba8Image {
        Rgba8Image { width: 16, height: 8, pixels: [shade, 100, 50, 255].repeat(16 * 8) }
    }

    #[test]
    fn missing_different_and_equal_goldens() {
        let dir = std::env::temp_dir().join(format!("shadelab-golden-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).unwrap();
        let golden = dir.join("g.png");
        let missing = check(&golden, &image(10), 0.01, &dir).unwrap_err();
        assert!(missing.contains("missing") && dir.join("g-actual.png").is_file(), "{missing}");
        std::fs::remove_file(dir.join("g-actual.png")).unwrap();
        image(10).write_png(&golden).unwrap();
        assert_eq!(check(&golden, &image(10), 0.01, &dir), Ok(0.0));
        assert!(!dir.join("g-actual.png").exists(), "a pass leaves nothing behind");
        let failed = check(&golden, &image(250), 0.01, &dir).unwrap_err();
        assert!(failed.contains("above 0.01"), "{failed}");
        assert!(dir.join("g-actual.png").is_file() && dir.join("g-difference.png").is_file());
        let other_size = Rgba8Image { width: 8, ..image(10) };
        let other_size = Rgba8Image { pixels: other_size.pixels[..8 * 8 * 4].to_vec(), ..other_size };
        assert!(check(&golden, &other_size, 0.01, &dir).unwrap_err().contains("8x8"));
        let _ = std::fs::remove_dir_all(&dir);
    }
}
