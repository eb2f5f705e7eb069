//! `vkshade watch`: renders a scene again whenever its file (or a file it reads) changes, or
//! with `--shaders DIR` a GLSL file in DIR, keeping the last good image when an edit is broken.

use std::collections::HashSet;
use std::path::{Path, PathBuf};
use std::sync::mpsc;
use std::time::{Duration, Instant};

use clap::Args;
use notify::Watcher as _;

use super::{bad_input, renderer, runtime, DeviceArgs, Failure, Overrides};
use vkshade::Renderer;

#[derive(Args)]
pub(crate) struct WatchArgs {
    /// The scene file (TOML) or glTF file to watch.
    pub(crate) scene: PathBuf,
    /// Where to write each frame: .png or .exr, replaced only by a complete, good frame.
    #[arg(short, long, default_value = "frame.png")]
    pub(crate) output: PathBuf,
    #[command(flatten)]
    pub(crate) overrides: Overrides,
    #[command(flatten)]
    pub(crate) device: DeviceArgs,
}

/// Edits arrive as several events (a write, a rename into place): wait this long for the rest.
const SETTLE: Duration = Duration::from_millis(50);

/// Runs until interrupted. A scene that cannot be read or rendered is reported with its
/// `file:line:col` on standard error, GLSL that does not compile with its `file:line`; the last
/// good image stays. What no edit can mend ends it at once, with exit 2: a scene that is not
/// there to start from, an output that is the scene or cannot be written.
pub(crate) fn watch(args: WatchArgs) -> Result<(), Failure> {
    match std::fs::metadata(&args.scene) {
        Ok(m) if m.is_file() => {}
        Ok(_) => return Err(bad_input(anyhow::anyhow!("{}: is not a regular file; watch needs a scene file", args.scene.display()))),
        Err(e) => return Err(bad_input(anyhow::anyhow!("{}: {e}; watch needs a scene file to start from", args.scene.display()))),
    }
    vkshade::output::Destination::resolve(&args.output, std::slice::from_ref(&args.scene)).map_err(bad_input)?;
    let mut renderer = renderer(&args.device, args.overrides.budget())?;
    let (events, changes) = mpsc::channel();
    let mut watcher = notify::recommended_watcher(move |event: notify::Result<notify::Event>| {
        use notify::event::{EventKind, ModifyKind};
        // What changes a file's content: not reading it (vkshade's own reads are events too),
        // nor its times or permissions.
        match event {
            Ok(event) if matches!(event.kind, EventKind::Create(_) | EventKind::Remove(_) | EventKind::Modify(ModifyKind::Data(_) | ModifyKind::Name(_) | ModifyKind::Any)) => {
                let _ = events.send(event.paths);
            }
            _ => {}
        }
    })
    .map_err(runtime)?;
    // The folders of what the scene reads are watched, not the files: an editor that saves by
    // renaming a new file into place would end a file's watch.
    let mut inputs: HashSet<PathBuf> = HashSet::from([absolute(&args.scene)]);
    let mut folders: HashSet<PathBuf> = HashSet::new();
    let shaders = args.device.shaders.as_deref().map(absolute);
    if let Some(dir) = &shaders {
        watcher.watch(dir, notify::RecursiveMode::NonRecursive).map_err(runtime)?;
        folders.insert(dir.clone());
    }
    let mut written = false;
    loop {
        let start = Instant::now();
        let result = render_once(&args, &mut renderer);
        if let Ok((read, _)) = &result {
            inputs.extend(read.iter().map(|p| absolute(p)));
        }
        // Watched before the frame is announced: an edit made as soon as it is seen is caught.
        for folder in inputs.iter().filter_map(|p| p.parent()) {
            if folders.insert(folder.to_path_buf()) {
                watcher.watch(folder, notify::RecursiveMode::NonRecursive).map_err(runtime)?;
            }
        }
        let output = args.output.display();
        match result {
            Ok((_, size)) => {
                written = true;
                outln!("{} -> {output}: {}x{}, {:.2} s", args.scene.display(), size.0, size.1, start.elapsed().as_secs_f64());
            }
            Err(failure) if written => note!("vkshade: error: {}; {output} keeps the last good frame", super::message(&failure.error)),
            Err(failure) => note!("vkshade: error: {}; nothing is written to {output} until the scene renders", super::message(&failure.error)),
        }
        // The next change to one of the inputs or shaders, and whatever follows it closely.
        let in_shaders = |paths: &[PathBuf]| paths.iter().any(|p| shaders.as_ref().is_some_and(|dir| p.parent() == Some(dir.as_path())));
        let mut shaders_changed = false;
        loop {
            let paths = changes.recv().map_err(runtime)?;
            shaders_changed |= in_shaders(&paths);
            if shaders_changed || paths.iter().any(|p| inputs.contains(&absolute(p))) {
                break;
            }
        }
        while let Ok(paths) = changes.recv_timeout(SETTLE) {
            shaders_changed |= in_shaders(&paths);
        }
        if let (true, Some(dir)) = (shaders_changed, &shaders) {
            // Compiled again when the frame needs them.
            match vkshade::vk::Folder::new(dir) {
                // SAFETY: as for `--shaders` in `cli::renderer`: the user's edit of glsl/.
                Ok(folder) => unsafe { renderer.set_shaders(Some(folder)) },
                Err(e) => note!("vkshade: error: --shaders: {e}"),
            }
        }
    }
}

/// One frame of the scene as it is now, written to the output; the files it read, and its size.
fn render_once(args: &WatchArgs, renderer: &mut Renderer) -> Result<(Vec<PathBuf>, (u32, u32)), Failure> {
    let mut scene = super::load(&args.scene, &args.overrides)?;
    let destination = super::destination(&args.output, &mut scene, std::slice::from_ref(&args.scene))?;
    let choice = renderer.choose(&scene, vkshade::render::accuracy::Views::Camera, Some(1));
    let frame = choice.and_then(|choice| renderer.prepare_chosen(&scene, choice)).and_then(|p| p.draw()).map_err(super::render_failure)?;
    if frame.non_finite() > 0 && !scene.shading.literal {
        return Err(runtime(vkshade::Error::NonFinite { count: frame.non_finite() }));
    }
    frame.save_to(&destination).map_err(runtime)?;
    Ok((scene.inputs.clone(), (frame.width(), frame.height())))
}

fn absolute(path: &Path) -> PathBuf {
    std::path::absolute(path).unwrap_or_else(|_| path.to_path_buf())
}
