//! `shadelab render` and `shadelab export-mesh`: one image of a scene, and a procedural shape as an OBJ file.

use std::path::{Path, PathBuf};

use anyhow::Context as _;

use crate::gpu::capture::{DRIVER_SRGB8_FORMAT, HeadlessRenderer, LINEAR_FORMAT, RenderRequest};
use crate::model::image::ImageKind;
use crate::model::scene::{Scene, Shape, obj_export};
use crate::model::shading::{Build, Encode, InterpSpace, Interpolation, Output, Reflection, Terms, Variant};
use crate::studies::harness::Harness;
use crate::util::check_writable;

/// Options of `shadelab render`.
#[derive(Debug, Clone)]
pub struct RenderOptions {
    /// A built-in scene name.
    pub scene: String,
    /// Interpolation.
    pub interpolation: Interpolation,
    /// Reflection model; `None` takes the scene's declared one ([`Scene::reflection`]).
    pub reflection: Option<Reflection>,
    /// Term mask.
    pub terms: Terms,
    /// Where varyings are interpolated linearly.
    pub space: InterpSpace,
    /// Width and height.
    pub size: (u32, u32),
    /// Samples per pixel; `None` takes the scene's `msaa` (1 unless it names one).
    pub msaa: Option<crate::model::Samples>,
    /// Output `.png` (8-bit sRGB) or `.exr` (linear float); `None` derives `<scene>-<interp>-<reflect>.png`.
    pub out: Option<PathBuf>,
    /// Ordered dithering of the 8-bit output instead of exact rounding (PNG only).
    pub dither: bool,
    /// Who makes the PNG's codes.
    pub encode: Encode,
}

/// Renders a scene to a PNG or OpenEXR file and returns the path written.
pub fn render(harness: &Harness, options: &RenderOptions) -> anyhow::Result<PathBuf> {
    let scene = Scene::open(&options.scene)?;
    let reflection = scene.reflection(options.reflection);
    let variant = Variant::new(options.interpolation, reflection);
    let out = options.out.clone().unwrap_or_else(|| {
        let stem = crate::util::file_stem(&scene.name);
        PathBuf::from(format!("{stem}-{}-{reflection}.png", options.interpolation))
    });
    check_writable(&out)?;
    let kind = ImageKind::of(&out)?;
    if options.dither && kind != ImageKind::Png {
        anyhow::bail!("--dither applies to 8-bit output: give --out a .png name, or drop --dither for an EXR");
    }
    if options.encode == Encode::Driver && kind != ImageKind::Png {
        anyhow::bail!("--encode driver makes 8-bit codes: give --out a .png name, or drop --encode for an EXR");
    }
    if options.encode == Encode::Driver && options.dither {
        anyhow::bail!("--dither is shadelab's own encode, not the driver's: drop --dither or --encode driver");
    }
    harness.run(|h| {
        let ctx = h.context_with_cache(super::default_pipeline_cache())?;
        // Multisampled targets are float (one sample is always offered), or under the driver's encode sRGB.
        let format = match (options.encode, kind) {
            (Encode::Driver, ImageKind::Png) => DRIVER_SRGB8_FORMAT,
            _ => LINEAR_FORMAT,
        };
        let samples =
            crate::model::Samples::for_scene(&ctx, options.msaa, (scene.msaa, Path::new(&options.scene)), format)
                .map_err(anyhow::Error::msg)?;
        let mut renderer = HeadlessRenderer::new(&ctx, scene)?;
        let request = RenderRequest {
            variant,
            terms: options.terms,
            output: Output::Shade,
            width: options.size.0,
            height: options.size.1,
            build: Build::Spec,
            samples,
            space: options.space,
            encode: options.encode,
        };
        match kind {
            ImageKind::Png if options.dither => renderer.render_float(&request)?.to_srgb8_dithered().write_png(&out)?,
            ImageKind::Png => renderer.render_srgb8(&request)?.write_png(&out)?,
            ImageKind::Exr => renderer.render_float(&request)?.write(&out)?,
        }
        Ok(())
    })?;
    Ok(out)
}

/// Writes a procedural shape as an OBJ file and returns a one-line summary.
pub fn export_mesh(shape: Shape, tessellation: Option<u32>, out: &std::path::Path) -> anyhow::Result<String> {
    if let Some(t) = tessellation.filter(|&t| t == 0 || t > crate::model::scene::MAX_TESSELLATION) {
        anyhow::bail!("tessellation {t} must be 1 to {}", crate::model::scene::MAX_TESSELLATION);
    }
    check_writable(out)?;
    let t = tessellation.unwrap_or(shape.default_tessellation());
    shape.check_budget(t).map_err(anyhow::Error::msg)?;
    let mesh = shape.mesh(Some(t));
    let text = obj_export::to_obj(&mesh, shape.name(), &format!("shadelab {} tessellation {t}", shape.name()));
    crate::util::write_atomic(out, text.as_bytes()).with_context(|| format!("cannot write {}", out.display()))?;
    Ok(format!("{}: {} vertices, {} triangles", out.display(), mesh.vertices.len(), mesh.triangle_count()))
}
