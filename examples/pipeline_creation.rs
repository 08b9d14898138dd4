//! Measures what building the forward pipelines costs: the one a render needs (lazy) against all 15 variants
//! up front, each with an empty pipeline cache. `cargo run --release --example pipeline_creation`.

use std::time::Instant;

use shadelab::capture::TargetFormat;
use shadelab::render::{ForwardPass, PipelineKey};
use shadelab::shading::{Build, Output, Variant};
use shadelab::vk::{Context, ContextOptions};

fn main() -> anyhow::Result<()> {
    let ctx = Context::new(&ContextOptions::default())?;
    let key = |variant| PipelineKey {
        variant,
        output: Output::Shade,
        color_format: TargetFormat::Srgb8.vk(),
        build: Build::Spec,
    };
    let mut runs = Vec::new();
    for _ in 0..5 {
        let mut lazy = ForwardPass::new(&ctx)?;
        let start = Instant::now();
        lazy.ensure(key(Variant::default()))?;
        let one = start.elapsed();
        let mut eager = ForwardPass::new(&ctx)?;
        let start = Instant::now();
        for variant in Variant::all() {
            eager.ensure(key(variant))?;
        }
        runs.push((one, start.elapsed()));
    }
    runs.sort();
    let (one, all) = runs[runs.len() / 2];
    println!("device: {}", ctx.info.name);
    println!("one pipeline (lazy, what a render of one variant needs): {:.1} ms", one.as_secs_f64() * 1e3);
    println!(
        "all 15 variants up front: {:.1} ms ({:.1}x)",
        all.as_secs_f64() * 1e3,
        all.as_secs_f64() / one.as_secs_f64()
    );
    Ok(())
}
