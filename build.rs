//! Writes the forward pass's numbered choices (src/model/shading/choices.rs) as Rust enums (`OUT_DIR/choices.rs`)
//! and GLSL constants (`OUT_DIR/glsl/choices.glsl`), compiles every GLSL stage under `shaders/` to SPIR-V (see
//! `build/glsl.rs`) and writes `OUT_DIR/shaders.rs`, which embeds each module with `include_bytes!`. A failing compile prints every message
//! with file:line and stops the build.

use std::fmt::Write as _;
use std::path::PathBuf;
use std::{env, fs};

#[path = "src/model/shading/choices.rs"]
mod choices;
#[path = "build/glsl.rs"]
mod glsl;
#[path = "src/model/shading/varyings.rs"]
#[allow(dead_code)] // build.rs uses only part of it
mod varyings;

use varyings::{SurfaceInputs, VALUE_COUNTS, Varyings};

/// Writes one module and returns its line of the table.
fn embed(out_dir: &std::path::Path, file: &str, ident: &str, words: &[u8]) -> String {
    let spv = out_dir.join(format!("{file}.spv"));
    fs::write(&spv, words).unwrap_or_else(|e| panic!("cannot write {}: {e}", spv.display()));
    format!(
        "/// SPIR-V of `shaders/{file}`.\npub const {ident}: &[u8] = include_bytes!({:?});\n",
        spv.display().to_string()
    )
}

/// The `VARYINGS` define of a set (shaders/include/varyings.glsl).
fn set_define(set: Varyings) -> (&'static str, String) {
    ("VARYINGS", set.0.to_string())
}

/// The Rust name of a stage's modules: `forward.vert` → `FORWARD_VERT`.
fn ident(stage: &str) -> String {
    stage.to_uppercase().replace(['.', '-'], "_")
}

/// Compiles variants of the stages into OUT_DIR, collecting failures.
struct Modules<'a> {
    compiler: &'a shaderc::Compiler,
    shader_dir: &'a std::path::Path,
    generated: &'a std::path::Path,
    out_dir: &'a std::path::Path,
    failures: &'a mut Vec<String>,
}

impl Modules<'_> {
    /// Compiles `stage` with `defines` to `OUT_DIR/{stage}.{tag}.spv` and returns the expression that embeds it
    /// (an empty slice when it failed; the failure is kept).
    fn compile(&mut self, stage: &str, tag: &str, defines: &[(&str, String)]) -> String {
        let defines: Vec<(&str, &str)> = defines.iter().map(|(k, v)| (*k, v.as_str())).collect();
        let include_dir = self.shader_dir.join("include");
        match glsl::compile(
            self.compiler,
            &self.shader_dir.join(stage),
            &[include_dir.as_path(), self.generated],
            &defines,
        ) {
            Ok(words) => {
                let path = self.out_dir.join(format!("{stage}.{tag}.spv"));
                fs::write(&path, words).unwrap_or_else(|e| panic!("cannot write {}: {e}", path.display()));
                format!("include_bytes!({:?})", path.display().to_string())
            }
            Err(message) => {
                self.failures.push(message);
                "&[]".into()
            }
        }
    }

    /// `stage` once per set, as the table `{STAGE}_SETS` of (bits, module). The fragment stage has no module
    /// for the empty set: the primitive-id AOV, the only output that reads nothing, has its own.
    fn by_set(&mut self, stage: &str, sets: &[Varyings]) -> String {
        self.by_set_as(stage, sets, "", &[])
    }

    /// [`Self::by_set`] with `defines` added, as the table `{STAGE}{suffix}_SETS`.
    fn by_set_as(&mut self, stage: &str, sets: &[Varyings], suffix: &str, defines: &[(&str, String)]) -> String {
        let entries: Vec<String> = sets
            .iter()
            .filter(|set| !(stage == "forward.frag" && **set == Varyings::NONE))
            .map(|&set| {
                let tag = format!("varyings-{}{}", set.0, suffix.to_lowercase().replace('_', "-"));
                let all: Vec<(&str, String)> = [set_define(set)].into_iter().chain(defines.iter().cloned()).collect();
                format!("({}, {})", set.0, self.compile(stage, &tag, &all))
            })
            .collect();
        format!(
            "/// `shaders/{stage}` per set of varyings (`VARYINGS`, src/model/shading/varyings.rs){}.\npub const {}{suffix}_SETS: &[(u32, &[u8])] = &[{}];\n",
            if defines.is_empty() { "" } else { ", with the defines of its name" },
            ident(stage),
            entries.join(", ")
        )
    }
}

fn main() {
    let root = PathBuf::from(env::var("CARGO_MANIFEST_DIR").expect("cargo sets CARGO_MANIFEST_DIR"));
    let shader_dir = root.join("shaders");
    let include_dir = shader_dir.join("include");
    let out_dir = PathBuf::from(env::var("OUT_DIR").expect("cargo sets OUT_DIR"));
    let generated = out_dir.join("glsl");
    fs::create_dir_all(&generated).expect("cannot create OUT_DIR/glsl");
    fs::write(out_dir.join("choices.rs"), choices::rust_enums()).expect("cannot write choices.rs");
    fs::write(generated.join("choices.glsl"), choices::glsl_constants()).expect("cannot write choices.glsl");
    println!("cargo:rerun-if-changed=src/model/shading/choices.rs");
    println!("cargo:rerun-if-changed={}", shader_dir.display());
    println!("cargo:rerun-if-changed=build/glsl.rs");
    println!("cargo:rerun-if-changed=src/model/shading/varyings.rs");
    for include in glsl::list(&include_dir) {
        println!("cargo:rerun-if-changed={}", include.display());
    }

    let compiler = shaderc::Compiler::new().expect("shaderc compiler could not be created");
    let mut failures = Vec::new();
    let mut table = String::from("// Generated by build.rs: every SPIR-V module compiled from shaders/.\n");
    for source in glsl::list(&shader_dir).into_iter().filter(|p| glsl::stage_of(p).is_some()) {
        println!("cargo:rerun-if-changed={}", source.display());
        let words = match glsl::compile(&compiler, &source, &[&include_dir, &generated], &[]) {
            Ok(words) => words,
            Err(message) => {
                failures.push(message);
                continue;
            }
        };
        let file = source.file_name().expect("listed files have names").to_string_lossy().into_owned();
        table += &embed(&out_dir, &file, &ident(&file), &words);
    }
    // The forward pass's stages once per set of varyings a pipeline can take (src/model/shading/varyings.rs says which
    // and why), the primitive-id AOV's fragment module, the benchmark's uber shader (one pipeline branching on a
    // push constant, every varying) and its separate modules (the variant compiled in by #define, with the
    // varyings of the variant and of a textured or untextured object).
    let mut modules = Modules {
        compiler: &compiler,
        shader_dir: &shader_dir,
        generated: &generated,
        out_dir: &out_dir,
        failures: &mut failures,
    };
    let sets = Varyings::every_set();
    table += &modules.by_set("forward.vert", &sets.vertex);
    table += &modules.by_set("forward.frag", &sets.fragment);
    table += &modules.by_set("flat.geom", &sets.geometry);
    // Flat's vertex stage for devices without geometry shaders: it reads the mesh and averages the face itself.
    table += &modules.by_set_as("forward.vert", &sets.pulled, "_PULLED", &[("PULLED", "1".into())]);
    // The primitive-id AOV reads no varying and has a module of its own (see forward.frag).
    let primitive =
        modules.compile("forward.frag", "primitive", &[set_define(Varyings::NONE), ("PRIMITIVE_AOV", "1".into())]);
    table += &format!(
        "/// The primitive-id AOV's fragment module.\npub const FORWARD_FRAG_PRIMITIVE: &[u8] = {primitive};\n"
    );
    // Without geometry shaders no fragment stage reads gl_PrimitiveID: a pulled vertex stage hands it on.
    let pulled = [set_define(Varyings::NONE), ("PRIMITIVE_AOV", "1".into()), ("PULLED", "1".into())];
    let vert = modules.compile("forward.vert", "primitive-pulled", &pulled);
    let pulled = [set_define(Varyings::NONE), ("PRIMITIVE_AOV", "1".into()), ("PULLED_PRIMITIVE", "1".into())];
    let frag = modules.compile("forward.frag", "primitive-pulled", &pulled);
    table += &format!(
        "/// The primitive-id AOV's vertex module without geometry shaders.\npub const FORWARD_VERT_PRIMITIVE_PULLED: &[u8] = {vert};\n/// The primitive-id AOV's fragment module without geometry shaders.\npub const FORWARD_FRAG_PRIMITIVE_PULLED: &[u8] = {frag};\n"
    );
    for stage in ["forward.vert", "forward.frag"] {
        let ident = ident(stage);
        let uber = modules.compile(stage, "uber", &[("UBER", "1".into())]);
        table += &format!("/// `shaders/{stage}` as the uber shader.\npub const {ident}_UBER: &[u8] = {uber};\n");
        let mut separate = Vec::new();
        for interpolation in 0..VALUE_COUNTS[0] {
            for reflection in 0..VALUE_COUNTS[1] {
                let pair: Vec<String> = [false, true]
                    .into_iter()
                    .map(|textured| {
                        let fragment = Varyings::fragment(
                            interpolation,
                            reflection,
                            0,
                            SurfaceInputs { textured, ..SurfaceInputs::PLAIN },
                        );
                        let set = if stage == "forward.vert" { fragment.vertex(reflection, false) } else { fragment };
                        let defines = [
                            ("SEPARATE_INTERPOLATION", format!("{interpolation}u")),
                            ("SEPARATE_REFLECTION", format!("{reflection}u")),
                            set_define(set),
                        ];
                        let tag = format!("separate-{interpolation}-{reflection}-{}", textured as u8);
                        modules.compile(stage, &tag, &defines)
                    })
                    .collect();
                separate.push(format!("[{}]", pair.join(", ")));
            }
        }
        writeln!(
            table,
            "/// `shaders/{stage}` per variant (index interpolation * {} + reflection) and untextured / textured object, chosen by #define.\npub const {ident}_SEPARATE: [[&[u8]; 2]; {}] = [{}];",
            VALUE_COUNTS[1],
            separate.len(),
            separate.join(", ")
        )
        .expect("writing to a String cannot fail");
    }
    if !failures.is_empty() {
        for line in failures.iter().flat_map(|m| m.lines()) {
            println!("cargo:warning={line}");
            eprintln!("{line}");
        }
        eprintln!("error: {} shader(s) failed to compile", failures.len());
        std::process::exit(1);
    }
    fs::write(out_dir.join("shaders.rs"), table).expect("cannot write shaders.rs");
    git_revision(&root);
    truth_digest(&root, &shader_dir);
}

/// A digest of what a measured error depends on in the source — the shaders and the exact reference's code — for
/// caches of measurements (the live planner's error models): FNV-1a over the files' bytes.
fn truth_digest(root: &std::path::Path, shader_dir: &std::path::Path) {
    let mut files = glsl::list(shader_dir);
    files.extend(glsl::list(&shader_dir.join("include")));
    for file in ["src/model/shading/oracle.rs", "src/studies/truth/reference.rs", "src/studies/truth/shapes.rs"] {
        let path = root.join(file);
        println!("cargo:rerun-if-changed={}", path.display());
        files.push(path);
    }
    files.sort();
    let mut hash: u64 = 0xcbf2_9ce4_8422_2325;
    for file in &files {
        for &b in fs::read(file).unwrap_or_default().iter() {
            hash = (hash ^ u64::from(b)).wrapping_mul(0x0100_0000_01b3);
        }
    }
    println!("cargo:rustc-env=SHADELAB_TRUTH_DIGEST={hash:016x}");
}

/// Passes the checkout's revision to the benchmark report (`unknown` outside a git checkout).
fn git_revision(root: &std::path::Path) {
    let git = root.join(".git");
    if git.join("HEAD").exists() {
        println!("cargo:rerun-if-changed={}", git.join("HEAD").display());
        if let Ok(head) = fs::read_to_string(git.join("HEAD"))
            && let Some(reference) = head.trim().strip_prefix("ref: ")
        {
            let path = git.join(reference);
            if path.exists() {
                println!("cargo:rerun-if-changed={}", path.display());
            }
        }
    }
    let revision = std::process::Command::new("git")
        .args(["rev-parse", "--short=12", "HEAD"])
        .current_dir(root)
        .output()
        .ok()
        .filter(|o| o.status.success())
        .map(|o| String::from_utf8_lossy(&o.stdout).trim().to_string())
        .filter(|r| !r.is_empty())
        .unwrap_or_else(|| "unknown".into());
    println!("cargo:rustc-env=SHADELAB_GIT_REVISION={revision}");
}
