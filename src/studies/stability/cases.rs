//! The hostile inputs of the numeric sweep, as scenes: extreme material parameters, views and lights at the
//! limits of the equations, degenerate geometry and extreme scales. Every scene passes validation — these are
//! inputs a user may give, and every variant must shade them without a NaN, an infinity or a negative value.

use std::sync::Arc;

use glam::{Mat4, Vec2, Vec3, Vec4};

use crate::model::scene::{Light, LightKind, Mesh, Object, Scene, Vertex};

use crate::model::shading::{MAX_COLOUR, Material};

/// One input of the sweep.
#[derive(Debug, Clone)]
pub struct Case {
    /// What kind of input (`m_shi`, `light`, `geometry`…).
    pub group: &'static str,
    /// This input, e.g. `m_shi = 1e4`.
    pub name: String,
    /// The scene that holds it.
    pub scene: Scene,
}

/// The base scene: the default scene (a glossy sphere on a floor under a point and a directional light).
pub fn base() -> Scene {
    Scene::default_scene()
}

fn with_material(name: String, group: &'static str, change: impl Fn(&mut Material)) -> Case {
    let mut scene = base();
    scene.objects.iter_mut().for_each(|o| change(&mut o.material));
    Case { group, name, scene }
}

fn with_lights(group: &'static str, name: &str, lights: Vec<Light>) -> Case {
    let mut scene = base();
    scene.lights = lights;
    Case { group, name: name.into(), scene }
}

fn point(position: Vec3, colour: f32) -> Light {
    Light::rgb(LightKind::Point { position }, Vec3::splat(colour), Vec3::splat(colour))
}

fn object(name: &str, mesh: Mesh, transform: Mat4) -> Object {
    Object {
        name: name.into(),
        mesh: Arc::new(mesh),
        transform,
        material: Material::default(),
        variant: Default::default(),
        texture: None,
        maps: Default::default(),
        shape: None,
        normals: None,
        entry: 0,
        raster_lights: crate::model::scene::ALL_LIGHTS,
        spectra: None,
    }
}

/// A fan of triangles in y = 0 around the origin whose vertex normals are `normal(i)`, plus `extra` triangles.
fn fan(normal: impl Fn(usize) -> Vec3, extra: &[[Vec3; 3]]) -> Mesh {
    let n = 12;
    let mut vertices = vec![Vertex::new(Vec3::ZERO, normal(0), Vec2::splat(0.5), Vec4::new(1.0, 0.0, 0.0, 1.0))];
    for i in 0..n {
        let a = i as f32 / n as f32 * std::f32::consts::TAU;
        let p = Vec3::new(a.cos(), 0.0, -a.sin());
        vertices.push(Vertex::new(p, normal(i + 1), Vec2::new(p.x, p.z) * 0.5 + 0.5, Vec4::new(1.0, 0.0, 0.0, 1.0)));
    }
    let mut indices: Vec<u32> = (0..n as u32).flat_map(|i| [0, 1 + i, 1 + (i + 1) % n as u32]).collect();
    for tri in extra {
        let first = vertices.len() as u32;
        vertices.extend(tri.iter().map(|&p| Vertex::new(p, Vec3::Y, Vec2::ZERO, Vec4::new(1.0, 0.0, 0.0, 1.0))));
        indices.extend([first, first + 1, first + 2]);
    }
    Mesh::new(vertices, indices)
}

fn with_object(group: &'static str, name: &str, object: Object) -> Case {
    let mut scene = base();
    scene.objects = vec![object];
    scene.camera.target = Vec3::ZERO;
    scene.camera.position = Vec3::new(0.0, 2.0, 2.5);
    Case { group, name: name.into(), scene }
}

/// The sphere alone at `scale`, with camera and lights scaled alike.
fn scaled(scale: f32) -> Case {
    let mut scene = base();
    scene.objects.truncate(1);
    let o = &mut scene.objects[0];
    o.transform = Mat4::from_scale(Vec3::splat(scale)) * o.transform;
    scene.camera.position *= scale;
    scene.camera.target *= scale;
    scene.camera.near *= scale;
    scene.camera.far *= scale;
    if let LightKind::Point { position } = &mut scene.lights[0].kind {
        *position *= scale;
    }
    Case { group: "scale", name: format!("mesh at {scale:e}"), scene }
}

/// Every case; `quick` keeps one or two of each group.
pub fn cases(quick: bool) -> Vec<Case> {
    let mut all = Vec::new();
    let shininess: &[f32] = if quick { &[0.0, 1.0e4] } else { &[0.0, 0.5, 1.0, 1.0e3, 1.0e4] };
    for &s in shininess {
        all.push(with_material(format!("m_shi = {s}"), "m_shi", |m| m.shininess = s));
        all.push(with_material(format!("m_shi = {s}, normalised"), "m_shi", |m| {
            m.shininess = s;
            m.normalized = true;
        }));
    }
    let roughness: &[f32] = if quick { &[0.0, 1.0] } else { &[0.0, 1.0e-6, 1.0e-3, 1.0] };
    for &r in roughness {
        all.push(with_material(format!("roughness = {r}"), "roughness", |m| m.roughness = r));
    }
    let isotropy: &[f32] = if quick { &[0.0] } else { &[0.0, 1.0e-6, 1.0] };
    for &p in isotropy {
        all.push(with_material(format!("isotropy = {p}"), "isotropy", |m| m.isotropy = p));
    }
    for ior in [1.0f32, 10.0] {
        all.push(with_material(format!("ior = {ior}"), "ior", |m| m.ior = ior));
    }
    // Grazing: the eye a hair above the floor, looking along it (n·v → 0 over the whole floor).
    let mut grazing = base();
    grazing.camera.position = Vec3::new(0.0, 1.0e-3, 6.0);
    grazing.camera.target = Vec3::new(0.0, 1.0e-3, 0.0);
    all.push(Case { group: "view", name: "grazing (n·v → 0)".into(), scene: grazing });
    let eye = base().camera.position;
    all.push(with_lights("light", "behind the surface", vec![point(Vec3::new(0.5, -2.0, 0.5), 1.0)]));
    all.push(with_lights(
        "light",
        "directional from below",
        vec![Light::rgb(LightKind::Directional { direction: Vec3::Y }, Vec3::ONE, Vec3::ONE)],
    ));
    // The sphere's top pole is a vertex at (0, 2, 0): the light sits exactly on it; the floor's centre too.
    all.push(with_lights(
        "light",
        "on the surface",
        vec![point(Vec3::new(0.0, 2.0, 0.0), 1.0), point(Vec3::ZERO, 1.0)],
    ));
    all.push(with_lights("light", "at the eye", vec![point(eye, 1.0)]));
    for (name, c) in [("zero", 0.0f32), ("denormal 1e-40", 1.0e-40), ("largest allowed 1e6", MAX_COLOUR)] {
        let mut case =
            with_lights("colour", &format!("light colour {name}"), vec![point(eye, c), point(Vec3::Y * 4.0, c)]);
        case.scene.ambient = Vec3::splat(c);
        all.push(case);
    }
    let degenerate = [
        [Vec3::new(0.2, 0.0, 0.2), Vec3::new(0.4, 0.0, 0.4), Vec3::new(0.6, 0.0, 0.6)], // collinear
        [Vec3::new(-0.3, 0.0, 0.2); 3],                                                 // one point
    ];
    all.push(with_object(
        "geometry",
        "zero-area triangles",
        object("degenerate", fan(|_| Vec3::Y, &degenerate), Mat4::IDENTITY),
    ));
    all.push(with_object(
        "geometry",
        "zero-length normals",
        object("zero normals", fan(|_| Vec3::ZERO, &[]), Mat4::IDENTITY),
    ));
    let non_unit = |i: usize| Vec3::Y * if i.is_multiple_of(2) { 1.0e3 } else { 1.0e-3 };
    all.push(with_object("geometry", "non-unit normals", object("non-unit", fan(non_unit, &[]), Mat4::IDENTITY)));
    // Normals that point opposite ways at a triangle's vertices interpolate through zero inside it.
    let opposite = |i: usize| if i.is_multiple_of(2) { Vec3::Y } else { -Vec3::Y };
    all.push(with_object(
        "geometry",
        "opposite vertex normals",
        object("opposite", fan(opposite, &[]), Mat4::IDENTITY),
    ));
    let scales: &[f32] = if quick { &[1.0e-4] } else { &[1.0e-4, 1.0e4] };
    all.extend(scales.iter().map(|&s| scaled(s)));
    if !quick {
        let mut coarse = base();
        coarse.objects[0].retessellate(8);
        all.push(Case { group: "geometry", name: "coarse sphere (8 segments)".into(), scene: coarse });
    }
    all
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_case_is_a_valid_scene_with_a_unique_name() {
        let all = cases(false);
        let mut names = std::collections::HashSet::new();
        for case in &all {
            case.scene.validate().unwrap_or_else(|e| panic!("{}: {e}", case.name));
            assert!(names.insert(case.name.clone()), "{} twice", case.name);
        }
        assert!(all.len() > cases(true).len());
    }
}
