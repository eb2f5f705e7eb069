//! Explicit Vulkan, one concept per file, in the order an offscreen frame needs them:
//! instance (with validation) → device (with its queue and memory allocator) → buffers and
//! images → render pass and framebuffer → descriptors → pipeline → commands → readback.
//!
//! This module knows nothing of scenes, lighting or render's types; `render` is the only place
//! where a scene meets Vulkan, and it passes in everything scene-shaped (vertex layouts,
//! specialisation constants, formats).
//! Every object frees itself in `Drop` and holds an `Arc<Device>`, so the device (and the
//! instance it owns) outlive every resource made from them.
//!
//! What could break Vulkan's rules from safe code is not public, or is `unsafe` with its
//! contract (these examples do not compile):
//!
//! ```compile_fail,E0603
//! // Pipelines and shader modules are made of SPIR-V words: vkshade's own.
//! use vkshade::vk::GraphicsPipeline;
//! ```
//!
//! ```compile_fail,E0603
//! use vkshade::vk::ComputePipeline;
//! ```
//!
//! ```compile_fail,E0133
//! // A submission's command buffers and fence are the caller's to make valid.
//! fn submit(renderer: &vkshade::Renderer) -> vkshade::Result<()> {
//!     renderer.device().submit(&[], vkshade::ash::vk::Fence::null())
//! }
//! ```
//!
//! ```compile_fail,E0133
//! // Recording vkshade's pass into a command buffer relies on the caller's promises about it.
//! fn record(prepared: &vkshade::render::Prepared, cmd: vkshade::ash::vk::CommandBuffer) {
//!     prepared.record(cmd);
//! }
//! ```
//!
//! ```compile_fail,E0616
//! // What `update` plans with is changed only by `update`.
//! fn replan(drawable: &mut vkshade::Drawable, plan: vkshade::Plan) {
//!     drawable.plan = plan;
//! }
//! ```
//!
//! ```compile_fail,E0616
//! // A frame's pixels always make its size.
//! fn resize(frame: &mut vkshade::Frame) {
//!     frame.width += 1;
//! }
//! ```

mod buffer;
mod cache;
mod commands;
mod descriptors;
mod device;
mod external;
#[cfg(feature = "runtime-glsl")]
mod folder;
mod image;
mod instance;
mod pass;
mod physical;
mod pipeline;
pub mod shaders;
mod texture;

// What an engine that embeds vkshade uses: its own Vulkan handed in, vkshade's device handle,
// the validation layer's log, and the shaders.
pub use device::Device;
pub use external::RawVulkan;
#[cfg(feature = "runtime-glsl")]
pub use folder::{Folder, MAX_GLSL_BYTES};
pub use instance::{Validation, ValidationLog};
pub use physical::DeviceKind;

// The wrappers `render` builds with: unsafe to hand arbitrary handles or words to, so not public.
pub(crate) use buffer::Buffer;
pub(crate) use cache::PipelineCache;
pub(crate) use commands::{Commands, Timestamps};
#[cfg(feature = "viewer")]
pub(crate) use commands::{record_copy_to_host, tick_span};
pub(crate) use descriptors::{DescriptorPool, DescriptorSetLayout};
pub(crate) use image::Image;
pub(crate) use instance::Instance;
pub(crate) use pass::{Framebuffer, RenderPass};
pub(crate) use pipeline::{ComputePipeline, GraphicsPipeline, GraphicsPipelineDesc, PipelineLayout, Rendering, ShaderModule};
pub(crate) use texture::{SamplerDesc, Texture};
