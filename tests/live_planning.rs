//! Live planning under X (`demo --auto`): the default scene, the bunny and five objects at five distances zoomed
//! out and back in, and a scene of 27 tables whose repeated parts share their models; at every settle each
//! object's measured FLIP mean and 99th percentile over its own pixels are printed beside the prediction and are
//! within the bound (or marked OVER, which an object of 200 pixels or more may be only with its model corrected
//! from that measurement); on the default scene the frames under planning take less GPU time than the all-finest
//! baseline timed in the same frames, and saving writes the declared scene while `save-plan` writes the plan; while
//! models are fitted the window redraws its still views only a few times a second. Zero validation messages
//! (checked by `demo`).

use crate::common;

use common::window::{demo, display, temp_dir};

/// One object's verification at a `settle`, from the demo's output.
#[derive(Debug)]
struct Checked {
    object: String,
    tessellation: Option<u32>,
    mean: f64,
    tail: f64,
    pixels: usize,
    over: bool,
    /// Its model was corrected from this measurement.
    corrected: bool,
}

/// Per `settle`, each object's verification: "plan: sphere gouraud/blinn-phong 64 at 290 px: predicted 0.0040 /
/// 0.120, measured 0.0045 / 0.130 over its 1234 px (mean / p99): within 0.0200 / 0.200".
fn settled(stdout: &str) -> Vec<Vec<Checked>> {
    let mut out: Vec<Vec<Checked>> = Vec::new();
    for line in stdout.lines() {
        if line.starts_with("plan: view 0 FLIP ") {
            out.push(Vec::new());
        } else if let Some(rest) = line.strip_prefix("plan: ")
            && let Some((head, numbers)) = rest.split_once(": predicted ")
            && let Some(last) = out.last_mut()
        {
            let (choice, _size) = head.split_once(" at ").unwrap();
            let words: Vec<&str> = choice.split_whitespace().collect();
            let variant = words.iter().position(|w| w.contains('/')).unwrap();
            let object = words[..variant].join(" ");
            let tessellation = words.get(variant + 1).and_then(|t| t.parse().ok());
            let measured = numbers.split("measured ").nth(1).unwrap();
            let mut it = measured.split_whitespace();
            let mean = it.next().unwrap().parse().unwrap();
            it.next(); // "/"
            let tail = it.next().unwrap().parse().unwrap();
            let pixels = measured.split("over its ").nth(1).unwrap().split(' ').next().unwrap().parse().unwrap();
            let over = measured.contains("): OVER");
            last.push(Checked { object, tessellation, mean, tail, pixels, over, corrected: false });
        } else if let Some(rest) = line.strip_prefix("plan: ")
            && let Some((object, _)) = rest.split_once("'s model corrected by ")
            && let Some(c) = out.last_mut().and_then(|step| step.iter_mut().rev().find(|c| c.object == object))
        {
            c.corrected = true;
        }
    }
    out
}

/// Runs the demo on `scene` under live planning at 0.02 with `script` (in a fresh folder, models fitted small);
/// returns the folder, the output and the settles' verifications. Each object over its own pixels is within the
/// bound (FLIP mean <= 0.02, p99 <= 0.2) or marked OVER; an object of 200 pixels or more is within, or OVER with
/// its model corrected from that measurement (replanned from the next frame).
fn zoom(name: &str, scene: &str, script: &str) -> Option<(std::path::PathBuf, String, Vec<Vec<Checked>>)> {
    let display = display()?;
    let dir = temp_dir(name);
    std::fs::write(dir.join("script.txt"), script).unwrap();
    let models = dir.join("models");
    let args = ["--scene", scene, "--script", "script.txt", "--size", "640x480", "--auto", "0.02", "--quick-fit"];
    let mut all = args.to_vec();
    all.extend(["--model-cache", models.to_str().unwrap()]);
    let out = demo(&display, &dir, &all);
    let stdout = String::from_utf8_lossy(&out.stdout).into_owned();
    let steps = settled(&stdout);
    for c in steps.iter().flatten() {
        let within = c.mean <= 0.02 && c.tail <= 0.2;
        assert_eq!(c.over, !within, "an object over its bound is marked, one within is not: {c:?}\n{stdout}");
        assert!(
            c.pixels < 200 || within || c.corrected,
            "an object of 200 pixels or more is within its bound or its model corrected: {c:?}\n{stdout}"
        );
    }
    assert!(std::fs::read_dir(&models).unwrap().count() >= 1, "the models are cached");
    Some((dir, stdout, steps))
}

#[test]
fn zooming_out_and_back_in_the_default_scene_stays_within_each_objects_bound_and_saves_time() {
    // Enough frames for the baseline (timed once in 30) to be measured in 20 of them. Zoomed out, the scene is
    // saved (the user's) and the plan too.
    let script = "frames 40\nsettle\nzoom -16\nframes 40\nsettle\nsave declared.toml\nsave-plan plan.toml\nzoom 16\n\
                  frames 600\nsettle\nquit\n";
    let Some((dir, stdout, steps)) = zoom("live-planning", "default", script) else { return };
    assert_eq!(steps.len(), 3, "three settles verified: {stdout}");
    let sphere = |step: &Vec<Checked>| {
        step.iter().find(|c| c.object == "sphere").and_then(|c| c.tessellation).unwrap_or_else(|| panic!("{stdout}"))
    };
    // Within its own bound the sphere needs about as many segments small as large (its outline's toggled pixels
    // are a larger share of a small object): what changes with size is each step's own choice, verified above.
    let far = sphere(&steps[1]);
    let ratio: f64 = stdout
        .lines()
        .find_map(|l| l.split("planned / all-finest = ").nth(1))
        .and_then(|r| r.trim_end_matches(')').parse().ok())
        .unwrap_or_else(|| panic!("the baseline is timed in enough frames: {stdout}"));
    assert!(ratio < 1.0, "planning saves GPU time against the all-finest choice: {stdout}");
    // Saving writes the declared scene, never the plan; the plan is saved by its own name, as drawn.
    let sphere_of = |file: &str| -> toml::Table {
        let text = std::fs::read_to_string(dir.join(file)).unwrap_or_else(|e| panic!("{file}: {e}\n{stdout}"));
        let doc: toml::Table = text.parse().unwrap();
        let objects = doc["object"].as_array().unwrap();
        objects.iter().find(|o| o["name"].as_str() == Some("sphere")).unwrap().as_table().unwrap().clone()
    };
    let declared = sphere_of("declared.toml");
    assert_eq!(declared["tessellation"].as_integer(), Some(48), "the default scene's own: {declared:?}");
    assert!(!declared.contains_key("interp") && !declared.contains_key("reflect"), "{declared:?}");
    let plan = sphere_of("plan.toml");
    assert_eq!(plan["tessellation"].as_integer(), Some(i64::from(far)), "the plan as drawn zoomed out: {plan:?}");
    assert!(plan.contains_key("interp") && plan.contains_key("reflect"), "{plan:?}");
    assert!(std::fs::read_dir(dir.join("models")).unwrap().count() >= 2, "one model per object is cached");
}

#[test]
fn the_bunny_and_five_objects_at_five_distances_stay_within_their_bounds_as_they_shrink_and_grow() {
    let zooms = "frames 20\nsettle\nzoom -10\nframes 20\nsettle\nzoom -10\nframes 20\nsettle\nzoom 20\nframes 20\n\
                 settle\nquit\n";
    let scenes = concat!(env!("CARGO_MANIFEST_DIR"), "/assets/scenes");
    for (name, objects) in [("bunny", 1), ("distances", 6)] {
        let scene = format!("{scenes}/{name}.toml");
        let Some((_, stdout, steps)) = zoom(name, &scene, zooms) else { return };
        assert_eq!(steps.len(), 4, "{name}: four settles verified: {stdout}");
        assert!(steps[0].len() == objects, "{name}: every object verified at the start: {stdout}");
    }
}

#[test]
fn twenty_seven_tables_of_eight_meshes_and_materials_are_fitted_eight_times_the_largest_first() {
    let scene = concat!(env!("CARGO_MANIFEST_DIR"), "/assets/scenes/parts.toml");
    let Some((_, stdout, steps)) = zoom("parts", scene, "frames 20\nsettle\nquit\n") else { return };
    let ready: Vec<(&str, &str)> = stdout
        .lines()
        .filter_map(|l| l.strip_prefix("planning: "))
        .filter_map(|l| l.split_once("'s error model ready "))
        .collect();
    assert_eq!(ready.len(), 27, "every table planned: {stdout}");
    let fitted: Vec<&str> = ready.iter().filter(|(_, how)| how.contains("(fitted in ")).map(|r| r.0).collect();
    assert_eq!(fitted.len(), 8, "one fit per mesh and material: {fitted:?}\n{stdout}");
    let shared = ready.iter().filter(|(_, how)| how.contains("another table's, of the same mesh and material")).count();
    assert_eq!(shared, 19, "{stdout}");
    let mut first: Vec<&str> = ready[..4].iter().map(|r| r.0).collect();
    first.sort();
    assert_eq!(first, ["ball", "block", "ring", "table"], "the largest on screen first: {stdout}");
    assert_eq!(steps.len(), 1, "{stdout}");
    assert!(steps[0].len() >= 20, "the tables in view verified: {stdout}");
    // While it fits, the window holds its still views, redrawn four times a second (the progress, the models
    // that landed), not the frame after frame it draws otherwise, which take the fit's device and cores.
    let fitting_s: f64 = stdout
        .lines()
        .filter_map(|l| l.split("'s error model ready ").nth(1))
        .filter_map(|l| l.split(" s after planning began").next()?.parse().ok())
        .fold(0.0, f64::max);
    let frames: f64 = stdout
        .lines()
        .find_map(|l| l.strip_prefix("rendered ")?.split(' ').next()?.parse().ok())
        .unwrap_or_else(|| panic!("the demo says how many frames it drew: {stdout}"));
    let allowed = 40.0 + 10.0 * fitting_s;
    assert!(frames <= allowed, "{frames} frames drawn over {fitting_s} s of fitting (at most {allowed}): {stdout}");
}
