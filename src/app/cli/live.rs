//! `shadelab error-model`: each object's error model for live planning, fitted or loaded from the cache, what the
//! planner would choose from it at each fitted size, and with `--check` how well it predicts held-back views.

use std::path::{Path, PathBuf};

use super::args::ErrorModelArgs;
use crate::model::scene::Scene;
use crate::studies::harness::Harness;
use crate::studies::live::check::{Holdout, ObjectCheck, check};
use crate::studies::live::fit::FitOptions;
use crate::studies::live::{ErrorModel, cache, planner};
use crate::studies::truth::bound::Bound;

/// The tolerance the summary shows the planner's choices at.
const SHOWN_TOLERANCE: f64 = 0.02;

/// What `error-model --out` writes.
#[derive(serde::Serialize)]
struct Written<'a> {
    schema: &'static str,
    revision: &'static str,
    scene: &'a str,
    models: &'a [ErrorModel],
    checks: &'a [ObjectCheck],
}

/// The cache folder `option` names (`none`: no cache), else the default. One named that is a file, a device, a
/// FIFO or a link to nothing (or below a file) is refused before any fitting; a missing one is made when the first
/// model is kept; a default one that cannot be a folder is said in a notice and not used.
pub fn cache_folder(asked: Option<&Path>, option: &str) -> anyhow::Result<Option<PathBuf>> {
    match asked {
        Some(p) if p == Path::new("none") => Ok(None),
        Some(p) => match unusable_folder(p) {
            Some(what) => anyhow::bail!(
                "{option} {} is {what}: give a folder (it is made when missing), or `none` for no cache",
                p.display()
            ),
            None => Ok(Some(p.to_path_buf())),
        },
        None => Ok(cache::default_folder().filter(|p| match unusable_folder(p) {
            Some(what) => {
                crate::util::notice(format!(
                    "the error-model cache {} is {what}: models are fitted and not kept (give --cache or \
                     --model-cache a folder)",
                    p.display()
                ));
                false
            }
            None => true,
        })),
    }
}

/// What `folder` is, where it cannot hold the cache.
fn unusable_folder(folder: &Path) -> Option<&'static str> {
    match std::fs::metadata(folder) {
        Ok(m) if m.is_dir() => None,
        Ok(m) if m.is_file() => Some("a file"),
        Ok(_) => Some("not a folder (a device, FIFO or socket)"),
        Err(_) if std::fs::symlink_metadata(folder).is_ok() => Some("a symbolic link to nothing"),
        // Missing: made where its nearest existing folder is one.
        Err(_) => match folder.ancestors().skip(1).find(|a| !a.as_os_str().is_empty() && a.exists()) {
            Some(a) if !a.is_dir() => Some("below a file"),
            _ => None,
        },
    }
}

/// One model in a few lines: where it came from and the planner's choice at each fitted size.
fn describe(model: &ErrorModel, cached: bool) -> String {
    let source = if cached { "cached".to_string() } else { format!("fitted in {:.1} s", model.seconds) };
    let mut out = format!(
        "{} (against {}, {} candidates, {source}; on {})\n",
        model.object,
        model.declared,
        model.curves.len(),
        model.device
    );
    let finest = model.finest();
    for &size in &model.sizes {
        let Some(d) = planner::decide(model, size, Bound::object(SHOWN_TOLERANCE), None) else { continue };
        let c = &model.curves[d.curve];
        let tess = c.tessellation.map_or(String::new(), |t| format!(" {t}"));
        let saving = finest.map_or(String::new(), |f| format!(", finest {:.3} ms", model.gpu_ms(f, size)));
        let note = if d.within { "" } else { " (nothing predicted within: the most accurate)" };
        out += &format!(
            "  {size:>5.0} px: {}{tess} predicted mean / p99 {} at {:.3} ms{saving}{note}\n",
            c.variant,
            d.error.text(),
            d.gpu_ms
        );
    }
    out
}

/// One statistic's spread as printed: |measured − predicted| median and p90, measured / predicted median and
/// p10 – p90.
fn spread_cells(s: &crate::studies::live::check::Spread) -> [String; 4] {
    [
        format!("{:.4}", s.median_abs),
        format!("{:.4}", s.p90_abs),
        format!("{:.2}", s.median_ratio),
        format!("{:.2} - {:.2}", s.ratio_p10_p90.0, s.ratio_p10_p90.1),
    ]
}

fn check_lines(c: &ObjectCheck) -> String {
    let s = &c.spread;
    let line = |name: &str, spread| {
        let [median, p90, ratio, range] = spread_cells(spread);
        format!(
            "  held back, {name}: |measured - predicted| median {median}, p90 {p90}; measured / predicted median \
             {ratio} (p10 - p90 {range})\n"
        )
    };
    format!(
        "  held back: {} points ({} more predicted past {:.2}, not measured); planner choices within their bound \
         as measured (mean and p99): {} of {}\n{}{}",
        s.points,
        s.unmeasured,
        crate::studies::live::MEASURED_UP_TO,
        s.choices_within,
        s.choices,
        line("mean", &s.mean),
        line("p99", &s.tail)
    )
}

/// The Markdown summary `--out` writes beside the JSON: per object the planner's choice at each fitted size,
/// and with `--check` how far predictions were from measurements on the held-back views.
fn markdown(scene: &str, models: &[ErrorModel], checks: &[ObjectCheck], quick: bool) -> String {
    let device = models.first().map_or("", |m| m.device.as_str());
    let ppd = models.first().map_or(crate::studies::truth::bound::DEFAULT_PPD, |m| m.ppd);
    let far = if ppd == crate::studies::truth::bound::DEFAULT_PPD { String::new() } else { format!(" --ppd {ppd}") };
    let mut md = format!(
        "Error models of the `{scene}` scene on {device}, by `shadelab error-model{}{}{far}` (revision {}). Each \
         object alone, its error the FLIP over its own pixels against the exact reference of its declared model — \
         the mean and the 99th percentile, each the largest over the fitted view directions — at projected \
         diameters {}, seen at {ppd} pixels per degree.\n\n",
        if quick { " --quick" } else { "" },
        if checks.is_empty() { "" } else { " --check" },
        env!("SHADELAB_GIT_REVISION"),
        models.first().map_or(String::new(), |m| {
            m.sizes.iter().map(|s| format!("{s:.0}")).collect::<Vec<_>>().join(", ") + " px"
        })
    );
    let bound = Bound::object(SHOWN_TOLERANCE);
    md += &format!(
        "The cheapest candidate predicted within FLIP mean / p99 {} over the object's pixels at each size, against \
         Phong interpolation of the declared model at the finest tessellation:\n\n| object | size (px) | choice | \
         predicted mean | predicted p99 | GPU ms | finest GPU ms |\n|---|---|---|---|---|---|---|\n",
        bound.text()
    );
    for m in models {
        let finest = m.finest();
        for &size in &m.sizes {
            let Some(d) = planner::decide(m, size, bound, None) else { continue };
            let c = &m.curves[d.curve];
            let tess = c.tessellation.map_or(String::new(), |t| format!(" {t}"));
            let f = finest.map_or(f64::NAN, |f| m.gpu_ms(f, size));
            md += &format!(
                "| {} | {size:.0} | {}{tess} | {:.4} | {:.3} | {:.3} | {f:.3} |\n",
                m.object, c.variant, d.error.mean, d.error.tail, d.gpu_ms
            );
        }
    }
    if !checks.is_empty() {
        md += &format!(
            "\nHow well they predict, on views the fit did not use (two other directions, sizes between the fitted \
             ones and one past the largest): every candidate's measured mean and p99 against their predictions (of \
             those predicted within what the fit measures to, a mean of {:.2}), and the planner's choice at \
             tolerances 0.01, 0.02 and 0.05 (the p99 within ten times each) checked by measurement:\n\n\
             | object | statistic | points | abs(measured - predicted): median | p90 | measured / predicted: median \
             | p10 - p90 | choices within their bound as measured |\n|---|---|---|---|---|---|---|---|\n",
            crate::studies::live::MEASURED_UP_TO
        );
        for c in checks {
            let s = &c.spread;
            let choices = format!("{} of {}", s.choices_within, s.choices);
            for (name, spread) in [("mean", &s.mean), ("p99", &s.tail)] {
                md += &format!(
                    "| {} | {name} | {} | {} | {choices} |\n",
                    c.object,
                    s.points,
                    spread_cells(spread).join(" | ")
                );
            }
        }
    }
    md
}

/// Runs `error-model`.
pub fn error_model(harness: &Harness, args: ErrorModelArgs) -> anyhow::Result<()> {
    if let Some(out) = &args.out {
        crate::util::check_writable(out)?;
        crate::util::check_writable(&out.with_extension("md"))?;
        // Refused before any fitting: the models must not overwrite the scene they are of.
        let (path, _) = Scene::source(&args.scene)?;
        for written in [out.clone(), out.with_extension("md")] {
            if crate::util::same_file(&written, &path) {
                anyhow::bail!("--out {} would overwrite the scene being fitted: give it another name", out.display());
            }
        }
    }
    let scene = Scene::open(&args.scene)?;
    scene.validate().map_err(anyhow::Error::msg)?;
    let samples = args.msaa.unwrap_or(scene.msaa);
    let options = FitOptions {
        ppd: args.ppd,
        ..if args.quick {
            FitOptions::quick(scene.reflection(args.reflect), samples)
        } else {
            FitOptions::standard(scene.reflection(args.reflect), samples)
        }
    };
    let folder = cache_folder(args.cache.as_deref(), "--cache")?;
    harness.run(|h| {
        let ctx = h.context()?;
        crate::model::Samples::for_scene(
            &ctx,
            args.msaa,
            (scene.msaa, Path::new(&args.scene)),
            crate::gpu::capture::LINEAR_FORMAT,
        )
        .map_err(anyhow::Error::msg)?;
        let mut entries: Vec<usize> = scene.objects.iter().map(|o| o.entry).collect();
        entries.dedup();
        let mut models = Vec::new();
        let mut checks = Vec::new();
        for entry in entries {
            let bar = h.progress_bar(0, "steps");
            let name = &scene.objects.iter().find(|o| o.entry == entry).expect("listed").name;
            bar.set_message(format!("fitting {name}"));
            let progress = |done: usize, total: usize| {
                bar.set_length(total as u64);
                bar.set_position(done as u64);
                true
            };
            let (model, cached) = cache::load_or_fit(&ctx, folder.as_deref(), &scene, entry, &options, &progress)?;
            let mut lines = describe(&model, cached);
            if args.check {
                bar.set_message(format!("checking {name} on held-back views"));
                let checked = check(&ctx, &scene, entry, &model, &options, &Holdout::standard(), &progress)?;
                lines += &check_lines(&checked);
                checks.push(checked);
            }
            bar.finish_and_clear();
            print!("{lines}");
            models.push(model);
        }
        if let Some(out) = &args.out {
            let written = Written {
                schema: "shadelab-error-models/1",
                revision: env!("SHADELAB_GIT_REVISION"),
                scene: &scene.name,
                models: &models,
                checks: &checks,
            };
            crate::util::write_atomic(out, serde_json::to_string_pretty(&written)?.as_bytes())?;
            let md = markdown(&scene.name, &models, &checks, args.quick);
            crate::util::write_atomic(&out.with_extension("md"), md.as_bytes())?;
            eprintln!("wrote {} and {}", out.display(), out.with_extension("md").display());
        }
        Ok(())
    })
}
