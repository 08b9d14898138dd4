//! Which lights can reach an object enough to matter. A light is dropped from an object when a bound on what it
//! can add to any of the object's pixels is below a share of the tolerance: nothing at all when every point of
//! the object faces away from it (a floor lit from below), or too little when the material's colours times the
//! light's are that dim. The bounds are in linear radiance; a linear change ε changes an 8-bit sRGB code by at most 12.92 ε × 255 (the curve's steepest slope,
//! at black), and [`LIGHT_SHARE`] of the tolerance is spent on it.

use glam::Vec3;

use crate::model::scene::{Light, LightKind, Object};
use crate::model::shading::Reflection;

/// The share of the tolerance (taken as a change of display value) a dropped light may cost at most.
pub const LIGHT_SHARE: f64 = 0.1;

/// The steepest slope of the sRGB encoding (its linear part near black).
const SRGB_SLOPE: f64 = 12.92;

/// The largest linear radiance a light dropped at `tolerance` may have added to a pixel.
pub fn threshold(tolerance: f64) -> f64 {
    tolerance * LIGHT_SHARE / SRGB_SLOPE
}

/// A bound on the radiance `light` adds to a pixel of `object` lit with `reflection`: infinite where the lobe
/// has no bound below its peak (normalised lobes, the microfacet models) and the specular colours are not zero.
fn bound(light: &Light, object: &Object, reflection: Reflection) -> f64 {
    let max = |v: Vec3| f64::from(v.max_element().max(0.0));
    let m = &object.material;
    // A diffuse texture's texels are at most 1.
    let diffuse = max(m.diffuse * light.diffuse);
    let specular = max(m.specular * light.specular);
    let lobe = match reflection {
        Reflection::Lambert => 0.0,
        _ if specular == 0.0 => 0.0,
        Reflection::Phong | Reflection::BlinnPhong if !m.normalized => specular,
        _ => f64::INFINITY,
    };
    diffuse + lobe
}

/// Per light of `lights`: whether some point of `object` may face it. A light is faced by no point when, in
/// each triangle, every corner's normal faces away from it seen from every corner: then n·l < 0 at every point
/// the rasteriser or the reference shades, whatever the interpolation, since n·(L − p) over a triangle is a
/// combination, with positive weights, of those nine products. Double-sided and normal-mapped objects face every
/// light. This depends on the mesh, the transform and the lights' places only (not on any colour), and walks
/// every triangle once for all the lights.
pub fn facing(lights: &[Light], object: &Object) -> Vec<bool> {
    if object.material.double_sided || object.maps.normal.is_some() {
        return vec![true; lights.len()];
    }
    let normals = object.normal_matrix();
    let corners: Vec<(Vec3, Vec3)> = object
        .mesh
        .vertices
        .iter()
        .map(|v| (object.transform.transform_point3(v.position.into()), normals * Vec3::from(v.normal)))
        .collect();
    lights
        .iter()
        .map(|light| {
            let towards = |p: Vec3| match light.kind {
                LightKind::Point { position } | LightKind::Spot { position, .. } => position - p,
                LightKind::Directional { direction } => -direction,
            };
            !object.mesh.indices.chunks_exact(3).all(|t| {
                t.iter().all(|&i| t.iter().all(|&j| corners[i as usize].1.dot(towards(corners[j as usize].0)) < 0.0))
            })
        })
        .collect()
}

/// Per light of `lights`: a bound on what it adds to any pixel of `object` (drawn with `reflection` where it
/// declares none), 0 where no point of the object faces it (`facing`, as [`facing`] gives it).
pub fn bounds_facing(lights: &[Light], object: &Object, reflection: Reflection, facing: &[bool]) -> Vec<f64> {
    let r = object.variant.reflection.unwrap_or(reflection);
    lights.iter().zip(facing).map(|(light, &faced)| if faced { bound(light, object, r) } else { 0.0 }).collect()
}

/// [`bounds_facing`] with [`facing`] worked out here.
pub fn bounds(lights: &[Light], object: &Object, reflection: Reflection) -> Vec<f64> {
    bounds_facing(lights, object, reflection, &facing(lights, object))
}

/// The [`Object::raster_lights`] mask that keeps the lights whose `bounds` exceed [`threshold`] of `tolerance`.
pub fn mask(bounds: &[f64], tolerance: f64) -> u32 {
    let limit = threshold(tolerance);
    bounds.iter().enumerate().filter(|(_, b)| **b > limit).fold(0, |m, (k, _)| m | 1 << k)
}

/// Per light of `lights`: whether it may change a pixel of any of `objects` (drawn with `reflection` where they
/// declare none) by more than [`threshold`] of `tolerance`.
pub fn reaching(lights: &[Light], objects: &[&Object], reflection: Reflection, tolerance: f64) -> Vec<bool> {
    let masks: Vec<u32> = objects.iter().map(|o| mask(&bounds(lights, o, reflection), tolerance)).collect();
    (0..lights.len()).map(|k| masks.iter().any(|m| m & (1 << k) != 0)).collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::scene::Scene;

    fn light(kind: LightKind, colour: f32) -> Light {
        Light::rgb(kind, Vec3::splat(colour), Vec3::splat(colour))
    }

    #[test]
    fn a_light_below_the_floor_or_too_dim_is_dropped_and_the_others_kept() {
        let scene = Scene::default_scene();
        let floor: Vec<&Object> = scene.objects.iter().filter(|o| o.name == "floor").collect();
        let below = light(LightKind::Point { position: Vec3::new(0.0, -3.0, 0.0) }, 1.0);
        let above = light(LightKind::Point { position: Vec3::new(0.0, 3.0, 0.0) }, 1.0);
        let upwards = light(LightKind::Directional { direction: Vec3::Y }, 1.0);
        let dim = light(LightKind::Point { position: Vec3::new(0.0, 3.0, 0.0) }, 1e-6);
        let lights = [below, above, upwards, dim];
        let kept = reaching(&lights, &floor, Reflection::BlinnPhong, 0.02);
        assert_eq!(kept, [false, true, false, false]);
        // Beside the floor, just above its plane: the floor faces it.
        let grazing = light(LightKind::Point { position: Vec3::new(5.0, 0.01, 0.0) }, 1.0);
        assert_eq!(reaching(&[grazing], &floor, Reflection::BlinnPhong, 0.02), [true]);
        // A sphere faces every light.
        let ball: Vec<&Object> = scene.objects.iter().filter(|o| o.name == "sphere").collect();
        assert_eq!(reaching(&lights[..3], &ball, Reflection::BlinnPhong, 0.02), [true, true, true]);
    }

    #[test]
    fn a_dim_specular_light_is_kept_where_the_lobe_has_no_bound() {
        let scene = Scene::default_scene();
        let ball: Vec<&Object> = scene.objects.iter().filter(|o| o.name == "sphere").collect();
        let mut dim = light(LightKind::Point { position: Vec3::new(0.0, 5.0, 0.0) }, 0.0);
        dim.specular = Vec3::splat(1e-6);
        assert_eq!(reaching(std::slice::from_ref(&dim), &ball, Reflection::Phong, 0.02), [false]);
        assert_eq!(
            reaching(std::slice::from_ref(&dim), &ball, Reflection::CookTorrance, 0.02),
            [true],
            "the microfacet peak is unbounded"
        );
        assert_eq!(
            reaching(std::slice::from_ref(&dim), &ball, Reflection::Lambert, 0.02),
            [false],
            "Lambert has no lobe"
        );
    }
}
