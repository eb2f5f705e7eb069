//! How vkshade compiles GLSL with shaderc: the same options at build time (build.rs, which
//! includes this file) and at run time (`vk::Folder`), so a stage compiled from an
//! unchanged file is the SPIR-V built into the binary.

/// A stage's kind, from its file name's extension.
pub fn stage_kind(name: &str) -> Option<shaderc::ShaderKind> {
    match name.rsplit('.').next()? {
        "vert" => Some(shaderc::ShaderKind::Vertex),
        "frag" => Some(shaderc::ShaderKind::Fragment),
        "geom" => Some(shaderc::ShaderKind::Geometry),
        "comp" => Some(shaderc::ShaderKind::Compute),
        _ => None,
    }
}

/// Vulkan 1.1 GLSL, optimised for performance, warnings as errors; `#include "x"` is what
/// `include(x)` gives: the file's resolved name and its text, or why there is none.
pub fn compile_options<'a>(
    include: impl Fn(&str) -> Result<(String, String), String> + 'a,
) -> shaderc::CompileOptions<'a> {
    let mut options = shaderc::CompileOptions::new().expect("shaderc: cannot create options");
    options.set_target_env(shaderc::TargetEnv::Vulkan, shaderc::EnvVersion::Vulkan1_1 as u32);
    options.set_source_language(shaderc::SourceLanguage::GLSL);
    options.set_optimization_level(shaderc::OptimizationLevel::Performance);
    options.set_warnings_as_errors();
    options.set_include_callback(move |name, _kind, from, _depth| {
        include(name)
            .map(|(resolved_name, content)| shaderc::ResolvedInclude { resolved_name, content })
            .map_err(|e| format!("{from}: cannot include \"{name}\": {e}"))
    });
    options
}

/// The lines of a shaderc error that say where and what (`path:line: error: ...`), each once.
pub fn error_lines(error: &shaderc::Error) -> Vec<String> {
    let mut lines: Vec<String> = error
        .to_string()
        .lines()
        .map(str::trim)
        .filter(|l| l.contains(": error") || l.contains(": warning"))
        .map(String::from)
        .collect();
    if lines.is_empty() {
        lines.push(error.to_string());
    }
    lines.dedup();
    lines
}
