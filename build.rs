//! Compiles every shader stage in `glsl/` to SPIR-V with shaderc (glslang) and embeds it.
//!
//! `#include "x.glsl"` resolves against `glsl/`. A GLSL error fails the build with the file, the
//! line and the compiler's message. The result is `$OUT_DIR/shaders.rs`: one `pub static NAME:
//! &[u32]` per stage, named after the file (`phong.frag` becomes `PHONG_FRAG`); the stages in
//! `examples/shaders/` (an engine's own, including `lighting.glsl`) go to
//! `$OUT_DIR/example_shaders.rs`, which only the examples and tests include. The stages are
//! compiled on every core at once: the build waits for them.

use std::fmt::Write as _;
// Links the system's shaderc with what it needs (crates/shaderc-link).
use vkshade_shaderc_link as _;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};

// The compile options vkshade uses at run time too (`vk::Folder`).
#[path = "src/vk/glsl_options.rs"]
mod glsl_options;

fn main() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let glsl = root.join("glsl");
    println!("cargo:rerun-if-changed={}", glsl.display());
    let out_dir = PathBuf::from(std::env::var("OUT_DIR").unwrap());

    let mut shaders = compile_dir(&glsl, &glsl);
    // The stages by file name, and every file's text (what a folder of GLSL read at run time
    // falls back to).
    let mut files: Vec<PathBuf> = std::fs::read_dir(&glsl).unwrap().map(|e| e.unwrap().path()).collect();
    files.sort();
    shaders += "/// Each stage's SPIR-V, by its file name.\npub static STAGES: &[(&str, &[u32])] = &[\n";
    for path in files.iter().filter(|p| glsl_options::stage_kind(&p.display().to_string()).is_some()) {
        let name = path.file_name().unwrap().to_string_lossy();
        writeln!(shaders, "    ({name:?}, {}),", ident(&name)).unwrap();
    }
    shaders += "];\n/// Each file's GLSL, by its name.\npub static SOURCES: &[(&str, &str)] = &[\n";
    for path in &files {
        writeln!(shaders, "    ({:?}, include_str!({:?})),", path.file_name().unwrap().to_string_lossy(), path.display().to_string()).unwrap();
    }
    shaders += "];\n";
    std::fs::write(out_dir.join("shaders.rs"), shaders).expect("cannot write the generated shaders");
    // The examples' own shaders (an engine's, including lighting.glsl), for the examples and tests.
    let examples = root.join("examples/shaders");
    println!("cargo:rerun-if-changed={}", examples.display());
    let example_shaders = compile_dir(&examples, &glsl);
    std::fs::write(out_dir.join("example_shaders.rs"), example_shaders).expect("cannot write the generated shaders");
}

/// The Rust name of a stage's SPIR-V: `phong.frag` is `PHONG_FRAG`.
fn ident(file_name: &str) -> String {
    file_name.replace('.', "_").to_uppercase()
}

/// Every stage in `dir` (its includes from `include_dir`), as `pub static NAME: &[u32]` lines in
/// file order; a GLSL error fails the build.
fn compile_dir(dir: &Path, include_dir: &Path) -> String {
    let mut stages: Vec<PathBuf> = std::fs::read_dir(dir)
        .unwrap_or_else(|e| panic!("cannot read {}: {e}", dir.display()))
        .map(|entry| entry.expect("a readable folder entry").path())
        .filter(|path| glsl_options::stage_kind(&path.display().to_string()).is_some())
        .collect();
    stages.sort();
    for path in &stages {
        println!("cargo:rerun-if-changed={}", path.display());
    }

    // Each thread its own compiler, taking the next stage until none is left.
    let next = AtomicUsize::new(0);
    let threads = std::thread::available_parallelism().map_or(1, |n| n.get()).min(stages.len().max(1));
    let mut compiled: Vec<(usize, Result<Vec<u32>, Vec<String>>)> = std::thread::scope(|scope| {
        let workers: Vec<_> = (0..threads)
            .map(|_| {
                scope.spawn(|| {
                    let compiler = shaderc::Compiler::new().expect("shaderc: cannot create a compiler");
                    let options = glsl_options::compile_options(|name| {
                        let path = include_dir.join(name);
                        std::fs::read_to_string(&path).map(|text| (path.display().to_string(), text)).map_err(|e| e.to_string())
                    });
                    let mut done = Vec::new();
                    loop {
                        let i = next.fetch_add(1, Ordering::Relaxed);
                        let Some(path) = stages.get(i) else { return done };
                        let source = std::fs::read_to_string(path).expect("cannot read shader");
                        let kind = glsl_options::stage_kind(&path.display().to_string()).unwrap();
                        let result = compiler.compile_into_spirv(&source, kind, &path.display().to_string(), "main", Some(&options));
                        done.push((i, result.map(|a| a.as_binary().to_vec()).map_err(|e| glsl_options::error_lines(&e))));
                    }
                })
            })
            .collect();
        workers.into_iter().flat_map(|w| w.join().expect("a shader compiler thread panicked")).collect()
    });
    compiled.sort_by_key(|(i, _)| *i);

    let folder = dir.file_name().unwrap().to_string_lossy();
    let mut out = format!("// Generated by build.rs from {folder}/: SPIR-V words of each shader stage.\n");
    let mut failures = Vec::new();
    for (i, result) in compiled {
        let name = stages[i].file_name().unwrap().to_string_lossy().into_owned();
        match result {
            Ok(words) => writeln!(out, "/// The SPIR-V of `{folder}/{name}`.\npub static {}: &[u32] = &{words:?};", ident(&name)).unwrap(),
            // An error in a shared include shows once, not once per stage that includes it.
            Err(lines) => failures.extend(lines),
        }
    }
    if !failures.is_empty() {
        failures.sort();
        failures.dedup();
        for failure in &failures {
            println!("cargo:warning={failure}");
        }
        panic!("GLSL compilation failed:\n{}", failures.join("\n"));
    }
    out
}
