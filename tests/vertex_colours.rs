//! Vertex colours (a PLY's red, green, blue): they scale m_amb and m_diff as a texture does — interpolated per
//! pixel under Phong interpolation, lit at the vertices under Gouraud and flat — as the exact reference does.

use crate::common;

use common::{blinn_phong_reference, object_at, render, temp_dir, with_gpu, worst_display_error};
use shadelab::gpu::capture::HeadlessRenderer;
use shadelab::model::scene::load_scene;
use shadelab::model::shading::{Interpolation, Output, Reflection, Terms, Variant};
use shadelab::studies::truth::ReferenceRenderer;

const SIZE: (u32, u32) = (96, 72);

#[test]
fn vertex_colours_scale_ambient_and_diffuse_as_the_reference_does() {
    let dir = temp_dir("colours");
    let ply = "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\nproperty float z\n\
               property uchar red\nproperty uchar green\nproperty uchar blue\nelement face 1\n\
               property list uchar int vertex_indices\nend_header\n\
               -1 -1 0 255 40 40\n1 -1 0 40 255 40\n1 1 0 40 40 255\n-1 1 0 250 250 60\n4 0 1 2 3\n";
    std::fs::write(dir.join("quad.ply"), ply).unwrap();
    let scene = "ambient = [0.2, 0.2, 0.2]\n[camera]\nposition = [0.0, 0.0, 2.6]\ntarget = [0.0, 0.0, 0.0]\n\
                 fov = 50.0\n[[light]]\ntype = \"directional\"\ndirection = [-0.2, -0.3, -1.0]\n[[object]]\n\
                 mesh = \"quad.ply\"\n[object.material]\nambient = [0.8, 0.8, 0.8]\ndiffuse = [0.8, 0.8, 0.8]\n";
    std::fs::write(dir.join("s.toml"), scene).unwrap();
    let scene = load_scene(&dir.join("s.toml")).unwrap();
    assert!(scene.objects[0].mesh.coloured, "the PLY's colours are read");
    // A directional light on a plane: ambient + diffuse is constant over it, so the colour alone varies.
    let matte = Terms::AMBIENT.with(Terms::DIFFUSE);
    let truth = blinn_phong_reference(&ReferenceRenderer::new(&scene), matte, SIZE);
    with_gpu(|ctx| {
        let mut r = HeadlessRenderer::new(ctx, scene.clone()).unwrap();
        let ids = render(&mut r, Variant::default(), Output::Position, Terms::ALL, SIZE);
        let inside: Vec<usize> = (0..ids.pixels.len())
            .filter(|&i| object_at(ids.pixels[i][3]).is_some() && !truth.objects.silhouette[i])
            .collect();
        assert!(inside.len() > 2000, "{}", inside.len());
        // Phong and Gouraud interpolate the colour perspective-correctly, as the reference's barycentric mix is.
        for interpolation in [Interpolation::Phong, Interpolation::Gouraud] {
            let image = render(&mut r, Variant::new(interpolation, Reflection::BlinnPhong), Output::Shade, matte, SIZE);
            let worst = worst_display_error(&image, &truth, &inside);
            assert!(worst <= 2.0 / 255.0, "{interpolation}: {worst}");
        }
        // Flat: each triangle one colour, the mean of its three vertices' — two different colours in all.
        let flat =
            render(&mut r, Variant::new(Interpolation::Flat, Reflection::BlinnPhong), Output::Shade, matte, SIZE);
        let mut colours: Vec<[u32; 3]> =
            inside.iter().map(|&i| std::array::from_fn(|c| (flat.pixels[i][c] * 1000.0).round() as u32)).collect();
        colours.sort();
        colours.dedup();
        assert_eq!(colours.len(), 2, "two faces, two colours: {colours:?}");
    });
    let _ = std::fs::remove_dir_all(&dir);
}
