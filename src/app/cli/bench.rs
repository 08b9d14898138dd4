//! `shadelab bench`'s choices checked and its scene read.

use crate::gpu::capture::TargetKind;
use crate::model::scene::Scene;
use crate::model::shading::{Build, Encode, Interpolation, Reflection, Variant};
use crate::studies::bench::BenchOptions;

/// The bench command's choices, before they are checked.
pub struct BenchRequest<'a> {
    /// Scene name or file.
    pub scene: &'a str,
    /// `all` or comma-separated variants.
    pub variants: &'a str,
    /// Build ways.
    pub builds: Vec<Build>,
    /// `scene` or numbers.
    pub tessellations: &'a [String],
    /// Image sizes.
    pub sizes: Vec<(u32, u32)>,
    /// Measured frames.
    pub frames: u32,
    /// Warm-up frames.
    pub warmup: u32,
    /// The small sweep.
    pub quick: bool,
    /// Which sections run.
    pub sections: Vec<crate::studies::bench::Section>,
    /// What the draws are timed into.
    pub target: TargetKind,
    /// Who makes the 8-bit target's codes, each timed.
    pub encodes: Vec<Encode>,
}

/// Checks the bench choices and reads the scene.
pub fn bench_options(r: BenchRequest<'_>) -> anyhow::Result<BenchOptions> {
    let mut variants = if r.variants == "all" {
        Variant::all().collect()
    } else {
        r.variants
            .split(',')
            .map(|v| v.trim().parse::<Variant>())
            .collect::<Result<Vec<_>, _>>()
            .map_err(anyhow::Error::msg)?
    };
    let tessellations = super::tessellation::parse(r.tessellations)?;
    if r.frames == 0 {
        anyhow::bail!("--frames must be at least 1");
    }
    if r.builds.is_empty() {
        anyhow::bail!("--builds names no build way; valid: spec, pulled, uber, separate, floor");
    }
    let (mut sizes, mut frames, mut warmup) = (r.sizes, r.frames, r.warmup);
    let mut capture_sizes = vec![(320, 240), (800, 600), (1920, 1080)];
    if r.quick {
        if r.variants == "all" {
            variants = vec![Variant::default(), Variant::new(Interpolation::Flat, Reflection::Lambert)];
        }
        sizes = vec![(160, 120)];
        (frames, warmup) = (3, 1);
        capture_sizes = vec![(160, 120)];
    }
    let mut encodes: Vec<Encode> = Vec::new();
    for e in r.encodes {
        if !encodes.contains(&e) {
            encodes.push(e);
        }
    }
    if encodes.is_empty() {
        anyhow::bail!("--encode names no encode; valid: exact, driver");
    }
    if r.target == TargetKind::Float && encodes != [Encode::Exact] {
        anyhow::bail!(
            "--encode driver times the 8-bit target's encode, and --target float has none: drop --target float or \
             --encode"
        );
    }
    use crate::studies::bench::Section;
    if r.sections.is_empty() {
        anyhow::bail!("--only names no section; valid: draw, creation, capture, load");
    }
    if !r.sections.contains(&Section::Capture) {
        capture_sizes.clear();
    }
    let draw = r.sections.contains(&Section::Draw);
    let load = match r.sections.contains(&Section::Load) {
        true if crate::model::scene::is_model(std::path::Path::new(r.scene)) => {
            Some((std::path::PathBuf::from(r.scene), if r.quick { 1 } else { 3 }))
        }
        true => anyhow::bail!(
            "--only load times opening a model file: give one as --scene ({})",
            crate::model::scene::model_file::MODEL_EXTENSIONS
        ),
        false => None,
    };
    let scene = Scene::open(r.scene)?;
    super::tessellation::check(&scene, &tessellations)?;
    Ok(BenchOptions {
        scene,
        variants,
        builds: r.builds,
        tessellations,
        sizes,
        frames,
        warmup,
        creation: r.sections.contains(&Section::Creation),
        draw,
        capture_sizes,
        target: r.target,
        encodes,
        load,
    })
}
