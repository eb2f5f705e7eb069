#![deny(missing_docs)]
//! vkshade: the classic local lighting and shading model of a computer-graphics lecture
//! (Phong, Blinn-Phong, point / directional / spot lights, the OpenGL material table), rendered
//! with explicit Vulkan and checked against an f64 twin of the same equations.
//!
//! # Three ways to use it
//!
//! **The command line**: `vkshade render scene.toml -o frame.png` (the scene format is
//! `SCENE_FORMAT.md`; batches, sequences, studies and sheets are the CLI's other commands).
//!
//! **Render to memory**: vkshade makes its own device, render pass and readback, and hands
//! back a [`Frame`] of bytes (`examples/render_to_memory.rs`).
//!
//! ```no_run
//! use vkshade::glam::DVec3;
//! use vkshade::scene::{materials, Camera, Light, LightKind, MeshSource, Object, Scene};
//!
//! let mut scene = Scene::new(Camera::look_at(DVec3::new(0.0, 0.0, 4.0), DVec3::ZERO));
//! scene.lights.push(Light::new(LightKind::Point { position: DVec3::new(2.0, 2.0, 3.0) }));
//! scene.objects.push(Object::new(MeshSource::Sphere, materials::classic("gold").unwrap()));
//! scene.validate()?; // a scene built in code keeps the file format's rules
//!
//! let mut renderer = vkshade::Renderer::new(vkshade::Options::default())?;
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
//! **Record into your own frame**: on your instance, device, queue and (optionally) allocator
//! ([`Renderer::from_raw`] with a [`RawVulkan`]), [`Renderer::prepare_for`] a scene for your
//! [`Target`] (your render pass and subpass, or dynamic rendering; formats, samples, frames in
//! flight), then per frame [`Drawable::update`] the uniforms of one frame in flight and
//! [`Drawable::record`] the draws into your command buffer, inside your pass: no submission, no
//! wait, no allocation (`examples/embed_ash.rs`, `examples/turntable.rs`).
//!
//! ```no_run
//! # fn frame(instance: ash::Instance, physical: ash::vk::PhysicalDevice, device: ash::Device,
//! #          family: u32, queue: ash::vk::Queue, render_pass: ash::vk::RenderPass,
//! #          cmd: ash::vk::CommandBuffer, area: ash::vk::Rect2D, mut scene: vkshade::Scene) -> vkshade::Result<()> {
//! use vkshade::ash::vk;
//! use vkshade::{RawVulkan, Renderer, Target};
//!
//! let raw = RawVulkan::new(instance, vk::API_VERSION_1_1, physical, device, family, queue);
//! // SAFETY: the handles are valid and outlive the renderer; nothing else submits to `queue`
//! // while prepare_for uploads.
//! let mut renderer = unsafe { Renderer::from_raw(raw, vkshade::Options::default())? };
//! // SAFETY: subpass 0 of `render_pass` has this colour and depth attachment at 1 sample, and
//! // the pass outlives the renderer.
//! let target = unsafe { Target::render_pass(render_pass, 0, vk::Format::B8G8R8A8_SRGB) }
//!     .with_depth(vk::Format::D32_SFLOAT) // cleared to 0.0: vkshade's depth is reversed
//!     .with_frames_in_flight(2);
//! let mut drawable = renderer.prepare_for(&scene, &target)?;
//! // Each frame, after waiting for the fence of the frame that last used `slot`:
//! let slot = 0;
//! scene.camera.eye.x += 0.1;
//! drawable.update(slot, &scene, area.extent)?; // the projection at the aspect of the area drawn into
//! // SAFETY: `cmd` is recording inside subpass 0 of `render_pass`; `drawable` outlives it.
//! unsafe { drawable.record(cmd, slot, area) };
//! # Ok(()) }
//! ```
//!
//! `docs/engine.md` is the contract for this third way: what vkshade needs of your device
//! (Vulkan 1.1, a graphics queue; `geometryShader` and `dynamicRendering` where enabled), the
//! synchronisation rules, the descriptor and vertex layouts, the std140 blocks byte by byte
//! ([`render::gpu`]), the specialisation constants, and `glsl/lighting.glsl` as an include for
//! your own shaders ([`vk::shaders::LIGHTING_GLSL`]).
//!
//! The library prints nothing (it logs through the `log` crate), reads no environment
//! variable, and runs without the validation layer unless [`Options::validation`] asks.
//!
//! # Inside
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

// The ground: imported by every layer above, importing none of them.
pub mod error;
pub mod frame;
pub mod memory;
pub mod mesh;
pub mod output;
pub mod pixel;
// The layers, bottom to top (docs/architecture.md): each imports only those below it.
pub mod vk;
pub mod model;
pub mod scene;
pub mod lighting;
pub mod reference;
pub mod render;
pub mod capture;
pub mod compare;
pub mod sheet;
#[cfg(feature = "study")]
pub mod study;
#[cfg(feature = "viewer")]
pub mod view;

pub use error::{Error, Result};
/// The `ash` and `gpu-allocator` versions vkshade's raw handles and allocator belong to, and
/// the `glam` its scenes' vectors are.
pub use {ash, glam, gpu_allocator};
// Links the system's shaderc with what it needs where the GLSL compiler is in the process
// (crates/shaderc-link).
#[cfg(feature = "runtime-glsl")]
use vkshade_shaderc_link as _;
pub use frame::Frame;
pub use render::{Drawable, Options, Plan, Renderer, Target};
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
    shared::<memory::MemoryEstimate>();
    shared::<output::Destination>();
};
