//! Preparing a scene beside the frames: the renderer goes to a thread of its own with the
//! scene and comes back with its drawable, while the window draws the last one.

use std::time::Instant;

use super::{Event, Gpu, State};
use crate::view::controls;
use crate::error::{Error, Result};
use crate::pixel::ColorEncoding;
use crate::scene::Scene;
use crate::view::frames::IN_FLIGHT;
use crate::view::swapchain::DEPTH;
use crate::render::accuracy::Views;
use crate::{Drawable, Renderer, Target};

/// A scene being prepared on a thread of its own, with the renderer.
pub(super) struct Preparing {
    thread: std::thread::JoinHandle<(Renderer, Result<Drawable>)>,
    scene: Scene,
    why: String,
    start: Instant,
}

/// The target a scene is prepared for on this window: its colour encoding's surface format,
/// its samples, the window's depth and frames in flight.
pub(super) fn target_for(gpu: &Gpu, scene: &Scene) -> Result<Target> {
    let format = gpu.surface_format(scene.output.color == ColorEncoding::Srgb)?.format;
    Ok(Target::dynamic(format).with_depth(DEPTH).with_samples(scene.output.samples).with_frames_in_flight(IN_FLIGHT))
}

/// `scene` prepared for the window's `target`: under an error budget, chosen for every eye of
/// the orbit about its target (a drag keeps the choice) and as many frames as wanted.
pub(super) fn prepared(renderer: &mut Renderer, scene: &Scene, target: &Target) -> Result<Drawable> {
    let choice = renderer.choose(scene, Views::Orbit, None)?;
    renderer.prepare_for_chosen(scene, target, choice)
}

impl State {
    /// Prepares `scene` on a thread of its own (pipelines compile for a while, and the window
    /// keeps drawing the last scene meanwhile); `poll_prepared` takes the result. While one is
    /// being prepared, the next waits its turn (the latest change only).
    pub(super) fn prepare(&mut self, gpu: &Gpu, scene: Scene, why: &str) -> Result<()> {
        if self.preparing.is_some() {
            self.next = Some((scene, why.to_string()));
            return Ok(());
        }
        let target = target_for(gpu, &scene)?;
        let Some(mut renderer) = self.renderer.take() else {
            return Err(Error::Window("the renderer was lost with a thread that panicked; close the window and open it again".into()));
        };
        let wanted = scene.clone();
        let thread = std::thread::Builder::new()
            .name("vkshade prepare".into())
            .spawn(move || {
                let drawable = prepared(&mut renderer, &wanted, &target);
                (renderer, drawable)
            })
            .map_err(|e| Error::Window(format!("cannot start a thread to prepare the scene: {e}")))?;
        self.preparing = Some(Preparing { thread, scene, why: why.to_string(), start: Instant::now() });
        self.note = Some(format!("{why}: preparing"));
        Ok(())
    }

    /// Where the thread preparing a scene has finished: its drawable is drawn from now on, and
    /// the one it replaces is handed back (to drop once the frames in flight have finished).
    pub(crate) fn poll_prepared(&mut self, events: &mut dyn FnMut(Event)) -> Option<Drawable> {
        if !self.preparing.as_ref().is_some_and(|p| p.thread.is_finished()) {
            return None;
        }
        let done = self.preparing.take().expect("checked above");
        let mut old = None;
        match done.thread.join() {
            Ok((renderer, result)) => {
                self.renderer = Some(renderer);
                match result {
                    Ok(drawable) => old = self.adopt(drawable, done.scene, &done.why, done.start, events),
                    Err(e) => self.fail(e, events),
                }
            }
            Err(_) => self.fail(Error::Window("the thread preparing the scene panicked".into()), events),
        }
        // What changed meanwhile: the new drawable may follow it without preparing again.
        if let Some((scene, _)) = self.next.take() {
            self.pending = Some(scene);
        }
        old
    }

    /// Waits for a scene being prepared, its result dropped (the window is closing).
    pub(super) fn wait_for_preparing(&mut self) {
        if let Some(p) = self.preparing.take() {
            if let Ok((renderer, _)) = p.thread.join() {
                self.renderer = Some(renderer);
            }
        }
    }

    /// `drawable` is drawn from now on; the one it replaces is returned.
    pub(super) fn adopt(&mut self, drawable: Drawable, scene: Scene, why: &str, start: Instant, events: &mut dyn FnMut(Event)) -> Option<Drawable> {
        self.left_out = drawable.plan().left_out();
        let follows = drawable.follows_camera();
        let old = self.drawable.replace(drawable);
        // The camera may have moved while it was prepared (a drawable that does not follow
        // it is drawn from the camera it was prepared for, and the latest change comes next).
        let camera = if old.is_some() && follows { self.drawn.camera.clone() } else { scene.camera.clone() };
        self.drawn = Scene { camera, ..scene };
        self.error = None;
        if old.is_some() {
            self.announce(events);
        } else {
            self.announced = controls::describe(&self.drawn, self.switches.light);
        }
        let note = format!("{why}: prepared in {:.2} s", start.elapsed().as_secs_f64());
        events(Event::Note(note.clone()));
        self.note = Some(note);
        old
    }
}
