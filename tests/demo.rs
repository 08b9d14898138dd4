//! The windowed demo under X and as a native Wayland client: it opens, renders, and exits by itself with zero
//! validation messages; its screenshots equal headless renders code for code (one view, MSAA and split views); it
//! survives a resize storm through 0 × 0; and it switches through every variant by key — also as a device
//! without geometry shaders on Vulkan 1.2. Without a display the tests start Xvfb (weston for Wayland); without
//! them they skip, except under CI=true, where they fail.

use crate::common;

use std::process::Command;

use common::window::{
    Display, demo, demo_as, display, headless, headless_msaa, headless_of, max_diff, temp_dir, wayland,
};
use shadelab::gpu::capture::{HeadlessRenderer, RenderRequest};
use shadelab::model::image::Rgba8Image;
use shadelab::model::scene::Scene;
use shadelab::model::shading::{Interpolation, Reflection, Variant};

#[test]
fn the_window_shows_what_the_headless_render_shows() {
    the_window_shows_the_headless_render(display(), "single");
}

#[test]
fn a_native_wayland_window_shows_what_the_headless_render_shows() {
    the_window_shows_the_headless_render(wayland(), "single-wayland");
}

fn the_window_shows_the_headless_render(display: Option<Display>, name: &str) {
    let Some(display) = display else { return };
    let dir = temp_dir(name);
    let out = demo(&display, &dir, &["--frames", "4", "--size", "320x240", "--screenshot", "window.png"]);
    assert!(String::from_utf8_lossy(&out.stdout).contains("rendered 4 frames"));
    let window = Rgba8Image::read_png(&dir.join("window.png")).unwrap();
    let Some(expected) = headless(Variant::default(), (320, 240)) else { return };
    // The window's codes are the forward pass's last step's (one sample, no dithering), the PNG's the offscreen
    // pass's: the same exact encoding of the same floats.
    let diff = max_diff(&window, &expected);
    assert!(diff == 0, "window and headless differ by {diff} levels");
}

#[test]
fn under_the_drivers_encode_the_window_is_within_one_code_of_the_png() {
    let Some(display) = display() else { return };
    let dir = temp_dir("driver");
    for msaa in [1u32, 4] {
        let shot = format!("driver-{msaa}.png");
        let samples = msaa.to_string();
        let args =
            ["--encode", "driver", "--msaa", &samples, "--frames", "3", "--size", "320x240", "--screenshot", &shot];
        let out = demo(&display, &dir, &args);
        let window = Rgba8Image::read_png(&dir.join(&shot)).unwrap();
        let Some(exact) = headless_msaa(msaa, (320, 240)) else { return };
        assert!(String::from_utf8_lossy(&out.stdout).contains("codes: the driver's sRGB encode"));
        // The driver's encoder rounds the same floats the exact encode does: a code apart at most.
        let diff = max_diff(&window, &exact);
        assert!(diff <= 1, "{msaa}x: the window under the driver's encode differs by {diff} codes from the PNG");
        let lit = window.pixels.chunks_exact(4).filter(|p| p[..3] != window.pixels[..3]).count();
        assert!(lit > 320 * 240 / 10, "{msaa}x: the window shows the render ({lit} pixels differ from the corner)");
    }
}

#[test]
fn the_windows_default_encode_is_the_drivers_and_dithering_makes_it_exact() {
    let Some(display) = display() else { return };
    let dir = temp_dir("default-encode");
    for (extra, says) in [(None, "codes: the driver's sRGB encode"), (Some("--dither"), "codes: exact")] {
        let mut command = Command::new(env!("CARGO_BIN_EXE_shadelab"));
        let out = display
            .apply(command.args(["demo", "--labels", "off", "--frames", "2", "--size", "160x120"]))
            .args(extra)
            .current_dir(&dir)
            .output()
            .expect("the binary runs");
        let stdout = String::from_utf8_lossy(&out.stdout);
        assert!(out.status.success() && stdout.contains(says), "{extra:?}: {stdout}");
    }
}

#[test]
fn a_dithered_window_shows_the_dithered_png_of_the_same_render() {
    let Some(display) = display() else { return };
    let dir = temp_dir("dither");
    demo(&display, &dir, &["--dither", "--frames", "3", "--size", "320x240", "--screenshot", "dithered.png"]);
    let window = Rgba8Image::read_png(&dir.join("dithered.png")).unwrap();
    let mut expected = None;
    common::with_gpu(|ctx| {
        let mut r = HeadlessRenderer::new(ctx, Scene::default_scene()).unwrap();
        let float = r.render_float(&RenderRequest::new(Variant::default(), 320, 240)).unwrap();
        expected = Some(float.to_srgb8_dithered());
    });
    let Some(expected) = expected else { return };
    // The window's transfer function is f32, the CPU's f64: a code may land one apart on a step.
    assert!(max_diff(&window, &expected) <= 1, "the window's dither differs from the PNG's");
    let Some(rounded) = headless(Variant::default(), (320, 240)) else { return };
    let moved = window.pixels.iter().zip(&rounded.pixels).filter(|(a, b)| a != b).count();
    assert!(moved > 1000, "--dither changed only {moved} codes of the exactly rounded frame");
}

#[test]
fn the_window_with_msaa_shows_what_the_headless_msaa_render_shows_across_a_resize() {
    msaa_across_a_resize(display(), "msaa", None);
}

#[test]
fn a_native_wayland_window_with_msaa_shows_the_headless_msaa_render_across_a_resize() {
    msaa_across_a_resize(wayland(), "msaa-wayland", None);
}

#[test]
fn the_window_with_msaa_across_a_resize_without_geometry_shaders_on_vulkan_1_2() {
    msaa_across_a_resize(display(), "msaa-masked", Some(common::OTHER_DEVICES[0]));
}

fn msaa_across_a_resize(display: Option<Display>, name: &str, mask: Option<&str>) {
    let Some(display) = display else { return };
    let dir = temp_dir(name);
    // The resize rebuilds the swapchain, and with it the multisampled colour and depth images.
    std::fs::write(
        dir.join("resize.txt"),
        "frames 2\nresize 200 150\nframes 4\nresize 320 240\nframes 6\nscreenshot msaa.png\nquit\n",
    )
    .unwrap();
    let out = demo_as(&display, &dir, &["--msaa", "4", "--size", "320x240", "--script", "resize.txt"], mask);
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(!stdout.contains(" 0 swapchain rebuilds"), "the resizes rebuilt nothing: {stdout}");
    let window = Rgba8Image::read_png(&dir.join("msaa.png")).unwrap();
    let Some(expected) = headless_msaa(4, (320, 240)) else { return };
    let diff = max_diff(&window, &expected);
    assert!(diff == 0, "window and headless at 4 samples differ by {diff} levels");
    let Some(one) = headless(Variant::default(), (320, 240)) else { return };
    assert!(max_diff(&window, &one) > 2, "the window did not antialias");
}

#[test]
fn split_views_each_show_their_variant() {
    split_views(display(), "split", None);
}

#[test]
fn split_views_each_show_their_variant_without_geometry_shaders_on_vulkan_1_2() {
    // The flat view draws by vertex pulling.
    split_views(display(), "split-masked", Some(common::OTHER_DEVICES[0]));
}

fn split_views(display: Option<Display>, name: &str, mask: Option<&str>) {
    let Some(display) = display else { return };
    let dir = temp_dir(name);
    let views = [
        Variant::new(Interpolation::Flat, Reflection::Phong),
        Variant::new(Interpolation::Gouraud, Reflection::Phong),
        Variant::new(Interpolation::Phong, Reflection::Phong),
        Variant::new(Interpolation::Phong, Reflection::CookTorrance),
    ];
    let compare = views.map(|v| v.to_string()).join(",");
    let args = ["--compare", &compare, "--frames", "3", "--size", "480x360", "--screenshot", "quad.png"];
    demo_as(&display, &dir, &args, mask);
    let quad = Rgba8Image::read_png(&dir.join("quad.png")).unwrap();
    for (i, variant) in views.iter().enumerate() {
        let (x, y) = (240 * (i as u32 % 2), 180 * (i as u32 / 2));
        let Some(expected) = headless(*variant, (240, 180)) else { return };
        let diff = max_diff(&quad.crop([x, y, 240, 180]), &expected);
        // A view drawn at an offset into the window interpolates from other subpixel positions than a render of
        // its own size: its floats differ in the last bits, and a value on a code boundary lands one code away.
        // The pulled flat path differs from the geometry stage by as much (its mean is summed in another order).
        assert!(diff <= 1, "view {i} ({variant}) differs from its headless render by {diff} levels");
    }
}

#[test]
fn a_resize_storm_through_zero_size_leaves_a_correct_frame() {
    resize_storm(display(), "resize");
}

#[test]
fn a_resize_storm_through_zero_size_leaves_a_correct_frame_on_wayland() {
    resize_storm(wayland(), "resize-wayland");
}

fn resize_storm(display: Option<Display>, name: &str) {
    let Some(display) = display else { return };
    let dir = temp_dir(name);
    // X applies a size asynchronously, so a request can merge with the next one: the test asks for at least
    // three rebuilds, and waits ten frames after the last request.
    let script = "frames 2\nresize 400 300\nframes 4\nresize 200 150\nresize 640 480\nframes 4\nresize 0 0\nframes 5\n\
                  resize 330 250\nframes 1\nresize 320 240\nframes 10\nscreenshot final.png\nquit\n";
    std::fs::write(dir.join("storm.txt"), script).unwrap();
    let out = demo(&display, &dir, &["--script", "storm.txt", "--size", "256x256"]);
    let stdout = String::from_utf8_lossy(&out.stdout);
    let numbers: Vec<u64> = stdout.split(|c: char| !c.is_ascii_digit()).filter_map(|w| w.parse().ok()).collect();
    let (frames, rebuilds, idle) = (numbers[0], numbers[1], numbers[2]);
    assert!(frames >= 20 && rebuilds >= 3 && idle >= 5, "{stdout}");
    let last = Rgba8Image::read_png(&dir.join("final.png")).unwrap();
    let Some(expected) = headless(Variant::default(), (320, 240)) else { return };
    assert!(max_diff(&last, &expected) <= 2, "the frame after the storm is wrong");
}

#[test]
fn keys_switch_through_all_variants() {
    keys_switch_through_all_variants_as(None);
}

#[test]
fn keys_switch_through_all_variants_without_geometry_shaders_on_vulkan_1_2() {
    // Flat by vertex pulling: within one code of the headless geometry stage's image.
    keys_switch_through_all_variants_as(Some(common::OTHER_DEVICES[0]));
}

fn keys_switch_through_all_variants_as(mask: Option<&str>) {
    let Some(display) = display() else { return };
    let dir = temp_dir(if mask.is_some() { "keys-masked" } else { "keys" });
    let mut script = String::from("frames 1\n");
    let mut expected = Vec::new();
    for &i in Interpolation::ALL {
        for &r in Reflection::ALL {
            script += &format!("screenshot {i}-{r}.png\nkey r\n");
            expected.push(Variant::new(i, r));
        }
        script += "key i\n";
    }
    script += "quit\n";
    std::fs::write(dir.join("keys.txt"), script).unwrap();
    let out = demo_as(
        &display,
        &dir,
        &["--script", "keys.txt", "--size", "160x120", "--interp", "flat", "--reflect", "lambert"],
        mask,
    );
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        stdout.contains(&format!("{} pipelines built up front, 0 on demand", Variant::all().count())),
        "switching compiled pipelines: {stdout}"
    );
    let shots: Vec<_> = expected
        .iter()
        .map(|v| Rgba8Image::read_png(&dir.join(format!("{}-{}.png", v.interpolation, v.reflection))).unwrap())
        .collect();
    for (i, a) in shots.iter().enumerate() {
        for b in &shots[i + 1..] {
            assert!(max_diff(a, b) > 2, "two variants gave the same frame");
        }
    }
    for (variant, shot) in expected.iter().zip(&shots) {
        let Some(headless) = headless(*variant, (160, 120)) else { return };
        assert!(max_diff(shot, &headless) <= 2, "{variant}: the window shows another variant");
    }
}

#[test]
fn keys_retessellate_change_materials_and_move_the_light_like_the_scene_would() {
    let Some(display) = display() else { return };
    let dir = temp_dir("edit");
    std::fs::write(dir.join("edit.txt"), "frames 1\nkey -\nkey ]\nkey Right\nframes 2\nscreenshot edited.png\nquit\n")
        .unwrap();
    demo(&display, &dir, &["--script", "edit.txt", "--size", "200x150", "--interp", "flat"]);
    let shot = Rgba8Image::read_png(&dir.join("edited.png")).unwrap();
    // The same edits made to the scene directly: tessellation halved, m_shi doubled, light 0 turned 0.2 rad.
    let mut scene = Scene::default_scene();
    for o in &mut scene.objects {
        let (shape, t) = o.shape.expect("the default scene is made of shapes");
        o.mesh = std::sync::Arc::new(shape.mesh(Some(t / 2)));
        o.material.shininess *= 2.0;
    }
    if let shadelab::model::scene::LightKind::Point { position } = &mut scene.lights[0].kind {
        *position = glam::Quat::from_rotation_y(0.2) * *position;
    }
    let Some(expected) = headless_of(scene, Variant::new(Interpolation::Flat, Reflection::BlinnPhong), (200, 150))
    else {
        return;
    };
    let Some(unedited) = headless(Variant::new(Interpolation::Flat, Reflection::BlinnPhong), (200, 150)) else {
        return;
    };
    assert!(max_diff(&shot, &unedited) > 2, "the keys changed nothing");
    assert!(max_diff(&shot, &expected) <= 2, "the edited frame differs from the edited scene's render");
}

#[test]
fn a_failed_start_with_a_resize_first_in_the_script_is_an_error_not_a_panic() {
    let Some(display) = display() else { return };
    let dir = temp_dir("failed-start");
    // No such device: the context fails when the window opens, before any frame; the script's resize follows.
    let stderr = failing_script_with(&display, &dir, "resize 320 240\nframes 1\n", &["--device", "no-such-gpu"]);
    assert!(stderr.contains("no-such-gpu"), "{stderr}");
}

#[test]
fn a_resize_past_the_devices_image_size_names_its_script_line() {
    let Some(display) = display() else { return };
    let dir = temp_dir("huge-resize");
    let stderr = failing_script(&display, &dir, "frames 1\nresize 30000 200\nframes 1\n");
    assert!(stderr.contains("s.txt:2: resize 30000 200") && stderr.contains("at most"), "{stderr}");
    assert!(!stderr.contains("vkCreateSwapchainKHR"), "{stderr}");
}

/// Writes `shape` at `tessellation` as the OBJ file `name` in `dir`.
fn write_obj(dir: &std::path::Path, name: &str, shape: shadelab::model::scene::Shape, tessellation: u32) {
    let text = shadelab::model::scene::obj_export::to_obj(&shape.mesh(Some(tessellation)), shape.name(), "test");
    std::fs::write(dir.join(name), text).unwrap();
}

#[test]
fn opening_a_model_shows_what_a_headless_render_of_the_model_shows() {
    let Some(display) = display() else { return };
    let dir = temp_dir("open");
    write_obj(&dir, "torus.obj", shadelab::model::scene::Shape::Torus, 24);
    std::fs::write(dir.join("open.txt"), "frames 1\nopen torus.obj\nframes 2\nscreenshot shot.png\nquit\n").unwrap();
    let out = demo(&display, &dir, &["--script", "open.txt", "--size", "320x240"]);
    assert!(String::from_utf8_lossy(&out.stdout).contains("opened torus.obj"));
    let shot = Rgba8Image::read_png(&dir.join("shot.png")).unwrap();
    let scene = Scene::open(dir.join("torus.obj").to_str().unwrap()).unwrap();
    let Some(expected) = headless_of(scene, Variant::default(), (320, 240)) else { return };
    assert!(max_diff(&shot, &expected) <= 2, "the opened model differs from its headless render");
}

#[test]
fn a_scene_saved_after_edits_renders_what_the_window_showed() {
    let Some(display) = display() else { return };
    let dir = temp_dir("save");
    // Shininess, roughness, the light and the camera change; the saved file must carry all of them.
    let script = "frames 1\nkey ]\nkey .\nkey Right\nkey Up\ndrag 40 -15\nframes 2\nsave edited.toml\nscreenshot shot.png\nquit\n";
    std::fs::write(dir.join("edit.txt"), script).unwrap();
    let out = demo(&display, &dir, &["--script", "edit.txt", "--size", "320x240"]);
    assert!(String::from_utf8_lossy(&out.stdout).contains("saved the scene as edited.toml"));
    let shot = Rgba8Image::read_png(&dir.join("shot.png")).unwrap();
    let scene = shadelab::model::scene::load_scene(&dir.join("edited.toml")).expect("the saved scene loads");
    let Some(expected) = headless_of(scene, Variant::default(), (320, 240)) else { return };
    let unedited = headless(Variant::default(), (320, 240)).expect("renders");
    assert!(max_diff(&shot, &unedited) > 20, "the edits changed nothing visible");
    assert!(max_diff(&shot, &expected) <= 2, "the saved scene renders differently from the window");
}

#[test]
fn set_commands_edit_the_scene_and_the_saved_file_reproduces_them() {
    let Some(display) = display() else { return };
    let dir = temp_dir("set");
    let script = "frames 1\nset object.sphere.material.shininess 128\nset object.sphere.material.diffuse 0.1 0.5 0.2\n\
                  set light.0.position 1 4 2\nset camera.fov 35\nset object.floor.reflect cook-torrance\n\
                  set lights.add point -3 2 1\nset lights.remove 1\nframes 2\n\
                  save edited.toml\nscreenshot shot.png\nquit\n";
    std::fs::write(dir.join("set.txt"), script).unwrap();
    demo(&display, &dir, &["--script", "set.txt", "--size", "320x240"]);
    let saved = std::fs::read_to_string(dir.join("edited.toml")).unwrap();
    let scene = shadelab::model::scene::parse_scene(&saved, &dir.join("edited.toml")).expect("the saved scene loads");
    assert_eq!(scene.objects[0].material.shininess, 128.0);
    assert_eq!(
        scene.lights[0].kind,
        shadelab::model::scene::LightKind::Point { position: glam::Vec3::new(1.0, 4.0, 2.0) }
    );
    assert_eq!(scene.camera.fov_y_degrees, 35.0);
    assert_eq!(scene.lights.len(), 2, "one light added, the directional one removed");
    assert_eq!(
        scene.lights[1].kind,
        shadelab::model::scene::LightKind::Point { position: glam::Vec3::new(-3.0, 2.0, 1.0) }
    );
    let shot = Rgba8Image::read_png(&dir.join("shot.png")).unwrap();
    let Some(expected) = headless_of(scene, Variant::default(), (320, 240)) else { return };
    assert!(max_diff(&shot, &expected) <= 2, "the window after `set` differs from the saved scene's render");
    // A setting that names nothing stops the script with an error naming it.
    let stderr = failing_script(&display, &dir, "set object.teapot.material.ior 1.5\n");
    assert!(stderr.contains("no object \"teapot\""), "{stderr}");
}

/// Runs a demo script that must fail; returns its stderr, after checking it failed cleanly and in time.
fn failing_script(display: &common::window::Display, dir: &std::path::Path, script: &str) -> String {
    failing_script_with(display, dir, script, &[])
}

/// [`failing_script`] with more demo arguments.
fn failing_script_with(
    display: &common::window::Display,
    dir: &std::path::Path,
    script: &str,
    args: &[&str],
) -> String {
    std::fs::write(dir.join("s.txt"), script).unwrap();
    let start = std::time::Instant::now();
    let out = display
        .apply(Command::new(env!("CARGO_BIN_EXE_shadelab")).args(["demo", "--labels", "off", "--size", "320x240"]))
        .args(["--script", "s.txt"])
        .args(args)
        .current_dir(dir)
        .output()
        .expect("the binary runs");
    let stderr = String::from_utf8_lossy(&out.stderr).into_owned();
    assert_eq!(out.status.code(), Some(1), "{script:?} did not fail: {stderr}");
    assert!(!stderr.contains("panicked") && start.elapsed().as_secs() < 60, "{script:?}: {stderr}");
    stderr
}

#[test]
fn script_steps_that_cannot_run_fail_at_once_naming_their_line() {
    let Some(display) = display() else { return };
    let dir = temp_dir("script-errors");
    // Minimised, nothing is drawn: `settle` and `screenshot` fail instead of waiting for ever or doing nothing.
    let e = failing_script(&display, &dir, "frames 1\nresize 0 0\nsettle\n");
    assert!(e.contains("s.txt:3: settle: the window is minimised"), "{e}");
    let e = failing_script(&display, &dir, "frames 1\nresize 0 0\nframes 2\nscreenshot shot.png\nquit\n");
    assert!(e.contains("s.txt:4: screenshot shot.png: the window is minimised"), "{e}");
    // A screenshot into a folder that does not exist: an error, no folder made.
    let e = failing_script(&display, &dir, "frames 1\nscreenshot missing/shot.png\nquit\n");
    assert!(e.contains("s.txt:2: screenshot: output folder missing does not exist"), "{e}");
    assert!(!dir.join("missing").exists());
    // A pan to infinity leaves the camera where it was and fails; nothing is saved.
    let e = failing_script(&display, &dir, "frames 1\npan 1e38 1e38\nsave far.toml\nquit\n");
    assert!(e.contains("s.txt:2: the camera stays where it is"), "{e}");
    assert!(!dir.join("far.toml").exists());
    // A `set` that fails names its line as a parse error does.
    let e = failing_script(&display, &dir, "frames 1\nset object.teapot.interp flat\nquit\n");
    assert!(e.contains("s.txt:2: set object.teapot.interp: `object.teapot.interp`: no object \"teapot\""), "{e}");
}

#[test]
fn back_from_minimised_at_the_same_size_the_window_draws_again_and_tessellation_keys_stay_live() {
    let Some(display) = display() else { return };
    let dir = temp_dir("unminimise");
    let script = "frames 1\nresize 0 0\nframes 2\nresize 320 240\nframes 2\nscreenshot back.png\nquit\n";
    std::fs::write(dir.join("back.txt"), script).unwrap();
    demo(&display, &dir, &["--script", "back.txt", "--size", "320x240"]);
    let back = Rgba8Image::read_png(&dir.join("back.png")).unwrap();
    let Some(expected) = headless(Variant::default(), (320, 240)) else { return };
    assert_eq!(max_diff(&back, &expected), 0, "the frame after coming back is the headless render");
    // Twelve presses of `+` double the tessellation past what the window rebuilds live: it stops at the live
    // budget with a message, in seconds, not tens of seconds and gigabytes.
    let script = format!("{}frames 1\nquit\n", "key +\n".repeat(12));
    std::fs::write(dir.join("plus.txt"), script).unwrap();
    let start = std::time::Instant::now();
    let out = demo(&display, &dir, &["--script", "plus.txt", "--size", "160x120"]);
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(stdout.contains("while the window redraws live"), "{stdout}");
    eprintln!("twelve `+` presses took {:.1} s", start.elapsed().as_secs_f64());
}

#[test]
fn on_a_unorm_swapchain_the_window_shows_the_headless_codes_too() {
    // A surface without sRGB formats gets a UNORM swapchain: the pass writes each code / 255 (one sample) or the
    // encode pass does (MSAA). SHADELAB_SWAPCHAIN=unorm takes that path where the surface offers both.
    let Some(display) = display() else { return };
    let dir = temp_dir("unorm");
    for msaa in [1u32, 4] {
        let shot = format!("unorm-{msaa}.png");
        let out = display
            .apply(Command::new(env!("CARGO_BIN_EXE_shadelab")).args(["demo", "--labels", "off", "--frames", "3"]))
            .args(["--size", "320x240", "--msaa", &msaa.to_string(), "--screenshot", &shot])
            .current_dir(&dir)
            .env("SHADELAB_SWAPCHAIN", "unorm")
            .env("RUST_LOG", "shadelab=info")
            .output()
            .expect("the binary runs");
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert!(out.status.success(), "{stderr}");
        assert!(stderr.contains("8A8_UNORM"), "the swapchain is UNORM: {stderr}");
        let window = Rgba8Image::read_png(&dir.join(&shot)).unwrap();
        let Some(expected) = headless_msaa(msaa, (320, 240)) else { return };
        assert_eq!(max_diff(&window, &expected), 0, "{msaa}x: the UNORM window differs from the headless PNG");
    }
}

#[test]
fn an_opened_model_is_framed_whole_in_each_of_three_narrow_views() {
    let Some(display) = display() else { return };
    let dir = temp_dir("narrow-views");
    write_obj(&dir, "ball.obj", shadelab::model::scene::Shape::Sphere, 32);
    // Three views side by side in a 480 × 240 window: each 160 × 240, taller than wide.
    let compare = "phong/blinn-phong,gouraud/phong,flat/lambert";
    demo(
        &display,
        &dir,
        &["--scene", "ball.obj", "--compare", compare, "--frames", "3", "--size", "480x240"]
            .into_iter()
            .chain(["--screenshot", "three.png"])
            .collect::<Vec<_>>(),
    );
    let shot = Rgba8Image::read_png(&dir.join("three.png")).unwrap();
    let pixel = |x: u32, y: u32| &shot.pixels[(4 * (y * shot.width + x)) as usize..][..4];
    for view in 0..3 {
        let (x0, x1) = (view * 160, view * 160 + 159);
        let background = pixel(x0, 0).to_vec();
        let edge = (x0..=x1).flat_map(|x| [(x, 0), (x, 239)]).chain((0..240).flat_map(|y| [(x0, y), (x1, y)]));
        let touching: Vec<(u32, u32)> = edge.filter(|&(x, y)| pixel(x, y) != background.as_slice()).collect();
        assert!(touching.is_empty(), "view {view}: the model reaches the view's edge at {:?}", &touching[..1]);
        let centre = pixel(x0 + 80, 120);
        assert_ne!(centre, background.as_slice(), "view {view} shows the model");
    }
}

#[test]
fn without_any_display_the_demo_says_which_variables_to_set() {
    let dir = temp_dir("no-display");
    let out = Command::new(env!("CARGO_BIN_EXE_shadelab"))
        .args(["demo", "--frames", "1"])
        .current_dir(&dir)
        .env_remove("DISPLAY")
        .env_remove("WAYLAND_DISPLAY")
        .env_remove("WAYLAND_SOCKET")
        .output()
        .expect("the binary runs");
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{stderr}");
    assert!(stderr.contains("DISPLAY (X11) or WAYLAND_DISPLAY (Wayland)") && !stderr.contains("panicked"), "{stderr}");
}

#[test]
fn an_empty_script_ends_the_demo_at_once_and_a_path_keeps_its_hash() {
    let Some(display) = display() else { return };
    let dir = temp_dir("script-empty");
    for (script, shot) in
        [("", None), ("# nothing but a comment\n\n", None), ("frames 1\nscreenshot x#y.png\n", Some("x#y.png"))]
    {
        std::fs::write(dir.join("s.txt"), script).unwrap();
        let start = std::time::Instant::now();
        let mut child = display
            .apply(Command::new(env!("CARGO_BIN_EXE_shadelab")).args(["demo", "--labels", "off", "--size", "160x120"]))
            .args(["--script", "s.txt"])
            .current_dir(&dir)
            .stdout(std::process::Stdio::null())
            .stderr(std::process::Stdio::piped())
            .spawn()
            .expect("the binary runs");
        let status = loop {
            if let Some(status) = child.try_wait().unwrap() {
                break status;
            }
            if start.elapsed().as_secs() > 60 {
                let _ = child.kill();
                panic!("{script:?}: the demo did not exit when its script ended");
            }
            std::thread::sleep(std::time::Duration::from_millis(100));
        };
        assert!(status.success(), "{script:?}: {status}");
        if let Some(name) = shot {
            assert!(dir.join(name).is_file(), "{script:?}: no {name}");
        }
    }
}
