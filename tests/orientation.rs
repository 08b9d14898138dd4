//! Which side of a triangle is its front: a mirroring transform flips the winding on screen and an OBJ may wind
//! its faces clockwise while its normals point outward. Either way the surface must render as its plain twin.

use crate::common;

use common::with_gpu;
use glam::Vec3;
use shadelab::gpu::capture::{HeadlessRenderer, RenderRequest};
use shadelab::model::image::FloatImage;
use shadelab::model::scene::{Scene, Shape, load_scene, obj, obj_export};
use shadelab::model::shading::{Interpolation, Reflection, Variant};

const SIZE: (u32, u32) = (160, 120);

fn render(ctx: &std::sync::Arc<shadelab::gpu::vk::Context>, scene: Scene) -> FloatImage {
    let mut r = HeadlessRenderer::new(ctx, scene).expect("upload");
    let variant = Variant::new(Interpolation::Phong, Reflection::BlinnPhong);
    r.render_float(&RenderRequest::new(variant, SIZE.0, SIZE.1)).expect("render")
}

fn differing(a: &FloatImage, b: &FloatImage) -> usize {
    a.pixels.iter().zip(&b.pixels).filter(|(x, y)| (0..3).any(|c| (x[c] - y[c]).abs() > 2e-3)).count()
}

#[test]
fn a_mirrored_sphere_renders_as_the_sphere() {
    with_gpu(|ctx| {
        let mut plain = Scene::default_scene();
        plain.objects.truncate(1);
        let mut mirrored = plain.clone();
        let o = &mut mirrored.objects[0];
        o.transform *= glam::Mat4::from_scale(Vec3::new(-1.0, 1.0, 1.0));
        let (a, b) = (render(ctx, plain), render(ctx, mirrored));
        let lit = a.pixels.iter().filter(|p| p[0] > 0.05).count();
        assert!(lit > 2000, "the sphere covers only {lit} pixels");
        // A mirrored tessellated sphere is the same sphere but for its vertices' placement around the axis.
        let differ = differing(&a, &b);
        assert!(differ * 50 < lit, "{differ} of {lit} pixels differ from the unmirrored sphere");
    });
}

#[test]
fn a_clockwise_obj_with_outward_normals_renders_as_its_counter_clockwise_twin() {
    let dir = std::env::temp_dir().join(format!("shadelab-orientation-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let text = obj_export::to_obj(&Shape::Cube.mesh(Some(2)), "cube", "counter-clockwise");
    let clockwise: String = text
        .lines()
        .map(|l| match l.strip_prefix("f ") {
            Some(rest) => {
                let v: Vec<&str> = rest.split_whitespace().collect();
                format!("f {} {} {}\n", v[0], v[2], v[1])
            }
            None => format!("{l}\n"),
        })
        .collect();
    std::fs::write(dir.join("ccw.obj"), &text).unwrap();
    std::fs::write(dir.join("cw.obj"), &clockwise).unwrap();
    let loaded = obj::load_obj(&dir.join("cw.obj"), None).expect("the clockwise cube loads");
    assert!(
        loaded.warnings.iter().any(|w| w.contains("48 of 48 faces") && w.contains("wind clockwise")),
        "{:?}",
        loaded.warnings
    );
    let scene = |file: &str| {
        let path = dir.join(format!("{file}.toml"));
        let text = format!(
            "[camera]\nposition = [2.5, 2.0, 3.5]\ntarget = [0.0, 0.0, 0.0]\n[[light]]\ntype = \"point\"\nposition = [3.0, 4.0, 2.0]\n[[object]]\nobj = \"{file}.obj\"\n"
        );
        std::fs::write(&path, text).unwrap();
        load_scene(&path).expect("the scene loads")
    };
    let (ccw, cw) = (scene("ccw"), scene("cw"));
    with_gpu(|ctx| {
        let (a, b) = (render(ctx, ccw), render(ctx, cw));
        let lit = a.pixels.iter().filter(|p| p[0] > 0.05).count();
        assert!(lit > 3000, "the cube covers only {lit} pixels");
        assert_eq!(differing(&a, &b), 0, "the clockwise cube renders differently");
    });
    let _ = std::fs::remove_dir_all(&dir);
}
