//! The scene in a window (feature `viewer`): `vkshade view`. An orbit camera under the mouse,
//! the lecture's switches on keys and in a panel with sliders for every light and material,
//! the scene's files read again when they change, and the frame or the edited scene saved on a
//! key. It is built as an engine would build it, on the library's engine path: its own
//! instance, surface and device ([`gpu`]), [`crate::Renderer::from_raw`], then per frame
//! [`crate::Drawable::update`] and [`crate::Drawable::record`] into a dynamic-rendering pass on
//! the swapchain image ([`frames`]), so the window shows the pixels `vkshade render` writes.
//!
//! The library prints nothing here either: what the window has to say (a broken edit, a file
//! saved) comes to the caller as [`Event`]s.

use std::path::PathBuf;

mod camera;
mod controls;
mod frames;
mod gpu;
mod live;
mod panel;
mod save;
mod state;
mod swapchain;
mod viewer;
mod visible;

use crate::error::{Error, Result};
use crate::model::LoadOptions;
use crate::render::Options;
use crate::vk::Validation;

/// Each key of the window, and what it does (docs/viewer.md lists them).
pub fn keys() -> impl Iterator<Item = (&'static str, &'static str)> {
    controls::KEYS.iter().map(|k| (k.0, k.2))
}

/// What to open and how.
#[derive(Clone, Debug)]
#[non_exhaustive]
pub struct ViewOptions {
    /// The scene file, or a glTF file; None: the default scene (the brass sphere of
    /// `vkshade render` without arguments).
    pub scene: Option<PathBuf>,
    /// The window's inner size in pixels; None: the scene's `[output]` size.
    pub size: Option<(u32, u32)>,
    /// Present this many frames, then close (with `screenshot`, the last one is written).
    pub exit_after: Option<u64>,
    /// Where the last frame is written as a PNG when `exit_after` closes the window: the window
    /// as shown (the panel too, unless `hide_panel`).
    pub screenshot: Option<PathBuf>,
    /// GLSL compiled at run time instead of the shaders built in, read again on every save.
    pub shaders: Option<PathBuf>,
    /// Start with the panel hidden (`H` shows it).
    pub hide_panel: bool,
    /// The folder `S` and `P` write into.
    pub save_dir: PathBuf,
    /// How the scene's glTF files are read.
    pub models: LoadOptions,
    /// The renderer's options (pipeline cache, memory budget, uber pipelines).
    pub renderer: Options,
    /// The validation layer on the window's instance.
    pub validation: Validation,
    /// The error budget instead of the scene's: Some(None) draws exactly what the scene says
    /// (`error_budget = "off"`), Some(Some(steps)) chooses for that budget; None: the scene's.
    pub error_budget: Option<Option<f64>>,
}

impl ViewOptions {
    /// `scene` in a window of its own size, saving into the current folder.
    pub fn new(scene: Option<PathBuf>) -> Self {
        ViewOptions {
            scene,
            size: None,
            exit_after: None,
            screenshot: None,
            shaders: None,
            hide_panel: false,
            save_dir: PathBuf::from("."),
            models: LoadOptions::default(),
            renderer: Options::default(),
            validation: Validation::Off,
            error_budget: None,
        }
    }
}

/// What the window tells its caller.
#[derive(Clone, Debug, PartialEq)]
#[non_exhaustive]
pub enum Event {
    /// The window is open: its X11 window id (0 where it is not an X11 window) and size.
    Opened {
        /// The X11 window (for `xwd -id`, `xdotool`).
        window: u64,
        /// Its inner size, pixels.
        width: u32,
        /// See `width`.
        height: u32,
    },
    /// What the window now draws, after a key or the panel changed it (the switches, as
    /// `vkshade render`'s options name them).
    Showing(String),
    /// Something worth saying that is not an error (pipelines prepared again, and how long it took).
    Note(String),
    /// A broken edit (with its `file:line:col`) or a change the renderer refused: the window keeps
    /// its last good frame.
    Error(String),
    /// A scene file (and with `P`, its PNG) written, and the command that renders it again.
    Saved {
        /// The scene file written.
        scene: PathBuf,
        /// The PNG written beside it, where one was.
        image: Option<PathBuf>,
        /// `vkshade render SCENE -o PNG`.
        command: String,
    },
    /// The `--exit-after` screenshot written.
    Screenshot(PathBuf),
}

/// How the window's run ended.
#[derive(Clone, Debug, Default)]
#[non_exhaustive]
pub struct Summary {
    /// Frames presented.
    pub frames: u64,
    /// Seconds from the first frame presented to the last.
    pub seconds: f64,
    /// The longest time between two frames presented, milliseconds (a scene prepared again
    /// is prepared beside the frames, not between them).
    pub longest_frame_ms: f64,
    /// The mean GPU time of a frame's scene and of its panel, milliseconds (where the queue
    /// has timestamps).
    pub gpu_ms: Option<(f64, f64)>,
    /// The mean host time of a frame's panel (egui's layout and tessellation), milliseconds.
    pub panel_host_ms: f64,
    /// What the validation layer reported (where it was on).
    pub validation_messages: Vec<String>,
}

/// Opens the window and runs until it is closed (or `exit_after` frames are presented). A
/// scene that cannot be read at the start is an error before any window opens; later broken
/// edits are [`Event::Error`]s and the last good frame stays. Call it on the process's main
/// thread, once: the window system's event loop can be made only once per process.
pub fn run(options: ViewOptions, events: &mut dyn FnMut(Event)) -> Result<Summary> {
    use winit::platform::x11::EventLoopBuilderExtX11;
    // Read first: a scene that is not there or is broken needs no window to say so.
    let loaded = live::load(options.scene.as_deref(), &options.models, options.error_budget)?;
    let event_loop = winit::event_loop::EventLoop::builder()
        .with_x11()
        .with_any_thread(true)
        .build()
        .map_err(|e| Error::Window(format!("no X server answers (is DISPLAY set, and the X server running?): {e}")))?;
    let mut app = viewer::App::new(options, loaded, events);
    event_loop.run_app(&mut app).map_err(|e| Error::Window(format!("the event loop ended: {e}")))?;
    app.finish()
}
