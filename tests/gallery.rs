//! `shadelab gallery`: every figure matches its committed golden in docs/gallery (which the README shows), and
//! no golden is left without a figure.

use crate::common;

use std::path::Path;

use common::with_gpu;

/// Mean FLIP a figure may differ from its golden: llvmpipe differs by a few LSBs across CPUs and Mesa versions
/// (well below 1e-3), while a 25 % change of one exponent moves the sphere figures by 0.003 to 0.02.
const MAX_FLIP: f64 = 0.002;

#[test]
fn every_figure_matches_its_committed_golden() {
    let goldens = Path::new(env!("CARGO_MANIFEST_DIR")).join("docs/gallery");
    let failures = Path::new(env!("CARGO_TARGET_TMPDIR")).join("gallery-failures");
    let _ = std::fs::remove_dir_all(&failures);
    std::fs::create_dir_all(&failures).expect("a folder for failures");
    with_gpu(|ctx| {
        let rendered = shadelab::studies::gallery::render_all(ctx).expect("the gallery renders");
        let mut problems = Vec::new();
        for (figure, image) in &rendered {
            let golden = goldens.join(format!("{}.png", figure.name));
            if let Err(e) = shadelab::studies::truth::golden::check(&golden, image, MAX_FLIP, &failures) {
                problems.push(e);
            }
        }
        let names: Vec<String> = rendered.iter().map(|(f, _)| format!("{}.png", f.name)).collect();
        for entry in std::fs::read_dir(&goldens).expect("docs/gallery exists") {
            let file = entry.expect("a readable entry").file_name().to_string_lossy().into_owned();
            if file.ends_with(".png") && !names.contains(&file) {
                problems.push(format!("docs/gallery/{file} belongs to no figure"));
            }
        }
        assert!(
            problems.is_empty(),
            "{}\n(regenerate with `cargo run --release -- gallery --out docs/gallery` after checking the images)",
            problems.join("\n")
        );
    });
}
