//! Surface materials: the lecture's m_amb, m_diff, m_spec, m_shi plus what the physical models need.

use glam::{DVec3, Vec3};

use super::{Fresnel, Reflection};

/// Below this roughness the microfacet lobes are clamped (D would overflow; the highlight is sub-pixel anyway).
pub const MIN_ROUGHNESS: f64 = 0.01;

/// A metal's complex index of refraction n + i k, per RGB channel: what the physical models' Fresnel term is of
/// instead of `ior` (the spectral reference takes it per wavelength; docs/models.md).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Conductor {
    /// The real part n, > 0.
    pub n: Vec3,
    /// The extinction coefficient k, ≥ 0.
    pub k: Vec3,
}

/// glTF's metallic and roughness factors of a material whose metallic-roughness texture gives them per texel
/// (`TermMaps::metal_rough`): the point's metallic is the texture's B times `metallic`, its roughness α the square
/// of G times `roughness`, its F0 = mix(`dielectric_f0`, base colour, metallic), drawn as a conductor of k = 0.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Pbr {
    /// glTF's metallicFactor in [0, 1].
    pub metallic: f32,
    /// glTF's (perceptual) roughnessFactor in [0, 1].
    pub roughness: f32,
    /// F0 of a dielectric of the material's ior (0.04 at glTF's 1.5).
    pub dielectric_f0: f32,
}

impl Pbr {
    /// The point's metallic, roughness α (at least [`MIN_ROUGHNESS`]) and F0 per channel, at a
    /// texel of the metallic-roughness texture `texel` (its values / 255) on a base colour `base`.
    pub fn at(&self, texel: [f32; 4], base: Vec3) -> (f32, f32, Vec3) {
        let metallic = (texel[2] * self.metallic).clamp(0.0, 1.0);
        let r = (texel[1] * self.roughness).clamp(0.0, 1.0);
        let alpha = (r * r).max(MIN_ROUGHNESS as f32);
        let f0 = Vec3::splat(self.dielectric_f0).lerp(base, metallic).clamp(Vec3::ZERO, Vec3::ONE);
        (metallic, alpha, f0)
    }

    /// The conductor of k = 0 whose F0 is `f0` per channel: n = (1 + √F0) / (1 − √F0), √F0 at most 0.98.
    pub fn conductor(f0: Vec3) -> Conductor {
        let root = f0.clamp(Vec3::ZERO, Vec3::ONE).powf(0.5).min(Vec3::splat(0.98));
        Conductor { n: (Vec3::ONE + root) / (Vec3::ONE - root), k: Vec3::ZERO }
    }
}

/// The largest n or k a conductor may have (measured metals' k in the visible stays below 10).
pub const MAX_CONDUCTOR_INDEX: f32 = 100.0;

/// A material. Colours are linear RGB.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Material {
    /// m_amb: how much of the global ambient S_amb is reflected.
    pub ambient: Vec3,
    /// m_diff: Lambert diffuse reflectance.
    pub diffuse: Vec3,
    /// m_spec: specular colour (a tint on the physical models' Fresnel term).
    pub specular: Vec3,
    /// m_shi: Phong / Blinn exponent, ≥ 0.
    pub shininess: f32,
    /// Microfacet roughness in [0, 1]: Beckmann m for Cook-Torrance; Schlick's r is its square.
    /// Values below 0.01 are treated as 0.01 (see docs/models.md).
    pub roughness: f32,
    /// Index of refraction ≥ 1: Cook-Torrance's Fresnel and Schlick's f0 = ((n − 1) / (n + 1))².
    pub ior: f32,
    /// A metal: the Fresnel term of Cook-Torrance and Schlick is a conductor's, of this index, not `ior`'s.
    pub conductor: Option<Conductor>,
    /// Schlick's isotropy p in [0, 1]: 1 isotropic, towards 0 stretched along the tangent.
    pub isotropy: f32,
    /// m_emi: the light the surface emits, whatever lights it (the lecture's emission parameter).
    pub emission: Vec3,
    /// Opacity in [0, 1] (MTL `d`, glTF's base colour alpha): multiplies the texture's alpha into the coverage
    /// the alpha test compares with [`Material::alpha_cutoff`].
    pub opacity: f32,
    /// The alpha test in [0, 1]: a point whose coverage (opacity × the texture's alpha) is below it is cut out,
    /// not drawn and not seen by the reference. 0, the default, cuts nothing: the object is opaque and its
    /// pipelines carry no test.
    pub alpha_cutoff: f32,
    /// Seen from both sides (glTF's `doubleSided`, leaves and other thin cut-outs): a back face is drawn with
    /// the normal turned towards the viewer instead of being culled.
    pub double_sided: bool,
    /// How far a normal map bends the normal: its x and y times this (glTF's normal texture scale, MTL `-bm`).
    pub normal_scale: f32,
    /// Energy-normalised Phong and Blinn-Phong lobes (the physical models are normalised already): the lobe
    /// times `(n·l)` and [`Material::lobe_scale`], so that a white lobe reflects all the light at normal incidence.
    pub normalized: bool,
    /// Described physically — by its roughness and Fresnel term, as a glTF or PBR MTL material is: the lecture's
    /// Phong and Blinn-Phong lobes draw it through the matched parameters (docs/models.md), their exponent from
    /// the roughness ([`Material::lobe_exponent`]) and their height F0 / (4 m²), F0 its Fresnel term at normal
    /// incidence, so that every model draws the same surface; m_shi is then not read.
    pub physical: bool,
    /// The reflection model the material's file declares for it — glTF's own for a glTF material and an MTL
    /// one with PBR keys — which renders it when no model is asked for ([`crate::model::scene::Scene::reflection`]).
    /// `None`: the file declares none (the lecture's materials).
    pub declared: Option<Reflection>,
    /// glTF's factors where its metallic-roughness texture gives metallic and roughness per texel.
    pub pbr: Option<Pbr>,
}

impl Default for Material {
    fn default() -> Self {
        Self {
            ambient: Vec3::splat(0.5),
            diffuse: Vec3::splat(0.5),
            specular: Vec3::ONE,
            shininess: 32.0,
            roughness: 0.3,
            ior: 1.5,
            conductor: None,
            isotropy: 1.0,
            emission: Vec3::ZERO,
            opacity: 1.0,
            alpha_cutoff: 0.0,
            double_sided: false,
            normal_scale: 1.0,
            normalized: false,
            physical: false,
            declared: None,
            pbr: None,
        }
    }
}

/// The Blinn-Phong exponent whose lobe matches a Beckmann distribution of roughness `m`: near its peak
/// exp(−tan²α / m²) ≈ cos^s α with s = 2 / m² − 2 (Walter et al. 2007).
pub fn blinn_exponent(m: f64) -> f64 {
    let m = m.max(MIN_ROUGHNESS);
    (2.0 / (m * m) - 2.0).clamp(0.0, 1.0e4)
}

impl Material {
    /// What a normalised lobe (`normalized`) is multiplied by besides `(n·l)`, in the lecture's scale (π times the
    /// BRDF's factor): Phong (n + 2) / 2, the modified Phong BRDF's (n + 2) / 2π; Blinn-Phong the exact factor
    /// (n + 2)(n + 4) / (8 (2^(−n/2) + n)), whose large-n form is the common (n + 8) / 8π (that one reflects up to
    /// 6 % more than it receives at normal incidence for 1 ≤ n ≤ 100; docs/models.md). 1 for every other model and
    /// for unnormalised lobes.
    /// For a [`Material::physical`] one, 1 / (4 m²) (the lobe's height at normal incidence over F0).
    pub fn lobe_scale(&self, reflection: Reflection) -> f64 {
        let n = f64::from(self.shininess).max(0.0);
        let lobe = matches!(reflection, Reflection::Phong | Reflection::BlinnPhong);
        if self.physical && lobe {
            let m = f64::from(self.roughness).max(MIN_ROUGHNESS);
            return 1.0 / (4.0 * m * m);
        }
        match reflection {
            Reflection::Phong if self.normalized => (n + 2.0) / 2.0,
            Reflection::BlinnPhong if self.normalized => (n + 2.0) * (n + 4.0) / (8.0 * ((-n / 2.0).exp2() + n)),
            _ => 1.0,
        }
    }

    /// The exponent of the Phong or Blinn-Phong lobe: m_shi, or for a [`Material::physical`] one the exponent
    /// matched to its roughness m — Blinn-Phong's 2 / m² − 2, Phong's a quarter of it ((v·r) falls twice as fast
    /// in the half-angle as (n·h)).
    pub fn lobe_exponent(&self, reflection: Reflection) -> f64 {
        if !self.physical {
            return f64::from(self.shininess).max(0.0);
        }
        let s = blinn_exponent(f64::from(self.roughness));
        if reflection == Reflection::Phong { s / 4.0 } else { s }
    }

    /// The Fresnel term of the physical models in RGB: the conductor's, or the dielectric's of `ior` (≥ 1).
    pub fn fresnel(&self) -> Fresnel<DVec3> {
        match self.conductor {
            Some(c) => Fresnel::Conductor { n: c.n.as_dvec3(), k: c.k.as_dvec3() },
            None => Fresnel::Dielectric(f64::from(self.ior).max(1.0)),
        }
    }

    /// Whether the alpha test can cut anything out (its pipelines carry the test).
    pub fn is_cutout(&self) -> bool {
        self.alpha_cutoff > 0.0
    }

    /// Whether a point of texture alpha `alpha` (1 untextured) is drawn: its coverage, opacity × alpha, is at
    /// least the cutoff (the shader's test, in f32 as the shader computes it).
    pub fn covers(&self, alpha: f32) -> bool {
        self.opacity * alpha >= self.alpha_cutoff
    }

    /// Checks every parameter is finite and in range; the message names the parameter and the valid range.
    pub fn validate(&self) -> Result<(), String> {
        let colours =
            [("m_amb", self.ambient), ("m_diff", self.diffuse), ("m_spec", self.specular), ("m_emi", self.emission)];
        for (name, c) in colours {
            check_colour(name, c)?;
        }
        let ranges = [
            ("m_shi (shininess)", self.shininess, 0.0, 1.0e4),
            ("roughness", self.roughness, 0.0, 1.0),
            ("ior", self.ior, 1.0, 10.0),
            ("isotropy", self.isotropy, 0.0, 1.0),
            ("opacity", self.opacity, 0.0, 1.0),
            ("alpha_cutoff", self.alpha_cutoff, 0.0, 1.0),
            ("normal_scale", self.normal_scale, -10.0, 10.0),
        ];
        for (name, value, lo, hi) in ranges {
            if !value.is_finite() || !(lo..=hi).contains(&value) {
                return Err(format!("{name} = {value} must be in [{lo}, {hi}]"));
            }
        }
        if let Some(Conductor { n, k }) = self.conductor {
            let fine =
                |v: Vec3, lo: f32| v.is_finite() && v.min_element() >= lo && v.max_element() <= MAX_CONDUCTOR_INDEX;
            if !fine(n, f32::MIN_POSITIVE) || n.min_element() <= 0.0 || !fine(k, 0.0) {
                return Err(format!(
                    "the metal's index n = {n}, k = {k} must be finite, n above 0 and k 0 or more, both at most \
                     {MAX_CONDUCTOR_INDEX}"
                ));
            }
        }
        Ok(())
    }
}

/// The largest colour component a scene may give (S_amb, S_diff, S_spec, m_amb, m_diff, m_spec, background):
/// with the models' largest factors (Schlick's ~2.5e9) and 16 lights, the equation stays far below f32's range,
/// so no pixel overflows to infinity.
pub const MAX_COLOUR: f32 = 1.0e6;

/// Checks a colour is finite, ≥ 0 and at most [`MAX_COLOUR`]; the message names it.
pub fn check_colour(name: &str, c: Vec3) -> Result<(), String> {
    if !c.is_finite() || c.min_element() < 0.0 || c.max_element() > MAX_COLOUR {
        let c = format!("[{:?}, {:?}, {:?}]", c.x, c.y, c.z); // Debug keeps 1e30 short
        return Err(format!("{name} = {c} must be finite, ≥ 0 and at most {MAX_COLOUR:e}"));
    }
    Ok(())
}
