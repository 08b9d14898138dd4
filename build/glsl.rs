//! GLSL → SPIR-V with shaderc, shared by build.rs and the tests of the shader build: Vulkan 1.3 target,
//! `#include` resolved from include folders searched in order, warnings treated as errors, every message kept with file:line.

use std::path::{Path, PathBuf};

/// File endings that are shader stages, and their kinds.
pub const STAGES: &[(&str, shaderc::ShaderKind)] = &[
    ("vert", shaderc::ShaderKind::Vertex),
    ("frag", shaderc::ShaderKind::Fragment),
    ("geom", shaderc::ShaderKind::Geometry),
    ("comp", shaderc::ShaderKind::Compute),
];

/// The stage of a shader source, from its file ending.
pub fn stage_of(path: &Path) -> Option<shaderc::ShaderKind> {
    let ext = path.extension()?.to_str()?;
    STAGES.iter().find(|(e, _)| *e == ext).map(|(_, kind)| *kind)
}

/// Regular files of a folder, sorted; none when it is missing.
pub fn list(dir: &Path) -> Vec<PathBuf> {
    let Ok(entries) = std::fs::read_dir(dir) else { return Vec::new() };
    let mut files: Vec<PathBuf> = entries.filter_map(|e| e.ok().map(|e| e.path())).filter(|p| p.is_file()).collect();
    files.sort();
    files
}

/// Compiles one stage with `defines` (`NAME`, value) set; on failure returns shaderc's messages, one
/// `file:line: error: …` per line.
pub fn compile(
    compiler: &shaderc::Compiler,
    source: &Path,
    include_dirs: &[&Path],
    defines: &[(&str, &str)],
) -> Result<Vec<u8>, String> {
    let name = source.display().to_string();
    let text = std::fs::read_to_string(source).map_err(|e| format!("{name}: cannot read: {e}"))?;
    let kind = stage_of(source).ok_or_else(|| format!("{name}: not a shader stage (.vert, .frag, .geom, .comp)"))?;
    let mut options = shaderc::CompileOptions::new().map_err(|e| format!("shaderc options: {e}"))?;
    // Vulkan 1.2 (SPIR-V 1.5): the oldest version shadelab runs on takes the same modules.
    options.set_target_env(shaderc::TargetEnv::Vulkan, shaderc::EnvVersion::Vulkan1_2 as u32);
    options.set_source_language(shaderc::SourceLanguage::GLSL);
    options.set_warnings_as_errors();
    options.set_generate_debug_info();
    options.set_optimization_level(shaderc::OptimizationLevel::Performance);
    for (name, value) in defines {
        options.add_macro_definition(name, Some(value));
    }
    let include_dirs: Vec<std::path::PathBuf> = include_dirs.iter().map(|d| d.to_path_buf()).collect();
    options.set_include_callback(move |requested, _kind, from, _depth| {
        let found = include_dirs.iter().map(|d| d.join(requested)).find(|p| p.is_file());
        let Some(path) = found else {
            let looked: Vec<String> = include_dirs.iter().map(|d| d.display().to_string()).collect();
            return Err(format!("{from}: cannot include {requested:?} (looked in {})", looked.join(", ")));
        };
        let content = std::fs::read_to_string(&path).map_err(|e| format!("{from}: cannot read {requested:?}: {e}"))?;
        Ok(shaderc::ResolvedInclude { resolved_name: path.display().to_string(), content })
    });
    compiler.compile_into_spirv(&text, kind, &name, "main", Some(&options)).map(|a| a.as_binary_u8().to_vec()).map_err(
        |e| match e {
            shaderc::Error::CompilationError(_, messages) => messages.trim_end().to_string(),
            other => format!("{name}: {other}"),
        },
    )
}
