//! Which candidates an object's fit measures ([`super::fit`]): every variant at every level of its tessellation
//! ladder, less those that can only draw what another draws — what the declared model cannot show ([`candidates`])
//! and, at each size, what costs no less than a candidate at least as faithful by construction ([`dominated`]).

use glam::Vec3;

use super::planner::TIE;
use crate::model::scene::{Mesh, Scene, Shape};
use crate::model::shading::{Interpolation, Reflection, Variant};

/// One candidate the fit measures: a level of the object's tessellation ladder ([`super::fit::level_scenes`])
/// drawn with a variant.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Candidate {
    /// Index into the ladder.
    pub level: usize,
    /// The variant.
    pub variant: Variant,
}

/// The candidates worth fitting for the ladder `levels` of an object measured against `declared`, level-major.
/// Every variant at every level, less those that can only draw what another draws at no less cost:
/// - an object without a specular colour (m_spec = 0, so i_spec = 0 under every reflection model, which all share
///   the Lambert diffuse term), or one declared Lambert (a specular candidate adds a highlight its truth lacks,
///   at more cost), is fitted with its Lambert variants only, one per interpolation;
/// - a ladder that only cuts flat faces into more (a plane's or a cube's, its vertex normals its faces') draws
///   the same pixels under Phong interpolation at every level — the interpolated normal, position and texture
///   coordinates at a pixel do not depend on how the face is cut — so Phong interpolation is fitted at the
///   coarsest level, and at the finest only as the all-finest baseline the lab times plans against.
pub fn candidates(levels: &[Scene], declared: Reflection) -> Vec<Candidate> {
    let Some(first) = levels.first() else { return Vec::new() };
    let matte =
        declared == Reflection::Lambert || first.objects.iter().all(|o| o.material.specular.max_element() <= 0.0);
    let flat = refines_flat_faces(levels);
    let top = levels.len() - 1;
    let finest = if matte { Reflection::Lambert } else { declared };
    (0..levels.len())
        .flat_map(|level| Variant::all().map(move |variant| Candidate { level, variant }))
        .filter(|c| !matte || c.variant.reflection == Reflection::Lambert)
        .filter(|c| {
            let phong = c.variant.interpolation == Interpolation::Phong;
            !flat || !phong || c.level == 0 || (c.level == top && c.variant.reflection == finest)
        })
        .collect()
}

/// Whether every level of `levels` is a plane or cube whose vertex normals are its faces' ([`candidates`]).
fn refines_flat_faces(levels: &[Scene]) -> bool {
    levels.len() > 1
        && levels.iter().all(|level| {
            level
                .objects
                .iter()
                .all(|o| matches!(o.shape, Some((Shape::Plane | Shape::Cube, _))) && flat_faced(&o.mesh))
        })
}

/// Whether each vertex normal of each of `mesh`'s triangles lies along the triangle's normal.
fn flat_faced(mesh: &Mesh) -> bool {
    (0..mesh.triangle_count()).all(|t| {
        let corners = mesh.triangle(t);
        let [a, b, c] = corners.map(|v| Vec3::from(v.position));
        let face = (b - a).cross(c - a).normalize_or_zero();
        face == Vec3::ZERO
            || corners.iter().all(|v| Vec3::from(v.normal).normalize_or_zero().dot(face).abs() > 1.0 - 1e-5)
    })
}

/// The candidate drawn without planning, of `candidates`: Phong interpolation of the declared model (of Lambert
/// where only Lambert is fitted) at the finest level ([`super::ErrorModel::finest`]).
pub fn finest(candidates: &[Candidate], declared: Reflection) -> Option<usize> {
    let phong = |c: &Candidate| c.variant.interpolation == Interpolation::Phong;
    let fitted = candidates.iter().any(|c| phong(c) && c.variant.reflection == declared);
    (0..candidates.len())
        .filter(|&i| phong(&candidates[i]) && (!fitted || candidates[i].variant.reflection == declared))
        .max_by_key(|&i| candidates[i].level)
}

/// Whether candidate `b` draws the object at least as faithfully as `a` by construction: at the same level, with
/// an interpolation that evaluates the equation at least as finely (flat: each face the mean of its vertices'
/// colours; Gouraud: the colours interpolated; Phong: the equation solved per pixel), and `a`'s own reflection
/// model or the declared one (the truth's equation).
fn at_least_as_faithful(b: Candidate, a: Candidate, declared: Reflection) -> bool {
    b != a
        && b.level == a.level
        && b.variant.interpolation.value() >= a.variant.interpolation.value()
        && (b.variant.reflection == a.variant.reflection || b.variant.reflection == declared)
}

/// Per candidate, whether it is not worth measuring at a size where it takes `gpu_ms(candidate)`: another
/// candidate at least as faithful by construction ([`at_least_as_faithful`]) costs no more there — it is not
/// clearly cheaper than that one, by more than the planner's [`TIE`] — so the planner would never need it.
/// Measured on the default scene: another model's highlight on a Blinn-Phong truth is about ten times as far off
/// as the truth's own at the same interpolation, and flat shading about twice Gouraud's.
pub fn dominated(candidates: &[Candidate], declared: Reflection, gpu_ms: impl Fn(usize) -> f64) -> Vec<bool> {
    (0..candidates.len())
        .map(|a| {
            (0..candidates.len()).any(|b| {
                at_least_as_faithful(candidates[b], candidates[a], declared) && gpu_ms(a) >= gpu_ms(b) * (1.0 - TIE)
            })
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::studies::live::fit::{alone, level_scenes};

    #[test]
    fn a_matte_object_is_fitted_with_its_lambert_variants_alone() {
        let scene = Scene::default_scene();
        let sphere = level_scenes(&alone(&scene, 0));
        let all = candidates(&sphere, Reflection::BlinnPhong);
        assert_eq!(all.len(), Variant::all().count() * sphere.len(), "the glossy sphere: every variant, every level");
        let lambert = candidates(&sphere, Reflection::Lambert);
        assert_eq!(lambert.len(), 3 * sphere.len(), "declared Lambert: its Lambert variants");
        let mut matte = alone(&scene, 0);
        matte.objects.iter_mut().for_each(|o| o.material.specular = glam::Vec3::ZERO);
        let kept = candidates(&level_scenes(&matte), Reflection::BlinnPhong);
        assert_eq!(kept.len(), 3 * sphere.len(), "{kept:?}");
        assert!(kept.iter().all(|c| c.variant.reflection == Reflection::Lambert));
        let f = finest(&kept, Reflection::BlinnPhong).expect("a baseline");
        assert_eq!(
            kept[f],
            Candidate { level: sphere.len() - 1, variant: "phong/lambert".parse().expect("a variant") }
        );
    }

    #[test]
    fn a_flat_ladder_is_fitted_under_phong_interpolation_at_its_coarsest_level_and_its_baseline() {
        let scene = Scene::default_scene();
        let floor = level_scenes(&alone(&scene, 1));
        assert!(refines_flat_faces(&floor), "the floor is a plane");
        let kept = candidates(&floor, Reflection::BlinnPhong);
        let phong: Vec<_> = kept.iter().filter(|c| c.variant.interpolation == Interpolation::Phong).collect();
        assert_eq!(phong.len(), Variant::all().count() / 3 + 1, "{phong:?}");
        assert!(phong.iter().all(|c| c.level == 0 || c.variant.reflection == Reflection::BlinnPhong));
        let f = finest(&kept, Reflection::BlinnPhong).expect("a baseline");
        assert_eq!(kept[f].level, floor.len() - 1, "the baseline at the top of the ladder");
        // Smoothed normals bend a cube's faces: every level draws its own pixels.
        let mut smooth = alone(&scene, 1);
        smooth.objects.iter_mut().for_each(|o| {
            o.shape = Some((Shape::Cube, 3));
            o.normals = Some(crate::model::scene::geometry::NormalMode::Smooth { crease_degrees: 180.0 });
        });
        let smooth = level_scenes(&smooth);
        assert!(!refines_flat_faces(&smooth));
        assert!(!refines_flat_faces(&level_scenes(&alone(&scene, 0))), "a sphere's facets change with its level");
    }

    #[test]
    fn a_candidate_no_cheaper_than_a_more_faithful_one_is_not_measured() {
        let at = |level, text: &str| Candidate { level, variant: text.parse().expect("a variant") };
        let candidates = [
            at(0, "phong/blinn-phong"),
            at(0, "gouraud/blinn-phong"),
            at(0, "flat/blinn-phong"),
            at(0, "phong/cook-torrance"),
            at(0, "phong/lambert"),
            at(0, "gouraud/cook-torrance"),
            at(1, "flat/cook-torrance"),
        ];
        let ms = [2.0, 1.0, 1.0, 2.2, 1.5, 0.97, 0.1];
        let dominated = dominated(&candidates, Reflection::BlinnPhong, |c| ms[c]);
        assert_eq!(
            dominated,
            [
                false, // the truth's own model per pixel: nothing is more faithful
                false, // clearly cheaper than Phong interpolation
                true,  // flat no cheaper than Gouraud
                true,  // another model per pixel, no cheaper than the truth's
                false, // Lambert per pixel, clearly cheaper than Blinn-Phong per pixel
                true,  // within the tie of Gouraud Blinn-Phong
                false, // nothing at its level
            ]
        );
        let untimed = super::dominated(&candidates, Reflection::BlinnPhong, |c| if c == 1 { f64::NAN } else { ms[c] });
        assert!(!untimed[2], "nothing is dominated by a candidate not timed");
    }
}
