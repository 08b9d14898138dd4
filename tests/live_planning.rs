//! Live planning under X (`demo --auto`): zoomed out of the default scene and back in, the sphere's tessellation
//! falls and rises again, every settled view's measured FLIP is within the tolerance or marked as over it, each
//! object's measured share of it is printed beside its prediction, and the frames under planning take less GPU
//! time than the all-finest baseline timed in the same frames. Zero validation messages (checked by `demo`).

mod common;

use common::window::{demo, display, temp_dir};

/// The sphere's tessellation and the view's FLIP at each `settle`, from the demo's output.
struct Settled {
    sphere: u32,
    flip: f64,
    within: bool,
}

fn settled(stdout: &str) -> Vec<Settled> {
    let mut out: Vec<Settled> = Vec::new();
    for line in stdout.lines() {
        if let Some(rest) = line.strip_prefix("plan: view 0 FLIP ") {
            let flip = rest.split(',').next().unwrap().parse().unwrap();
            out.push(Settled { sphere: 0, flip, within: rest.contains(", within the tolerance") });
        } else if let Some(rest) = line.strip_prefix("plan: sphere ")
            && let Some(last) = out.last_mut()
            && rest.contains(": predicted ")
            && !rest.starts_with("ended at")
        {
            // "gouraud/blinn-phong 64 at 290 px: predicted …"
            last.sphere = rest.split_whitespace().nth(1).unwrap().parse().unwrap();
        }
    }
    out
}

#[test]
fn zooming_out_and_back_in_coarsens_and_refines_the_sphere_within_the_tolerance() {
    let Some(display) = display() else { return };
    let dir = temp_dir("live-planning");
    let script = "frames 40\nsettle\nzoom -16\nframes 40\nsettle\nzoom 16\nframes 40\nsettle\nquit\n";
    std::fs::write(dir.join("script.txt"), script).unwrap();
    let args = ["--script", "script.txt", "--size", "640x480", "--auto", "0.02", "--quick-fit"];
    let models = dir.join("models");
    let mut all = args.to_vec();
    all.extend(["--model-cache", models.to_str().unwrap()]);
    let out = demo(&display, &dir, &all);
    let stdout = String::from_utf8_lossy(&out.stdout);
    let steps = settled(&stdout);
    assert_eq!(steps.len(), 3, "three settles verified: {stdout}");
    let [near, far, back] = [&steps[0], &steps[1], &steps[2]];
    assert!(far.sphere < near.sphere, "zoomed out, the sphere is tessellated less: {stdout}");
    assert!(back.sphere > far.sphere, "zoomed back in, more again: {stdout}");
    for s in &steps {
        assert!(s.within == (s.flip <= 0.02), "a view over the tolerance is marked, one within is not: {stdout}");
    }
    assert!(steps.iter().all(|s| s.within), "at 0.02 the default scene's plan holds as measured: {stdout}");
    let ratio: f64 = stdout
        .lines()
        .find_map(|l| l.split("planned / all-finest = ").nth(1))
        .and_then(|r| r.trim_end_matches(')').parse().ok())
        .unwrap_or_else(|| panic!("the baseline is timed: {stdout}"));
    assert!(ratio < 1.0, "planning saves GPU time against the all-finest choice: {stdout}");
    // The models were stored: a second run reads them instead of fitting again.
    assert!(std::fs::read_dir(&models).unwrap().count() >= 2, "one model per object is cached");
}
