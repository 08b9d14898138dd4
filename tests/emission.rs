//! The lecture's emission term, i_tot = m_emi + i_amb + Σ (i_diff + i_spec): a surface in the dark shows its m_emi
//! in every variant, textured or not; the term mask switches it; lit, it adds to the rest; scene files, MTL's Ke
//! and saved scenes carry it.

use crate::common;

use common::{object_at, with_gpu};
use glam::Vec3;
use shadelab::gpu::capture::{HeadlessRenderer, RenderRequest};
use shadelab::model::scene::{Scene, parse_scene};
use shadelab::model::shading::{Output, Terms, Variant};

fn scene(extra: &str) -> Scene {
    parse_scene(&scene_text(extra), std::path::Path::new("emission.toml")).unwrap()
}

fn scene_text(extra: &str) -> String {
    format!(
        "ambient = [0.0, 0.0, 0.0]\n[camera]\nposition = [0.0, 0.0, 4.0]\ntarget = [0.0, 0.0, 0.0]\n{extra}\n\
         [[object]]\nshape = \"sphere\"\ntessellation = 24\ntexture = \"checker\"\n\
         [object.material]\nemission = [0.25, 0.5, 0.125]\n"
    )
}

#[test]
fn an_emissive_surface_in_the_dark_shows_its_emission_in_every_variant() {
    with_gpu(|ctx| {
        let dark = scene("");
        let mut r = HeadlessRenderer::new(ctx, dark.clone()).unwrap();
        let ids = r
            .render_float(&RenderRequest { output: Output::Position, ..RenderRequest::new(Variant::default(), 64, 64) })
            .unwrap();
        let inside: Vec<usize> = (0..64 * 64).filter(|&i| object_at(ids.pixels[i][3]).is_some()).collect();
        assert!(inside.len() > 500, "the sphere is seen");
        for variant in Variant::all() {
            for (terms, expected) in
                [(Terms::ALL, Vec3::new(0.25, 0.5, 0.125)), (Terms::EMISSION, Vec3::new(0.25, 0.5, 0.125))]
                    .into_iter()
                    .chain([(Terms::ALL.without(Terms::EMISSION), Vec3::ZERO)])
            {
                let image = r.render_float(&RenderRequest { terms, ..RenderRequest::new(variant, 64, 64) }).unwrap();
                for &i in &inside {
                    let p = Vec3::from_slice(&image.pixels[i][..3]);
                    // The checker texture modulates ambient and diffuse light, never what the surface emits.
                    assert!((p - expected).abs().max_element() < 1e-6, "{variant} {terms}: pixel {i} is {p}");
                }
            }
        }
        // Lit, the emission adds to the rest of the equation.
        let lit = scene("[[light]]\ntype = \"directional\"\ndirection = [0.0, 0.0, 1.0]\n");
        let mut plain = lit.clone();
        plain.objects[0].material.emission = Vec3::ZERO;
        let render = |s: Scene| {
            HeadlessRenderer::new(ctx, s)
                .unwrap()
                .render_float(&RenderRequest::new(Variant::default(), 64, 64))
                .unwrap()
        };
        let (with, without) = (render(lit), render(plain));
        for &i in &inside {
            let d = Vec3::from_slice(&with.pixels[i][..3]) - Vec3::from_slice(&without.pixels[i][..3]);
            assert!((d - Vec3::new(0.25, 0.5, 0.125)).abs().max_element() < 1e-5, "pixel {i}: {d}");
        }
    });
}

#[test]
fn scene_files_mtl_ke_and_saved_scenes_carry_the_emission() {
    let s = scene("");
    assert_eq!(s.objects[0].material.emission, Vec3::new(0.25, 0.5, 0.125));
    let saved =
        shadelab::model::scene::save::edited_scene_text(&scene_text(""), std::path::Path::new("."), &s).unwrap();
    assert!(saved.contains("emission = [0.25, 0.5, 0.125]"), "{saved}");
    let bad = "[camera]\nposition = [0.0, 0.0, 4.0]\ntarget = [0.0, 0.0, 0.0]\n[[object]]\nshape = \"cube\"\n\
               [object.material]\nemission = [-1.0, 0.0, 0.0]\n";
    let e = parse_scene(bad, std::path::Path::new("bad.toml")).unwrap_err().to_string();
    assert!(e.contains("m_emi"), "{e}");
    let dir = std::env::temp_dir().join(format!("shadelab-emission-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(dir.join("lamp.mtl"), "newmtl glow\nKd 0.1 0.1 0.1\nKe 2 1.5 0.5\nnewmtl grey\nKe 0.3\n").unwrap();
    std::fs::write(
        dir.join("lamp.obj"),
        "mtllib lamp.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nusemtl glow\nf 1 2 3\nusemtl grey\nf 2 4 3\n",
    )
    .unwrap();
    let loaded = shadelab::model::scene::obj::load_obj(&dir.join("lamp.obj"), None).unwrap();
    let emission: Vec<Vec3> = loaded.parts.iter().map(|p| p.material.emission).collect();
    assert_eq!(emission, [Vec3::new(2.0, 1.5, 0.5), Vec3::splat(0.3)]);
    let _ = std::fs::remove_dir_all(&dir);
}
