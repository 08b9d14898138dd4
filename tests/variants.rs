//! Every variant renders, stays finite (also on a scene built to break the equations) and is deterministic.

use crate::common;

use std::sync::Arc;

use common::{default_renderer, render, with_each_device, with_gpu};
use glam::{Mat4, Vec3};
use shadelab::gpu::capture::{HeadlessRenderer, RenderRequest};
use shadelab::model::scene::{Light, LightKind, Mesh, Object, Scene, Vertex, primitives};
use shadelab::model::shading::Material;
use shadelab::model::shading::{Interpolation, Output, Reflection, Terms, Variant};

const SIZE: (u32, u32) = (160, 120);

#[test]
fn every_variant_renders_finite_and_distinct() {
    with_each_device(|ctx| {
        let mut r = default_renderer(ctx);
        let background = r.scene().background;
        let mut images = Vec::new();
        for variant in Variant::all() {
            let img = render(&mut r, variant, Output::Shade, Terms::ALL, SIZE);
            assert!(img.all_finite(), "{variant}: non-finite pixel");
            let lit =
                img.pixels.iter().filter(|p| (Vec3::new(p[0], p[1], p[2]) - background).abs().max_element() > 1e-6);
            assert!(lit.count() > (SIZE.0 * SIZE.1 / 4) as usize, "{variant}: the scene barely covers the image");
            images.push((variant, img));
        }
        assert_eq!(r.pass().pipeline_count(), Variant::all().count());
        // Models that differ must give different images (Lambert has no specular, the rest differ in it).
        for (i, (va, a)) in images.iter().enumerate() {
            for (vb, b) in &images[i + 1..] {
                let max = a.pixels.iter().zip(&b.pixels).flat_map(|(p, q)| (0..3).map(move |c| (p[c] - q[c]).abs()));
                assert!(max.fold(0.0, f32::max) > 1e-3, "{va} and {vb} rendered the same image");
            }
        }
    });
}

#[test]
fn the_same_render_twice_is_bit_identical() {
    with_gpu(|ctx| {
        for variant in [Variant::new(Interpolation::Flat, Reflection::Schlick), Variant::default()] {
            let request = RenderRequest::new(variant, SIZE.0, SIZE.1);
            let mut a = default_renderer(ctx);
            let first = a.render_float(&request).unwrap();
            let again = a.render_float(&request).unwrap();
            let mut b = default_renderer(ctx);
            let other = b.render_float(&request).unwrap();
            assert!(first == again && first == other, "{variant}: renders differ");
            assert!(
                a.render_srgb8(&request).unwrap() == b.render_srgb8(&request).unwrap(),
                "{variant}: 8-bit renders differ"
            );
        }
    });
}

/// A scene aimed at every guard: m_shi = 0, roughness = 0, isotropy = 0, ior = 1, zero-length and
/// tangent-parallel normals, a point light exactly on a vertex, grazing views.
fn hostile_scene() -> Scene {
    let mut mesh = primitives::uv_sphere(1.0, 12, 6);
    for (i, v) in mesh.vertices.iter_mut().enumerate() {
        if i % 3 == 0 {
            v.normal = [0.0; 3];
        }
        if i % 5 == 0 {
            v.tangent = [v.normal[0], v.normal[1], v.normal[2], 1.0];
        }
    }
    let zero_normal_quad = Mesh {
        vertices: vec![
            Vertex::new(Vec3::new(-1.0, 0.0, -1.0), Vec3::ZERO, glam::Vec2::ZERO, glam::Vec4::ZERO),
            Vertex::new(Vec3::new(-1.0, 0.0, 1.0), Vec3::ZERO, glam::Vec2::Y, glam::Vec4::ZERO),
            Vertex::new(Vec3::new(1.0, 0.0, -1.0), Vec3::ZERO, glam::Vec2::X, glam::Vec4::ZERO),
        ],
        indices: vec![0, 1, 2],
        coloured: false,
    };
    let nasty = Material { shininess: 0.0, roughness: 0.0, isotropy: 0.0, ior: 1.0, ..Material::default() };
    let sharp = Material { shininess: 10_000.0, roughness: 0.0, isotropy: 0.0, ior: 10.0, ..Material::default() };
    let mut scene = Scene::default_scene();
    scene.objects = vec![
        Object {
            name: "nasty".into(),
            mesh: Arc::new(mesh.clone()),
            transform: Mat4::IDENTITY,
            material: nasty,
            variant: Default::default(),
            texture: None,
            maps: Default::default(),
            shape: None,
            normals: None,
            entry: 0,
            raster_lights: shadelab::model::scene::ALL_LIGHTS,
            spectra: None,
        },
        Object {
            name: "sharp".into(),
            mesh: Arc::new(mesh),
            transform: Mat4::from_translation(Vec3::new(2.2, 0.0, 0.0)),
            material: sharp,
            variant: Default::default(),
            texture: None,
            maps: Default::default(),
            shape: None,
            normals: None,
            entry: 0,
            raster_lights: shadelab::model::scene::ALL_LIGHTS,
            spectra: None,
        },
        Object {
            name: "zero normals".into(),
            mesh: Arc::new(zero_normal_quad),
            transform: Mat4::from_translation(Vec3::new(-2.0, -0.5, 0.0)),
            material: nasty,
            variant: Default::default(),
            texture: None,
            maps: Default::default(),
            shape: None,
            normals: None,
            entry: 0,
            raster_lights: shadelab::model::scene::ALL_LIGHTS,
            spectra: None,
        },
    ];
    scene.camera.target = Vec3::ZERO;
    scene.lights.push(Light {
        kind: LightKind::Point { position: Vec3::new(0.0, 1.0, 0.0) },
        diffuse: Vec3::ONE,
        specular: Vec3::ONE,
        spectra: None,
    });
    scene.lights.push(Light {
        kind: LightKind::Directional { direction: scene.camera.position },
        diffuse: Vec3::ONE,
        specular: Vec3::ONE,
        spectra: None,
    });
    scene
}

#[test]
fn no_variant_produces_nan_or_inf_where_the_equations_break() {
    with_each_device(|ctx| {
        let mut r = HeadlessRenderer::new(ctx, hostile_scene()).unwrap();
        for variant in Variant::all() {
            let img = render(&mut r, variant, Output::Shade, Terms::ALL, SIZE);
            let bad = img.pixels.iter().filter(|p| !p.iter().all(|c| c.is_finite())).count();
            assert_eq!(bad, 0, "{variant}: {bad} non-finite pixels");
        }
    });
}

#[test]
fn invalid_scenes_are_rejected_before_the_gpu_sees_them() {
    with_gpu(|ctx| {
        let mut scene = Scene::default_scene();
        Arc::make_mut(&mut scene.objects[0].mesh).indices[0] = 1_000_000;
        let err = HeadlessRenderer::new(ctx, scene).err().expect("out-of-range index rejected").to_string();
        assert!(err.contains("object \"sphere\"") && err.contains("1000000"), "{err}");
        let mut scene = Scene::default_scene();
        scene.objects[1].material.roughness = f32::NAN;
        let err = HeadlessRenderer::new(ctx, scene).err().expect("NaN roughness rejected").to_string();
        assert!(err.contains("roughness"), "{err}");
        let mut r = default_renderer(ctx);
        let err = r.render_float(&RenderRequest::new(Variant::default(), 100_000, 10)).unwrap_err().to_string();
        assert!(err.contains("100000x10"), "{err}");
    });
}

#[test]
fn an_object_with_its_own_variant_keeps_it_whatever_the_render_asks() {
    with_gpu(|ctx| {
        let forced = Variant::new(Interpolation::Flat, Reflection::Lambert);
        let mut scene = Scene::default_scene();
        scene.objects[1].variant = forced.into();
        let mut mixed = HeadlessRenderer::new(ctx, scene).unwrap();
        let mut plain = default_renderer(ctx);
        let ids = render(&mut plain, Variant::default(), Output::Position, Terms::ALL, SIZE);
        let asked = Variant::new(Interpolation::Phong, Reflection::Schlick);
        let got = render(&mut mixed, asked, Output::Shade, Terms::ALL, SIZE);
        let floor_forced = render(&mut plain, forced, Output::Shade, Terms::ALL, SIZE);
        let sphere_asked = render(&mut plain, asked, Output::Shade, Terms::ALL, SIZE);
        let (mut floor, mut sphere) = (0, 0);
        for (i, p) in ids.pixels.iter().enumerate() {
            match p[3].round() as i32 {
                1 => {
                    assert_eq!(got.pixels[i], sphere_asked.pixels[i], "the sphere did not use the requested variant");
                    sphere += 1;
                }
                2 => {
                    assert_eq!(got.pixels[i], floor_forced.pixels[i], "the floor did not keep its own variant");
                    floor += 1;
                }
                _ => {}
            }
        }
        assert!(floor > 1000 && sphere > 1000);
        assert_eq!(mixed.pass().pipeline_count(), 2);
    });
}
