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
pub use render::{Frame, Options, Plan, Renderer};
pub use scene::Scene;
pub use vk::Validation;
