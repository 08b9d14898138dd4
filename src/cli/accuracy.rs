//! The accuracy commands: `reference` (the exact CPU image of a scene) and `compare` (error metrics of two
//! image files, optionally per object and for interiors and silhouettes).

use std::path::PathBuf;

use anyhow::bail;

use super::check_writable;
use crate::accuracy::{Comparison, Difference, ReferenceRenderer, ReferenceRequest};
use crate::capture::{FloatImage, ImageKind};
use crate::scene::Scene;
use crate::shading::{Reflection, Terms};

/// Options of `shadelab reference`.
#[derive(Debug, Clone)]
pub struct ReferenceOptions {
    /// Scene name or file.
    pub scene: String,
    /// Reflection model of objects without their own.
    pub reflection: Reflection,
    /// Term mask.
    pub terms: Terms,
    /// Width and height.
    pub size: (u32, u32),
    /// Samples per pixel (a square number).
    pub samples: u32,
    /// Output `.png` or `.exr`; `None` derives `<scene>-reference-<reflect>.png`.
    pub out: Option<PathBuf>,
}

/// Renders the exact reference of a scene and returns the path written and the time it took.
pub fn reference(options: &ReferenceOptions) -> anyhow::Result<(PathBuf, std::time::Duration)> {
    let samples_per_side = ReferenceRequest::samples_per_side_of(options.samples).map_err(anyhow::Error::msg)?;
    let scene = Scene::open(&options.scene)?;
    let out = options
        .out
        .clone()
        .unwrap_or_else(|| PathBuf::from(format!("{}-reference-{}.png", scene.name, options.reflection)));
    ImageKind::of(&out)?;
    check_writable(&out)?;
    let start = std::time::Instant::now();
    let renderer = ReferenceRenderer::new(&scene);
    let request = ReferenceRequest {
        reflection: options.reflection,
        terms: options.terms,
        width: options.size.0,
        height: options.size.1,
        samples_per_side,
    };
    let reference = renderer.render(&request);
    let took = start.elapsed();
    reference.image.write(&out)?;
    Ok((out, took))
}

/// Options of `shadelab compare`.
#[derive(Debug, Clone)]
pub struct CompareOptions {
    /// The reference image.
    pub reference: PathBuf,
    /// The image under test.
    pub test: PathBuf,
    /// Where to write the FLIP error map (PNG).
    pub map: Option<PathBuf>,
    /// A scene whose geometry says which object each pixel shows (its camera at the images' size).
    pub scene: Option<String>,
    /// Only these objects (by name) in the per-object rows.
    pub objects: Vec<String>,
    /// Fail when the whole image's FLIP mean is above this.
    pub max_flip: Option<f64>,
    /// Fail when the whole image's RMSE is above this.
    pub max_rmse: Option<f64>,
    /// Print JSON instead of a table.
    pub json: bool,
}

/// Compares two image files; returns the report text, and an error when a `--max-*` bound is exceeded.
pub fn compare(options: &CompareOptions) -> anyhow::Result<String> {
    for (name, bound) in [("--max-flip", options.max_flip), ("--max-rmse", options.max_rmse)] {
        if let Some(b) = bound.filter(|b| !b.is_finite() || *b < 0.0) {
            bail!("{name} {b} must be a finite number ≥ 0");
        }
    }
    if let Some(map) = &options.map {
        if ImageKind::of(map)? != ImageKind::Png {
            bail!("--map {} must end in .png", map.display());
        }
        check_writable(map)?;
    }
    let reference = FloatImage::read(&options.reference)?;
    let test = FloatImage::read(&options.test)?;
    let difference = Difference::new(&reference, &test)
        .map_err(|e| anyhow::anyhow!("{} vs {}: {e}", options.reference.display(), options.test.display()))?;
    let scene = options.scene.as_deref().map(Scene::open).transpose()?;
    let names: Vec<String> = scene.iter().flat_map(|s| s.objects.iter().map(|o| o.name.clone())).collect();
    for wanted in &options.objects {
        if scene.is_none() {
            bail!("--object needs --scene: the scene's geometry says which pixels show which object");
        }
        if !names.contains(wanted) {
            bail!("the scene has no object {wanted:?}; its objects: {}", names.join(", "));
        }
    }
    let map = scene.as_ref().map(|s| ReferenceRenderer::new(s).object_map(reference.width, reference.height));
    let keep = |o: usize| options.objects.is_empty() || options.objects.contains(&names[o]);
    let comparison = Comparison::new(&difference, map.as_ref().map(|m| (m, names.as_slice())), &keep);
    if let Some(path) = &options.map {
        difference.flip_map_png().write_png(path)?;
    }
    let text = if options.json { serde_json::to_string_pretty(&comparison)? + "\n" } else { comparison.table() };
    let all = &comparison.all;
    if let Some(b) = options.max_flip.filter(|b| all.flip > *b) {
        print!("{text}");
        bail!("FLIP mean {:.6} is above --max-flip {b}", all.flip);
    }
    if let Some(b) = options.max_rmse.filter(|b| all.rmse > *b) {
        print!("{text}");
        bail!("RMSE {:.6} is above --max-rmse {b}", all.rmse);
    }
    Ok(text)
}
