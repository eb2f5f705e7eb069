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
    /// The shaders of `dir`, which must be a folder. Each of its files that takes the place of
    /// one of `glsl/`'s is read once now, so that one that cannot be (a folder, a device, a FIFO,
    /// over [`MAX_GLSL_BYTES`], not UTF-8) is refused here, as `Error::InvalidArgument`.
    pub fn new(dir: &Path) -> Result<Folder> {
        if !dir.is_dir() {
            let error = std::io::Error::new(std::io::ErrorKind::NotFound, "not a folder of GLSL files");
            return Err(Error::Io { path: dir.to_path_buf(), error });
        }
        for (name, _) in SOURCES {
            if std::fs::symlink_metadata(dir.join(name)).is_ok() {
                source(dir, name).map_err(|message| Error::InvalidArgument { message })?;
            }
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

/// The most a GLSL file of the folder may hold: far more than any shader, far less than a
/// link to a device that never ends (`/dev/zero`) would make the process take.
pub const MAX_GLSL_BYTES: u64 = 4 << 20;

/// The file `name` of `dir`, else of `glsl/` as built in: its name as messages give it, and its
/// text. Only a regular file (or a link to one) of at most [`MAX_GLSL_BYTES`] is read.
fn source(dir: &Path, name: &str) -> std::result::Result<(String, String), String> {
    let path = dir.join(name);
    let shown = path.display().to_string();
    match std::fs::metadata(&path) {
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => {
            return match SOURCES.iter().find(|s| s.0 == name) {
                Some((_, text)) => Ok((format!("glsl/{name} (built in)"), text.to_string())),
                None => Err(format!("{shown} not found, and glsl/ has no such file")),
            };
        }
        Err(e) => return Err(format!("{shown}: {e}")),
        Ok(m) if !m.is_file() => {
            return Err(format!("{shown}: is not a regular file (a folder, a device or a FIFO); a shader is a GLSL text file"));
        }
        Ok(_) => {}
    }
    let mut bytes = Vec::new();
    let read = std::fs::File::open(&path).and_then(|f| std::io::Read::read_to_end(&mut std::io::Read::take(f, MAX_GLSL_BYTES + 1), &mut bytes));
    read.map_err(|e| format!("{shown}: {e}"))?;
    if bytes.len() as u64 > MAX_GLSL_BYTES {
        return Err(format!("{shown}: a GLSL file is at most {MAX_GLSL_BYTES} bytes (4 MiB); this one is larger"));
    }
    String::from_utf8(bytes).map(|text| (shown.clone(), text)).map_err(|_| format!("{shown}: is not UTF-8 text"))
}
