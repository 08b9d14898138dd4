//! The shader build as build.rs runs it: includes resolve, and a broken shader reports every error with its
//! file and line (warnings count as errors).

#[path = "../build/glsl.rs"]
mod glsl;

use std::path::Path;

fn scratch(name: &str, files: &[(&str, &str)]) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("shadelab-glsl-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(dir.join("include")).unwrap();
    for (path, text) in files {
        std::fs::write(dir.join(path), text).unwrap();
    }
    dir
}

#[test]
fn every_project_shader_compiles_and_includes_resolve() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("shaders");
    let compiler = shaderc::Compiler::new().unwrap();
    let sources: Vec<_> = glsl::list(&root).into_iter().filter(|p| glsl::stage_of(p).is_some()).collect();
    assert!(sources.len() >= 3, "forward.vert, forward.frag and flat.geom expected");
    for source in sources {
        let spv = glsl::compile(&compiler, &source, &[&root.join("include")], &[]).unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(&spv[..4], &0x0723_0203u32.to_le_bytes(), "{}: not SPIR-V", source.display());
    }
}

#[test]
fn every_error_is_reported_with_file_and_line() {
    let dir = scratch(
        "errors",
        &[
            ("include/lib.glsl", "float helper() {\n    return undefined_a;\n}\n"),
            (
                "bad.frag",
                "#version 460\n#include \"lib.glsl\"\nlayout(location = 0) out vec4 c;\nvoid main() {\n    c = vec4(undefined_b);\n}\n",
            ),
        ],
    );
    let compiler = shaderc::Compiler::new().unwrap();
    let err = glsl::compile(&compiler, &dir.join("bad.frag"), &[&dir.join("include")], &[]).unwrap_err();
    let lib = format!("{}:2: error:", dir.join("include/lib.glsl").display());
    let bad = format!("{}:5: error:", dir.join("bad.frag").display());
    assert!(err.contains(&lib) && err.contains("undefined_a"), "include error not located:\n{err}");
    assert!(err.contains(&bad) && err.contains("undefined_b"), "second error missing:\n{err}");
}

#[test]
fn a_missing_include_and_a_warning_fail_the_build() {
    let dir = scratch(
        "warn",
        &[
            ("missing.vert", "#version 460\n#include \"nowhere.glsl\"\nvoid main() {}\n"),
            ("warn.vert", "#version 460\n#extension GL_GOOGLE_no_such_extension : warn\nvoid main() {}\n"),
        ],
    );
    let compiler = shaderc::Compiler::new().unwrap();
    let err = glsl::compile(&compiler, &dir.join("missing.vert"), &[&dir.join("include")], &[]).unwrap_err();
    assert!(err.contains("nowhere.glsl") && err.contains("missing.vert:2"), "{err}");
    let err = glsl::compile(&compiler, &dir.join("warn.vert"), &[&dir.join("include")], &[]).unwrap_err();
    assert!(err.contains("warn.vert:2"), "a warning did not fail the compile: {err}");
}
