//! `--up`, `--view` and `--orbit`: a Z-up model is seen standing, each side shows the part of the model on that
//! side, and the flags are refused where there is no model to turn (offered only by the commands that take a
//! scene). Each view is passed to the open, not set for the process as the command line does, since other tests
//! run beside these.

use crate::common;

use common::{object_at, with_gpu};
use glam::Vec3;
use shadelab::gpu::capture::{HeadlessRenderer, RenderRequest};
use shadelab::model::scene::framing::open_model_as;
use shadelab::model::scene::{Axis, ModelView, Scene, Shape, Side, obj_export};
use shadelab::model::shading::{Output, Variant};

/// Columns and rows of the image the model covers, and the mean position of each object's pixels (x, y from the
/// top): object 0 the pillar, 1 the knob.
fn footprint(ctx: &std::sync::Arc<shadelab::gpu::vk::Context>, scene: Scene) -> (usize, usize, [(f64, f64); 2]) {
    let (w, h) = (120u32, 120u32);
    let mut r = HeadlessRenderer::new(ctx, scene).unwrap();
    let image = r
        .render_float(&RenderRequest { output: Output::Position, ..RenderRequest::new(Variant::default(), w, h) })
        .unwrap();
    let at = |x: u32, y: u32| object_at(image.get(x, y)[3]);
    let cols = (0..w).filter(|&x| (0..h).any(|y| at(x, y).is_some())).count();
    let rows = (0..h).filter(|&y| (0..w).any(|x| at(x, y).is_some())).count();
    let mean = |object: usize| {
        let pixels: Vec<(u32, u32)> =
            (0..w * h).map(|i| (i % w, i / w)).filter(|&(x, y)| at(x, y) == Some(object)).collect();
        assert!(!pixels.is_empty(), "object {object} is seen");
        let n = pixels.len() as f64;
        pixels.iter().fold((0.0, 0.0), |(a, b), &(x, y)| (a + f64::from(x) / n, b + f64::from(y) / n))
    };
    (cols, rows, [mean(0), mean(1)])
}

#[test]
fn a_z_up_model_stands_and_each_side_shows_what_is_on_it() {
    let dir = std::env::temp_dir().join(format!("shadelab-model-view-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    // A pillar standing along +Z, with a knob on its front (−Y, a Z-up model's front) near the top.
    let mut pillar = Shape::Cube.mesh(None);
    for v in &mut pillar.vertices {
        v.position = (Vec3::from(v.position) * Vec3::new(0.2, 0.2, 1.0)).into();
    }
    let mut knob = Shape::Cube.mesh(None);
    for v in &mut knob.vertices {
        v.position = (Vec3::from(v.position) * 0.15 + Vec3::new(0.0, -0.3, 0.7)).into();
    }
    // Two objects in one file: the knob's faces index past the pillar's vertices.
    let offset = pillar.vertices.len() as u32;
    let knob_text: String = obj_export::to_obj(&knob, "knob", "test")
        .lines()
        .map(|l| match l.strip_prefix("f ") {
            Some(corners) => {
                let shift = |c: &str| -> String {
                    let indices: Vec<String> =
                        c.split('/').map(|i| (i.parse::<u32>().unwrap() + offset).to_string()).collect();
                    indices.join("/")
                };
                let corners: Vec<String> = corners.split(' ').map(shift).collect();
                format!("f {}\n", corners.join(" "))
            }
            None => format!("{l}\n"),
        })
        .collect();
    let path = dir.join("pillar.obj");
    std::fs::write(&path, obj_export::to_obj(&pillar, "pillar", "test") + &knob_text).unwrap();
    let open = |view: ModelView| open_model_as(&path, &view).unwrap();
    with_gpu(|ctx| {
        // Seen as Y-up, the pillar lies along the line of sight; as Z-up it stands: taller than wide.
        let (cols, rows, _) =
            footprint(ctx, open(ModelView { up: Axis::Z, side: Some(Side::Front), ..Default::default() }));
        assert!(rows > 2 * cols, "standing: {cols}x{rows} pixels");
        let (cols, rows, _) =
            footprint(ctx, open(ModelView { up: Axis::Z, side: Some(Side::Left), ..Default::default() }));
        assert!(rows > cols, "from the left, the knob sticks out sideways: {cols}x{rows}");
        // From the left (−X) a Z-up model's front (−Y) is on the screen's right, from the right on its left
        // (as in Blender's side views); from the top it is at the bottom; from the front the knob is high.
        let knob_minus_pillar = |side, orbit| {
            let [pillar, knob] = footprint(ctx, open(ModelView { up: Axis::Z, side, orbit, camera: None })).2;
            (knob.0 - pillar.0, knob.1 - pillar.1)
        };
        let left = knob_minus_pillar(Some(Side::Left), None);
        let right = knob_minus_pillar(Some(Side::Right), None);
        assert!(left.0 > 5.0 && right.0 < -5.0, "the knob's side: left view {left:?}, right view {right:?}");
        let top = knob_minus_pillar(Some(Side::Top), None);
        assert!(top.1 > 5.0, "from the top the front is below: {top:?}");
        let front = knob_minus_pillar(Some(Side::Front), None);
        assert!(front.1 < -5.0 && front.0.abs() < 1.0, "from the front the knob is high and centred: {front:?}");
        // An orbit of 90° from the front is the right side.
        let orbit = knob_minus_pillar(None, Some((90.0, 0.0)));
        assert!((orbit.0 - right.0).abs() < 0.5, "front + 90° = right: {orbit:?} vs {right:?}");
    });
    // The scene made for it says how it was seen, and the flags need a model.
    let run = |args: &[&str]| {
        std::process::Command::new(env!("CARGO_BIN_EXE_shadelab")).args(args).current_dir(&dir).output().unwrap()
    };
    let o = run(&["render", "--scene", "pillar.obj", "--up", "z", "--view", "back", "--size", "32x32", "-v"]);
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert!(stderr.contains("--up z --view back") && stderr.contains("up = [0.0, 0.0, 1.0]"), "{stderr}");
    assert!(stderr.contains("up +z"), "the summary names the up axis: {stderr}");
    let o = run(&["render", "--up", "-z", "--size", "32x32"]);
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(1), "{stderr}");
    assert!(stderr.contains("--up, --view and --orbit turn a model"), "{stderr}");
    let o = run(&["render", "--scene", "pillar.obj", "--orbit", "0,95"]);
    assert!(String::from_utf8_lossy(&o.stderr).contains("elevation -90 to 90"), "{o:?}");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn the_model_options_are_offered_by_the_commands_that_take_a_scene_and_refused_by_the_others() {
    let help = |args: &[&str]| {
        let o = std::process::Command::new(env!("CARGO_BIN_EXE_shadelab")).args(args).output().unwrap();
        assert!(o.status.success(), "{args:?}: {o:?}");
        String::from_utf8_lossy(&o.stdout).into_owned()
    };
    let options = ["--save-scene", "--up", "--view", "--orbit"];
    for command in ["render", "demo", "bench", "reference", "compare", "chart", "auto", "error-model"] {
        let text = help(&[command, "--help"]);
        assert!(text.contains("--scene"), "{command} takes a scene: {text}");
        assert!(options.iter().all(|o| text.contains(o)), "{command} --help offers the model's options: {text}");
    }
    assert!(options.iter().all(|o| help(&["--help"]).contains(o)), "so does shadelab's own (it renders)");
    for command in ["stability", "gallery", "devices", "export-mesh"] {
        let text = help(&[command, "--help"]);
        assert!(options.iter().all(|o| !text.contains(o)), "{command} has no scene to view: {text}");
    }
    let o = std::process::Command::new(env!("CARGO_BIN_EXE_shadelab")).args(["stability", "--up", "z"]).output();
    let o = o.unwrap();
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert!(!o.status.success() && stderr.contains("'--up'"), "refused, naming the option: {stderr}");
}
