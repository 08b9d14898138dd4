//! The numeric sweep: every variant renders every hostile case ([`cases`]) into the float target, in both
//! interpolation spaces, at one sample per pixel and under MSAA (where an input read outside its triangle would
//! be extrapolated), and each image is searched for non-finite pixels, negative values and values above the
//! largest the equation can give for that scene (from the models' largest factors under the shader's guards).

use super::cases::Case;
use crate::gpu::capture::{HeadlessRenderer, RenderRequest};
use crate::gpu::vk::Context;
use crate::model::Samples;
use crate::model::scene::Scene;
use crate::model::shading::oracle::largest_factor;
use crate::model::shading::{InterpSpace, Interpolation, Reflection, Variant};

/// The largest value any channel of any pixel of `scene` can take under `variant`: the background, or an
/// object's m_emi + m_amb S_amb + Σ_k (m_diff S_diff^k + m_spec S_spec^k · largest factor), texture ≤ 1.
pub fn largest_value(scene: &Scene, variant: Variant) -> f64 {
    let max = |v: glam::Vec3| f64::from(v.max_element());
    let object = |o: &crate::model::scene::Object| {
        let m = &o.material;
        let reflection = o.variant.apply(variant).reflection;
        let factor = largest_factor(reflection, m);
        max(m.emission)
            + max(m.ambient * scene.ambient)
            + scene
                .lights
                .iter()
                .map(|l| max(m.diffuse * l.diffuse) + max(m.specular * l.specular) * factor)
                .sum::<f64>()
    };
    scene.objects.iter().map(object).fold(max(scene.background), f64::max)
}

/// What one variant did with one case.
#[derive(Debug, Clone, serde::Serialize)]
pub struct SweepResult {
    /// The case's group.
    pub group: &'static str,
    /// The case.
    pub case: String,
    /// `interpolation/reflection`, and the space when it is the screen.
    pub variant: String,
    /// Samples per pixel.
    pub samples: u32,
    /// Pixels in the image.
    pub pixels: usize,
    /// Pixels with a NaN or infinite channel.
    pub non_finite: usize,
    /// Pixels with a negative channel.
    pub negative: usize,
    /// Pixels with a channel above [`largest_value`].
    pub above_bound: usize,
    /// The largest finite channel value.
    pub max_value: f64,
    /// [`largest_value`].
    pub bound: f64,
}

impl SweepResult {
    /// Whether the image is free of all three faults.
    pub fn clean(&self) -> bool {
        self.non_finite == 0 && self.negative == 0 && self.above_bound == 0
    }
}

/// How many images the sweep renders per case and sample count: every variant in both interpolation spaces.
pub const IMAGES_PER_CASE_AND_SAMPLES: usize = 2 * Interpolation::ALL.len() * Reflection::ALL.len();

/// Renders every case with every variant, in both interpolation spaces and at each of `samples`, at `size`
/// and counts the faults.
pub fn run(
    ctx: &std::sync::Arc<Context>,
    cases: &[Case],
    size: (u32, u32),
    samples: &[Samples],
    mut progress: impl FnMut(),
) -> anyhow::Result<Vec<SweepResult>> {
    let mut results = Vec::new();
    let mut renderer: Option<HeadlessRenderer> = None;
    for case in cases {
        match renderer.as_mut() {
            Some(r) => r.replace_scene(case.scene.clone())?,
            None => renderer = Some(HeadlessRenderer::new(ctx, case.scene.clone())?),
        }
        let r = renderer.as_mut().expect("set above");
        // Both interpolation spaces: screen space multiplies every varying by w and then by 1/w, a path of its own.
        let configs = samples
            .iter()
            .flat_map(|&n| Variant::all().flat_map(move |v| InterpSpace::ALL.iter().map(move |&space| (v, space, n))));
        for (variant, space, samples) in configs {
            let request = RenderRequest { space, samples, ..RenderRequest::new(variant, size.0, size.1) };
            let image = r.render_float(&request)?;
            let bound = largest_value(&case.scene, variant);
            let limit = bound * (1.0 + 1e-4) + 1e-6;
            let mut result = SweepResult {
                group: case.group,
                case: case.name.clone(),
                variant: match space {
                    InterpSpace::Perspective => variant.to_string(),
                    InterpSpace::Screen => format!("{variant} (screen space)"),
                },
                samples: samples.count(),
                pixels: image.pixels.len(),
                non_finite: 0,
                negative: 0,
                above_bound: 0,
                max_value: 0.0,
                bound,
            };
            for p in &image.pixels {
                let rgb = &p[..3];
                if rgb.iter().any(|c| !c.is_finite()) {
                    result.non_finite += 1;
                    continue;
                }
                result.negative += usize::from(rgb.iter().any(|&c| c < 0.0));
                result.above_bound += usize::from(rgb.iter().any(|&c| f64::from(c) > limit));
                result.max_value = rgb.iter().map(|&c| f64::from(c)).fold(result.max_value, f64::max);
            }
            results.push(result);
            progress();
        }
    }
    Ok(results)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::shading::Material;
    use crate::model::shading::oracle::specular_factor;
    use glam::DVec3;

    #[test]
    fn the_largest_factor_bounds_every_model_at_random_directions() {
        let mut state = 11u64;
        let mut unit = move || {
            state = state.wrapping_mul(6_364_136_223_846_793_005).wrapping_add(1_442_695_040_888_963_407);
            (state >> 11) as f64 / (1u64 << 53) as f64
        };
        let materials = [
            Material { roughness: 0.0, isotropy: 0.0, ior: 10.0, shininess: 0.0, ..Material::default() },
            Material {
                roughness: 1.0,
                isotropy: 1.0,
                ior: 1.0,
                shininess: 1.0e4,
                normalized: true,
                ..Material::default()
            },
            Material { roughness: 0.2, isotropy: 0.3, shininess: 0.5, normalized: true, ..Material::default() },
        ];
        for m in &materials {
            for &reflection in Reflection::ALL {
                let bound = largest_factor(reflection, m);
                let mut seen = 0.0f64;
                for _ in 0..50_000 {
                    let mut dir = |lift: f64| {
                        let z = lift + (1.0 - lift) * unit();
                        let phi = std::f64::consts::TAU * unit();
                        let s = (1.0 - z * z).sqrt();
                        DVec3::new(s * phi.cos(), s * phi.sin(), z)
                    };
                    let (l, v) = (dir(1e-6), dir(0.0));
                    let f = specular_factor(reflection, DVec3::Z, v, l, l.z, DVec3::X, m);
                    assert!(f.is_finite() && f >= 0.0, "{reflection}: {f}");
                    seen = seen.max(f);
                }
                assert!(seen <= bound, "{reflection} {m:?}: {seen} above the bound {bound}");
            }
        }
    }
}
