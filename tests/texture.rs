//! Textured rendering: the texture modulates ambient + diffuse for every interpolation (specular added on top),
//! matching the oracle at every pixel given the sampled texel, and the GPU's sampling of a magnified texture
//! matching a CPU bilinear filter of the sRGB-decoded texels.

use crate::common;

use std::sync::Arc;

use common::{
    Aovs, LINEAR_TOLERANCE, TOLERANCE, barycentric, display, display_error, dvec3, linear_error, object_at, render,
    with_gpu,
};
use glam::{DVec2, DVec3, Mat4, Vec3};
use shadelab::gpu::capture::{HeadlessRenderer, RenderRequest};
use shadelab::model::image::srgb_to_linear;
use shadelab::model::scene::{Object, Scene, Shape, Texture};
use shadelab::model::shading::Material;
use shadelab::model::shading::oracle::{self, Environment};
use shadelab::model::shading::{Interpolation, Output, Reflection, Terms, Variant};

const SIZE: (u32, u32) = (160, 120);

/// A 16² texture: a colour gradient under a 4 × 4 checker, so bilinear filtering is visible.
fn gradient_checker() -> Texture {
    let pixels = (0..16 * 16)
        .flat_map(|i| {
            let (x, y) = (i % 16, i / 16);
            let dark = ((x / 4 + y / 4) % 2) as u8 * 90;
            [255 - dark - (x * 8) as u8, 60 + (y * 10) as u8, 20 + (x * y / 2) as u8, 255]
        })
        .collect();
    Texture {
        name: "gradient-checker".into(),
        width: 16,
        height: 16,
        pixels,
        encoding: shadelab::model::scene::TexelEncoding::Srgb8,
    }
}

/// A textured plane facing the camera and a textured sphere beside it, in the default lighting.
fn textured_scene() -> Scene {
    let mut scene = Scene::default_scene();
    let texture = Arc::new(gradient_checker());
    let material = Material { shininess: 24.0, ..scene.objects[0].material };
    scene.objects = vec![
        Object {
            name: "panel".into(),
            mesh: Arc::new(Shape::Plane.mesh(Some(6))),
            transform: Mat4::from_translation(Vec3::new(-0.6, 1.0, 0.0))
                * Mat4::from_rotation_x(1.3)
                * Mat4::from_scale(Vec3::splat(0.9)),
            material: Material { diffuse: Vec3::ONE, ambient: Vec3::ONE, ..material },
            variant: Default::default(),
            texture: Some(texture.clone()),
            maps: Default::default(),
            shape: None,
            normals: None,
            entry: 0,
            raster_lights: shadelab::model::scene::ALL_LIGHTS,
            spectra: None,
        },
        Object {
            name: "ball".into(),
            mesh: Arc::new(Shape::Sphere.mesh(Some(32))),
            transform: Mat4::from_translation(Vec3::new(1.2, 0.9, 0.0)) * Mat4::from_scale(Vec3::splat(0.7)),
            material,
            variant: Default::default(),
            texture: Some(texture),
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

fn aovs(r: &mut HeadlessRenderer) -> Aovs {
    Aovs::render(r, SIZE)
}

#[test]
fn textured_renders_match_the_oracle_for_every_interpolation() {
    with_gpu(|ctx| {
        let scene = textured_scene();
        let env = Environment::of(&scene);
        let mut r = HeadlessRenderer::new(ctx, scene.clone()).unwrap();
        let a = aovs(&mut r);
        for &reflection in [Reflection::Phong, Reflection::CookTorrance].iter() {
            let lights: Vec<_> = scene.objects.iter().map(|o| o.vertex_light(&env, reflection, Terms::ALL)).collect();
            for &interpolation in Interpolation::ALL {
                let img = render(&mut r, Variant::new(interpolation, reflection), Output::Shade, Terms::ALL, SIZE);
                let (mut checked, mut worst, mut brightest) = (0, 0.0f64, 0.0f64);
                for (i, p) in a.position.pixels.iter().enumerate() {
                    let Some(object) = object_at(p[3]) else { continue };
                    let o = &scene.objects[object];
                    let tex = dvec3(a.texture.pixels[i]);
                    let t = a.primitive.pixels[i][0] as usize;
                    let corners = [0, 1, 2].map(|k| o.mesh.indices[3 * t + k] as usize);
                    let lit = match interpolation {
                        Interpolation::Phong => oracle::light(&env, &a.point(i), &o.material, reflection, Terms::ALL),
                        Interpolation::Flat => {
                            let mean = |f: fn(&oracle::Lit) -> DVec3| {
                                corners.iter().map(|&c| f(&lights[object][c])).sum::<DVec3>() / 3.0
                            };
                            oracle::Lit { base: mean(|l| l.base), specular: mean(|l| l.specular) }
                        }
                        Interpolation::Gouraud => {
                            let [pa, pb, pc] = corners.map(|c| o.world_vertex(c).position);
                            let b = barycentric(dvec3(*p), pa, pb, pc);
                            let blend = |f: fn(&oracle::Lit) -> DVec3| {
                                corners.iter().zip(b.to_array()).map(|(&c, w)| f(&lights[object][c]) * w).sum::<DVec3>()
                            };
                            oracle::Lit { base: blend(|l| l.base), specular: blend(|l| l.specular) }
                        }
                    };
                    let expected = lit.total(tex);
                    let err = display_error(img.pixels[i], expected);
                    assert!(
                        err <= TOLERANCE,
                        "{interpolation}/{reflection}: pixel {i} {:?}, oracle {expected}",
                        img.pixels[i]
                    );
                    let linear = linear_error(img.pixels[i], expected);
                    assert!(
                        linear <= LINEAR_TOLERANCE,
                        "{interpolation}/{reflection}: pixel {i} {:?}, oracle {expected} unclamped ({linear:.2e})",
                        img.pixels[i]
                    );
                    worst = worst.max(linear);
                    brightest = brightest.max(expected.max_element());
                    checked += 1;
                }
                assert!(checked > 3000, "{interpolation}/{reflection}: only {checked} pixels");
                eprintln!("{interpolation}/{reflection}: worst unclamped {worst:.2e}, brightest {brightest:.3}");
            }
        }
    });
}

/// Bilinear sample of level 0 with repeat addressing, on sRGB-decoded texels (Vulkan filters sRGB formats after
/// conversion to linear).
fn bilinear(t: &Texture, uv: DVec2) -> DVec3 {
    let (w, h) = (f64::from(t.width), f64::from(t.height));
    let (x, y) = (uv.x * w - 0.5, uv.y * h - 0.5);
    let (x0, y0) = (x.floor(), y.floor());
    let (fx, fy) = (x - x0, y - y0);
    let texel = |xi: f64, yi: f64| {
        let xi = xi.rem_euclid(w) as u32;
        let yi = yi.rem_euclid(h) as u32;
        let k = (4 * (yi * t.width + xi)) as usize;
        DVec3::new(
            srgb_to_linear(t.pixels[k]).into(),
            srgb_to_linear(t.pixels[k + 1]).into(),
            srgb_to_linear(t.pixels[k + 2]).into(),
        )
    };
    let top = texel(x0, y0) * (1.0 - fx) + texel(x0 + 1.0, y0) * fx;
    let bottom = texel(x0, y0 + 1.0) * (1.0 - fx) + texel(x0 + 1.0, y0 + 1.0) * fx;
    top * (1.0 - fy) + bottom * fy
}

#[test]
fn a_magnified_texture_samples_like_a_cpu_bilinear_filter() {
    with_gpu(|ctx| {
        let scene = textured_scene();
        let texture = scene.objects[0].texture.clone().unwrap();
        let mut r = HeadlessRenderer::new(ctx, scene).unwrap();
        let a = aovs(&mut r);
        let (mut checked, mut worst) = (0, 0.0f64);
        for (i, p) in a.position.pixels.iter().enumerate() {
            // The panel shows the 16² texture over ~100 pixels: magnified, so level 0 is sampled.
            if object_at(p[3]) != Some(0) {
                continue;
            }
            let uv = DVec2::new(a.uv.pixels[i][0].into(), a.uv.pixels[i][1].into());
            let expected = bilinear(&texture, uv);
            let gpu = a.texture.pixels[i];
            let err = (0..3).map(|c| (display(gpu[c].into()) - display(expected[c])).abs()).fold(0.0, f64::max);
            worst = worst.max(err);
            assert!(err <= TOLERANCE, "pixel {i} at uv {uv}: GPU {gpu:?}, CPU {expected}");
            checked += 1;
        }
        assert!(checked > 2000, "only {checked} panel pixels");
        eprintln!("{checked} texels within {:.3}/255", worst * 255.0);
    });
}

#[test]
fn an_untextured_object_samples_white() {
    with_gpu(|ctx| {
        let mut r = HeadlessRenderer::new(ctx, Scene::default_scene()).unwrap();
        let tex = render(&mut r, Variant::default(), Output::Texture, Terms::ALL, SIZE);
        let covered: Vec<_> = tex.pixels.iter().filter(|p| object_at(p[3]).is_some()).collect();
        assert!(covered.len() > 1000);
        assert!(covered.iter().all(|p| p[..3] == [1.0, 1.0, 1.0]), "the stand-in texture is not exactly white");
    });
}

#[test]
fn textured_renders_8_bit_as_the_exact_encoding_of_their_floats() {
    with_gpu(|ctx| {
        let mut r = HeadlessRenderer::new(ctx, textured_scene()).unwrap();
        for &interpolation in Interpolation::ALL {
            let variant = Variant::new(interpolation, Reflection::BlinnPhong);
            let request = RenderRequest::new(variant, SIZE.0, SIZE.1);
            common::assert_exact_8bit(&mut r, &request, &format!("textured {variant}"));
        }
        let request =
            RenderRequest { output: Output::Texture, ..RenderRequest::new(Variant::default(), SIZE.0, SIZE.1) };
        common::assert_exact_8bit(&mut r, &request, "the texture AOV");
    });
}
