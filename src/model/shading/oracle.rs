//! The CPU shading oracle: the illumination equation and the six reflection models in f64, with the same
//! guards as `shaders/include/illumination.glsl`. Tests check GPU pixels against it; the accuracy work uses
//! it as the reference. Formulas and sources: docs/models.md.

use std::f64::consts::PI;

use glam::{DVec3, DVec4};

use super::Material;
pub use super::fresnel_dielectric;
use super::{Channels, Fresnel, MIN_ROUGHNESS, Reflection, Terms};

/// Below this isotropy Schlick's A(w) is clamped (it diverges as p → 0).
pub const MIN_ISOTROPY: f64 = 0.01;
/// Smallest cosine the physical models divide by.
pub const MIN_COSINE: f64 = 1e-4;
/// Squared lengths at or below this are treated as zero vectors.
pub const MIN_LENGTH2: f64 = 1e-12;

/// A spot light's cone (glTF's KHR_lights_punctual falloff): a point at angle θ from the axis receives
/// t² of the light, t = clamp((cos θ − cos(outer)) · scale, 0, 1), scale = 1 / (cos(inner) − cos(outer)).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Cone {
    /// The unit axis the light shines along.
    pub axis: DVec3,
    /// cos of the outer half-angle.
    pub cos_outer: f64,
    /// 1 / (cos(inner) − cos(outer)).
    pub scale: f64,
}

impl Cone {
    /// The share of the light reaching a point that sees it along the unit `l` (from the point to the light).
    pub fn reach(&self, l: DVec3) -> f64 {
        let t = ((self.axis.dot(-l) - self.cos_outer) * self.scale).clamp(0.0, 1.0);
        t * t
    }
}

/// A light in the shader's form: `position.w` = 1 point at xyz, 0 direction towards the light. Its colours are
/// RGB, or spectra in the spectral reference.
#[derive(Debug, Clone, Copy)]
pub struct OracleLight<C = DVec3> {
    /// Homogeneous position or direction.
    pub position: DVec4,
    /// A spot light's cone (a point light with a cone).
    pub cone: Option<Cone>,
    /// S_diff.
    pub diffuse: C,
    /// S_spec.
    pub specular: C,
}

/// Everything about a scene the equation reads besides the surface point and material.
#[derive(Debug, Clone)]
pub struct Environment<C = DVec3> {
    /// The observer's position.
    pub eye: DVec3,
    /// S_amb.
    pub ambient: C,
    /// The lights.
    pub lights: Vec<OracleLight<C>>,
}

/// A material's colours, in the channels the equation carries (RGB, or spectra), and its Fresnel term.
#[derive(Debug, Clone, Copy)]
pub struct Palette<C> {
    /// m_amb.
    pub ambient: C,
    /// m_diff.
    pub diffuse: C,
    /// m_spec.
    pub specular: C,
    /// m_emi.
    pub emission: C,
    /// The physical models' Fresnel term: a dielectric's or a metal's.
    pub fresnel: Fresnel<C>,
}

impl Palette<DVec3> {
    /// The RGB colours of `m`.
    pub fn of(m: &Material) -> Self {
        Self {
            ambient: m.ambient.as_dvec3(),
            diffuse: m.diffuse.as_dvec3(),
            specular: m.specular.as_dvec3(),
            emission: m.emission.as_dvec3(),
            fresnel: m.fresnel(),
        }
    }
}

/// A surface point: position, normal and tangent, none of which need be unit length.
#[derive(Debug, Clone, Copy)]
pub struct SurfacePoint {
    /// World position.
    pub position: DVec3,
    /// Normal (renormalised here; zero-length means "face the viewer").
    pub normal: DVec3,
    /// Tangent xyz (handedness in w is unused by the models).
    pub tangent: DVec3,
}

/// `x^e` for `x ≥ 0` with `0^0 = 1`.
pub fn safe_pow(x: f64, e: f64) -> f64 {
    if x <= 0.0 { if e <= 0.0 { 1.0 } else { 0.0 } } else { x.powf(e) }
}

/// The tangent `t` orthogonalised against the unit normal `n` (Gram-Schmidt); any perpendicular when `t` is
/// missing or parallel (illumination.glsl's `tangent_frame`).
pub fn tangent_frame(n: DVec3, t: DVec3) -> DVec3 {
    let o = t - n * n.dot(t);
    if o.length_squared() > MIN_LENGTH2 {
        return o.normalize();
    }
    let a = if n.x.abs() < 0.9 { DVec3::X } else { DVec3::Y };
    (a - n * n.dot(a)).normalize()
}

/// Beckmann's distribution of microfacet normals, D = exp(−tan²α / m²) / (π m² cos⁴α) with cos α = `nh` > 0.
pub fn beckmann(nh: f64, m: f64) -> f64 {
    let m2 = m * m;
    let nh2 = nh * nh;
    ((nh2 - 1.0) / (nh2 * m2)).exp() / (PI * m2 * nh2 * nh2)
}

/// The GGX (Trowbridge-Reitz) distribution of microfacet normals, D = α² / (π ((n·h)² (α² − 1) + 1)²), with
/// α = `alpha` (glTF 2.0, Appendix B).
pub fn ggx(nh: f64, alpha: f64) -> f64 {
    let a2 = alpha * alpha;
    let d = nh * nh * (a2 - 1.0) + 1.0;
    a2 / (PI * d * d)
}

/// The height-correlated Smith visibility of GGX, V = G / (4 (n·l)(n·v)) =
/// 0.5 / ((n·l) √((n·v)² (1 − α²) + α²) + (n·v) √((n·l)² (1 − α²) + α²)) (glTF 2.0, Appendix B).
pub fn smith_visibility(nl: f64, nv: f64, alpha: f64) -> f64 {
    let a2 = alpha * alpha;
    0.5 / (nl * (nv * nv * (1.0 - a2) + a2).sqrt() + nv * (nl * nl * (1.0 - a2) + a2).sqrt())
}

/// The share of one light's diffuse term `reflection` keeps: glTF's 1 − F(v·h), what its specular lobe did not
/// reflect (F Schlick's, of `fresnel`'s F0); 1 for every other model, the lecture's i_diff. `v`, `l` unit.
pub fn diffuse_weight<C: Channels>(reflection: Reflection, v: DVec3, l: DVec3, fresnel: &Fresnel<C>) -> C {
    if reflection != Reflection::Gltf {
        return C::splat(1.0);
    }
    let hv = l + v;
    let vh = if hv.length_squared() > MIN_LENGTH2 { v.dot(hv.normalize()).clamp(MIN_COSINE, 1.0) } else { 1.0 };
    C::splat(1.0) + fresnel.schlick(vh) * -1.0
}

/// What a Phong or Blinn-Phong lobe is multiplied by: energy-normalised, its scale times `(n·l)`; physical, its
/// matched height F0 / (4 m²) (`fresnel`'s F0); else 1.
fn normalization<C: Channels>(reflection: Reflection, nl: f64, m: &Material, fresnel: &Fresnel<C>) -> C {
    if m.physical {
        fresnel.normal() * m.lobe_scale(reflection)
    } else if m.normalized {
        C::splat(m.lobe_scale(reflection) * nl)
    } else {
        C::splat(1.0)
    }
}

/// The specular factor of one light, `i_spec = m_spec · S_spec · factor`, of a dielectric of the material's `ior`
/// (whatever its `conductor`); `n`, `v`, `l` unit, `nl > 0`.
pub fn specular_factor(reflection: Reflection, n: DVec3, v: DVec3, l: DVec3, nl: f64, t: DVec3, m: &Material) -> f64 {
    let fresnel = Fresnel::Dielectric(f64::from(m.ior).max(1.0));
    specular(reflection, n, v, l, nl, t, m, &fresnel)
}

/// [`specular_factor`] with the Fresnel term `fresnel`, in its channels (a metal's colour is its Fresnel term's).
#[allow(clippy::too_many_arguments)] // the geometry of one light at one point, as the shader takes it
pub fn specular<C: Channels>(
    reflection: Reflection,
    n: DVec3,
    v: DVec3,
    l: DVec3,
    nl: f64,
    t: DVec3,
    m: &Material,
    fresnel: &Fresnel<C>,
) -> C {
    let shininess = m.lobe_exponent(reflection);
    let zero = C::splat(0.0);
    match reflection {
        Reflection::Lambert => return zero,
        Reflection::Phong => {
            let r = 2.0 * nl * n - l;
            return normalization(reflection, nl, m, fresnel) * safe_pow(v.dot(r).max(0.0), shininess);
        }
        _ => {}
    }
    let hv = l + v;
    if hv.length_squared() <= MIN_LENGTH2 {
        return zero;
    }
    let h = hv.normalize();
    let nh = n.dot(h);
    if reflection == Reflection::BlinnPhong {
        return normalization(reflection, nl, m, fresnel) * safe_pow(nh.max(0.0), shininess);
    }
    let nv = n.dot(v);
    if nv <= 0.0 {
        return zero;
    }
    let nv = nv.clamp(MIN_COSINE, 1.0);
    let nh = nh.clamp(MIN_COSINE, 1.0);
    let vh = v.dot(h).clamp(MIN_COSINE, 1.0);
    let roughness = f64::from(m.roughness).clamp(MIN_ROUGHNESS, 1.0);
    if reflection == Reflection::CookTorrance {
        let d = beckmann(nh, roughness);
        let g = (2.0 * nh * nv / vh).min(2.0 * nh * nl / vh).min(1.0);
        return fresnel.exact(vh) * (PI * d * g / (4.0 * nv));
    }
    if reflection == Reflection::Gltf {
        return fresnel.schlick(vh) * (PI * ggx(nh, roughness) * smith_visibility(nl, nv, roughness) * nl);
    }
    let r = roughness * roughness;
    let p = f64::from(m.isotropy).clamp(MIN_ISOTROPY, 1.0);
    let zd = 1.0 + r * nh * nh - nh * nh;
    let z = r / (zd * zd);
    let hp = h - n * nh;
    let a = if hp.length_squared() > MIN_LENGTH2 {
        let w = hp.dot(t) / hp.length();
        (p / (p * p - p * p * w * w + w * w)).sqrt()
    } else {
        1.0
    };
    let gv = nv / (r - r * nv + nv);
    let gl = nl / (r - r * nl + nl);
    let d = gv * gl * z * a / (4.0 * PI * nv * nl) + (1.0 - gv * gl) / PI;
    fresnel.schlick(vh) * (PI * d * nl)
}

/// The largest specular factor (i_spec = m_spec S_spec · factor) `reflection` can return for `material` under
/// the guards of `the shader and this oracle`: n·v ≥ MIN_COSINE, roughness ≥ MIN_ROUGHNESS, isotropy ≥
/// MIN_ISOTROPY, F ≤ 1, G ≤ 1 (glTF's diffuse weight 1 − F ≤ 1 keeps i_diff's bound).
pub fn largest_factor(reflection: Reflection, material: &Material) -> f64 {
    let roughness = f64::from(material.roughness).clamp(MIN_ROUGHNESS, 1.0);
    match reflection {
        Reflection::Lambert => 0.0,
        Reflection::Phong | Reflection::BlinnPhong => material.lobe_scale(reflection),
        Reflection::CookTorrance => {
            // π D F G / (4 n·v); D's largest value over the clamped n·h (at n·h = 1 unless m > 1/√2).
            let d = (0..=10_000)
                .map(|i| beckmann(MIN_COSINE + (1.0 - MIN_COSINE) * f64::from(i) / 10_000.0, roughness))
                .fold(0.0, f64::max);
            PI * d / (4.0 * MIN_COSINE)
        }
        Reflection::Schlick => {
            // G(v)/v ≤ 1/r, Z ≤ 1/r, A ≤ 1/√p, the multiple-scattering term ≤ 1/π: π S D (n·l) ≤ 1/(4 r² √p) + 1.
            let r = roughness * roughness;
            let p = f64::from(material.isotropy).clamp(MIN_ISOTROPY, 1.0);
            1.0 / (4.0 * r * r * p.sqrt()) + 1.0
        }
        Reflection::Gltf => {
            // D ≤ 1 / (π α²) (at n·h = 1, α ≤ 1), V (n·l) ≤ 0.5 / √((n·v)² (1 − α²) + α²) ≤ 0.5 / α, F ≤ 1.
            1.0 / (2.0 * roughness.powi(3))
        }
    }
}

/// The illumination equation split as the renderer splits it: `base` = i_amb + Σ i_diff (what a diffuse texture
/// modulates), `specular` = Σ i_spec; i_tot = texture · base + specular.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Lit<C = DVec3> {
    /// i_amb + Σ_k i_diff^k.
    pub base: C,
    /// Σ_k i_spec^k, and m_emi: what no texture modulates.
    pub specular: C,
}

impl<C: Channels> Lit<C> {
    /// i_tot under a texture of linear colour `texture` (white: the plain equation).
    pub fn total(self, texture: C) -> C {
        texture * self.base + self.specular
    }
}

/// The illumination equation i_tot = i_amb + Σ_k (i_diff^k + i_spec^k) at one surface point.
pub fn illuminate(
    env: &Environment,
    point: &SurfacePoint,
    m: &Material,
    reflection: Reflection,
    terms: Terms,
) -> DVec3 {
    light(env, point, m, reflection, terms).total(DVec3::ONE)
}

/// The two parts of the equation at one surface point (see [`Lit`]).
pub fn light(env: &Environment, point: &SurfacePoint, m: &Material, reflection: Reflection, terms: Terms) -> Lit {
    light_with(env, point, m, &Palette::of(m), reflection, terms)
}

/// [`light`] in the channels of `env` and `palette` (RGB, or spectra): `m` gives every parameter but colours and
/// the Fresnel term, which are the palette's.
pub fn light_with<C: Channels>(
    env: &Environment<C>,
    point: &SurfacePoint,
    m: &Material,
    palette: &Palette<C>,
    reflection: Reflection,
    terms: Terms,
) -> Lit<C> {
    let to_eye = env.eye - point.position;
    let n_in = point.normal;
    let has_n = n_in.length_squared() > MIN_LENGTH2;
    let mut n = if has_n { n_in.normalize() } else { DVec3::Z };
    let v = if to_eye.length_squared() > MIN_LENGTH2 { to_eye.normalize() } else { n };
    if !has_n {
        n = v;
    }
    let mut lit = Lit { base: C::splat(0.0), specular: C::splat(0.0) };
    if terms.contains(Terms::AMBIENT) {
        lit.base += palette.ambient * env.ambient;
    }
    if terms.contains(Terms::EMISSION) {
        lit.specular += palette.emission;
    }
    let t = if reflection == Reflection::Schlick { tangent_frame(n, point.tangent) } else { DVec3::ZERO };
    for light in &env.lights {
        let lv = light.position.truncate() - light.position.w * point.position;
        if lv.length_squared() <= MIN_LENGTH2 {
            continue;
        }
        let l = lv.normalize();
        let nl = n.dot(l);
        if nl <= 0.0 {
            continue;
        }
        let reach = light.cone.map_or(1.0, |c| c.reach(l));
        if reach <= 0.0 {
            continue; // outside a spot light's cone
        }
        if terms.contains(Terms::DIFFUSE) {
            let weight = diffuse_weight(reflection, v, l, &palette.fresnel);
            lit.base += palette.diffuse * light.diffuse * weight * (nl * reach);
        }
        if reflection != Reflection::Lambert && terms.contains(Terms::SPECULAR) {
            let factor = specular(reflection, n, v, l, nl, t, m, &palette.fresnel);
            lit.specular += palette.specular * light.specular * factor * reach;
        }
    }
    lit
}

#[cfg(test)]
mod tests {
    use super::*;

    fn env_with_light(l: DVec3) -> Environment {
        Environment {
            eye: DVec3::new(0.0, 0.0, 10.0),
            ambient: DVec3::splat(0.1),
            lights: vec![OracleLight {
                position: l.extend(0.0),
                cone: None,
                diffuse: DVec3::ONE,
                specular: DVec3::ONE,
            }],
        }
    }

    fn point(n: DVec3) -> SurfacePoint {
        SurfacePoint { position: DVec3::ZERO, normal: n, tangent: DVec3::X }
    }

    fn white() -> Material {
        Material {
            ambient: glam::Vec3::ONE,
            diffuse: glam::Vec3::ONE,
            specular: glam::Vec3::ONE,
            ..Material::default()
        }
    }

    #[test]
    fn lambert_follows_the_cosine_law() {
        for deg in [0.0f64, 30.0, 60.0, 89.0, 91.0, 180.0] {
            let l = DVec3::new(deg.to_radians().sin(), 0.0, deg.to_radians().cos());
            let c = illuminate(&env_with_light(l), &point(DVec3::Z), &white(), Reflection::Lambert, Terms::DIFFUSE);
            assert!((c.x - deg.to_radians().cos().max(0.0)).abs() < 1e-12, "{deg}: {c}");
        }
    }

    #[test]
    fn phong_and_blinn_peak_at_the_mirror_direction() {
        let n = DVec3::Z;
        let l = DVec3::new(0.6, 0.0, 0.8);
        let v = DVec3::new(-0.6, 0.0, 0.8);
        let m = white();
        assert!((specular_factor(Reflection::Phong, n, v, l, 0.8, DVec3::X, &m) - 1.0).abs() < 1e-12);
        assert!((specular_factor(Reflection::BlinnPhong, n, v, l, 0.8, DVec3::X, &m) - 1.0).abs() < 1e-12);
        let off = DVec3::new(-0.5, 0.3, 0.8).normalize();
        let r = 2.0 * 0.8 * n - l;
        let expected = off.dot(r).powf(m.shininess as f64);
        assert!((specular_factor(Reflection::Phong, n, off, l, 0.8, DVec3::X, &m) - expected).abs() < 1e-12);
    }

    #[test]
    fn fresnel_matches_f0_at_normal_incidence_and_one_at_grazing() {
        let eta: f64 = 1.5;
        let f0 = ((eta - 1.0) / (eta + 1.0)).powi(2);
        assert!((fresnel_dielectric(1.0, eta) - f0).abs() < 1e-12);
        assert!(fresnel_dielectric(MIN_COSINE, eta) > 0.99);
        assert_eq!(fresnel_dielectric(0.5, 0.5), 1.0);
    }

    #[test]
    fn schlick_isotropic_is_symmetric_about_the_normal_and_anisotropic_is_not() {
        let n = DVec3::Z;
        let l = DVec3::new(0.3, 0.0, 1.0).normalize();
        let along = DVec3::new(-0.25, 0.0, 1.0).normalize();
        let across = DVec3::new(0.0, -0.25, 1.0).normalize();
        let lx = DVec3::new(0.0, 0.3, 1.0).normalize();
        let mut m = white();
        m.isotropy = 1.0;
        let iso_a = specular_factor(Reflection::Schlick, n, along, l, n.dot(l), DVec3::X, &m);
        let iso_b = specular_factor(Reflection::Schlick, n, across, lx, n.dot(lx), DVec3::X, &m);
        assert!((iso_a - iso_b).abs() < 1e-12);
        m.isotropy = 0.2;
        let an_a = specular_factor(Reflection::Schlick, n, along, l, n.dot(l), DVec3::X, &m);
        let an_b = specular_factor(Reflection::Schlick, n, across, lx, n.dot(lx), DVec3::X, &m);
        assert!((an_a - an_b).abs() > 1e-3 * an_a.max(an_b));
    }

    #[test]
    fn every_guard_keeps_the_result_finite() {
        let mut nasty = white();
        nasty.shininess = 0.0;
        nasty.roughness = 0.0;
        nasty.isotropy = 0.0;
        nasty.ior = 1.0;
        let normals = [DVec3::ZERO, DVec3::Z, DVec3::new(1e-9, 0.0, 0.0), DVec3::new(0.0, 1.0, 1e-7)];
        let lights = [DVec3::Z, DVec3::X, -DVec3::Z, DVec3::new(0.0, 0.0, 1e-9), DVec3::new(1.0, 0.0, 1e-8)];
        for r in Reflection::ALL {
            for n in normals {
                for l in lights {
                    for tangent in [DVec3::ZERO, DVec3::Z, DVec3::X] {
                        for mat in [nasty, white()] {
                            let mut env = env_with_light(l);
                            env.lights.push(OracleLight { position: DVec4::new(0.0, 0.0, 0.0, 1.0), ..env.lights[0] });
                            for eye in [DVec3::ZERO, DVec3::new(0.0, 0.0, 5.0), DVec3::new(5.0, 0.0, 1e-9)] {
                                env.eye = eye;
                                let p = SurfacePoint { position: DVec3::ZERO, normal: n, tangent };
                                let c = illuminate(&env, &p, &mat, *r, Terms::ALL);
                                assert!(c.is_finite(), "{r} n={n} l={l} t={tangent} eye={eye}: {c}");
                            }
                        }
                    }
                }
            }
        }
    }
}
