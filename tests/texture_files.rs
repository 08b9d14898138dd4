//! Textures in the formats users have: PNG (8 and 16 bits, grey, alpha), JPEG, TGA and BMP load as the texels
//! they hold; a file a scene names that cannot be read is an error, one an MTL names a warning; broken and
//! oversized files are refused with the file's name, sizes before any pixel is decoded.

use crate::common;

use common::temp_dir;

use std::path::{Path, PathBuf};

use shadelab::model::scene::{Texture, TextureError, load_scene};

/// A 37 × 23 gradient with an alpha ramp: every texel different, odd sizes.
fn source() -> image::RgbaImage {
    image::RgbaImage::from_fn(37, 23, |x, y| image::Rgba([(x * 7) as u8, (y * 11) as u8, (x * y) as u8, 255 - x as u8]))
}

fn save(dir: &Path, name: &str, image: impl Into<image::DynamicImage>) -> PathBuf {
    let path = dir.join(name);
    image.into().save(&path).unwrap();
    path
}

#[test]
fn png_jpeg_tga_and_bmp_textures_load_as_their_texels() {
    let dir = temp_dir("formats");
    let rgba = source();
    let rgb = image::DynamicImage::ImageRgba8(rgba.clone()).to_rgb8();
    let opaque = |p: &image::Rgba<u8>| [p[0], p[1], p[2], 255];
    let smooth = image::RgbImage::from_fn(37, 23, |x, y| image::Rgb([(x * 6) as u8, (y * 10) as u8, 128]));
    let cases: Vec<(PathBuf, Vec<u8>, u8)> = vec![
        (save(&dir, "a.png", rgba.clone()), rgba.as_raw().clone(), 0),
        (save(&dir, "a.tga", rgba.clone()), rgba.as_raw().clone(), 0),
        (save(&dir, "a.bmp", rgb.clone()), rgba.pixels().flat_map(opaque).collect(), 0),
        // JPEG is lossy (and has no alpha): within a few codes of a smooth gradient.
        (save(&dir, "a.jpg", smooth.clone()), smooth.pixels().flat_map(|p| [p[0], p[1], p[2], 255]).collect(), 8),
    ];
    for (path, expected, tolerance) in cases {
        let t = Texture::load(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        assert_eq!((t.width, t.height), (37, 23), "{}", path.display());
        let worst = t.pixels.iter().zip(&expected).map(|(a, b)| a.abs_diff(*b)).max().unwrap();
        assert!(worst <= tolerance, "{}: texels differ by up to {worst}", path.display());
    }
    // 16-bit and grey PNGs: the nearest 8-bit code of each sample.
    let wide = image::ImageBuffer::<image::Rgba<u16>, _>::from_fn(5, 3, |x, y| {
        image::Rgba([(x * 13000) as u16, (y * 30000) as u16, 257 * 7 + 128, 65535])
    });
    let t = Texture::load(&save(&dir, "wide.png", wide)).unwrap();
    assert_eq!(t.encoding, shadelab::model::scene::TexelEncoding::LinearHalf, "16 bits keep their precision");
    let [r, g, b, a] = t.linear(4);
    assert!((f64::from(r) - srgb_decode(52000.0 / 65535.0)).abs() < 1e-3 * srgb_decode(52000.0 / 65535.0), "{r}");
    assert_eq!((g, a), (0.0, 1.0));
    assert!((f64::from(b) - srgb_decode(1927.0 / 65535.0)).abs() < 1e-6, "{b}");
    // Three samples within one 8-bit code stay three values.
    let close = image::ImageBuffer::<image::Rgba<u16>, _>::from_fn(3, 1, |x, _| {
        image::Rgba([30000 + 10 * x as u16, 0, 0, 65535])
    });
    let t = Texture::load(&save(&dir, "close.png", close)).unwrap();
    let reds: Vec<f32> = (0..3).map(|i| t.linear(i)[0]).collect();
    assert!(reds[0] < reds[1] && reds[1] < reds[2], "{reds:?}");
    let grey = image::GrayImage::from_fn(4, 4, |x, _| image::Luma([x as u8 * 60]));
    let t = Texture::load(&save(&dir, "grey.png", grey)).unwrap();
    assert_eq!(&t.pixels[12..16], &[180, 180, 180, 255]);
    let _ = std::fs::remove_dir_all(&dir);
}

/// The sRGB transfer function's inverse in f64.
fn srgb_decode(c: f64) -> f64 {
    if c <= 0.040_45 { c / 12.92 } else { ((c + 0.055) / 1.055).powf(2.4) }
}

#[test]
fn a_16_bit_texture_reaches_the_gpu_finer_than_any_8_bit_code() {
    let dir = temp_dir("wide-gpu");
    // Every texel halfway between the 8-bit codes 117 and 118: its 8-bit rounding is half a code off.
    let value = 117 * 257 + 128;
    let wide = image::ImageBuffer::<image::Rgba<u16>, _>::from_pixel(4, 4, image::Rgba([value, value, value, 65535]));
    save(&dir, "wide.png", wide);
    let text = "[camera]\nposition = [0.0, 0.0, 3.0]\ntarget = [0.0, 0.0, 0.0]\n[[object]]\nshape = \"cube\"\n\
                texture = \"wide.png\"\n";
    std::fs::write(dir.join("s.toml"), text).unwrap();
    let scene = load_scene(&dir.join("s.toml")).unwrap();
    let exact = srgb_decode(f64::from(value) / 65535.0);
    let as_8_bit = f64::from(shadelab::model::image::srgb_to_linear(118));
    common::with_gpu(|ctx| {
        let mut r = shadelab::gpu::capture::HeadlessRenderer::new(ctx, scene).unwrap();
        let request = shadelab::gpu::capture::RenderRequest {
            output: shadelab::model::shading::Output::Texture,
            ..shadelab::gpu::capture::RenderRequest::new(shadelab::model::shading::Variant::default(), 32, 32)
        };
        let image = r.render_float(&request).unwrap();
        let centre = f64::from(image.get(16, 16)[0]);
        assert!((centre - exact).abs() < 3e-4, "sampled {centre}, the file holds {exact}");
        assert!((as_8_bit - exact).abs() > 1e-3, "an 8-bit code would be {as_8_bit}");
    });
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn broken_and_oversized_texture_files_are_refused_naming_the_file() {
    let dir = temp_dir("broken");
    let rgba = source();
    for name in ["t.png", "t.jpg", "t.tga", "t.bmp"] {
        let path = if name.ends_with("jpg") {
            save(&dir, name, image::DynamicImage::ImageRgba8(rgba.clone()).to_rgb8())
        } else {
            save(&dir, name, rgba.clone())
        };
        let bytes = std::fs::read(&path).unwrap();
        std::fs::write(&path, &bytes[..bytes.len() / 3]).unwrap();
        match Texture::load(&path) {
            Err(TextureError::Unreadable(e)) => assert!(e.contains(name), "{e}"),
            other => panic!("{name} cut short: {other:?}"),
        }
    }
    std::fs::write(dir.join("text.png"), "not an image").unwrap();
    assert!(matches!(Texture::load(&dir.join("text.png")), Err(TextureError::Unreadable(e)) if e.contains("text.png")));
    // A TGA header declaring 60000 × 60000 texels (18 bytes and nothing else): refused from the header.
    let mut header = [0u8; 18];
    header[2] = 2; // uncompressed true colour
    header[12..14].copy_from_slice(&60000u16.to_le_bytes());
    header[14..16].copy_from_slice(&60000u16.to_le_bytes());
    header[16] = 32;
    std::fs::write(dir.join("huge.tga"), header).unwrap();
    match Texture::load(&dir.join("huge.tga")) {
        Err(TextureError::TooLarge(e)) => assert!(e.contains("huge.tga") && e.contains("60000x60000"), "{e}"),
        Err(TextureError::Unreadable(e)) => assert!(e.contains("huge.tga"), "{e}"),
        Ok(_) => panic!("a 60000² texture loaded"),
    }
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_texture_the_scene_names_must_load_and_one_an_mtl_names_warns() {
    let dir = temp_dir("named");
    save(&dir, "bricks.jpg", image::DynamicImage::ImageRgba8(source()).to_rgb8());
    let scene = |texture: &str| {
        format!(
            "[camera]\nposition = [0.0, 0.0, 4.0]\ntarget = [0.0, 0.0, 0.0]\n\n[[object]]\nshape = \"plane\"\n\
             texture = \"{texture}\"\n"
        )
    };
    std::fs::write(dir.join("good.toml"), scene("bricks.jpg")).unwrap();
    let loaded = load_scene(&dir.join("good.toml")).expect("a JPEG texture loads");
    assert_eq!(loaded.objects[0].texture.as_ref().map(|t| t.width), Some(37));
    std::fs::write(dir.join("missing.toml"), scene("nowhere.tga")).unwrap();
    let e = load_scene(&dir.join("missing.toml")).expect_err("a missing texture the scene names is an error");
    assert!(e.to_string().contains("nowhere.tga") && e.to_string().contains("texture"), "{e}");
    // An MTL's map_Kd that cannot be read: the model renders with m_diff, and the warning names the file.
    std::fs::write(dir.join("m.mtl"), "newmtl skin\nKd 0.8 0.6 0.5\nmap_Kd gone.tga\n").unwrap();
    std::fs::write(
        dir.join("m.obj"),
        "mtllib m.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 0 1\nusemtl skin\nf 1/1 2/2 3/3\n",
    )
    .unwrap();
    let loaded = shadelab::model::scene::obj::load_obj(&dir.join("m.obj"), None).expect("the model loads");
    assert!(loaded.parts[0].texture.is_none());
    assert!(loaded.warnings.iter().any(|w| w.contains("gone.tga")), "{:?}", loaded.warnings);
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_photos_exif_orientation_turns_the_texture_upright() {
    let dir = temp_dir("exif");
    // Stored 32 × 16, left half red, right half blue; Exif orientation 6: shown turned 90° clockwise, so the
    // left edge is the top one.
    let stored =
        image::RgbImage::from_fn(32, 16, |x, _| image::Rgb(if x < 16 { [220, 20, 20] } else { [20, 20, 220] }));
    let mut jpeg = Vec::new();
    image::DynamicImage::ImageRgb8(stored)
        .write_to(&mut std::io::Cursor::new(&mut jpeg), image::ImageFormat::Jpeg)
        .unwrap();
    // An APP1 Exif segment: a big-endian TIFF header and one IFD entry, Orientation (0x0112) = 6.
    let mut app1 = vec![0xFF, 0xE1, 0, 34];
    app1.extend(b"Exif\0\0MM\0\x2A\0\0\0\x08\0\x01\x01\x12\0\x03\0\0\0\x01\0\x06\0\0\0\0\0\0");
    jpeg.splice(2..2, app1);
    let path = dir.join("phone.jpg");
    std::fs::write(&path, &jpeg).unwrap();
    let t = Texture::load(&path).unwrap();
    assert_eq!((t.width, t.height), (16, 32), "turned upright");
    let at = |x: u32, y: u32| &t.pixels[(4 * (y * t.width + x)) as usize..][..3];
    assert!(at(8, 4)[0] > 180 && at(8, 4)[2] < 60, "the top is the stored left half: {:?}", at(8, 4));
    assert!(at(8, 28)[2] > 180 && at(8, 28)[0] < 60, "the bottom is the stored right half: {:?}", at(8, 28));
    let _ = std::fs::remove_dir_all(&dir);
}
