//! What each command does with its arguments: the shared steps (the harness with the device and validation
//! policy, the model's scene, the outputs a run may not write onto) and each command's call into the library and
//! its printed summary.

use std::path::PathBuf;
use std::process::ExitCode;

use super::args::{
    AutoArgs, BenchArgs, ChartArgs, Cli, Command, CompareArgs, DemoArgs, GpuArgs, ModelArgs, OnOff, ReferenceArgs,
    RenderArgs,
};
use super::render::RenderOptions;
use crate::model::shading::Encode;
use crate::studies::harness::{Harness, Timing, fail_on_validation_messages};
use crate::studies::truth::ColourModel;

/// Runs the command `cli` names and says how it ended: errors on stderr, the exit status returned.
pub fn run(cli: Cli) -> ExitCode {
    let harness = |gpu: &GpuArgs, timing| {
        Harness::new(gpu.device.clone(), gpu.validation.map(|v| matches!(v, OnOff::On)), timing)
    };
    // From here on no file this run reads can be replaced by what it writes.
    crate::util::protect_inputs();
    let none = ModelArgs::default();
    let (scene, model) = match &cli.command {
        None => (Some(cli.render.view.scene.as_str()), &cli.render.view.model),
        Some(Command::Render(a)) => (Some(a.view.scene.as_str()), &a.view.model),
        Some(Command::Demo(a)) => (Some(a.view.scene.as_str()), &a.view.model),
        Some(Command::Bench(a)) => (Some(a.scene.as_str()), &a.model),
        Some(Command::Reference(a)) => (Some(a.scene.as_str()), &a.model),
        Some(Command::Chart(a)) => (Some(a.scene.as_str()), &a.model),
        Some(Command::Auto(a)) => (Some(a.scene.as_str()), &a.model),
        Some(Command::ErrorModel(a)) => (Some(a.scene.as_str()), &a.model),
        Some(Command::Compare(a)) => (a.scene.as_deref(), &a.model),
        _ => (None, &none),
    };
    use crate::model::scene::ViewChoice;
    let side = match model.view {
        Some(ViewChoice::Side(s)) => Some(s),
        _ => None,
    };
    let camera = match model.view {
        Some(ViewChoice::Camera(n)) => Some(n),
        _ => None,
    };
    let view = crate::model::scene::ModelView { up: model.up.unwrap_or_default(), side, orbit: model.orbit, camera };
    let viewed = model.up.is_some() || model.view.is_some() || model.orbit.is_some();
    if viewed && !scene.is_some_and(|s| crate::model::scene::is_model(std::path::Path::new(s))) {
        eprintln!(
            "error: --up, --view and --orbit turn a model opened as it is (--scene model.obj); a scene file has \
             its own camera (edit its [camera], or save a model's scene with --save-scene)"
        );
        return ExitCode::from(1);
    }
    crate::model::scene::framing::set_model_view(view);
    let saved_scene = match super::saved_scene::scene_for_model(scene, model, &named_outputs(&cli), cli.verbose) {
        Ok(saved) => saved,
        Err(e) => {
            eprintln!("error: {e:#}");
            return ExitCode::from(1);
        }
    };
    let result = match cli.command {
        Some(Command::Devices) => super::devices().map(|text| print!("{text}")),
        Some(Command::Demo(args)) => demo(&harness(&args.gpu, Timing::Untimed), args),
        Some(Command::Bench(args)) => bench(&harness(&args.gpu, Timing::Timed), args),
        Some(Command::ExportMesh { shape, tessellation, out }) => {
            super::render::export_mesh(shape, tessellation, &out).map(|line| println!("{line}"))
        }
        Some(Command::Render(args)) => render(&harness(&args.gpu, Timing::Untimed), args),
        Some(Command::Reference(args)) => reference(args),
        Some(Command::Compare(args)) => compare(args),
        Some(Command::Chart(args)) => chart(&harness(&args.gpu, Timing::Timed), args),
        Some(Command::Auto(args)) => auto(&harness(&args.gpu, Timing::Timed), args),
        Some(Command::ErrorModel(args)) => super::live::error_model(&harness(&args.gpu, Timing::Timed), args),
        Some(Command::Gallery { out, gpu }) => {
            super::stability::gallery(&harness(&gpu, Timing::Untimed), &out).map(|written| {
                println!("wrote {} files in {}", written.len(), out.display());
            })
        }
        Some(Command::Stability(args)) => {
            super::stability::stability(&harness(&args.gpu, Timing::Untimed), &args.out, args.quick).map(
                |(findings, written)| {
                    findings.iter().for_each(|f| println!("- {}", f.replace("**", "")));
                    println!("\nwrote {} files in {}", written.len(), args.out.display());
                },
            )
        }
        None => render(&harness(&cli.render.gpu, Timing::Untimed), cli.render),
    };
    // The model's scene is written only once the command has done its work.
    let result = result.and_then(|()| saved_scene.as_ref().map_or(Ok(()), super::saved_scene::save_scene));
    let notices = crate::util::take_notices();
    if !notices.is_empty() {
        let count = if notices.len() == 1 { "1 problem".to_string() } else { format!("{} problems", notices.len()) };
        eprintln!("warning: {count} in the files this run read, each worked around as it says:");
        notices.iter().for_each(|n| eprintln!("  - {n}"));
    }
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e:#}");
            ExitCode::from(if super::is_no_device(&e) { super::EXIT_NO_DEVICE as u8 } else { 1 })
        }
    }
}

/// The files and folders the command names as its outputs (`--out`, `--map`, `--screenshot`; auto's report beside
/// its plan): `--save-scene` may be none of them.
fn named_outputs(cli: &Cli) -> Vec<PathBuf> {
    let mut outputs: Vec<PathBuf> = match &cli.command {
        None => cli.render.out.iter().cloned().collect(),
        Some(Command::Render(a)) => a.out.iter().cloned().collect(),
        Some(Command::Reference(a)) => a.out.iter().cloned().collect(),
        Some(Command::Compare(a)) => a.map.iter().cloned().collect(),
        Some(Command::Auto(a)) => a.out.iter().flat_map(|o| [o.clone(), o.with_extension("md")]).collect(),
        Some(Command::ErrorModel(a)) => a.out.iter().flat_map(|o| [o.clone(), o.with_extension("md")]).collect(),
        Some(Command::Demo(a)) => a.screenshot.iter().cloned().collect(),
        Some(Command::Bench(a)) => vec![a.out.clone()],
        Some(Command::Chart(a)) => vec![a.out.clone()],
        Some(Command::Stability(a)) => vec![a.out.clone()],
        Some(Command::Gallery { out, .. }) | Some(Command::ExportMesh { out, .. }) => vec![out.clone()],
        Some(Command::Devices) => Vec::new(),
    };
    outputs.retain(|o| !o.as_os_str().is_empty());
    outputs
}

fn render(harness: &Harness, args: RenderArgs) -> anyhow::Result<()> {
    let options = RenderOptions {
        scene: args.view.scene,
        interpolation: args.view.interp,
        reflection: args.view.reflect,
        terms: args.terms,
        space: args.view.interp_space,
        size: args.size,
        msaa: args.msaa,
        out: args.out,
        dither: args.dither,
        encode: args.encode,
    };
    let path = super::render::render(harness, &options)?;
    println!("{}", path.display());
    Ok(())
}

fn reference(args: ReferenceArgs) -> anyhow::Result<()> {
    let (path, took) = super::accuracy::reference(&super::accuracy::ReferenceOptions {
        scene: args.scene,
        reflection: args.reflect,
        terms: args.terms,
        size: args.size,
        samples: args.samples,
        colour: if args.spectral { ColourModel::Spectral } else { ColourModel::Rgb },
        out: args.out,
    })?;
    println!("{}", path.display());
    eprintln!("ray cast in {:.3} s", took.as_secs_f64());
    Ok(())
}

fn compare(args: CompareArgs) -> anyhow::Result<()> {
    let outcome = super::accuracy::compare(&super::accuracy::CompareOptions {
        reference: args.reference,
        test: args.test,
        map: args.map,
        scene: args.scene,
        objects: args.objects,
        max_flip: args.max_flip,
        max_rmse: args.max_rmse,
        measure: args.measure,
        json: args.json,
        ppd: args.ppd,
    })?;
    for warning in &outcome.warnings {
        eprintln!("warning: {warning}");
    }
    print!("{}", outcome.text);
    match outcome.exceeded {
        Some(bound) => anyhow::bail!(bound),
        None => Ok(()),
    }
}

fn chart(harness: &Harness, args: ChartArgs) -> anyhow::Result<()> {
    let options = super::accuracy::chart_options(super::accuracy::ChartRequest {
        scene: &args.scene,
        tessellations: &args.tess,
        size: args.size,
        samples: args.samples,
        msaa: args.msaa,
        frames: args.frames,
        metric: args.metric,
        measure: args.measure,
        quick: args.quick,
        colour: if args.spectral { ColourModel::Spectral } else { ColourModel::Rgb },
        ppd: args.ppd,
    })?;
    harness.run_into(&args.out, |h| {
        let report = crate::studies::chart::run(h, &options)?;
        print!("{}", report.summary());
        let written = report.write(&args.out)?;
        println!("\nwrote {}", written.iter().map(|p| p.display().to_string()).collect::<Vec<_>>().join(", "));
        Ok(())
    })
}

fn auto(harness: &Harness, args: AutoArgs) -> anyhow::Result<()> {
    let (plan, written) = super::accuracy::auto(
        harness,
        super::accuracy::AutoRequest {
            scene: &args.scene,
            tolerance: args.tolerance,
            metric: args.metric,
            measure: args.measure,
            weight: args.weight,
            ppd: args.ppd,
            reflection: args.reflect,
            size: args.size,
            samples: args.samples,
            msaa: args.msaa,
            frames: args.frames,
            out: args.out,
            colour: if args.spectral { ColourModel::Spectral } else { ColourModel::Rgb },
        },
    )?;
    if args.json {
        println!("{}", serde_json::to_string_pretty(&plan)?);
        plan.warnings.iter().for_each(|w| eprintln!("warning: {w}"));
    } else {
        print!("{}", plan.table());
    }
    if let Some(path) = written {
        eprintln!("wrote {} and {}", path.display(), path.with_extension("md").display());
    }
    Ok(())
}

fn demo(harness: &Harness, args: DemoArgs) -> anyhow::Result<()> {
    if args.help_keys {
        println!("{}", crate::app::demo::controls::HELP);
        return Ok(());
    }
    let options = super::demo::demo_options(
        harness,
        super::demo::DemoRequest {
            scene: &args.view.scene,
            interpolation: args.view.interp,
            reflection: args.view.reflect,
            space: args.view.interp_space,
            compare: args.compare,
            present_mode: args.present_mode,
            size: args.size,
            frames: args.frames,
            screenshot: args.screenshot,
            msaa: args.msaa,
            script: args.script.as_deref(),
            labels: matches!(args.labels, OnOff::On),
            panel: args.panel,
            dither: args.dither,
            encode: args.encode,
            auto: args.auto,
            quick_fit: args.quick_fit,
            model_cache: args.model_cache.as_deref(),
            weight: args.weight,
            ppd: args.ppd,
        },
    )?;
    let report = crate::app::demo::run(options)?;
    let s = report.stats;
    println!(
        "rendered {} frames ({} swapchain rebuilds, {} idle ticks while minimised), {} pipelines built up front, \
         {} on demand, {} validation messages",
        s.frames,
        s.rebuilds,
        report.idle_ticks,
        s.pipelines_up_front,
        s.pipelines_on_demand,
        report.validation_messages
    );
    if s.timed_frames > 0 {
        let per_view: Vec<String> = (s.view_ms_sum.iter().zip(s.view_frames))
            .filter(|(_, n)| *n > 0)
            .map(|(sum, n)| format!("{:.3}", sum / n as f64))
            .collect();
        let each = if per_view.len() > 1 { format!(" (each view: {} ms)", per_view.join(", ")) } else { String::new() };
        println!(
            "views: {:.3} ms GPU a frame on average over {} timed frames{each}",
            s.gpu_ms_sum / s.timed_frames as f64,
            s.timed_frames
        );
    }
    println!(
        "{}",
        match s.encode {
            Encode::Exact => "codes: exact, a PNG's of the same render",
            Encode::Driver => "codes: the driver's sRGB encode (--encode exact for a PNG's own codes)",
        }
    );
    if s.ui_frames > 0 {
        println!(
            "UI overlay: {:.3} ms GPU a frame on average over {} timed frames (apart from the views' times)",
            s.ui_ms_sum / s.ui_frames as f64,
            s.ui_frames
        );
    }
    if s.ui_shown > 0 {
        println!(
            "UI drawn anew on {} of the {} frames that showed it ({} of them only where it changed)",
            s.ui_redraws, s.ui_shown, s.ui_partial_redraws
        );
        println!(
            "UI textures: egui's (the font atlas) waited for the device {} times; {} error maps uploaded in frames \
             (none waits)",
            s.ui_texture_waits, s.error_maps
        );
    }
    if !report.label_boxes.is_empty() {
        let boxes: Vec<String> =
            report.label_boxes.iter().map(|b| format!("{},{} {}x{}", b[0], b[1], b[2], b[3])).collect();
        println!("view labels at {}", boxes.join("; "));
    }
    report.planning.iter().for_each(|l| println!("{l}"));
    if !report.planning.is_empty() {
        println!("{}", crate::app::demo::planning::savings(s.baseline_frames, s.planned_ms_sum, s.baseline_ms_sum));
    }
    if let Some(b) = report.panel_box {
        println!("lab panel at {},{} {}x{}", b[0], b[1], b[2], b[3]);
    }
    if report.measurements > 0 {
        println!(
            "{} error measurements against the exact reference, {:.2} s each on average (off the frame loop, on every core)",
            report.measurements,
            report.measuring_seconds / report.measurements as f64
        );
    }
    fail_on_validation_messages(report.validation_messages)
}

fn bench(harness: &Harness, args: BenchArgs) -> anyhow::Result<()> {
    let options = super::bench::bench_options(super::bench::BenchRequest {
        scene: &args.scene,
        variants: &args.variants,
        builds: args.builds,
        tessellations: &args.tess,
        sizes: args.size,
        frames: args.frames,
        warmup: args.warmup,
        quick: args.quick,
        sections: args.only,
        target: args.target,
        encodes: args.encode,
    })?;
    let baseline = args.compare.as_deref().map(crate::studies::bench::read).transpose()?;
    // An output over the baseline is refused before any timing (writing it would be refused after the run).
    if let Some(compare) = &args.compare {
        for name in crate::studies::bench::FILES {
            let out = args.out.join(name);
            if crate::util::same_file(compare, &out) {
                anyhow::bail!(
                    "--out {} would write {} over the --compare baseline {}: give another --out",
                    args.out.display(),
                    out.display(),
                    compare.display()
                );
            }
        }
    }
    harness.run_into(&args.out, |h| {
        let report = crate::studies::bench::run(h, &options)?;
        print!("{}", report.tables());
        if let Some(baseline) = baseline {
            print!("\n{}", report.compare(&baseline));
        }
        let [json, csv, markdown] = crate::studies::bench::write(&report, &args.out)?;
        println!("\nwrote {}, {} and {}", json.display(), csv.display(), markdown.display());
        Ok(())
    })
}
