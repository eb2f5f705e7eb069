//! What the window draws and why: the scene as its file says, the panel's edits and the camera
//! on it, the switches on top; the renderer and the drawable prepared for it, updated every
//! frame and prepared again when the pipelines cannot follow a change; the files read again
//! when they change; and the saves.

use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::time::Instant;

mod prepare;

use prepare::{target_for, Preparing};

use ash::vk;
use glam::DVec3;

use super::controls::{self, Action, Switches};
use super::frames::{GpuTimes, Shot};
use super::gpu::Gpu;
use super::live::{self, Watched};
use super::save::{self, Edited};
use super::{camera, panel, Event, ViewOptions};
use crate::error::{Error, Result};
use crate::pixel::ColorEncoding;
use crate::scene::{Camera, Light, Material, Scene};
use crate::{Drawable, Frame, Renderer};

pub(crate) struct State {
    /// The scene file; None: the default scene.
    path: Option<PathBuf>,
    save_dir: PathBuf,
    models: crate::model::LoadOptions,
    shaders: Option<PathBuf>,
    /// The text the scene was read from, and the scene as read.
    text: String,
    original: Scene,
    /// The scene as read, with the panel's edits and the camera moved.
    base: Scene,
    /// The file's camera (`R` goes back to it).
    home: Camera,
    switches: Switches,
    /// The scene the drawable draws: the last good one.
    drawn: Scene,
    /// A change to adopt at the next update.
    pending: Option<Scene>,
    dirty: bool,
    renderer: Option<Renderer>,
    drawable: Option<Drawable>,
    preparing: Option<Preparing>,
    /// The change to prepare once the one being prepared is done.
    next: Option<(Scene, String)>,
    /// The shaders' folder changed while a scene was being prepared.
    shaders_changed: bool,
    /// `S` and `P` asked for and not yet done.
    saves: (bool, bool),
    /// What was last said to be drawn (`Event::Showing`).
    announced: String,
    extent: vk::Extent2D,
    actions: Vec<Action>,
    toggle_panel: bool,
    pub(crate) quit: bool,
    error: Option<String>,
    note: Option<String>,
    pub(crate) gpu_times: Option<GpuTimes>,
    left_out: Vec<String>,
    camera_lines: String,
    samples: Vec<u32>,
    watched: Watched,
}

pub(crate) type Edits = (Vec<Light>, DVec3, Vec<Material>, Camera);

fn edits(scene: &Scene) -> Edits {
    (scene.lights.clone(), scene.shading.global_ambient, scene.objects.iter().map(|o| o.material.clone()).collect(), scene.camera.clone())
}

impl State {
    pub(crate) fn new(options: &ViewOptions, scene: Scene, text: String) -> Self {
        State {
            path: options.scene.clone(),
            save_dir: options.save_dir.clone(),
            models: options.models.clone(),
            shaders: options.shaders.clone(),
            text,
            home: scene.camera.clone(),
            base: scene.clone(),
            drawn: scene.clone(),
            original: scene,
            switches: Switches::default(),
            pending: None,
            dirty: false,
            renderer: None,
            drawable: None,
            preparing: None,
            next: None,
            shaders_changed: false,
            saves: (false, false),
            announced: String::new(),
            extent: vk::Extent2D::default(),
            actions: Vec::new(),
            toggle_panel: false,
            quit: false,
            error: None,
            note: None,
            gpu_times: None,
            left_out: Vec::new(),
            camera_lines: String::new(),
            samples: vec![1],
            watched: Watched::default(),
        }
    }

    /// The renderer on the window's device, and the scene prepared for it at the window's
    /// `size`.
    pub(crate) fn start(&mut self, gpu: &mut Gpu, options: &ViewOptions, size: (u32, u32), events: &mut dyn FnMut(Event)) -> Result<()> {
        // SAFETY: the handles are the Gpu's, which outlives the renderer (State::release drops it
        // first); every use of the queue holds the renderer's queue lock (`Gpu::with_queue`).
        let mut renderer = unsafe { Renderer::from_raw(gpu.raw(), options.renderer.clone())? };
        gpu.shared = Some(Arc::clone(renderer.device()));
        if let Some(dir) = &self.shaders {
            // SAFETY: the user's own edit of glsl/ (`--shaders`); the validation layer reports a
            // broken interface.
            unsafe { renderer.set_shaders(Some(crate::vk::Folder::new(dir)?)) };
            self.watched.set_shaders(dir);
        }
        self.samples = renderer.sample_counts();
        self.renderer = Some(renderer);
        self.watched.set_files(&self.base.inputs);
        self.extent = vk::Extent2D { width: size.0, height: size.1 };
        let shown = controls::applied(&mut self.switches, &self.base);
        let shown = self.fitted(shown);
        let target = target_for(gpu, &shown)?;
        let start = Instant::now();
        let drawable = prepare::prepared(self.renderer.as_mut().expect("made above"), &shown, &target)?;
        self.adopt(drawable, shown, "the scene", start, events);
        Ok(())
    }

    /// `scene` as the window draws it: under an error budget, at the window's size (what the
    /// budget chooses for; each other size is chosen again).
    fn fitted(&self, mut scene: Scene) -> Scene {
        if scene.output.budget().is_some() && self.extent.width > 0 && self.extent.height > 0 {
            (scene.output.width, scene.output.height) = (self.extent.width, self.extent.height);
        }
        scene
    }

    /// The scene's name: its file, or "the default scene".
    pub(crate) fn name(&self) -> String {
        self.path.as_ref().map_or("the default scene".into(), |p| p.display().to_string())
    }

    pub(crate) fn queue(&mut self, action: Action) {
        self.actions.push(action);
    }

    pub(crate) fn take_panel_toggle(&mut self) -> bool {
        std::mem::take(&mut self.toggle_panel)
    }

    pub(crate) fn move_camera(&mut self, change: impl FnOnce(&mut Camera)) {
        change(&mut self.base.camera);
        self.dirty = true;
    }

    pub(crate) fn srgb(&self) -> bool {
        self.drawn.output.color == ColorEncoding::Srgb
    }

    pub(crate) fn samples(&self) -> u32 {
        self.drawable.as_ref().map_or(1, |d| d.target().samples)
    }

    pub(crate) fn background(&self) -> [f32; 3] {
        self.drawn.output.background.as_vec3().to_array()
    }

    pub(crate) fn drawable(&self) -> &Drawable {
        self.drawable.as_ref().expect("prepared at the start")
    }

    pub(crate) fn panel_parts(&mut self, fps: f64, visible: bool) -> (panel::Info<'_>, &mut Scene, &mut Switches) {
        self.camera_lines = camera::lines(&self.base.camera);
        let info = panel::Info {
            shown: &self.drawn,
            left_out: &self.left_out,
            gpu: self.gpu_times,
            fps,
            camera: &self.camera_lines,
            error: self.error.as_deref(),
            note: self.note.as_deref(),
            samples: &self.samples,
            visible,
        };
        (info, &mut self.base, &mut self.switches)
    }

    /// Reads the scene (or the shaders) again where a file changed since the last look.
    pub(crate) fn look_at_files(&mut self, gpu: &Gpu, options: &ViewOptions, events: &mut dyn FnMut(Event)) {
        let changed = self.watched.poll();
        // Taken up once the renderer is back from a scene being prepared.
        self.shaders_changed |= changed.shaders;
        if self.shaders_changed {
            if let (Some(dir), Some(renderer)) = (&self.shaders, self.renderer.as_mut()) {
                self.shaders_changed = false;
                match crate::vk::Folder::new(dir) {
                    // SAFETY: as in `start`.
                    Ok(folder) => unsafe { renderer.set_shaders(Some(folder)) },
                    Err(e) => return self.fail(e, events),
                }
                let shown = controls::applied(&mut self.switches, &self.base);
                let shown = self.fitted(shown);
                if let Err(e) = self.prepare(gpu, shown, "the shaders read again") {
                    self.fail(e, events);
                }
            }
        }
        if !changed.scene {
            return;
        }
        match live::load(options.scene.as_deref(), &self.models, options.error_budget) {
            Ok((scene, text)) => {
                // The orbit stays unless the file moved the camera.
                let camera = if scene.camera != self.home { scene.camera.clone() } else { self.base.camera.clone() };
                self.home = scene.camera.clone();
                self.watched.set_files(&scene.inputs);
                self.base = Scene { camera, ..scene.clone() };
                self.original = scene;
                self.text = text;
                self.error = None;
                self.dirty = true;
                events(Event::Note(format!("{} read again", self.name())));
            }
            Err(e) => self.fail(e, events),
        }
    }

    fn fail(&mut self, error: Error, events: &mut dyn FnMut(Event)) {
        let message = error.to_string();
        events(Event::Error(message.clone()));
        self.error = Some(message);
    }

    /// Carries out the queued keys and buttons, and takes up the panel's and the camera's
    /// changes (a save waits until what it saves is what is drawn: `take_saves`).
    pub(crate) fn apply(&mut self, gpu: &Gpu, before: &Edits, events: &mut dyn FnMut(Event)) {
        let lights = self.base.lights.len();
        for action in std::mem::take(&mut self.actions) {
            let shown = controls::applied(&mut self.switches, &self.base);
            if controls::apply_action(&mut self.switches, action, &shown, lights, &self.samples) {
                self.dirty = true;
                continue;
            }
            match action {
                Action::ResetCamera => {
                    self.base.camera = self.home.clone();
                    self.dirty = true;
                }
                Action::SaveScene => self.saves.0 = true,
                Action::SaveImage => self.saves.1 = true,
                Action::TogglePanel => self.toggle_panel = true,
                Action::Quit => self.quit = true,
                _ => {}
            }
        }
        self.dirty |= edits(&self.base) != *before;
        if std::mem::take(&mut self.dirty) {
            let candidate = controls::applied(&mut self.switches, &self.base);
            let candidate = self.fitted(candidate);
            match candidate.validate() {
                Err(e) => self.fail(e, events),
                // Another format or sample count: prepared now, before the swapchain follows.
                Ok(()) if candidate.output.samples != self.samples() || candidate.output.color != self.drawn.output.color => {
                    let why = format!("{} sample(s), {}", candidate.output.samples, if candidate.output.color == ColorEncoding::Srgb { "srgb" } else { "linear" });
                    if let Err(e) = self.prepare(gpu, candidate, &why) {
                        self.fail(e, events);
                    }
                }
                Ok(()) => self.pending = Some(candidate),
            }
        }
    }

    /// The saves asked for (the scene file, the frame's PNG), once the scene drawn is the scene
    /// as changed: nothing is being prepared or waits to be drawn.
    pub(crate) fn take_saves(&mut self) -> (bool, bool) {
        if self.preparing.is_some() || self.pending.is_some() || self.next.is_some() {
            return (false, false);
        }
        std::mem::take(&mut self.saves)
    }

    /// Says what is drawn where it is another than last said.
    fn announce(&mut self, events: &mut dyn FnMut(Event)) {
        let what = controls::describe(&self.drawn, self.switches.light);
        if what != self.announced {
            events(Event::Showing(what.clone()));
            self.announced = what;
        }
    }

    pub(crate) fn snapshot(&self) -> Edits {
        edits(&self.base)
    }

    /// Writes frame `slot`'s uniforms for the scene drawn (a pending change first, prepared
    /// again where the pipelines cannot follow it).
    pub(crate) fn update(&mut self, gpu: &Gpu, slot: usize, extent: vk::Extent2D, events: &mut dyn FnMut(Event)) -> Result<()> {
        self.extent = extent;
        // Under an error budget another size is another choice.
        let resized = self.fitted(self.drawn.clone());
        if resized.output != self.drawn.output && self.pending.is_none() && self.preparing.is_none() && self.next.is_none() {
            self.pending = Some(resized);
        }
        if let Some(candidate) = self.pending.take() {
            let drawable = self.drawable.as_mut().expect("prepared at the start");
            match drawable.update(slot, &candidate, extent) {
                Ok(()) => {
                    self.drawn = candidate;
                    self.announce(events);
                }
                Err(Error::Changed { what: why }) => {
                    // Drawn as it was meanwhile, seen from where the camera is now where the
                    // drawable follows a camera (regions chosen for one view do not).
                    if drawable.follows_camera() {
                        self.drawn.camera = candidate.camera.clone();
                    }
                    if let Err(e) = self.prepare(gpu, candidate, &why) {
                        self.fail(e, events);
                    }
                }
                Err(e) => self.fail(e, events),
            }
        }
        // Under an error budget the scene is drawn at the size it was chosen for until the
        // window's size is prepared.
        let drawn = &self.drawn;
        let size = match drawn.output.budget() {
            Some(_) => vk::Extent2D { width: drawn.output.width, height: drawn.output.height },
            None => extent,
        };
        self.drawable.as_mut().expect("prepared at the start").update(slot, drawn, size)
    }

    /// The scene as shown, as a scene file's text to be read from `folder`.
    fn scene_text(&self, folder: &Path) -> Result<String> {
        let from = self.path.as_deref().and_then(Path::parent).filter(|p| !p.as_os_str().is_empty()).unwrap_or(Path::new("."));
        let e = Edited { text: &self.text, folder: from, original: &self.original, edited: &self.base, switches: &self.switches, size: (self.extent.width, self.extent.height) };
        save::scene_text(&e, folder)
    }

    /// `S` (no shot) and `P`: the scene file, and the PNG beside it.
    pub(crate) fn save(&mut self, shot: Option<Frame>, events: &mut dyn FnMut(Event)) {
        let stem = self.path.as_deref().and_then(Path::file_stem).map_or("default".into(), |s| s.to_string_lossy().into_owned());
        let result = save::free_name(&self.save_dir, &stem).and_then(|base| {
            let (toml, png) = (base.with_extension("toml"), base.with_extension("png"));
            let text = self.scene_text(&self.save_dir)?;
            // What is written must read back (a switch can make a scene the format refuses: a
            // factor term with several lights), else nothing is written.
            crate::scene::from_str_with(&text, &toml.display().to_string(), &self.models)
                .map_err(|e| Error::InvalidArgument { message: format!("nothing saved: the scene as switched does not read back ({e})") })?;
            crate::output::write_text(&toml, &text)?;
            if let Some(frame) = &shot {
                frame.save(&png)?;
            }
            Ok((toml, png))
        });
        match result {
            Ok((toml, png)) => {
                let command = format!("vkshade render {} -o {}", toml.display(), png.display());
                events(Event::Saved { scene: toml, image: shot.is_some().then_some(png), command });
            }
            Err(e) => self.fail(e, events),
        }
    }

    /// A screenshot read back: to `path` (`--screenshot`: failing to is the run's failure), else
    /// saved with its scene (`P`).
    pub(crate) fn write_shot(&mut self, shot: Shot, format: vk::Format, path: Option<&Path>, events: &mut dyn FnMut(Event)) -> Result<()> {
        let mut rgba = shot.rgba;
        let bgra = matches!(format, vk::Format::B8G8R8A8_SRGB | vk::Format::B8G8R8A8_UNORM);
        for pixel in rgba.chunks_exact_mut(4) {
            if bgra {
                pixel.swap(0, 2);
            }
            // The window is opaque (its alpha is not composited); the scene's frame keeps its
            // coverage, as vkshade render writes it.
            if path.is_some() {
                pixel[3] = 255;
            }
        }
        let frame = Frame::from_rgba8(shot.width, shot.height, rgba)?.with_color(self.drawn.output.color);
        match path {
            Some(path) => {
                frame.save_to(&crate::output::Destination::resolve(path, &self.base.inputs)?)?;
                events(Event::Screenshot(path.to_path_buf()));
            }
            None => self.save(Some(frame), events),
        }
        Ok(())
    }

    /// Drops the drawable, then the renderer (saving its pipeline cache), before the device goes:
    /// after a scene being prepared is done and the device is idle.
    pub(crate) fn release(&mut self, gpu: &Gpu) {
        self.wait_for_preparing();
        gpu.wait_idle();
        self.drawable = None;
        if let Some(renderer) = self.renderer.take() {
            let _ = renderer.save_pipeline_cache();
        }
    }
}
