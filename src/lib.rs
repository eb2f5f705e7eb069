#![deny(missing_docs)]
//! vkshade: the classic local lighting and shading model of a computer-graphics lecture
//! (Phong, Blinn-Phong, point / directional / spot lights, the OpenGL material table), rendered
//! offscreen with explicit Vulkan and checked against an f64 twin of the same equations.
//!
//! ```no_run
//! let scene = vkshade::scene::from_path("scenes/spot_inner_outer.toml".as_ref())?;
//! let mut renderer = vkshade::Renderer::new(Default::default())?;
//! let frame = renderer.render(&scene)?;
//! frame.save("frame.png".as_ref())?;
//!
//! // A scene's GPU resources, kept for as many frames as wanted, and timed.
//! let prepared = renderer.prepare(&scene)?;
//! let (frame, timing) = vkshade::render::timing::time_frames(&prepared, 1, 5, false)?;
//! println!("median {:?}, compile {:?}, {} non-finite", timing.median(), timing.compile, frame.non_finite());
//! # Ok::<(), vkshade::Error>(())
//! ```
//!
//! Data flows one way: `scene` (validated plain data) → `render::Plan` (what this scene needs)
//! → `vk` (explicit Vulkan) → [`Frame`]. `lighting` is the f64 twin of `glsl/lighting.glsl`;
//! `reference` renders with it on the CPU, through the same triangles or through the exact
//! shapes; `study` measures every shading choice's GPU time and error against the exact image.
//!
//! # Threads
//!
//! Every public type is `Send` and `Sync` (checked at compile time below). A [`Renderer`] is
//! changed only through `&mut self` (preparing caches pipelines), so one thread prepares at a
//! time; a [`render::Prepared`] draws through `&self` from any number of threads: its command
//! buffer is behind a lock, and every submission to the device's one queue (and every wait for
//! the device to be idle) holds the device's queue lock, as Vulkan requires. Two renderers have
//! two devices and share nothing. `output::remove_partial_files` may be called from any thread,
//! a signal handler's included.

pub mod output;
pub mod capture;
pub mod error;
pub mod lighting;
pub mod model;
pub mod reference;
pub mod render;
pub mod scene;
pub mod sheet;
pub mod study;
pub mod vk;

pub use error::{Error, Result};
/// The `ash` and `gpu-allocator` versions vkshade's raw handles and allocator belong to, and
/// the `glam` its scenes' vectors are.
pub use {ash, glam, gpu_allocator};
pub use render::{Drawable, Frame, Options, Plan, Renderer, Target};
pub use scene::Scene;
pub use vk::{RawVulkan, Validation};

// The promises of "Threads" above, kept by the compiler.
const _: () = {
    const fn shared<T: Send + Sync>() {}
    shared::<Renderer>();
    shared::<render::Prepared>();
    shared::<render::Drawable>();
    shared::<Frame>();
    shared::<Scene>();
    shared::<Plan>();
    shared::<Error>();
    shared::<render::MemoryEstimate>();
    shared::<output::Destination>();
};
