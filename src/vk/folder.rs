//! GLSL read from a folder and compiled in the process (feature `runtime-glsl`), with the options
//! build.rs compiles `glsl/` with.

use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::sync::Arc;

use super::shaders::SOURCES;
use crate::error::{Error, Result};

#[path = "glsl_options.rs"]
mod glsl_options;

/// The GLSL of a folder, compiled at run time with the options build.rs uses. A file the folder
/// lacks is `glsl/`'s own, as built into the binary: a folder holding only an edited
/// `lighting.glsl` changes every stage that includes it. Stages are compiled when first asked
/// for, and kept.
pub struct Folder {
    dir: PathBuf,
    compiler: shaderc::Compiler,
    compiled: HashMap<String, Arc<Vec<u32>>>,
}

impl Folder {
    /// The shaders of `dir`, which must be a folder; nothing is read yet.
    pub fn new(dir: &Path) -> Result<Folder> {
        if !dir.is_dir() {
            let error = std::io::Error::new(std::io::ErrorKind::NotFound, "not a folder of GLSL files");
            return Err(Error::Io { path: dir.to_path_buf(), error });
        }
        let compiler = shaderc::Compiler::new().map_err(|e| Error::Glsl { lines: vec![format!("shaderc: cannot create a compiler: {e}")] })?;
        Ok(Folder { dir: dir.to_path_buf(), compiler, compiled: HashMap::new() })
    }

    /// The folder.
    pub fn dir(&self) -> &Path {
        &self.dir
    }

    /// The SPIR-V of stage `name` (`phong.frag`), compiled from the folder's file or, where it
    /// has none, from `glsl/`'s; a GLSL error is `Error::Glsl`, with each message's file and line.
    pub fn stage(&mut self, name: &str) -> Result<Arc<Vec<u32>>> {
        if let Some(words) = self.compiled.get(name) {
            return Ok(Arc::clone(words));
        }
        let kind = glsl_options::stage_kind(name).ok_or_else(|| Error::Glsl { lines: vec![format!("{name}: not a shader stage")] })?;
        let dir = self.dir.clone();
        let (path, text) = source(&dir, name).map_err(|e| Error::Glsl { lines: vec![format!("{name}: {e}")] })?;
        let options = glsl_options::compile_options(move |include| source(&dir, include));
        let artifact = self
            .compiler
            .compile_into_spirv(&text, kind, &path, "main", Some(&options))
            .map_err(|e| Error::Glsl { lines: glsl_options::error_lines(&e) })?;
        let words = Arc::new(artifact.as_binary().to_vec());
        self.compiled.insert(name.to_string(), Arc::clone(&words));
        Ok(words)
    }
}

/// The file `name` of `dir`, else of `glsl/` as built in: its name as messages give it, and its text.
fn source(dir: &Path, name: &str) -> std::result::Result<(String, String), String> {
    let path = dir.join(name);
    match std::fs::read_to_string(&path) {
        Ok(text) => Ok((path.display().to_string(), text)),
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => match SOURCES.iter().find(|s| s.0 == name) {
            Some((_, text)) => Ok((format!("glsl/{name} (built in)"), text.to_string())),
            None => Err(format!("{} not found, and glsl/ has no such file", path.display())),
        },
        Err(e) => Err(format!("{}: {e}", path.display())),
    }
}
