//! Explicit Vulkan, one concept per file, in the order an offscreen frame needs them:
//! instance (with validation) → device (with its queue and memory allocator) → buffers and
//! images → render pass and framebuffer → descriptors → pipeline → commands → readback.
//!
//! This module knows nothing of scenes; `render` is the only place where a scene meets Vulkan.
//! Every object frees itself in `Drop` and holds an `Arc<Device>`, so the device (and the
//! instance it owns) outlive every resource made from them.

pub mod buffer;
pub mod cache;
pub mod commands;
pub mod descriptors;
pub mod device;
pub mod external;
pub mod image;
pub mod instance;
pub mod pass;
mod physical;
pub mod pipeline;
pub mod shaders;
pub mod texture;

pub use buffer::Buffer;
pub use cache::PipelineCache;
pub use commands::{Commands, Timestamps};
pub use descriptors::{DescriptorPool, DescriptorSetLayout};
pub use device::Device;
pub use physical::DeviceKind;
pub use external::RawVulkan;
pub use image::Image;
pub use instance::{Instance, Validation, ValidationLog};
pub use pass::{Framebuffer, RenderPass};
pub use texture::{SamplerDesc, Texture};
pub use pipeline::{ComputePipeline, GraphicsPipeline, GraphicsPipelineDesc, PipelineLayout, Rendering};
