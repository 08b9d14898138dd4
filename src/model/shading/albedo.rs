//! Directional albedo: how much of the light arriving from all directions a surface sends towards one viewer,
//! integrated from the oracle's own formulas — for the energy checks (studies::stability::energy) and for what a
//! physically described material's ambient term is (its albedo under uniform light, [`uniform_albedo`]). Each
//! integral comes with an error estimate from the same rule at half the resolution.

use std::f64::consts::PI;

use glam::{DVec3, Vec3};
use rayon::prelude::*;

use super::MIN_ROUGHNESS;
use super::oracle::{ggx, smith_visibility, specular_factor};
use super::{Material, Reflection};

/// An integral and how far it may be from the exact value.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Estimate {
    /// The integral at the full resolution.
    pub value: f64,
    /// |value − the same rule at half the resolution|: an upper estimate of the error.
    pub error: f64,
}

/// The BRDF f(l, v) per unit m_spec (Lambert: the diffuse lobe of a white m_diff), about the normal +Z with the
/// tangent +X; 0 when either direction is below the horizon. The renderer's specular term is π f (n·l).
pub fn brdf(reflection: Reflection, material: &Material, l: DVec3, v: DVec3) -> f64 {
    let (nl, nv) = (l.z, v.z);
    if nl <= 0.0 || nv <= 0.0 {
        return 0.0;
    }
    if reflection == Reflection::Lambert {
        return 1.0 / PI;
    }
    specular_factor(reflection, DVec3::Z, v, l, nl, DVec3::X, material) / (PI * nl)
}

/// A unit vector at polar angle `theta` from +Z and azimuth `phi` from +X.
pub fn direction(theta: f64, phi: f64) -> DVec3 {
    DVec3::new(theta.sin() * phi.cos(), theta.sin() * phi.sin(), theta.cos())
}

/// ∫ g(ω) dω over the upper hemisphere (z > 0), by the midpoint rule in polar coordinates about `axis` with the
/// polar angle α = α_max u² (u uniform), so that samples crowd where the lobes peak; `rows` rings of 2·`rows`
/// samples. α_max is where the rings leave the hemisphere and each ring is clipped to it exactly (its arc above
/// the horizon is found analytically), so a lobe cut by the horizon costs no accuracy: the integrand is only
/// evaluated where it is defined.
fn integrate_about(axis: DVec3, rows: usize, g: &(dyn Fn(DVec3) -> f64 + Sync)) -> f64 {
    let axis = axis.normalize();
    let (b1, b2) = axis.any_orthonormal_pair();
    let columns = 2 * rows;
    let du = 1.0 / rows as f64;
    // On the ring at polar angle α, z(φ) = axis.z cos α + sin α · radius · cos(φ − centre).
    let radius = b1.z.hypot(b2.z);
    let centre = b2.z.atan2(b1.z);
    let alpha_max = PI / 2.0 + axis.z.clamp(-1.0, 1.0).acos();
    (0..rows)
        .into_par_iter()
        .map(|i| {
            let u = (i as f64 + 0.5) * du;
            let alpha = alpha_max * u * u;
            let (a, r) = (axis.z * alpha.cos(), alpha.sin() * radius);
            // The arc where z > 0: |φ − centre| < half.
            let half = if r <= 1e-15 || a >= r {
                if a > 0.0 { PI } else { 0.0 }
            } else if a <= -r {
                0.0
            } else {
                (-a / r).acos()
            };
            if half == 0.0 {
                return 0.0;
            }
            let dphi = 2.0 * half / columns as f64;
            let weight = alpha.sin() * 2.0 * alpha_max * u * du * dphi;
            (0..columns)
                .map(|j| {
                    let phi = centre - half + (j as f64 + 0.5) * dphi;
                    let w = axis * alpha.cos() + (b1 * phi.cos() + b2 * phi.sin()) * alpha.sin();
                    if w.z > 0.0 { g(w) } else { 0.0 }
                })
                .sum::<f64>()
                * weight
        })
        // Collected in row order and summed in one thread, so the result is the same bits every run.
        .collect::<Vec<f64>>()
        .into_iter()
        .sum()
}

/// [`integrate_about`] at `rows` and `rows / 2`, as an [`Estimate`].
pub fn estimate(axis: DVec3, rows: usize, g: &(dyn Fn(DVec3) -> f64 + Sync)) -> Estimate {
    let value = integrate_about(axis, rows, g);
    let coarse = integrate_about(axis, rows / 2, g);
    Estimate { value, error: (value - coarse).abs() }
}

/// The directional albedo a(v) = ∫ f(l, v) (n·l) dω_l towards a viewer `theta_v` from the normal (in the plane
/// of the tangent): what fraction of uniform white light a white surface reflects towards it. At most 1 for a
/// model that conserves energy.
pub fn albedo(reflection: Reflection, material: &Material, theta_v: f64, rows: usize) -> Estimate {
    let v = direction(theta_v, 0.0);
    let mirror = DVec3::new(-v.x, -v.y, v.z);
    estimate(mirror, rows, &|l| brdf(reflection, material, l, v) * l.z)
}

/// The hemispherical albedo of glTF's BRDF under uniform light, in the three parts it is linear in: with w the
/// Schlick weight (1 − v·h)⁵ and F = F0 + (1 − F0) w, the specular lobe reflects F0·S + T and the diffuse term
/// c_diff·(1 − F0)·W, where S = ⟨∫ D V (1 − w) (n·l) dω_l⟩, T = ⟨∫ D V w (n·l) dω_l⟩ and W = ⟨∫ (1 − w) (n·l) / π dω_l⟩,
/// ⟨⟩ the cosine-weighted mean over the viewer's directions (what uniform light seen from everywhere is).
/// `views` view angles (midpoints in sin²θ_v) × `rows` rings about the mirror direction.
pub fn gltf_albedo_parts(alpha: f64, views: usize, rows: usize) -> [f64; 3] {
    let alpha = alpha.clamp(MIN_ROUGHNESS, 1.0);
    let mut parts = [0.0; 3];
    for i in 0..views {
        let u = (i as f64 + 0.5) / views as f64;
        let v = direction(u.sqrt().asin(), 0.0);
        let mirror = DVec3::new(-v.x, -v.y, v.z);
        let weight = |l: DVec3| {
            let h = (l + v).normalize();
            (1.0 - v.dot(h).clamp(0.0, 1.0)).powi(5)
        };
        let lobe = |l: DVec3| ggx((l + v).normalize().z.max(0.0), alpha) * smith_visibility(l.z, v.z, alpha) * l.z;
        parts[0] += integrate_about(mirror, rows, &|l| lobe(l) * (1.0 - weight(l)));
        parts[1] += integrate_about(mirror, rows, &|l| lobe(l) * weight(l));
        parts[2] += integrate_about(DVec3::Z, rows, &|l| (1.0 - weight(l)) * l.z / PI);
    }
    parts.map(|p| p / views as f64)
}

/// [`gltf_albedo_parts`] at α = k / 32 for k = 0 to 32 (α = 0 at the clamp [`MIN_ROUGHNESS`]), 16 view angles
/// × 128 rings; `tests::the_table_is_the_integral` recomputes it (every row with `SHADELAB_ALBEDO_TABLE=all`).
const GLTF_ALBEDO: [[f64; 3]; 33] = [
    [0.95557, 0.04413, 0.99643],
    [0.95424, 0.04256, 0.99643],
    [0.94915, 0.03849, 0.99643],
    [0.94075, 0.03399, 0.99643],
    [0.92949, 0.02987, 0.99643],
    [0.91575, 0.02627, 0.99643],
    [0.89991, 0.02317, 0.99643],
    [0.88235, 0.02051, 0.99643],
    [0.86339, 0.01822, 0.99643],
    [0.84336, 0.01626, 0.99643],
    [0.82250, 0.01456, 0.99643],
    [0.80106, 0.01309, 0.99643],
    [0.77924, 0.01181, 0.99643],
    [0.75721, 0.01069, 0.99643],
    [0.73512, 0.00972, 0.99643],
    [0.71309, 0.00886, 0.99643],
    [0.69124, 0.00810, 0.99643],
    [0.66965, 0.00742, 0.99643],
    [0.64841, 0.00682, 0.99643],
    [0.62756, 0.00629, 0.99643],
    [0.60717, 0.00581, 0.99643],
    [0.58727, 0.00538, 0.99643],
    [0.56789, 0.00500, 0.99643],
    [0.54906, 0.00465, 0.99643],
    [0.53078, 0.00433, 0.99643],
    [0.51308, 0.00404, 0.99643],
    [0.49595, 0.00378, 0.99643],
    [0.47940, 0.00354, 0.99643],
    [0.46342, 0.00333, 0.99643],
    [0.44800, 0.00313, 0.99643],
    [0.43314, 0.00294, 0.99643],
    [0.41882, 0.00277, 0.99643],
    [0.40504, 0.00262, 0.99643],
];

/// What a physically described material reflects under uniform white light, per channel — its m_amb, the
/// lecture's ambient term read for such a material (docs/models.md): glTF's diffuse term of `diffuse` (c_diff)
/// and its specular lobe of `f0` (F0) and roughness α = `alpha`, each over the whole hemisphere of light and
/// averaged over the viewer's ([`gltf_albedo_parts`], tabulated). So a metal, which has no diffuse term, shows
/// its colour under S_amb instead of black.
pub fn uniform_albedo(diffuse: Vec3, f0: Vec3, alpha: f32) -> Vec3 {
    let x = f64::from(alpha).clamp(0.0, 1.0) * 32.0;
    let k = (x.floor() as usize).min(31);
    let t = x - k as f64;
    let [s, tail, w] = [0, 1, 2].map(|j| GLTF_ALBEDO[k][j] * (1.0 - t) + GLTF_ALBEDO[k + 1][j] * t);
    let (diffuse, f0) = (diffuse.as_dvec3(), f0.as_dvec3());
    (diffuse * (DVec3::ONE - f0) * w + f0 * s + DVec3::splat(tail)).as_vec3()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_table_is_the_integral() {
        // Every fourth row, the ends included (SHADELAB_ALBEDO_TABLE=all: every row, printing the table to paste).
        let all = std::env::var_os("SHADELAB_ALBEDO_TABLE").is_some();
        let rows: Vec<u32> = if all { (0..=32).collect() } else { (0..=32).step_by(4).collect() };
        let table: Vec<[f64; 3]> = rows.iter().map(|&k| gltf_albedo_parts(f64::from(k) / 32.0, 16, 128)).collect();
        let text: Vec<String> = table.iter().map(|p| format!("[{:.5}, {:.5}, {:.5}]", p[0], p[1], p[2])).collect();
        for (&k, want) in rows.iter().zip(&table) {
            let row = GLTF_ALBEDO[k as usize];
            for j in 0..3 {
                assert!((row[j] - want[j]).abs() < 2e-5, "α = {k}/32, part {j}: computed [{}]", text.join(", "));
            }
        }
    }

    #[test]
    fn a_white_mirror_reflects_everything_and_a_black_dielectric_only_its_fresnel() {
        // F0 = 1: the lobe reflects S + T, all of it for a smooth surface (GGX single scattering loses some as
        // it roughens); c_diff = 0 and F0 = 0.04: about 5 %, the dielectric's Fresnel averaged over the sphere.
        let mirror = uniform_albedo(Vec3::ZERO, Vec3::ONE, 0.0);
        assert!((mirror.x - 1.0).abs() < 0.01, "{mirror}");
        let rough = uniform_albedo(Vec3::ZERO, Vec3::ONE, 1.0);
        assert!(rough.x < 0.95 && rough.x > 0.4, "{rough}");
        let glass = uniform_albedo(Vec3::ZERO, Vec3::splat(0.04), 0.1);
        assert!(glass.x > 0.04 && glass.x < 0.12, "{glass}");
        // A white dielectric: its diffuse term and its lobe together about 1.
        let white = uniform_albedo(Vec3::ONE, Vec3::splat(0.04), 0.5);
        assert!((white.x - 1.0).abs() < 0.05, "{white}");
        // A gold-coloured metal keeps its colour's order.
        let gold = uniform_albedo(Vec3::ZERO, Vec3::new(1.0, 0.78, 0.34), 0.3);
        assert!(gold.x > gold.y && gold.y > gold.z && gold.z > 0.25, "{gold}");
    }
}
