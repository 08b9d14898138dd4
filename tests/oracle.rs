//! GPU pixels against the f64 CPU oracle: Phong interpolation per pixel, flat per triangle, Gouraud as the
//! barycentric blend of the oracle's vertex colours, and the term mask term by term.

use crate::common;

use common::{
    Aovs, LINEAR_TOLERANCE, TOLERANCE, barycentric, default_renderer, display, display_error, dvec3, linear_error,
    object_at, render, with_each_device, with_gpu,
};
use glam::{DVec3, Vec4Swizzles};
use shadelab::model::image::FloatImage;
use shadelab::model::scene::Scene;
use shadelab::model::shading::oracle::{self, Environment, SurfacePoint};
use shadelab::model::shading::{Interpolation, Output, Reflection, Terms, Variant};

const SIZE: (u32, u32) = (200, 150);

fn aovs(r: &mut shadelab::gpu::capture::HeadlessRenderer) -> Aovs {
    Aovs::render(r, SIZE)
}

/// Whether the oracle itself is stable at this point: a 1e-4 nudge of the normal must not move the result by
/// more than 1/255 (pixels on a cut-off such as n·l = 0 or a silhouette's n·v = 0 are not a fair probe).
fn well_conditioned(
    env: &Environment,
    p: &SurfacePoint,
    scene: &Scene,
    object: usize,
    reflection: Reflection,
    terms: Terms,
) -> bool {
    let m = &scene.objects[object].material;
    let base = oracle::illuminate(env, p, m, reflection, terms);
    let n = p.normal.normalize_or_zero();
    [DVec3::X, DVec3::Y, DVec3::Z, -DVec3::X, -DVec3::Y, -DVec3::Z].iter().all(|d| {
        let nudged = SurfacePoint { normal: n + *d * 1e-4, ..*p };
        let c = oracle::illuminate(env, &nudged, m, reflection, terms);
        (0..3).all(|k| (display(c[k]) - display(base[k])).abs() <= 1.0 / 255.0)
    })
}

/// Compares a Phong-interpolated render to the oracle at every covered, well-conditioned pixel.
fn check_phong(scene: &Scene, a: &Aovs, img: &FloatImage, reflection: Reflection, terms: Terms) {
    let env = Environment::of(scene);
    let (mut checked, mut skipped, mut worst) = (0, 0, 0.0f64);
    for (i, object) in a.covered() {
        let p = a.point(i);
        if !well_conditioned(&env, &p, scene, object, reflection, terms) {
            skipped += 1;
            continue;
        }
        let expected = oracle::illuminate(&env, &p, &scene.objects[object].material, reflection, terms);
        let err = display_error(img.pixels[i], expected);
        worst = worst.max(err);
        assert!(
            err <= TOLERANCE,
            "{reflection} {terms}: pixel {i} is {:?}, oracle {expected} (error {err:.4})",
            img.pixels[i]
        );
        checked += 1;
    }
    assert!(checked > 2000, "{reflection}: only {checked} pixels checked");
    assert!(skipped * 50 < checked, "{reflection}: {skipped} of {checked} pixels ill-conditioned");
    eprintln!("{reflection} [{terms}]: {checked} pixels within {:.4}/255 ({skipped} skipped)", worst * 255.0);
}

#[test]
fn phong_interpolation_matches_the_oracle_per_pixel_for_every_model_and_term_mask() {
    with_each_device(|ctx| {
        let mut r = default_renderer(ctx);
        let a = aovs(&mut r);
        let scene = r.scene().clone();
        for &reflection in Reflection::ALL {
            let variant = Variant::new(Interpolation::Phong, reflection);
            let ambient = Terms::AMBIENT;
            let ambient_diffuse = Terms::AMBIENT.with(Terms::DIFFUSE);
            for terms in [ambient, ambient_diffuse, Terms::ALL] {
                let img = render(&mut r, variant, Output::Shade, terms, SIZE);
                check_phong(&scene, &a, &img, reflection, terms);
            }
            // The masks differ by exactly one term: (a+d+s) − (a+d) is the oracle's specular alone.
            let full = render(&mut r, variant, Output::Shade, Terms::ALL, SIZE);
            let no_spec = render(&mut r, variant, Output::Shade, ambient_diffuse, SIZE);
            let env = Environment::of(&scene);
            for (i, object) in a.covered() {
                let p = a.point(i);
                if !well_conditioned(&env, &p, &scene, object, reflection, Terms::SPECULAR) {
                    continue;
                }
                let s = oracle::illuminate(&env, &p, &scene.objects[object].material, reflection, Terms::SPECULAR);
                let diff = dvec3(full.pixels[i]) - dvec3(no_spec.pixels[i]);
                let err = (diff - s).abs().max_element();
                assert!(
                    err <= TOLERANCE.max(1e-3 * s.max_element()),
                    "{reflection}: specular term at {i} is {diff}, oracle {s}"
                );
            }
        }
    });
}

/// `scene` drawn under Phong interpolation with each of `reflections`, each image checked against the oracle per
/// pixel ([`check_phong`]).
fn drawn_as_the_oracle_says(
    ctx: &std::sync::Arc<shadelab::gpu::vk::Context>,
    scene: &Scene,
    reflections: [Reflection; 2],
) -> Vec<(Reflection, FloatImage)> {
    let mut r = shadelab::gpu::capture::HeadlessRenderer::new(ctx, scene.clone()).expect("upload");
    let a = aovs(&mut r);
    reflections
        .into_iter()
        .map(|reflection| {
            let img = render(&mut r, Variant::new(Interpolation::Phong, reflection), Output::Shade, Terms::ALL, SIZE);
            check_phong(scene, &a, &img, reflection, Terms::ALL);
            (reflection, img)
        })
        .collect()
}

#[test]
fn normalised_phong_and_blinn_lobes_match_the_oracle_and_change_the_image() {
    with_gpu(|ctx| {
        let mut scene = Scene::default_scene();
        for o in &mut scene.objects {
            o.material.normalized = true;
        }
        let mut plain = default_renderer(ctx);
        for (reflection, img) in drawn_as_the_oracle_says(ctx, &scene, [Reflection::Phong, Reflection::BlinnPhong]) {
            let variant = Variant::new(Interpolation::Phong, reflection);
            let unnormalised = render(&mut plain, variant, Output::Shade, Terms::ALL, SIZE);
            let changed = img.pixels.iter().zip(&unnormalised.pixels).filter(|(x, y)| (x[0] - y[0]).abs() > 0.01);
            assert!(changed.count() > 500, "{reflection}: normalising the lobe left the image as it was");
        }
    });
}

#[test]
fn physical_materials_draw_phong_and_blinn_matched_to_their_roughness_and_fresnel_as_the_oracle_does() {
    with_gpu(|ctx| {
        let mut scene = Scene::default_scene();
        for (o, metal) in scene.objects.iter_mut().zip([false, true]) {
            // Roughness 1, glTF's default: m_shi 0 unmatched, a white lobe everywhere (the white silhouette).
            o.material.roughness = 1.0;
            o.material.shininess = 0.0;
            o.material.physical = true;
            if metal {
                let n = glam::Vec3::new(4.0, 2.0, 1.5);
                o.material.conductor = Some(shadelab::model::shading::Conductor { n, k: glam::Vec3::ZERO });
            }
        }
        for (reflection, img) in drawn_as_the_oracle_says(ctx, &scene, [Reflection::Phong, Reflection::BlinnPhong]) {
            let saturated = img.pixels.iter().filter(|p| p[..3].iter().all(|&c| c >= 1.0)).count();
            assert!(saturated < 50, "{reflection}: {saturated} pixels white, as unmatched m_shi 0 draws them");
        }
    });
}

#[test]
fn metals_match_the_oracle_per_pixel_and_take_their_colour_from_n_and_k() {
    with_gpu(|ctx| {
        let mut scene = Scene::default_scene();
        let c = shadelab::model::spectrum::colorimetry();
        for (o, name) in scene.objects.iter_mut().zip(["copper", "gold"]) {
            let metal = shadelab::model::spectrum::metals::named(name).unwrap();
            let n = shadelab::model::spectrum::Sampled::of(&metal.n);
            let k = shadelab::model::spectrum::Sampled::of(&metal.k);
            o.material.conductor = Some(shadelab::model::scene::GivenMetal::new(n, k).rgb);
            assert!(c.band_average(&n).min_element() > 0.0);
        }
        let mut plain = default_renderer(ctx);
        let physical = [Reflection::CookTorrance, Reflection::Schlick];
        for (reflection, img) in drawn_as_the_oracle_says(ctx, &scene, physical) {
            let variant = Variant::new(Interpolation::Phong, reflection);
            let dielectric = render(&mut plain, variant, Output::Shade, Terms::ALL, SIZE);
            let changed = img.pixels.iter().zip(&dielectric.pixels).filter(|(x, y)| (x[0] - y[0]).abs() > 0.01);
            assert!(changed.count() > 500, "{reflection}: the metal looks as the dielectric did");
        }
    });
}

#[test]
fn a_spot_light_lights_its_cone_as_the_oracle_says_and_nothing_outside_it() {
    with_gpu(|ctx| {
        use shadelab::model::scene::{Light, LightKind};
        let mut scene = Scene::default_scene();
        // Above the sphere, aimed down past it at the plane: the cone's ring falls on both.
        let kind = LightKind::Spot {
            position: glam::Vec3::new(0.8, 4.0, 0.5),
            direction: glam::Vec3::new(-0.2, -1.0, -0.1),
            inner: 10f32.to_radians(),
            outer: 22f32.to_radians(),
        };
        scene.lights = vec![Light::rgb(kind, glam::Vec3::splat(0.9), glam::Vec3::ONE)];
        let physical = [Reflection::BlinnPhong, Reflection::Gltf];
        let drawn = drawn_as_the_oracle_says(ctx, &scene, physical);
        // Outside the cone a point receives the ambient term alone; inside, the light.
        let mut r = shadelab::gpu::capture::HeadlessRenderer::new(ctx, scene.clone()).unwrap();
        let ambient = render(
            &mut r,
            Variant::new(Interpolation::Phong, Reflection::BlinnPhong),
            Output::Shade,
            Terms::AMBIENT,
            SIZE,
        );
        let (_, lit) = &drawn[0];
        let same = |i: usize| (0..3).all(|c| (lit.pixels[i][c] - ambient.pixels[i][c]).abs() < 1e-6);
        let a = aovs(&mut r);
        let (dark, bright) = a.covered().fold((0, 0), |(d, b), (i, _)| if same(i) { (d + 1, b) } else { (d, b + 1) });
        assert!(dark > 3000 && bright > 2000, "{dark} pixels outside the cone, {bright} lit");
    });
}

#[test]
fn flat_triangles_are_one_colour_the_mean_of_the_oracle_vertex_colours() {
    with_each_device(|ctx| {
        let mut r = default_renderer(ctx);
        let scene = r.scene().clone();
        let env = Environment::of(&scene);
        let primitive = render(&mut r, Variant::default(), Output::Primitive, Terms::ALL, SIZE);
        for &reflection in Reflection::ALL {
            let img = render(&mut r, Variant::new(Interpolation::Flat, reflection), Output::Shade, Terms::ALL, SIZE);
            let colors: Vec<_> = scene.objects.iter().map(|o| o.vertex_colors(&env, reflection, Terms::ALL)).collect();
            let mut faces = std::collections::HashMap::new();
            for (i, p) in primitive.pixels.iter().enumerate() {
                let Some(object) = object_at(p[1]) else { continue };
                let face = faces.entry((object, p[0] as usize)).or_insert(img.pixels[i]);
                assert_eq!(
                    *face, img.pixels[i],
                    "{reflection}: triangle {} of object {object} is not one colour",
                    p[0]
                );
            }
            assert!(faces.len() > 100, "{reflection}: only {} triangles visible", faces.len());
            let mut brightest = 0.0f64;
            for ((object, t), gpu) in &faces {
                let (object, t, gpu) = (*object, *t, *gpu);
                let mesh = &scene.objects[object].mesh;
                let idx = &mesh.indices[3 * t..3 * t + 3];
                let mean = idx.iter().map(|&v| colors[object][v as usize]).sum::<DVec3>() / 3.0;
                let err = display_error(gpu, mean);
                assert!(
                    err <= TOLERANCE,
                    "{reflection}: triangle {t} of object {object} is {gpu:?}, mean {mean} (error {err:.4})"
                );
                let linear = linear_error(gpu, mean);
                assert!(
                    linear <= LINEAR_TOLERANCE,
                    "{reflection}: triangle {t}: {gpu:?} vs {mean} unclamped ({linear:.4})"
                );
                brightest = brightest.max(mean.max_element());
            }
            // The unclamped check sees what the display check cannot: faces brighter than white.
            if matches!(reflection, Reflection::Phong | Reflection::BlinnPhong) {
                assert!(brightest > 1.0, "{reflection}: no face above 1.0 (brightest {brightest}) to check unclamped");
            }
        }
    });
}

#[test]
fn gouraud_pixels_blend_the_oracle_vertex_colours_and_match_them_at_vertices() {
    with_each_device(|ctx| {
        let mut r = default_renderer(ctx);
        let scene = r.scene().clone();
        let env = Environment::of(&scene);
        let a = aovs(&mut r);
        for &reflection in Reflection::ALL {
            let img = render(&mut r, Variant::new(Interpolation::Gouraud, reflection), Output::Shade, Terms::ALL, SIZE);
            let colors: Vec<_> = scene.objects.iter().map(|o| o.vertex_colors(&env, reflection, Terms::ALL)).collect();
            let (mut checked, mut near_vertex, mut worst_linear, mut brightest) = (0, 0, 0.0f64, 0.0f64);
            for (i, object) in a.covered() {
                let t = a.primitive.pixels[i][0] as usize;
                let o = &scene.objects[object];
                let idx = &o.mesh.indices[3 * t..3 * t + 3];
                let [pa, pb, pc] = [0, 1, 2].map(|k| o.world_vertex(idx[k] as usize).position);
                let b = barycentric(dvec3(a.position.pixels[i]), pa, pb, pc);
                // The interpolated position carries llvmpipe's f32 interpolation error (~1e-4 world units), a few
                // thousandths in barycentrics on these small triangles.
                assert!(b.min_element() > -1e-2, "pixel {i} lies outside its triangle {t}: {b}");
                let [ca, cb, cc] = [0, 1, 2].map(|k| colors[object][idx[k] as usize]);
                let expected = ca * b.x + cb * b.y + cc * b.z;
                let err = display_error(img.pixels[i], expected);
                assert!(
                    err <= TOLERANCE,
                    "{reflection}: pixel {i} is {:?}, blend {expected} (error {err:.4})",
                    img.pixels[i]
                );
                let linear = linear_error(img.pixels[i], expected);
                worst_linear = worst_linear.max(linear);
                brightest = brightest.max(expected.max_element());
                assert!(
                    linear <= LINEAR_TOLERANCE,
                    "{reflection}: pixel {i} is {:?}, blend {expected} unclamped (error {linear:.4})",
                    img.pixels[i]
                );
                if b.max_element() > 0.97 {
                    let vertex = [ca, cb, cc][b.to_array().iter().position(|&w| w > 0.97).unwrap()];
                    let err = display_error(img.pixels[i], vertex);
                    assert!(
                        err <= 2.0 * TOLERANCE,
                        "{reflection}: pixel {i} at a vertex is {:?}, vertex {vertex}",
                        img.pixels[i]
                    );
                    near_vertex += 1;
                }
                checked += 1;
            }
            assert!(checked > 5000 && near_vertex > 20, "{reflection}: {checked} pixels, {near_vertex} at vertices");
            eprintln!("gouraud/{reflection}: worst unclamped error {worst_linear:.2e}, brightest {brightest:.3}");
            if matches!(reflection, Reflection::Phong | Reflection::BlinnPhong) {
                assert!(brightest > 1.0, "{reflection}: no pixel above 1.0 (brightest {brightest}) to check unclamped");
            }
        }
    });
}

#[test]
fn the_sphere_shows_its_near_side_and_faces_the_camera() {
    with_gpu(|ctx| {
        let mut r = default_renderer(ctx);
        let scene = r.scene().clone();
        let a = aovs(&mut r);
        let centre = scene.objects[0].transform.w_axis.xyz();
        let clip = scene.camera.view_projection(SIZE.0 as f32 / SIZE.1 as f32) * centre.extend(1.0);
        let ndc = clip.xy() / clip.w;
        let (x, y) = (((ndc.x + 1.0) * 0.5 * SIZE.0 as f32) as u32, ((ndc.y + 1.0) * 0.5 * SIZE.1 as f32) as u32);
        let i = (y * SIZE.0 + x) as usize;
        assert_eq!(object_at(a.position.pixels[i][3]), Some(0), "the sphere is not at its projected centre");
        let eye = scene.camera.position.as_dvec3();
        let c = centre.as_dvec3();
        let near = c + (eye - c).normalize();
        let p = dvec3(a.position.pixels[i]);
        assert!((p - near).length() < 0.05, "pixel at the sphere's centre shows {p}, the near side is {near}");
        assert!(dvec3(a.normal.pixels[i]).dot(eye - p) > 0.0, "the visible normal faces away from the camera");
    });
}

/// Rotated, non-uniformly scaled objects (a cube with per-face normals and a squashed sphere): normals must go
/// through the inverse transpose, tangents through the model matrix.
fn transformed_scene() -> Scene {
    use glam::{Mat4, Quat, Vec3};
    use shadelab::model::scene::{Object, primitives};
    use std::sync::Arc;
    let mut scene = Scene::default_scene();
    let material = scene.objects[0].material;
    scene.objects = vec![
        Object {
            name: "cube".into(),
            mesh: Arc::new(primitives::cube(1.0, 1)),
            transform: Mat4::from_scale_rotation_translation(
                Vec3::new(1.4, 0.7, 1.0),
                Quat::from_euler(glam::EulerRot::YXZ, 0.7, 0.4, 0.2),
                Vec3::new(-1.1, 0.9, 0.0),
            ),
            material,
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
            name: "squashed sphere".into(),
            mesh: Arc::new(primitives::uv_sphere(1.0, 32, 16)),
            transform: Mat4::from_scale_rotation_translation(
                Vec3::new(0.5, 1.0, 0.8),
                Quat::from_rotation_z(0.5),
                Vec3::new(1.2, 1.0, 0.3),
            ),
            material,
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
    scene
}

#[test]
fn transformed_objects_match_the_oracle() {
    with_gpu(|ctx| {
        let scene = transformed_scene();
        let mut r = shadelab::gpu::capture::HeadlessRenderer::new(ctx, scene.clone()).unwrap();
        let a = aovs(&mut r);
        for &reflection in Reflection::ALL {
            let img = render(&mut r, Variant::new(Interpolation::Phong, reflection), Output::Shade, Terms::ALL, SIZE);
            check_phong(&scene, &a, &img, reflection, Terms::ALL);
        }
        // Every visible cube pixel's normal is its face's geometric normal N = (P2 − P1) × (P3 − P1) computed from
        // the transformed corners — independent of the normal matrix the renderer and the oracle share.
        let cube = &scene.objects[0];
        let mut seen = 0;
        for (i, _) in a.covered().filter(|&(_, o)| o == 0) {
            let t = a.primitive.pixels[i][0] as usize;
            let [p1, p2, p3] = [0, 1, 2].map(|k| {
                let v = cube.mesh.vertices[cube.mesh.indices[3 * t + k] as usize].position;
                cube.transform.as_dmat4().transform_point3(DVec3::from(v.map(f64::from)))
            });
            let face = (p2 - p1).cross(p3 - p1).normalize();
            let n = dvec3(a.normal.pixels[i]).normalize();
            assert!(face.dot(n) > 1.0 - 1e-5, "cube pixel {i}: normal {n}, face normal {face}");
            seen += 1;
        }
        assert!(seen > 1000, "only {seen} cube pixels visible");
    });
}
