//! `SHADELAB_DEVICE_MASK` makes the device behave as if it lacked what the variable names: here geometry
//! shaders and MSAA, so that the paths other devices take run on this one. In process the mask is passed to the
//! context (the variable is the command line's way; setting it here would reach the tests running beside).

use crate::common;

use common::{with_gpu, with_gpu_as};
use shadelab::gpu::capture::{HeadlessRenderer, RenderRequest};
use shadelab::gpu::render::FlatPath;
use shadelab::gpu::vk::DeviceMask;
use shadelab::model::Samples;
use shadelab::model::scene::Scene;
use shadelab::model::shading::{Build, Interpolation, Reflection, Variant};

const SIZE: (u32, u32) = (96, 72);

/// `shadelab devices` with `SHADELAB_DEVICE_MASK` set to `mask`.
fn devices_as(mask: &str) -> String {
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_shadelab"))
        .arg("devices")
        .env("SHADELAB_DEVICE_MASK", mask)
        .output()
        .expect("the binary runs");
    String::from_utf8_lossy(&out.stdout).into_owned()
}

fn flat_images(r: &mut HeadlessRenderer) -> Vec<Vec<u8>> {
    Reflection::ALL
        .iter()
        .map(|&reflection| {
            let request = RenderRequest::new(Variant::new(Interpolation::Flat, reflection), SIZE.0, SIZE.1);
            r.render_srgb8(&request).unwrap().pixels
        })
        .collect()
}

#[test]
fn a_device_masked_of_geometry_shaders_draws_every_variant_and_refuses_only_what_needs_them() {
    // The unmasked device's flat images, by whichever path it takes.
    let mut unmasked = Vec::new();
    with_gpu(|ctx| unmasked = flat_images(&mut HeadlessRenderer::new(ctx, Scene::default_scene()).unwrap()));
    let mask = |names: &str| Some(DeviceMask::parse(names).expect("known names"));
    with_gpu_as(mask("geometry-shader,msaa"), |ctx| {
        assert!(!ctx.geometry_shader && ctx.mask.geometry_shader);
        let mut r = HeadlessRenderer::new(ctx, Scene::default_scene()).unwrap();
        assert_eq!(r.pass().flat_path(), FlatPath::Pulled);
        let err = r.set_flat_path(FlatPath::Geometry).unwrap_err().to_string();
        assert!(err.contains("geometry shaders"), "{err}");
        let masked = flat_images(&mut r);
        for (i, (a, b)) in unmasked.iter().zip(&masked).enumerate() {
            let worst = a.iter().zip(b).map(|(x, y)| x.abs_diff(*y)).max().unwrap();
            assert!(worst <= 1, "{}: {worst} codes apart", Reflection::ALL[i]);
        }
        // Every other variant draws as it did.
        for variant in Variant::all().filter(|v| v.interpolation != Interpolation::Flat) {
            r.render_srgb8(&RenderRequest::new(variant, SIZE.0, SIZE.1)).unwrap();
        }
        // The uber build always has a geometry stage: refused by name, not a validation error.
        let uber = RenderRequest { build: Build::Uber, ..RenderRequest::new(Variant::default(), SIZE.0, SIZE.1) };
        let err = r.render_srgb8(&uber).unwrap_err().to_string();
        assert!(err.contains("geometry shaders") && err.contains("uber"), "{err}");
        // MSAA masked: one sample a pixel is all there is.
        let offered = Samples::supported(ctx, ash::vk::Format::R8G8B8A8_UNORM);
        assert_eq!(offered, vec![Samples::ONE], "{offered:?}");
        let err = Samples::new(4).unwrap().check(ctx, ash::vk::Format::R8G8B8A8_UNORM).unwrap_err();
        assert!(err.contains('1'), "{err}");
    });
    // Vulkan 1.2: the same images, dynamic rendering and synchronization2 taken from their extensions.
    with_gpu_as(mask("vulkan-1.3"), |ctx| {
        assert_eq!(ctx.api_version, ash::vk::API_VERSION_1_2);
        let masked = flat_images(&mut HeadlessRenderer::new(ctx, Scene::default_scene()).unwrap());
        assert!(masked == unmasked, "the same commands under other names draw the same pixels");
    });
    // `bench` on a device without timestamps, statistics or geometry shaders still runs, on wall-clock times and
    // without the configurations that need a geometry stage; `devices` says what it takes.
    let dir = common::temp_dir("bench");
    let mask = "geometry-shader,vulkan-1.3,pipeline-statistics,timestamps";
    let run = |args: &[&str]| {
        std::process::Command::new(env!("CARGO_BIN_EXE_shadelab"))
            .args(args)
            .env("SHADELAB_DEVICE_MASK", mask)
            .output()
            .expect("the binary runs")
    };
    let out = dir.join("bench");
    let bench =
        run(&["bench", "--quick", "--only", "draw", "--variants", "flat/lambert", "--out", out.to_str().unwrap()]);
    assert!(bench.status.success(), "{}", String::from_utf8_lossy(&bench.stderr));
    let md = std::fs::read_to_string(out.join("bench.md")).unwrap();
    assert!(md.contains("wall-clock times (no timestamps)") && md.contains("| flat/lambert |"), "{md}");
    let devices = String::from_utf8_lossy(&run(&["devices"]).stdout).into_owned();
    assert!(
        devices.contains("flat interpolation by vertex pulling") && devices.contains("timestamps: none"),
        "{devices}"
    );
    // Without lavapipe's measures (`driver`), on its timestamps written once: GPU times, and `devices` says so.
    let lavapipe = devices_as("").contains("(each written twice, lavapipe)");
    let once = dir.join("once");
    let bench = std::process::Command::new(env!("CARGO_BIN_EXE_shadelab"))
        .args(["bench", "--quick", "--only", "draw", "--variants", "phong/phong", "--out", once.to_str().unwrap()])
        .env("SHADELAB_DEVICE_MASK", "driver")
        .output()
        .expect("the binary runs");
    assert!(bench.status.success(), "{}", String::from_utf8_lossy(&bench.stderr));
    let md = std::fs::read_to_string(once.join("bench.md")).unwrap();
    assert!(!md.contains("wall-clock times") && md.contains("| phong/phong |"), "{md}");
    assert!(devices_as("driver").contains("(each written once)"), "{}", devices_as("driver"));
    let mut seen = false;
    with_gpu(|ctx| seen = ctx.features.lavapipe());
    assert_eq!(lavapipe, seen, "devices and the context agree on the driver");
    let _ = std::fs::remove_dir_all(&dir);
    // A name the mask does not know is an error that lists the ones it does, from the variable too.
    let err = DeviceMask::parse("geometry-shaders").expect_err("an unknown name is refused").to_string();
    assert!(
        err.contains("\"geometry-shaders\"") && err.contains("geometry-shader, vulkan-1.3, pipeline-statistics"),
        "{err}"
    );
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_shadelab"))
        .arg("devices")
        .env("SHADELAB_DEVICE_MASK", "geometry-shaders")
        .output()
        .expect("the binary runs");
    assert!(!out.status.success() && String::from_utf8_lossy(&out.stderr).contains("\"geometry-shaders\""));
}
