//! The frame-capture tool: batches of scenes and sequences of frames written as files, with
//! encoding overlapped with rendering.
//!
//! A capture is a list of [`Request`]s, each one frame of one scene to one file. [`run`] renders
//! them in order on the calling thread, reusing what it can (the device and pipelines always; a
//! sequence's whole prepared scene, with only its camera moved), and hands each frame to encode
//! workers through a bounded queue, so memory stays bounded however long the capture. The first
//! failure stops it, with the frame's file named: never a silent gap.

use std::path::{Path, PathBuf};
use std::sync::{mpsc, Arc};
use std::time::{Duration, Instant};

use glam::DQuat;

use crate::error::{Error, Result};
use crate::frame::Frame;
use crate::render::accuracy::Views;
use crate::render::{Prepared, Renderer};
use crate::scene::{Camera, Scene};

mod pattern;
mod resume;

pub use pattern::Pattern;
pub use resume::{is_whole, whole};

/// One frame to render and where to write it.
#[derive(Clone, Debug, PartialEq)]
pub struct Request {
    /// The scene's name (its file's stem), for messages.
    pub name: String,
    /// The frame's number in its sequence (0 in a batch).
    pub frame: u32,
    /// The scene of the frame.
    pub scene: Scene,
    /// Where it is written.
    pub path: PathBuf,
    /// The cameras of every frame of its sequence (a shard's frames among them), which an error
    /// budget chooses for once (None: a frame of its own).
    pub sequence: Option<Arc<Vec<Camera>>>,
}

/// Every `count`-th frame from `index` (`I/N`, 0 <= I < N): shards of one capture split it with
/// no overlap and no gap.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Shard {
    /// This shard's number, `I`.
    pub index: u32,
    /// How many shards, `N`.
    pub count: u32,
}

impl Shard {
    /// The whole capture: one shard.
    pub const ALL: Shard = Shard { index: 0, count: 1 };

    /// `I/N` with 0 <= I < N.
    pub fn parse(text: &str) -> std::result::Result<Shard, String> {
        let parsed = text.split_once('/').and_then(|(i, n)| Some((i.trim().parse().ok()?, n.trim().parse().ok()?)));
        match parsed {
            Some((index, count)) if count > 0 && index < count => Ok(Shard { index, count }),
            _ => Err(format!("{text}: a shard is I/N with 0 <= I < N, e.g. 0/4")),
        }
    }

    /// Whether `frame` is this shard's (none is, of a shard of 0 shards).
    pub fn has(&self, frame: u32) -> bool {
        frame.checked_rem(self.count) == Some(self.index)
    }
}

/// The camera turned by `degrees` about its target, around its up axis.
pub fn orbit(camera: &Camera, degrees: f64) -> Camera {
    let turn = DQuat::from_axis_angle(camera.up.normalize(), degrees.to_radians());
    Camera { eye: camera.target + turn * (camera.eye - camera.target), ..camera.clone() }
}

/// One file per scene in `dir`: `dir/NAME.EXT`.
pub fn batch(scenes: Vec<(String, Scene)>, dir: &Path, extension: &str) -> Vec<Request> {
    scenes
        .into_iter()
        .map(|(name, scene)| Request { path: dir.join(format!("{name}.{extension}")), name, frame: 0, scene, sequence: None })
        .collect()
}

/// `frames` frames of `scene`, the camera turning `orbit_degrees` about its target over the whole
/// sequence (frame k at `orbit_degrees * k / frames`), the frames of `shard` only.
pub fn sequence(name: &str, scene: &Scene, frames: u32, orbit_degrees: f64, pattern: &Pattern, shard: Shard) -> Vec<Request> {
    let camera = |k: u32| orbit(&scene.camera, orbit_degrees * k as f64 / frames as f64);
    // Every shard chooses for the whole sequence: its frames are drawn alike whatever the shards.
    let cameras = Arc::new((0..frames).map(camera).collect::<Vec<Camera>>());
    (0..frames)
        .filter(|&k| shard.has(k))
        .map(|k| {
            let mut s = scene.clone();
            s.camera = camera(k);
            Request { name: name.to_string(), frame: k, scene: s, path: pattern.path(k), sequence: Some(Arc::clone(&cameras)) }
        })
        .collect()
}

/// A frame that was written.
#[derive(Clone, Debug, PartialEq)]
pub struct Written {
    /// The frame's number in its sequence.
    pub frame: u32,
    /// Its name (the batch entry's or the sequence's).
    pub name: String,
    /// The file written.
    pub path: PathBuf,
    /// Pixels across.
    pub width: u32,
    /// Pixels down.
    pub height: u32,
    /// The GPU time of its render pass, where the device can tell.
    pub gpu: Option<Duration>,
    /// Submit to pixels in host memory.
    pub render: Duration,
    /// Encoding and writing the file.
    pub encode: Duration,
    /// Frames written so far, this one included, of `total`.
    pub done: usize,
    /// Frames in the capture (this shard's).
    pub total: usize,
}

/// A capture stopped by a frame that failed.
#[derive(Debug, thiserror::Error)]
#[error("frame {frame} ({}): {source}", path.display())]
pub struct Failed {
    /// The frame's number.
    pub frame: u32,
    /// The file it was to be written to (nothing is left there).
    pub path: PathBuf,
    /// Why it failed.
    #[source]
    pub source: Error,
}

/// A frame an encode worker has finished with: its request, the frame, how long it took to
/// render, and the time to encode and write it or why that failed.
type Finished = (usize, Frame, Duration, Result<Duration>);

/// Renders every request in order and writes its file, encoding on `workers` threads (at least
/// one) while the next frame renders; at most `2 * workers` frames wait in memory. Calls
/// `written` for each file, in order of completion.
pub fn run(
    renderer: &mut Renderer,
    requests: &[Request],
    workers: usize,
    written: &mut dyn FnMut(&Written),
) -> std::result::Result<(), Failed> {
    std::thread::scope(|scope| {
        let encoders = Encoders::start(scope, requests, workers.max(1));
        let mut progress = Progress { requests, written, done: 0, failure: None };
        let mut frames = Frames { prepared: None, previous: None };
        for (index, request) in requests.iter().enumerate() {
            // Files finished meanwhile; the first failure stops the capture.
            encoders.results.try_iter().for_each(|finished| progress.finished(finished));
            if progress.failure.is_some() {
                break;
            }
            let start = Instant::now();
            let frame = frames.draw(renderer, request).map_err(|source| request.failed(source))?;
            if encoders.frames.send((index, frame, start.elapsed())).is_err() {
                break;
            }
        }
        let Encoders { frames, results } = encoders;
        drop(frames);
        results.into_iter().for_each(|finished| progress.finished(finished));
        progress.failure.map_or(Ok(()), Err)
    })
}

impl Request {
    fn failed(&self, source: Error) -> Failed {
        Failed { frame: self.frame, path: self.path.clone(), source }
    }
}

/// The encode workers: rendered frames go in (at most two per worker wait), written files' times
/// (or failures) come out.
struct Encoders {
    frames: mpsc::SyncSender<(usize, Frame, Duration)>,
    results: mpsc::Receiver<Finished>,
}

impl Encoders {
    fn start<'scope>(scope: &'scope std::thread::Scope<'scope, '_>, requests: &'scope [Request], workers: usize) -> Encoders {
        let (frames, jobs) = mpsc::sync_channel::<(usize, Frame, Duration)>(2 * workers);
        let jobs = std::sync::Arc::new(std::sync::Mutex::new(jobs));
        let (to_main, results) = mpsc::channel::<Finished>();
        for _ in 0..workers {
            let (jobs, to_main) = (std::sync::Arc::clone(&jobs), to_main.clone());
            scope.spawn(move || loop {
                let job = jobs.lock().unwrap_or_else(|p| p.into_inner()).recv();
                let Ok((index, frame, render)) = job else { break };
                let start = Instant::now();
                let saved = frame.save(&requests[index].path).map(|()| start.elapsed());
                if to_main.send((index, frame, render, saved)).is_err() {
                    break;
                }
            });
        }
        Encoders { frames, results }
    }
}

/// What has been written, for the `written` callback, and the first failure.
struct Progress<'a> {
    requests: &'a [Request],
    written: &'a mut dyn FnMut(&Written),
    done: usize,
    failure: Option<Failed>,
}

impl Progress<'_> {
    fn finished(&mut self, (index, frame, render, saved): Finished) {
        let request = &self.requests[index];
        match saved {
            Ok(encode) => {
                self.done += 1;
                (self.written)(&Written {
                    frame: request.frame,
                    name: request.name.clone(),
                    path: request.path.clone(),
                    width: frame.width,
                    height: frame.height,
                    gpu: frame.gpu_time,
                    render,
                    encode,
                    done: self.done,
                    total: self.requests.len(),
                });
            }
            Err(source) => {
                if self.failure.is_none() {
                    self.failure = Some(request.failed(source));
                }
            }
        }
    }
}

/// Rendering the requests one after another: a sequence's next frame, the same scene but for
/// its camera, is the prepared scene with the camera moved; any other is prepared anew.
struct Frames<'a> {
    prepared: Option<Prepared>,
    previous: Option<&'a Scene>,
}

impl<'a> Frames<'a> {
    fn draw(&mut self, renderer: &mut Renderer, request: &'a Request) -> Result<Frame> {
        let moved = match (&mut self.prepared, self.previous) {
            (Some(p), Some(previous)) => same_but_camera(previous, &request.scene) && p.update(&request.scene).is_ok(),
            _ => false,
        };
        if !moved {
            self.prepared = None; // its resources go before the next scene's are made
            // An error budget chooses once for the whole sequence (one frame of a batch).
            let choice = match &request.sequence {
                Some(cameras) => renderer.choose(&request.scene, Views::Cameras(cameras.to_vec()), Some(cameras.len() as u64))?,
                None => renderer.choose(&request.scene, Views::Camera, Some(1))?,
            };
            self.prepared = Some(renderer.prepare_chosen(&request.scene, choice)?);
        }
        let frame = self.prepared.as_ref().expect("prepared above").draw()?;
        if frame.non_finite() > 0 && !request.scene.shading.literal {
            return Err(Error::NonFinite { count: frame.non_finite() });
        }
        self.previous = Some(&request.scene);
        Ok(frame)
    }
}

/// Whether `b` is `a` but for the camera (a sequence's next frame).
fn same_but_camera(a: &Scene, b: &Scene) -> bool {
    Scene { camera: b.camera.clone(), ..a.clone() } == *b
}
