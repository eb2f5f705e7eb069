//! What the commands share: their device and scene options, loading a scene with them, starting
//! the renderer, and the failures and exit codes.

use std::path::Path;

use vkshade::{Options, Renderer, Scene, Validation};

/// print!, for standard output (see [`write_stdout`]).
macro_rules! out {
    ($($arg:tt)*) => { $crate::cli::write_stdout(format_args!($($arg)*)) };
}

/// println!, as [`out!`].
macro_rules! outln {
    ($($arg:tt)*) => { $crate::cli::write_stdout(format_args!("{}\n", format_args!($($arg)*))) };
}

/// eprintln!, but a standard error that cannot be written (closed, full) is not a panic: there
/// is nowhere left to say anything. Nothing is said once a signal is ending the run: its own
/// line says what the run leaves, and what fails meanwhile fails because of it.
macro_rules! note {
    ($($arg:tt)*) => {{
        use std::io::Write as _;
        if $crate::cli::STOPPING.load(std::sync::atomic::Ordering::SeqCst) == 0 {
            let _ = writeln!(std::io::stderr(), $($arg)*);
        }
    }};
}

/// The signal that is ending the run, once one has arrived (0 until then).
pub(crate) static STOPPING: std::sync::atomic::AtomicI32 = std::sync::atomic::AtomicI32::new(0);

pub mod bench;
pub mod capture;
pub mod compare;
pub mod render;
pub mod sheet;
pub mod study;
pub mod watch;
#[cfg(feature = "viewer")]
pub mod view;
pub mod args;
mod scene;

pub(crate) use args::{default_memory_budget, DeviceArgs, Overrides, ValidationArg};
pub(crate) use scene::{is_model, load, model_scene};

/// A failure and the exit code it maps to.
pub(crate) struct Failure {
    pub(crate) code: u8,
    pub(crate) error: anyhow::Error,
}

/// Writes to standard output. The first failure to (a pipe whose reader has gone: `plan |
/// head -1`; a full disk) stops what goes there and nothing else: the run goes on, and
/// [`stdout_failure`] says at its end whether the failure costs the exit status.
pub(crate) fn write_stdout(args: std::fmt::Arguments) {
    use std::io::Write as _;
    let mut failed = STDOUT_FAILED.lock().unwrap_or_else(|p| p.into_inner());
    if failed.is_none() {
        let mut stdout = std::io::stdout().lock();
        *failed = stdout.write_fmt(args).and_then(|()| stdout.flush()).err();
    }
}

static STDOUT_FAILED: std::sync::Mutex<Option<std::io::Error>> = std::sync::Mutex::new(None);

/// How standard output ended: a reader that went away (a closed pipe) costs nothing, since
/// what was asked for was made; any other failure to write it is exit 1.
pub(crate) fn stdout_failure() -> Option<Failure> {
    let failed = STDOUT_FAILED.lock().unwrap_or_else(|p| p.into_inner());
    let error = failed.as_ref().filter(|e| e.kind() != std::io::ErrorKind::BrokenPipe)?;
    Some(runtime(anyhow::anyhow!("cannot write to standard output: {error}")))
}

/// The error and its causes, each said once: an error that names its cause in its own message
/// is not followed by the cause again.
pub(crate) fn message(error: &anyhow::Error) -> String {
    let mut message = error.to_string();
    for cause in error.chain().skip(1) {
        let cause = cause.to_string();
        if !message.contains(&cause) {
            message = format!("{message}: {cause}");
        }
    }
    message
}

pub(crate) fn bad_input(error: impl Into<anyhow::Error>) -> Failure {
    Failure { code: 2, error: error.into() }
}

pub(crate) fn runtime(error: impl Into<anyhow::Error>) -> Failure {
    Failure { code: 1, error: error.into() }
}

/// A failure to render: bad input where it is the user's GLSL (`--shaders`), else a runtime one.
pub(crate) fn render_failure(error: vkshade::Error) -> Failure {
    match error {
        vkshade::Error::Glsl { .. } => bad_input(error),
        other => runtime(other),
    }
}

/// `path` checked as the output of `scene` (read from `given`): never one of its inputs. An
/// OpenEXR output makes the scene render in float (RGBA32F).
pub(crate) fn destination(path: &Path, scene: &mut Scene, given: &[std::path::PathBuf]) -> Result<vkshade::output::Destination, Failure> {
    let inputs: Vec<_> = scene.inputs.iter().chain(given).cloned().collect();
    let destination = vkshade::output::Destination::resolve(path, &inputs).map_err(bad_input)?;
    if destination.format == vkshade::output::FileFormat::Exr {
        scene.output.format = vkshade::scene::PixelFormat::Rgba32F;
    }
    Ok(destination)
}

/// On a terminal, a frame that takes more than two seconds shows a spinner with the time it has
/// taken, until the spinner is dropped.
pub(crate) struct Spinner {
    done: std::sync::Arc<std::sync::atomic::AtomicBool>,
    thread: Option<std::thread::JoinHandle<()>>,
}

impl Spinner {
    pub(crate) fn start(what: &'static str) -> Spinner {
        use std::io::IsTerminal as _;
        use std::sync::atomic::Ordering;
        let done = std::sync::Arc::new(std::sync::atomic::AtomicBool::new(false));
        let thread = std::io::stderr().is_terminal().then(|| {
            let done = std::sync::Arc::clone(&done);
            std::thread::spawn(move || {
                let tick = std::time::Duration::from_millis(100);
                let start = std::time::Instant::now();
                while start.elapsed() < std::time::Duration::from_secs(2) {
                    if done.load(Ordering::Relaxed) {
                        return;
                    }
                    std::thread::sleep(tick);
                }
                let style = indicatif::ProgressStyle::with_template("{spinner} {msg} ({elapsed})").expect("a valid template");
                let bar = indicatif::ProgressBar::new_spinner().with_style(style).with_message(what);
                bar.enable_steady_tick(tick);
                while !done.load(Ordering::Relaxed) {
                    std::thread::sleep(tick);
                }
                bar.finish_and_clear();
            })
        });
        Spinner { done, thread }
    }
}

impl Drop for Spinner {
    fn drop(&mut self) {
        self.done.store(true, std::sync::atomic::Ordering::Relaxed);
        if let Some(thread) = self.thread.take() {
            let _ = thread.join();
        }
    }
}

/// Makes `folder` (and its parents) for the files a command writes into it: one that cannot be
/// made (a file is there, a read-only file system) is bad input, found before anything renders.
pub(crate) fn output_folder(folder: &Path) -> Result<(), Failure> {
    std::fs::create_dir_all(folder).map_err(|e| bad_input(anyhow::anyhow!("{}: cannot be made a folder: {e}", folder.display())))
}

/// --validation, else VKSHADE_VALIDATION (1, on, auto, 0, off), else off.
fn validation_choice(device: &DeviceArgs) -> Result<ValidationArg, Failure> {
    if let Some(choice) = device.validation {
        return Ok(choice);
    }
    let Some(value) = std::env::var_os("VKSHADE_VALIDATION") else { return Ok(ValidationArg::Off) };
    match value.to_str().unwrap_or("").to_ascii_lowercase().as_str() {
        "1" | "on" | "true" | "yes" => Ok(ValidationArg::On),
        "auto" => Ok(ValidationArg::Auto),
        "0" | "off" | "false" | "no" | "" => Ok(ValidationArg::Off),
        _ => Err(bad_input(anyhow::anyhow!("VKSHADE_VALIDATION={}: must be 1 (on), auto or 0 (off)", value.to_string_lossy()))),
    }
}

/// The renderer, refusing scenes over `memory_budget` bytes.
pub(crate) fn renderer(device: &DeviceArgs, memory_budget: u64) -> Result<Renderer, Failure> {
    let validation = match validation_choice(device)? {
        ValidationArg::Auto => Validation::IfInstalled,
        ValidationArg::On => Validation::Required,
        ValidationArg::Off => Validation::Off,
    };
    let pipeline_cache_dir = if device.no_pipeline_cache { None } else { cache_dir() };
    let frame_timeout = device.timeout.map(std::time::Duration::from_secs_f64);
    // --device, else VKSHADE_DEVICE: which one chose is what a wrong choice's message names.
    let chosen = match &device.device {
        Some(d) => Some(("--device", d.clone())),
        None => std::env::var("VKSHADE_DEVICE").ok().filter(|d| !d.is_empty()).map(|d| ("VKSHADE_DEVICE", d)),
    };
    let options = Options::default()
        .with_validation(validation)
        .with_uber(device.uber)
        .with_pipeline_cache_dir(pipeline_cache_dir)
        .with_memory_budget(Some(memory_budget))
        .with_frame_timeout(frame_timeout)
        .with_device(chosen.as_ref().map(|c| c.1.clone()));
    let failed = |e: anyhow::Error| runtime(e.context("cannot start Vulkan"));
    let renderer = Renderer::new(options)
        .map_err(|e| match (&e, &chosen, std::env::var_os("VK_DRIVER_FILES")) {
            // A name no device has is bad input, from the switch or the variable alike.
            (vkshade::Error::NoDevice(why), Some((name, _)), _) if why.contains("matches none of") => {
                bad_input(anyhow::anyhow!("{name}: {e}"))
            }
            // The variable limits the loader to the drivers it names: say so, it is often the cause.
            (vkshade::Error::NoDevice(_), _, Some(files)) => failed(anyhow::anyhow!(
                "{e} (VK_DRIVER_FILES={} limits the Vulkan loader to the drivers it names: unset it, or name an installed \
                 driver's file, such as /usr/share/vulkan/icd.d/lvp_icd.x86_64.json)",
                files.to_string_lossy()
            )),
            _ => failed(anyhow::Error::new(e)),
        })?;
    for note in renderer.notes() {
        note!("vkshade: note: {note}");
    }
    let mut renderer = renderer;
    if let Some(dir) = &device.shaders {
        let folder = vkshade::vk::Folder::new(dir).map_err(|e| bad_input(anyhow::anyhow!("--shaders: {e}")))?;
        // SAFETY: the folder is the user's own edit of glsl/ (`--shaders` says so); keeping its
        // interface is theirs, and the validation layer (`--validation on`) reports a mismatch.
        unsafe { renderer.set_shaders(Some(folder)) };
    }
    Ok(renderer)
}

/// The pipeline cache's folder: $XDG_CACHE_HOME/vkshade, else ~/.cache/vkshade (the XDG base
/// directory rules; a relative $XDG_CACHE_HOME is ignored, as they say).
fn cache_dir() -> Option<std::path::PathBuf> {
    let absolute = |v: std::ffi::OsString| Some(std::path::PathBuf::from(v)).filter(|p| p.is_absolute());
    let base = std::env::var_os("XDG_CACHE_HOME")
        .and_then(absolute)
        .or_else(|| std::env::var_os("HOME").and_then(absolute).map(|h| h.join(".cache")))?;
    Some(base.join("vkshade"))
}

/// Saves the pipeline cache for the next run; failing to is a note, not a failure.
pub(crate) fn save_pipeline_cache(renderer: &Renderer) {
    if let Err(e) = renderer.save_pipeline_cache() {
        note!("vkshade: note: the pipeline cache was not saved: {e}");
    }
}

/// A JSON string, quoted, with backslashes, quotes and control characters escaped (for the
/// `--json` lines of bench and capture).
pub(crate) fn json_string(s: &str) -> String {
    let mut out = String::from("\"");
    for c in s.chars() {
        match c {
            '"' => out.push_str("\\\""),
            '\\' => out.push_str("\\\\"),
            c if (c as u32) < 0x20 => out.push_str(&format!("\\u{:04x}", c as u32)),
            c => out.push(c),
        }
    }
    out.push('"');
    out
}
