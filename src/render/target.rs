//! What a [`super::Drawable`] draws into: the caller's render pass (or dynamic rendering), its
//! attachments' formats, the sample count, and how many frames may be in flight.

use ash::vk;

/// How the caller's pass is begun: a render pass and the subpass vkshade draws in, or dynamic
/// rendering (`vkCmdBeginRendering`; the device must have it on, see [`crate::vk::RawVulkan`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum TargetPass {
    /// The caller's render pass, and the subpass in which [`super::Drawable::record`] is called.
    RenderPass {
        /// The caller's render pass: kept alive while the renderer caches pipelines for it
        /// ([`super::Renderer::forget_target`] lets them go).
        render_pass: vk::RenderPass,
        /// The subpass the draws are recorded in.
        subpass: u32,
    },
    /// Dynamic rendering with one colour attachment of the target's colour format.
    Dynamic,
}

/// The caller's frame, as pipelines must know it. Made with [`Target::render_pass`] or
/// [`Target::dynamic`] and the `with_*` methods.
///
/// Depth is reversed: nearer is greater, the test is `GREATER`, so the caller clears the depth
/// attachment to 0.0 (the far plane, or infinity). Colour is written without blending; an
/// `*_SRGB` format encodes on store, a `*_UNORM` one stores the lecture's linear values as
/// they are.
#[non_exhaustive]
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct Target {
    /// The caller's pass.
    pub pass: TargetPass,
    /// The format of the colour attachment the draws write (attachment 0 of the subpass).
    pub color_format: vk::Format,
    /// The depth attachment's format, where the subpass has one: then vkshade's draws test and
    /// write depth. A scene whose objects can hide each other needs one.
    pub depth_format: Option<vk::Format>,
    /// The subpass's sample count: 1, 2, 4 or 8.
    pub samples: u32,
    /// How many frames may be in flight at once: each has its own uniform buffers and
    /// descriptor sets, so [`super::Drawable::update`] of frame `i` never touches what the GPU
    /// may still read for another.
    pub frames_in_flight: usize,
}

impl Target {
    /// Subpass `subpass` of the caller's `render_pass`, with one colour attachment of
    /// `color_format`; no depth, 1 sample, 1 frame in flight.
    pub fn render_pass(render_pass: vk::RenderPass, subpass: u32, color_format: vk::Format) -> Self {
        Target { pass: TargetPass::RenderPass { render_pass, subpass }, color_format, depth_format: None, samples: 1, frames_in_flight: 1 }
    }

    /// Dynamic rendering into one colour attachment of `color_format`; no depth, 1 sample,
    /// 1 frame in flight.
    pub fn dynamic(color_format: vk::Format) -> Self {
        Target { pass: TargetPass::Dynamic, color_format, depth_format: None, samples: 1, frames_in_flight: 1 }
    }

    /// With a depth attachment of `format` (cleared to 0.0: reversed Z).
    pub fn with_depth(mut self, format: vk::Format) -> Self {
        self.depth_format = Some(format);
        self
    }

    /// With `samples` samples per pixel.
    pub fn with_samples(mut self, samples: u32) -> Self {
        self.samples = samples;
        self
    }

    /// With `frames` frames in flight (at least 1).
    pub fn with_frames_in_flight(mut self, frames: usize) -> Self {
        self.frames_in_flight = frames;
        self
    }

    /// What the pipelines depend on: everything but the frames in flight.
    pub(crate) fn pipeline_key(&self) -> Target {
        Target { frames_in_flight: 1, ..*self }
    }
}
