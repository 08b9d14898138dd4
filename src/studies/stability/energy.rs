//! Energy and symmetry of the reflection models, integrated on the CPU from the oracle's own formulas: the
//! directional albedo of every lobe (the white furnace: how much of the light arriving from all directions a
//! white surface sends towards one viewer), Helmholtz reciprocity f(l, v) = f(v, l) and the normalisation of
//! Beckmann's D. Each integral comes with an error estimate from the same rule at half the resolution, so a test
//! can say "at most 1 + the integration error".

use std::f64::consts::PI;

use glam::DVec3;

use crate::model::shading::Material;
use crate::model::shading::Reflection;
use crate::model::shading::albedo::estimate;
use crate::model::shading::albedo::{Estimate, albedo, brdf, direction};
use crate::model::shading::oracle::{beckmann, diffuse_weight, ggx};

/// ∫ D(h) (n·h) dω_h for Beckmann's D of roughness `m`: 1 when D is normalised.
pub fn beckmann_integral(m: f64, rows: usize) -> Estimate {
    estimate(DVec3::Z, rows, &|h| beckmann(h.z, m) * h.z)
}

/// ∫ D(h) (n·h) dω_h for GGX's D of α = `alpha` (glTF's model): 1 when D is normalised.
pub fn ggx_integral(alpha: f64, rows: usize) -> Estimate {
    estimate(DVec3::Z, rows, &|h| ggx(h.z, alpha) * h.z)
}

/// The largest |f(l, v) − f(v, l)| relative to the larger of the two, over `pairs` pseudo-random pairs of
/// directions at least `min_cos` above the horizon (fixed seed: the same pairs every run). Values below 1e-9 are
/// left out: far in a lobe's tail both are subnormal and their relative difference is rounding.
pub fn reciprocity_error(reflection: Reflection, material: &Material, pairs: usize, min_cos: f64) -> f64 {
    reciprocity_error_of(&|l, v| brdf(reflection, material, l, v), pairs, min_cos)
}

/// [`reciprocity_error`] of any BRDF `f(l, v)`.
fn reciprocity_error_of(f: &dyn Fn(DVec3, DVec3) -> f64, pairs: usize, min_cos: f64) -> f64 {
    let mut state = 0x5eed_u64;
    let mut unit = move || {
        state = state.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = state;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        (z ^ (z >> 31)) as f64 / u64::MAX as f64
    };
    let mut worst = 0.0f64;
    for _ in 0..pairs {
        let mut pick = || {
            let z = min_cos + (1.0 - min_cos) * unit();
            direction(z.acos(), 2.0 * PI * unit())
        };
        let (l, v) = (pick(), pick());
        let (a, b) = (f(l, v), f(v, l));
        let scale = a.abs().max(b.abs());
        if scale > 1e-9 {
            worst = worst.max((a - b).abs() / scale);
        }
    }
    worst
}

/// One lobe of the energy table: a model with one material.
#[derive(Debug, Clone, serde::Serialize)]
pub struct Lobe {
    /// The model's CLI name.
    pub reflection: Reflection,
    /// The parameter that varies, as text (`m_shi = 32`, `m = 0.3, ior = 1.5`).
    pub parameter: String,
    /// Energy-normalised (Phong and Blinn-Phong only).
    pub normalized: bool,
    /// glTF's whole BRDF: its specular lobe and its diffuse term of a white m_diff weighted by 1 − F(v·h) (the
    /// spec's mix of the two); otherwise the specular lobe alone.
    pub with_diffuse: bool,
    /// The material.
    #[serde(skip)]
    pub material: Material,
}

impl Lobe {
    /// A lobe of `reflection`, unnormalised, without a diffuse term.
    fn of(reflection: Reflection, parameter: String, material: Material) -> Self {
        Self { reflection, parameter, normalized: false, with_diffuse: false, material }
    }

    /// The row's label, e.g. `blinn-phong normalised, m_shi = 32`.
    pub fn label(&self) -> String {
        let norm = if self.normalized { " normalised" } else { "" };
        let diffuse = if self.with_diffuse { " with its diffuse term" } else { "" };
        format!("{}{norm}{diffuse}, {}", self.reflection, self.parameter)
    }

    /// Its BRDF f(l, v) ([`brdf`], with the weighted white diffuse term where [`Lobe::with_diffuse`]).
    pub fn brdf(&self, l: DVec3, v: DVec3) -> f64 {
        let specular = brdf(self.reflection, &self.material, l, v);
        if !self.with_diffuse || l.z <= 0.0 || v.z <= 0.0 {
            return specular;
        }
        specular + diffuse_weight(self.reflection, v, l, &self.material.fresnel()).x / PI
    }

    /// Its directional albedo towards a viewer `theta_v` from the normal ([`albedo`]; the diffuse term's share
    /// integrated about the normal, where it is spread).
    pub fn albedo(&self, theta_v: f64, rows: usize) -> Estimate {
        let specular = albedo(self.reflection, &self.material, theta_v, rows);
        if !self.with_diffuse {
            return specular;
        }
        let v = direction(theta_v, 0.0);
        let fresnel = self.material.fresnel();
        let weight = |l: DVec3| diffuse_weight(self.reflection, v, l, &fresnel).x;
        let diffuse = estimate(DVec3::Z, rows, &|l| if l.z > 0.0 { weight(l) / PI * l.z } else { 0.0 });
        Estimate { value: specular.value + diffuse.value, error: specular.error + diffuse.error }
    }

    /// Its largest relative reciprocity error over `pairs` pairs ([`reciprocity_error`]).
    pub fn reciprocity_error(&self, pairs: usize) -> f64 {
        reciprocity_error_of(&|l, v| self.brdf(l, v), pairs, 0.05)
    }
}

/// Every lobe the report integrates: the lecture's Phong and Blinn-Phong unnormalised and normalised over the
/// exponents where they fail (below 1) and where they are sharp, the physical models over roughness and ior.
pub fn lobes() -> Vec<Lobe> {
    let base = Material { specular: glam::Vec3::ONE, ..Material::default() };
    let mut lobes = vec![Lobe::of(Reflection::Lambert, "m_diff = 1".into(), base)];
    for reflection in [Reflection::Phong, Reflection::BlinnPhong] {
        for normalized in [false, true] {
            for shininess in [0.0f32, 0.5, 1.0, 4.0, 32.0, 1000.0] {
                let material = Material { shininess, normalized, ..base };
                lobes.push(Lobe { normalized, ..Lobe::of(reflection, format!("m_shi = {shininess}"), material) });
            }
        }
    }
    for reflection in [Reflection::CookTorrance, Reflection::Gltf] {
        for ior in [1.5f32, 10.0] {
            for roughness in [0.05f32, 0.3, 1.0] {
                let material = Material { roughness, ior, ..base };
                let parameter = format!("m = {roughness}, ior = {ior}");
                lobes.push(Lobe::of(reflection, parameter, material));
            }
        }
    }
    for (roughness, isotropy) in [(0.05f32, 1.0f32), (0.3, 1.0), (1.0, 1.0), (0.3, 0.1)] {
        for ior in [1.5f32, 10.0] {
            let material = Material { roughness, ior, isotropy, ..base };
            let parameter = format!("m = {roughness}, p = {isotropy}, ior = {ior}");
            lobes.push(Lobe::of(Reflection::Schlick, parameter, material));
        }
    }
    // glTF's whole BRDF, a white dielectric and a dielectric of ior 10 (F0 0.67): its energy is its mix's.
    for (roughness, ior) in [(0.05f32, 1.5f32), (0.3, 1.5), (1.0, 1.5), (0.3, 10.0)] {
        let material = Material { roughness, ior, diffuse: glam::Vec3::ONE, ..base };
        let parameter = format!("m = {roughness}, ior = {ior}");
        lobes.push(Lobe { with_diffuse: true, ..Lobe::of(Reflection::Gltf, parameter, material) });
    }
    lobes
}

/// The lobes the albedo chart follows over the view angle: the lecture's lobes where they fail (m_shi = 0.5)
/// and where they are sharp, both forms, and the physical models at their brightest.
pub fn chart_lobes() -> Vec<Lobe> {
    let wanted: [(Reflection, bool, &str); 11] = [
        (Reflection::Lambert, false, "m_diff = 1"),
        (Reflection::Phong, false, "m_shi = 0.5"),
        (Reflection::Phong, true, "m_shi = 0.5"),
        (Reflection::BlinnPhong, false, "m_shi = 0.5"),
        (Reflection::BlinnPhong, true, "m_shi = 0.5"),
        (Reflection::BlinnPhong, false, "m_shi = 32"),
        (Reflection::BlinnPhong, true, "m_shi = 32"),
        (Reflection::CookTorrance, false, "m = 0.05, ior = 10"),
        (Reflection::Schlick, false, "m = 0.05, p = 1, ior = 10"),
        (Reflection::Gltf, false, "m = 0.05, ior = 10"),
        (Reflection::Gltf, false, "m = 0.05, ior = 1.5"),
    ];
    let all = lobes();
    // glTF's rows are its whole BRDF (diffuse and specular), where its energy fails.
    let whole = |l: &Lobe| l.with_diffuse == (l.reflection == Reflection::Gltf && l.parameter.ends_with("1.5"));
    wanted
        .iter()
        .filter_map(|&(r, n, p)| {
            all.iter().find(|l| l.reflection == r && l.normalized == n && l.parameter == p && whole(l)).cloned()
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    const ROWS: usize = 384;

    fn material(shininess: f32, normalized: bool) -> Material {
        Material { shininess, normalized, ..Material::default() }
    }

    #[test]
    fn a_white_lambertian_surface_reflects_everything() {
        for deg in [0.0f64, 45.0, 85.0] {
            let a = albedo(Reflection::Lambert, &Material::default(), deg.to_radians(), ROWS);
            assert!((a.value - 1.0).abs() < 1e-3 + a.error, "{deg}°: {a:?}");
        }
    }

    #[test]
    fn normalised_phong_reflects_everything_at_normal_incidence_and_never_more() {
        for reflection in [Reflection::Phong, Reflection::BlinnPhong] {
            for shininess in [0.0f32, 1.0, 4.0, 32.0, 1000.0] {
                let m = material(shininess, true);
                let normal = albedo(reflection, &m, 0.0, ROWS);
                assert!((normal.value - 1.0).abs() < 2e-3 + normal.error, "{reflection} {shininess}: {normal:?}");
                for deg in [30.0f64, 60.0, 80.0, 89.0] {
                    let a = albedo(reflection, &m, deg.to_radians(), ROWS);
                    assert!(a.value <= 1.0 + 2e-3 + a.error, "{reflection} {shininess} at {deg}°: {a:?}");
                }
            }
        }
    }

    #[test]
    fn the_lectures_unnormalised_lobes_create_energy_at_small_exponents() {
        for reflection in [Reflection::Phong, Reflection::BlinnPhong] {
            let a = albedo(reflection, &material(0.5, false), 0.0, ROWS);
            assert!(a.value > 1.2, "{reflection}: {a:?}");
        }
    }

    #[test]
    fn beckmann_is_normalised() {
        for m in [0.01f64, 0.05, 0.3, 0.6, 1.0] {
            let e = beckmann_integral(m, 512);
            assert!((e.value - 1.0).abs() < 1e-3, "m = {m}: {e:?}");
        }
    }

    #[test]
    fn ggx_is_normalised() {
        for alpha in [0.05f64, 0.3, 0.6, 1.0] {
            let e = ggx_integral(alpha, 512);
            assert!((e.value - 1.0).abs() < 2e-3, "α = {alpha}: {e:?}");
        }
    }

    #[test]
    fn gltf_diffuse_and_specular_together_conserve_energy_but_at_grazing_views_of_smooth_dielectrics() {
        let whole = |m| Lobe { with_diffuse: true, ..Lobe::of(Reflection::Gltf, String::new(), m) };
        // The spec's mix weights the diffuse term by 1 − F(v·h) per light, which is not 1 minus the specular
        // lobe's directional albedo: seen near grazing, a smooth dielectric's sharp lobe reflects F(v·n) of the
        // light while the diffuse term, lit mostly from where v·h is large, keeps nearly all of its own.
        for (roughness, ior) in [(0.05f32, 1.5f32), (0.3, 1.5), (1.0, 1.5), (0.3, 10.0)] {
            let m = Material { roughness, ior, diffuse: glam::Vec3::ONE, ..Material::default() };
            for deg in [0.0f64, 45.0] {
                let a = whole(m).albedo(deg.to_radians(), ROWS);
                assert!(a.value <= 1.0 + 2e-3 + a.error, "m = {roughness}, ior = {ior} at {deg}°: {a:?}");
                assert!(a.value > 0.85, "m = {roughness}, ior = {ior} at {deg}°: {a:?}");
            }
        }
        let smooth = Material { roughness: 0.05, ior: 1.5, diffuse: glam::Vec3::ONE, ..Material::default() };
        let grazing = whole(smooth).albedo(80f64.to_radians(), ROWS);
        assert!(grazing.value > 1.2, "{grazing:?}");
        let rough = Material { roughness: 1.0, ..smooth };
        assert!(whole(rough).albedo(80f64.to_radians(), ROWS).value <= 1.0);
        assert!(whole(rough).reciprocity_error(2_000) < 1e-6, "1 − F(v·h) is symmetric in l and v");
    }

    #[test]
    fn the_symmetric_models_are_reciprocal_and_the_lectures_are_not() {
        let m = Material { roughness: 0.3, isotropy: 0.2, ..material(20.0, true) };
        let symmetric = [
            Reflection::Lambert,
            Reflection::Phong,
            Reflection::BlinnPhong,
            Reflection::CookTorrance,
            Reflection::Gltf,
        ];
        for reflection in symmetric {
            let e = reciprocity_error(reflection, &m, 20_000, 0.05);
            assert!(e < 1e-6, "{reflection}: {e}");
        }
        let schlick = reciprocity_error(Reflection::Schlick, &m, 20_000, 0.05);
        assert!(schlick < 1e-6, "schlick: {schlick}");
        for reflection in [Reflection::Phong, Reflection::BlinnPhong] {
            let e = reciprocity_error(reflection, &material(20.0, false), 2_000, 0.05);
            assert!(e > 0.1, "unnormalised {reflection} should not be reciprocal: {e}");
        }
    }

    #[test]
    fn cook_torrance_and_gltf_conserve_energy_and_schlick_only_away_from_grazing() {
        let physical = lobes();
        let albedo_at = |lobe: &Lobe, deg: f64| albedo(lobe.reflection, &lobe.material, deg.to_radians(), ROWS);
        let mut schlick_grazing = 0.0f64;
        let models = [Reflection::CookTorrance, Reflection::Schlick, Reflection::Gltf];
        for lobe in physical.iter().filter(|l| models.contains(&l.reflection)) {
            for deg in [0.0f64, 45.0, 80.0, 89.0] {
                let a = albedo_at(lobe, deg);
                if lobe.reflection == Reflection::Schlick && deg > 85.0 {
                    schlick_grazing = schlick_grazing.max(a.value);
                } else {
                    assert!(a.value <= 1.0 + 2e-3 + a.error, "{} at {deg}°: {a:?}", lobe.label());
                }
            }
        }
        // Schlick's G(v) = v / (r − r v + v) stays near 1 at grazing views where Smith's masking of his Z lobe
        // falls to a half: the lobe reflects more than arrives (docs/models.md, Energy).
        assert!(schlick_grazing > 1.4, "Schlick at 89°: {schlick_grazing}");
    }
}
