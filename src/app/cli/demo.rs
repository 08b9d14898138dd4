//! `shadelab demo`'s choices checked and its files read before the window opens.

use std::path::PathBuf;

use anyhow::Context as _;

use crate::app::demo::DemoOptions;
use crate::gpu::vk::PresentMode;
use crate::model::scene::Scene;
use crate::model::shading::{Encode, InterpSpace, Interpolation, Reflection, Variant};
use crate::studies::harness::Harness;
use crate::util::check_writable;

/// The demo's command-line choices, before files are read.
pub struct DemoRequest<'a> {
    /// Scene name or file.
    pub scene: &'a str,
    /// First view's interpolation.
    pub interpolation: Interpolation,
    /// First view's reflection model; `None` takes the scene's declared one ([`Scene::reflection`]).
    pub reflection: Option<Reflection>,
    /// Where the views interpolate at the start.
    pub space: InterpSpace,
    /// Split views.
    pub compare: Vec<Variant>,
    /// Presentation mode.
    pub present_mode: PresentMode,
    /// Window size (`None`: the default, fitted to the screen).
    pub size: Option<(u32, u32)>,
    /// Frames before exit.
    pub frames: Option<u64>,
    /// Last-frame screenshot.
    pub screenshot: Option<PathBuf>,
    /// Samples per pixel (`None`: the scene's `msaa`).
    pub msaa: Option<crate::model::Samples>,
    /// Script file.
    pub script: Option<&'a std::path::Path>,
    /// Per-view labels at the start.
    pub labels: bool,
    /// Lab panel at the start.
    pub panel: bool,
    /// Ordered dithering of the window's codes.
    pub dither: bool,
    /// Who makes the window's codes (`None`: the window's default, exact when dithering).
    pub encode: Option<Encode>,
    /// Live planning's tolerance.
    pub auto: Option<f64>,
    /// Small fits.
    pub quick_fit: bool,
    /// The error-model cache (`none`: no cache).
    pub model_cache: Option<&'a std::path::Path>,
    /// How live planning's tolerance bounds an object.
    pub weight: crate::studies::truth::bound::Weight,
    /// FLIP's viewing condition.
    pub ppd: f64,
}

/// Reads the scene and script and checks the choices, so the window opens only for a valid request.
pub fn demo_options(harness: &Harness, r: DemoRequest<'_>) -> anyhow::Result<DemoOptions> {
    if let Some(t) = r.auto
        && let Err(e) = crate::studies::live::check_tolerance(t)
    {
        anyhow::bail!("--auto {e}");
    }
    if r.auto.is_none() && (r.quick_fit || r.model_cache.is_some()) {
        let given = if r.quick_fit { "--quick-fit" } else { "--model-cache" };
        anyhow::bail!("{given} applies to live planning: add --auto TOLERANCE (e.g. --auto 0.02), or drop {given}");
    }
    if r.compare.len() == 1 || r.compare.len() > 4 {
        anyhow::bail!("--compare takes 2 to 4 variants, got {}", r.compare.len());
    }
    if let Some(path) = &r.screenshot {
        check_writable(path)?;
    }
    if r.dither && r.encode == Some(Encode::Driver) {
        anyhow::bail!("--dither is shadelab's own encode, not the driver's: drop --dither or --encode driver");
    }
    let encode = match r.encode {
        Some(encode) => encode,
        None if r.dither => Encode::Exact,
        None => crate::app::demo::WINDOW_ENCODE,
    };
    let script = match r.script {
        Some(path) => {
            let text = crate::util::read_text_limited(path, crate::util::limits::SCRIPT, "demo script")
                .with_context(|| format!("cannot read script {}", path.display()))?;
            Some(crate::app::demo::script::parse(path, &text).map_err(anyhow::Error::msg)?)
        }
        None => None,
    };
    let source = Scene::source(r.scene)?;
    let scene = crate::model::scene::parse_scene(&source.1, &source.0)?;
    let variant = Variant::new(r.interpolation, scene.reflection(r.reflection));
    Ok(DemoOptions {
        msaa: r.msaa.unwrap_or(scene.msaa),
        scene,
        source,
        variant,
        space: r.space,
        compare: r.compare,
        present_mode: r.present_mode,
        size: r.size.map(|(w, h)| [w, h]),
        frames: r.frames,
        screenshot: r.screenshot,
        script,
        validation: harness.validation(),
        device: harness.device().clone(),
        pipeline_cache: super::default_pipeline_cache(),
        labels: r.labels,
        panel: r.panel,
        dither: r.dither,
        encode,
        auto: r.auto,
        quick_fit: r.quick_fit,
        model_cache: super::live::cache_folder(r.model_cache, "--model-cache")?,
        weight: r.weight,
        ppd: r.ppd,
    })
}
