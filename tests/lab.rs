//! The demo as a lab, under X: the panel takes its side of the window and the views tile the rest, labels draw
//! only inside their boxes, an error
//! view shows the FLIP map of another view against the exact reference, a click selects the object under it,
//! and after edits made by name (what the panel makes) the window with the panel hidden equals a headless render
//! of the saved scene, which saves back to the same file; a UI that stays the same is not drawn again, and the
//! window shows it unchanged. Zero validation messages throughout (checked by `demo`).

use crate::common;

use common::window::{Display, demo, demo_as, display, headless_of, max_diff, temp_dir};
use shadelab::gpu::capture::{HeadlessRenderer, RenderRequest};
use shadelab::model::image::{FloatImage, Rgba8Image};
use shadelab::model::scene::Scene;
use shadelab::model::shading::{Interpolation, Output, Reflection, Terms, Variant};
use shadelab::studies::truth::{ColourModel, Difference, ReferenceRenderer, ReferenceRequest};

/// Parses `x,y WxH` boxes after `prefix` in the demo's exit summary.
fn boxes(stdout: &str, prefix: &str) -> Vec<[u32; 4]> {
    let line =
        stdout.lines().find_map(|l| l.strip_prefix(prefix)).unwrap_or_else(|| panic!("no {prefix:?} in {stdout}"));
    line.split("; ")
        .map(|b| {
            let (xy, wh) = b.trim().split_once(' ').expect("x,y WxH");
            let (x, y) = xy.split_once(',').expect("x,y");
            let (w, h) = wh.split_once('x').expect("WxH");
            [x, y, w, h].map(|v| v.parse().expect("a number"))
        })
        .collect()
}

fn inside(b: &[u32; 4], x: u32, y: u32) -> bool {
    x >= b[0] && x < b[0] + b[2] && y >= b[1] && y < b[1] + b[3]
}

/// Runs a script in `dir` and returns the demo's standard output.
fn run(display: &Display, dir: &std::path::Path, script: &str, args: &[&str]) -> String {
    std::fs::write(dir.join("script.txt"), script).unwrap();
    let mut all = vec!["--script", "script.txt"];
    all.extend_from_slice(args);
    String::from_utf8_lossy(&demo(display, dir, &all).stdout).into_owned()
}

#[test]
fn the_panel_takes_its_side_of_the_window_and_the_views_tile_the_rest() {
    let Some(display) = display() else { return };
    let dir = temp_dir("panel");
    let script = "frames 2\nscreenshot hidden.png\nkey F1\nframes 3\nscreenshot shown.png\nkey F1\nframes 3\n\
                  screenshot hidden-again.png\nquit\n";
    let stdout = run(&display, &dir, script, &["--size", "800x500"]);
    let [panel] = boxes(&stdout, "lab panel at ")[..] else { panic!("one panel: {stdout}") };
    assert!(panel[0] > 300 && panel[0] + panel[2] >= 799, "the panel sits on the right: {panel:?}");
    assert!(stdout.contains("UI overlay: "), "the UI's own GPU cost is reported apart: {stdout}");
    let read = |name: &str| Rgba8Image::read_png(&dir.join(name)).unwrap();
    let (hidden, shown, again) = (read("hidden.png"), read("shown.png"), read("hidden-again.png"));
    let Some(whole) = common::window::headless(Variant::default(), (800, 500)) else { return };
    assert_eq!(max_diff(&hidden, &whole), 0, "without the panel the view fills the window");
    assert_eq!(max_diff(&again, &whole), 0, "with the panel closed again the view fills the window again");
    // With it, the view is drawn whole in the space beside it: what a render of that size shows.
    let Some(beside) = common::window::headless(Variant::default(), (panel[0], 500)) else { return };
    assert_eq!(max_diff(&shown.crop([0, 0, panel[0], 500]), &beside), 0, "the view beside the panel");
    let changed = (panel[1]..panel[1] + panel[3])
        .flat_map(|y| (panel[0]..panel[0] + panel[2]).map(move |x| (x, y)))
        .filter(|&(x, y)| hidden.get(x, y) != shown.get(x, y))
        .count();
    assert!(changed * 2 > (panel[2] * panel[3]) as usize, "the panel changed only {changed} of its pixels");
}

#[test]
fn a_panel_that_stays_the_same_is_drawn_once_and_shown_from_its_image_after() {
    // Without timestamps no GPU time moves in the panel or the labels: once the error is measured the UI stays
    // the same, so it is not drawn again, and what the window shows stays what it showed when it was drawn.
    let Some(display) = display() else { return };
    let dir = temp_dir("panel-cached");
    let script = "key F1\nsettle\nframes 3\nscreenshot drawn.png\nframes 25\nscreenshot kept.png\nquit\n";
    std::fs::write(dir.join("script.txt"), script).unwrap();
    let out =
        demo_as(&display, &dir, &["--script", "script.txt", "--size", "800x500", "--labels", "on"], Some("timestamps"));
    let stdout = String::from_utf8_lossy(&out.stdout);
    let line = stdout.lines().find(|l| l.starts_with("UI drawn anew on")).unwrap_or_else(|| panic!("{stdout}"));
    let numbers: Vec<u64> = line.split(|c: char| !c.is_ascii_digit()).filter_map(|w| w.parse().ok()).collect();
    let [redraws, shown, _in_part] = numbers[..] else { panic!("{line}") };
    assert!(shown >= 28 && redraws * 4 < shown, "a still UI was drawn anew on {redraws} of {shown} frames: {line}");
    let drawn = Rgba8Image::read_png(&dir.join("drawn.png")).unwrap();
    let kept = Rgba8Image::read_png(&dir.join("kept.png")).unwrap();
    assert!(drawn.pixels == kept.pixels, "the UI shown from its image differs from the UI as drawn");
    let [panel] = boxes(&stdout, "lab panel at ")[..] else { panic!("one panel: {stdout}") };
    let dark = (panel[1]..panel[1] + panel[3]).filter(|&y| kept.get(panel[0] + panel[2] / 2, y)[0] < 60).count();
    assert!(dark * 2 > panel[3] as usize, "the panel's dark background shows in the window");
}

#[test]
fn in_narrow_views_labels_wrap_and_stay_whole_inside_their_views() {
    let Some(display) = display() else { return };
    let dir = temp_dir("narrow-labels");
    let compare = "flat/cook-torrance,gouraud/cook-torrance,phong/cook-torrance";
    let stdout =
        run(&display, &dir, "frames 4\nquit\n", &["--size", "420x300", "--compare", compare, "--labels", "on"]);
    let labels = boxes(&stdout, "view labels at ");
    assert_eq!(labels.len(), 3, "{stdout}");
    for (i, b) in labels.iter().enumerate() {
        let view = [140 * i as u32, 0, 140, 300];
        assert!(
            b[0] >= view[0] && b[0] + b[2] <= view[0] + view[2] + 1 && b[1] + b[3] <= view[3],
            "label {i} at {b:?} is cut off by its view {view:?}: {stdout}"
        );
        assert!(b[3] > 60, "label {i} wrapped onto more lines in a narrow view: {b:?}");
    }
}

#[test]
fn labels_change_no_pixel_outside_their_boxes() {
    let Some(display) = display() else { return };
    let dir = temp_dir("labels");
    let script = "frames 2\nscreenshot bare.png\nkey l\nframes 3\nscreenshot labelled.png\nquit\n";
    let stdout = run(&display, &dir, script, &["--size", "640x240", "--compare", "flat/phong,phong/cook-torrance"]);
    let labels = boxes(&stdout, "view labels at ");
    assert_eq!(labels.len(), 2, "a label in each view: {stdout}");
    assert!(labels[0][0] < 320 && labels[1][0] >= 320, "each label in its own view: {labels:?}");
    let bare = Rgba8Image::read_png(&dir.join("bare.png")).unwrap();
    let labelled = Rgba8Image::read_png(&dir.join("labelled.png")).unwrap();
    let mut changed = [0usize; 2];
    for y in 0..bare.height {
        for x in 0..bare.width {
            let same = bare.get(x, y) == labelled.get(x, y);
            match labels.iter().position(|b| inside(b, x, y)) {
                Some(i) => changed[i] += usize::from(!same),
                None => assert!(same, "pixel ({x}, {y}) outside the labels {labels:?} changed"),
            }
        }
    }
    assert!(changed.iter().all(|&n| n > 100), "the labels drew too little: {changed:?}");
}

#[test]
fn an_error_view_shows_the_flip_map_of_another_view_against_the_exact_reference() {
    let Some(display) = display() else { return };
    let dir = temp_dir("error-view");
    let script = "set views 2\nset view.0.interp gouraud\nset view.1.shows error 0\nsettle\nframes 2\nscreenshot shot.png\nquit\n";
    let stdout = run(&display, &dir, script, &["--size", "640x240"]);
    assert!(stdout.contains("error measurements against the exact reference"), "{stdout}");
    // The map is the lab's own texture, copied in a frame's commands: egui's uploads (which wait) carry none.
    let maps: u32 = (stdout.split(" error maps uploaded in frames").next())
        .and_then(|before| before.rsplit(' ').next()?.parse().ok())
        .unwrap_or_else(|| panic!("no count of error maps uploaded: {stdout}"));
    assert!(maps >= 1, "{stdout}");
    let shot = Rgba8Image::read_png(&dir.join("shot.png")).unwrap();
    let (view, map) = (shot.crop([0, 0, 320, 240]), shot.crop([320, 0, 320, 240]));
    let request = ReferenceRequest {
        reflection: Variant::default().reflection,
        terms: Terms::ALL,
        width: 320,
        height: 240,
        samples_per_side: 1,
        colour: ColourModel::Rgb,
    };
    let reference = ReferenceRenderer::new(&Scene::default_scene()).render(&request).image;
    let rendered = FloatImage::from_srgb8(&view);
    let expected = Difference::new(&reference, &rendered).unwrap().flip_map_png();
    let near = expected
        .pixels
        .chunks(4)
        .zip(map.pixels.chunks(4))
        .filter(|(a, b)| a.iter().zip(b.iter()).take(3).all(|(x, y)| x.abs_diff(*y) <= 2));
    let share = near.count() as f64 / (320.0 * 240.0);
    assert!(share > 0.99, "only {:.1} % of the error view matches the FLIP map of view 0", 100.0 * share);
    let lit = map.pixels.chunks(4).filter(|p| p[0] > 60).count();
    assert!(lit > 50, "Gouraud's lost highlight shows in the map ({lit} bright pixels)");
}

#[test]
fn a_click_selects_the_object_its_pixel_shows() {
    let Some(display) = display() else { return };
    let dir = temp_dir("pick");
    // A coarse sphere: its polygons cover less than the exact sphere, and a click picks what the pixel shows.
    let mut scene = Scene::default_scene();
    scene.objects[0].retessellate(6);
    let Some(ids) = aov_objects(&scene, 320, 240) else { return };
    let exact = ReferenceRenderer::new(&scene).object_map(320, 240);
    let pixel = |want: &dyn Fn(usize) -> bool| {
        let i = (0..ids.len()).find(|&i| want(i)).expect("such a pixel");
        (i as u32 % 320, i as u32 / 320)
    };
    let sphere = pixel(&|i| ids[i] == Some(0) && (i % 320) > 20);
    let floor = pixel(&|i| ids[i] == Some(1));
    let background = pixel(&|i| ids[i].is_none());
    // Inside the exact sphere, outside its polygons: the floor or the background shows there.
    let gap = pixel(&|i| exact.object(i) == Some(0) && ids[i] != Some(0));
    let script = format!(
        "set object.sphere.tessellation 6\nframes 1\nclick {} {}\nclick {} {}\nclick {} {}\nclick {} {}\nframes 1\nquit\n",
        sphere.0, sphere.1, floor.0, floor.1, background.0, background.1, gap.0, gap.1
    );
    let stdout = run(&display, &dir, &script, &["--size", "320x240"]);
    let picks: Vec<&str> = stdout.lines().filter(|l| l.starts_with("selected object")).collect();
    let gap_pick = match ids[(gap.1 * 320 + gap.0) as usize] {
        Some(1) => vec!["selected object 1 (floor)"],
        _ => vec![],
    };
    let mut expected = vec!["selected object 0 (sphere)", "selected object 1 (floor)"];
    expected.extend(gap_pick);
    assert_eq!(picks, expected, "{stdout}");
}

/// Which object each pixel of a headless render shows (the position AOV's alpha), `None` without a device.
fn aov_objects(scene: &Scene, width: u32, height: u32) -> Option<Vec<Option<usize>>> {
    let mut ids = None;
    common::with_gpu(|ctx| {
        let mut r = HeadlessRenderer::new(ctx, scene.clone()).unwrap();
        let request =
            RenderRequest { output: Output::Position, ..RenderRequest::new(Variant::default(), width, height) };
        let image = r.render_float(&request).unwrap();
        ids = Some(image.pixels.iter().map(|p| common::object_at(p[3])).collect());
    });
    ids
}

#[test]
fn after_edits_by_name_the_window_equals_the_saved_scene_which_saves_back_the_same() {
    let Some(display) = display() else { return };
    let dir = temp_dir("round-trip");
    let script = "key F1\nframes 1\nset object.sphere.material.shininess 128\nset object.sphere.material.specular 0.9 0.8 0.3\n\
                  set light.0.kind directional\nset ambient 0.2 0.1 0.1\nset object.0.tessellation 24\n\
                  set view.0.reflect cook-torrance\nset object.floor.material.roughness 0.6\nkey F1\nframes 2\n\
                  save edited.toml\nscreenshot shot.png\nquit\n";
    run(&display, &dir, script, &["--size", "320x240"]);
    let scene = shadelab::model::scene::load_scene(&dir.join("edited.toml")).expect("the saved scene loads");
    assert_eq!(scene.objects[0].shape.map(|s| s.1), Some(24));
    assert!(matches!(scene.lights[0].kind, shadelab::model::scene::LightKind::Directional { .. }));
    let shot = Rgba8Image::read_png(&dir.join("shot.png")).unwrap();
    let variant = Variant::new(Interpolation::Phong, Reflection::CookTorrance);
    let Some(expected) = headless_of(scene, variant, (320, 240)) else { return };
    assert!(max_diff(&shot, &expected) <= 2, "the window with the panel hidden differs from the saved scene");
    // Open the saved file and save it again: the same text.
    run(&display, &dir, "frames 1\nsave again.toml\nquit\n", &["--scene", "edited.toml", "--size", "320x240"]);
    let (first, again) = (
        std::fs::read_to_string(dir.join("edited.toml")).unwrap(),
        std::fs::read_to_string(dir.join("again.toml")).unwrap(),
    );
    assert_eq!(first, again, "a saved scene does not save back as itself");
}
