//! Parameters of the cheaper models matched to a Cook-Torrance material, for the question "how far is each
//! model from the physically based one?" (docs/models.md derives the mapping).
//!
//! Near its peak the Beckmann distribution of width m behaves as a Blinn-Phong lobe (n·h)^s with
//! s = 2 / m² − 2, and Cook-Torrance's specular factor there is π D F G / (4 n·v) ≈ F0 / (4 m²) at normal
//! incidence (D(1) = 1 / (π m²), G = 1). So the matched Blinn-Phong material has m_shi = 2 / m² − 2 and its
//! m_spec scaled by F0 / (4 m²). Phong's (v·r)^s' narrows twice as fast in the half-angle, so s' = s / 4 with the
//! same scale. Schlick's model already takes its r as m² from the same roughness, so it keeps the material, as glTF's GGX model does (its α is the same m).
//! What matching cannot remove — Fresnel's rise and G's fall towards grazing angles, the 1 / (n·v) term — is the
//! model error the chart reports.

use crate::model::shading::MIN_ROUGHNESS;
use crate::model::shading::Material;
use crate::model::shading::Reflection;
use crate::model::shading::blinn_exponent;

/// `material` re-expressed for `reflection` so that its highlight matches the Cook-Torrance highlight of the
/// same material: exponent from the roughness, peak height from Fresnel at normal incidence — a dielectric's
/// ((η − 1)/(η + 1))², a metal's ((n − 1)² + k²)/((n + 1)² + k²) per channel, so a matched metal keeps its colour.
pub fn matched(reflection: Reflection, material: &Material) -> Material {
    let m = f64::from(material.roughness).max(MIN_ROUGHNESS);
    let f0 = material.fresnel().exact(1.0);
    let scale = (f0 / (4.0 * m * m)).as_vec3();
    let s = blinn_exponent(m);
    match reflection {
        Reflection::BlinnPhong => {
            Material { shininess: s as f32, specular: material.specular * scale, normalized: false, ..*material }
        }
        Reflection::Phong => Material {
            shininess: (s / 4.0) as f32,
            specular: material.specular * scale,
            normalized: false,
            ..*material
        },
        // Lambert has no lobe; the physical models take the roughness and Fresnel term as they are.
        _ => *material,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::shading::oracle::specular_factor;
    use glam::DVec3;

    #[test]
    fn matched_blinn_phong_meets_cook_torrance_at_the_peak_and_follows_its_lobe() {
        let material = Material { roughness: 0.2, ior: 1.5, shininess: 8.0, ..Material::default() };
        let blinn = matched(Reflection::BlinnPhong, &material);
        assert!((blinn.shininess - 48.0).abs() < 1e-3);
        let n = DVec3::Z;
        let ct = |v: DVec3, l: DVec3| specular_factor(Reflection::CookTorrance, n, v, l, n.dot(l), DVec3::X, &material);
        let bp = |v: DVec3, l: DVec3| {
            f64::from(blinn.specular.x) * specular_factor(Reflection::BlinnPhong, n, v, l, n.dot(l), DVec3::X, &blinn)
        };
        let v = DVec3::Z;
        assert!((ct(v, v) - bp(v, v)).abs() < 0.02 * ct(v, v), "peak {} vs {}", ct(v, v), bp(v, v));
        // 0.1 rad off the mirror direction both fall to the same fraction within 15 %.
        let l = DVec3::new(0.2f64.sin(), 0.0, 0.2f64.cos());
        let (a, b) = (ct(v, l) / ct(v, v), bp(v, l) / bp(v, v));
        assert!((a - b).abs() < 0.15 * a, "lobe {a} vs {b}");
    }

    #[test]
    fn a_physical_material_draws_the_matched_lobes_of_the_same_rule() {
        let material = Material { roughness: 0.35, ior: 1.7, shininess: 3.0, ..Material::default() };
        let physical = Material { physical: true, ..material };
        let (n, t) = (DVec3::Z, DVec3::X);
        for reflection in [Reflection::Phong, Reflection::BlinnPhong] {
            let m = matched(reflection, &material);
            for (v, l) in [(DVec3::Z, DVec3::Z), (DVec3::new(0.3, 0.0, 0.954), DVec3::new(-0.2, 0.1, 0.97))] {
                let (v, l) = (v.normalize(), l.normalize());
                let want = f64::from(m.specular.x) * specular_factor(reflection, n, v, l, n.dot(l), t, &m);
                let got = specular_factor(reflection, n, v, l, n.dot(l), t, &physical);
                assert!((want - got).abs() <= 1e-5 * want.max(1e-3), "{reflection}: {got} against {want}");
            }
        }
    }

    #[test]
    fn a_matched_metal_keeps_its_colour_at_the_peak() {
        let conductor =
            crate::model::shading::Conductor { n: glam::Vec3::new(0.27, 0.9, 1.1), k: glam::Vec3::new(3.4, 2.6, 2.3) };
        let material = Material { roughness: 0.2, conductor: Some(conductor), ..Material::default() };
        let blinn = matched(Reflection::BlinnPhong, &material);
        let (n, v) = (DVec3::Z, DVec3::Z);
        let fresnel = material.fresnel();
        let ct = crate::model::shading::oracle::specular(
            Reflection::CookTorrance,
            n,
            v,
            v,
            1.0,
            DVec3::X,
            &material,
            &fresnel,
        );
        let bp = blinn.specular.as_dvec3() * specular_factor(Reflection::BlinnPhong, n, v, v, 1.0, DVec3::X, &blinn);
        assert!((ct - bp).abs().max_element() < 0.02 * ct.max_element(), "peak {ct} vs {bp}");
        assert!(bp.x > bp.y && bp.y > bp.z, "copper's red stays the strongest: {bp}");
    }
}
