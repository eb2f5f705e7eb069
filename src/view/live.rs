//! The scene as its files say, read again when one of them changes: the scene file, the glTF
//! files and textures it reads, and the `--shaders` folder's GLSL. The files are looked at a
//! few times a second (their size and modification time), as `vkshade watch` hears of them.

use std::path::{Path, PathBuf};
use std::time::{Duration, Instant, SystemTime};

use crate::error::Result;
use crate::model::LoadOptions;
use crate::scene::{self, Scene};

/// How often the files are looked at.
const EVERY: Duration = Duration::from_millis(200);

/// A scene file, or a glTF file read as the scene its text makes (`model_scene_text`).
pub(crate) fn is_model(path: &Path) -> bool {
    path.extension().and_then(|e| e.to_str()).is_some_and(|e| e.eq_ignore_ascii_case("gltf") || e.eq_ignore_ascii_case("glb"))
}

/// The scene at `path` (None: the default scene), and the scene file's text it was read from
/// (a glTF file's made-up text).
pub(crate) fn load(path: Option<&Path>, options: &LoadOptions, budget: Option<Option<f64>>) -> Result<(Scene, String)> {
    let (mut scene, text) = read(path, options)?;
    match budget {
        Some(Some(steps)) => scene.output.error_budget = Some(steps),
        Some(None) => (scene.output.error_budget, scene.output.default_budget) = (None, false),
        None => {}
    }
    Ok((scene, text))
}

fn read(path: Option<&Path>, options: &LoadOptions) -> Result<(Scene, String)> {
    let Some(path) = path else { return Ok((Scene::default_scene(), scene::DEFAULT_SCENE.to_string())) };
    let name = path.display().to_string();
    if is_model(path) {
        let text = scene::model_scene_text(path, None, options)?;
        // The made-up text's mesh path is the file's name, read from its folder (the name's).
        let scene = scene::from_str_with(&text, &name, options)?;
        return Ok((scene, text));
    }
    let text = scene::read_text(path)?;
    let mut scene = scene::from_str_with(&text, &name, options)?;
    scene.inputs.insert(0, path.to_path_buf());
    Ok((scene, text))
}

/// What was last seen of each watched file: its size and modification time (None: missing).
#[derive(Default)]
pub(crate) struct Watched {
    files: Vec<(PathBuf, Option<(u64, SystemTime)>)>,
    shaders: Option<(PathBuf, Vec<(PathBuf, Option<(u64, SystemTime)>)>)>,
    last_look: Option<Instant>,
}

/// What changed.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub(crate) struct Changed {
    pub(crate) scene: bool,
    pub(crate) shaders: bool,
}

fn stamp(path: &Path) -> Option<(u64, SystemTime)> {
    let m = std::fs::metadata(path).ok()?;
    Some((m.len(), m.modified().ok()?))
}

fn folder_stamps(dir: &Path) -> Vec<(PathBuf, Option<(u64, SystemTime)>)> {
    let mut files: Vec<PathBuf> = std::fs::read_dir(dir).map(|d| d.filter_map(|e| e.ok().map(|e| e.path())).collect()).unwrap_or_default();
    files.sort();
    files.into_iter().map(|p| { let s = stamp(&p); (p, s) }).collect()
}

impl Watched {
    /// Watches `files` (what the scene read; on a failed read, at least the scene file) from now.
    pub(crate) fn set_files(&mut self, files: &[PathBuf]) {
        self.files = files.iter().map(|p| (p.clone(), stamp(p))).collect();
    }

    /// Watches the GLSL folder from now.
    pub(crate) fn set_shaders(&mut self, dir: &Path) {
        self.shaders = Some((dir.to_path_buf(), folder_stamps(dir)));
    }

    /// What changed since the last look, looking at most every 200 ms.
    pub(crate) fn poll(&mut self) -> Changed {
        if self.last_look.is_some_and(|t| t.elapsed() < EVERY) {
            return Changed::default();
        }
        self.last_look = Some(Instant::now());
        let mut changed = Changed::default();
        for (path, seen) in &mut self.files {
            let now = stamp(path);
            if now != *seen {
                *seen = now;
                changed.scene = true;
            }
        }
        if let Some((dir, seen)) = &mut self.shaders {
            let now = folder_stamps(dir);
            if now != *seen {
                *seen = now;
                changed.shaders = true;
            }
        }
        changed
    }
}
