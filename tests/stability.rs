//! `shadelab stability`: the numeric sweep finds no fault in any variant, the highlight a tessellation keeps
//! behaves as the lecture says, and the quick report runs end to end.

use crate::common;

use common::with_gpu;
use shadelab::gpu::capture::LINEAR_FORMAT;
use shadelab::model::Samples;
use shadelab::studies::stability::{cases, sweep};

#[test]
fn no_variant_produces_a_non_finite_negative_or_impossible_pixel_on_any_hostile_input() {
    with_gpu(|ctx| {
        let all = cases::cases(false);
        let four = Samples::new(4).unwrap();
        let samples = shadelab::gpu::render::sample_sweep(ctx, LINEAR_FORMAT, Some(&[Samples::ONE, four]))
            .expect("lavapipe and every GPU offer 4 samples for RGBA32F");
        let results = sweep::run(ctx, &all, (64, 48), &samples, || {}).expect("the sweep renders");
        assert_eq!(results.len(), all.len() * sweep::IMAGES_PER_CASE_AND_SAMPLES * 2);
        let faults: Vec<String> = results
            .iter()
            .filter(|r| !r.clean())
            .map(|r| {
                format!(
                    "{} {} ×{}: {} non-finite, {} negative, {} above {:.3e} (max {:.3e})",
                    r.case, r.variant, r.samples, r.non_finite, r.negative, r.above_bound, r.bound, r.max_value
                )
            })
            .collect();
        assert!(faults.is_empty(), "{} faults:\n{}", faults.len(), faults.join("\n"));
        // The sweep can see a fault: the largest allowed colours reach far above 1.
        assert!(results.iter().any(|r| r.max_value > 1.0e5), "no case lit anything brightly");
    });
}

#[test]
fn gouraud_gains_the_highlight_with_tessellation_and_phong_interpolation_keeps_it_at_every_level() {
    use shadelab::model::shading::Interpolation;
    with_gpu(|ctx| {
        let points = shadelab::studies::stability::highlight::peaks(ctx, false, (160, 120), || {}).expect("renders");
        for surface in ["glossy sphere", "two-triangle floor"] {
            let of = |i: Interpolation| -> Vec<(u32, f64)> {
                points
                    .iter()
                    .filter(|p| p.surface == surface && p.interpolation == i)
                    .map(|p| (p.tessellation, p.ratio))
                    .collect()
            };
            let phong = of(Interpolation::Phong);
            let gouraud = of(Interpolation::Gouraud);
            eprintln!("{surface}: gouraud {gouraud:?}\n  phong {phong:?}\n  flat {:?}", of(Interpolation::Flat));
            assert!(phong.iter().all(|&(_, r)| r >= 0.98), "{surface}: Phong interpolation lost the peak: {phong:?}");
            for w in gouraud.windows(2) {
                assert!(w[1].1 >= w[0].1 - 0.02, "{surface}: Gouraud's peak fell from {w:?}");
            }
            let (first, last) = (gouraud[0].1, gouraud[gouraud.len() - 1].1);
            assert!(last > first + 0.2, "{surface}: Gouraud's peak rose only from {first} to {last}");
        }
    });
}

#[test]
fn gouraud_highlights_crawl_as_the_sphere_turns_and_per_pixel_ones_stay_put() {
    use shadelab::model::shading::Interpolation;
    with_gpu(|ctx| {
        let points = shadelab::studies::stability::highlight::crawl(ctx, true, (160, 120), || {}).expect("renders");
        for p in &points {
            eprintln!(
                "{} {:?} {} change {:.5} pulse {:.4}",
                p.reflection, p.interpolation, p.tessellation, p.change, p.peak_pulse
            );
        }
        for reflection in shadelab::studies::stability::highlight::CRAWL_MODELS {
            let at = |i: Option<Interpolation>, t: u32| {
                let found =
                    points.iter().find(|p| p.reflection == reflection && p.interpolation == i && p.tessellation == t);
                found.expect("measured")
            };
            let exact = at(None, 0);
            let (gouraud, phong) = (at(Some(Interpolation::Gouraud), 32), at(Some(Interpolation::Phong), 32));
            assert!(gouraud.change > 3.0 * phong.change, "change: Gouraud {gouraud:?}, Phong {phong:?} at 32 segments");
            assert!(
                gouraud.peak_pulse > 0.05 && phong.peak_pulse < 0.01,
                "pulse: Gouraud {gouraud:?}, Phong {phong:?}"
            );
            assert!(exact.change < 1e-4 && exact.peak_pulse < 1e-3, "the exact sphere's highlight moved: {exact:?}");
        }
    });
}

#[test]
fn the_quick_report_runs_end_to_end_and_links_everything_it_writes() {
    let dir = std::env::temp_dir().join(format!("shadelab-stability-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let run = |args: &[&str]| {
        std::process::Command::new(env!("CARGO_BIN_EXE_shadelab")).args(args).output().expect("the binary runs")
    };
    if !run(&["devices"]).status.success() {
        assert!(!common::under_ci(), "CI=true but no Vulkan device");
        return;
    }
    let out = run(&["stability", "--quick", "--out", dir.to_str().expect("utf-8 temp path")]);
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(out.status.success(), "stability --quick failed: {}\n{stdout}", String::from_utf8_lossy(&out.stderr));
    assert!(stdout.contains("Numeric sweep") && stdout.contains("no non-finite pixel"), "{stdout}");
    let html = std::fs::read_to_string(dir.join("index.html")).expect("index.html");
    let markdown = std::fs::read_to_string(dir.join("report.md")).expect("report.md");
    for file in ["highlight.svg", "crawl.svg", "albedo.svg", "lobes.svg", "space-screen.png", "space-difference.png"] {
        assert!(dir.join(file).is_file(), "{file} missing");
        assert!(
            html.contains(&format!("src=\"{file}\"")) && markdown.contains(&format!("({file})")),
            "{file} not linked"
        );
    }
    for csv in ["sweep.csv", "highlight.csv", "crawl.csv", "albedo.csv", "reciprocity.csv"] {
        let text = std::fs::read_to_string(dir.join(csv)).expect(csv);
        let columns = text.lines().next().expect("a header").split(',').count();
        assert!(text.lines().count() > 2 && columns > 1, "{csv} is empty");
    }
    // A file where the folder should be is refused before any work.
    let file = dir.join("report.md");
    let refused = run(&["stability", "--quick", "--out", file.to_str().expect("utf-8")]);
    assert!(!refused.status.success() && String::from_utf8_lossy(&refused.stderr).contains("is a file, not a folder"));
    let _ = std::fs::remove_dir_all(&dir);
}
