//! What a [`super::Drawable`] draws into: the caller's render pass (or dynamic rendering), its
//! attachments' formats, the sample count, and how many frames may be in flight.

use ash::vk;

/// How the caller's pass is begun: a render pass and the subpass vkshade draws in, or dynamic
/// rendering (`vkCmdBeginRendering`; the device must have it on, see [`crate::vk::RawVulkan`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum TargetPass {
    /// The caller's render pass, and the subpass in which [`super::Drawable::record`] is called.
    RenderPass {
        /// The caller's render pass: it must stay valid while the renderer caches pipelines
        /// for it, until [`super::Renderer::forget_target`] lets them go ([`Target::render_pass`]
        /// says the whole contract).
        render_pass: vk::RenderPass,
        /// The subpass the draws are recorded in.
        subpass: u32,
    },
    /// Dynamic rendering with one colour attachment of the target's colour format.
    Dynamic,
}

/// The caller's frame, as pipelines must know it. Made with [`Target::dynamic`] or (unsafe: a
/// raw handle) [`Target::render_pass`], and the `with_*` methods; read with its accessors.
///
/// Depth is reversed: nearer is greater, the test is `GREATER`, so the caller clears the depth
/// attachment to 0.0 (the far plane, or infinity). Colour is written without blending; an
/// `*_SRGB` format encodes on store, a `*_UNORM` one stores the lecture's linear values as
/// they are.
#[non_exhaustive]
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct Target {
    pub(crate) pass: TargetPass,
    pub(crate) color_format: vk::Format,
    pub(crate) depth_format: Option<vk::Format>,
    pub(crate) samples: u32,
    pub(crate) frames_in_flight: usize,
}

/// The most frames a target may have in flight (each has its own uniform buffers and
/// descriptor sets).
pub const MAX_FRAMES_IN_FLIGHT: usize = 16;

impl Target {
    /// Subpass `subpass` of the caller's `render_pass`, with one colour attachment of
    /// `color_format`; no depth, 1 sample, 1 frame in flight.
    ///
    /// # Safety
    /// `render_pass` is a render pass of the device the renderer draws with, and its subpass
    /// `subpass` has the attachments this target is prepared with: colour attachment 0 of
    /// `color_format`, the depth attachment [`Target::with_depth`] names (else none) and the
    /// sample count [`Target::with_samples`] gives. It stays valid while the renderer holds
    /// pipelines for it: until [`super::Renderer::forget_target`] with this target (after which
    /// no [`super::Drawable`] prepared for it is recorded), or the renderer is dropped. The
    /// renderer caches pipelines by the handle: a pass destroyed without `forget_target`, and
    /// another made at the same handle, would be drawn with pipelines made for the first.
    pub unsafe fn render_pass(render_pass: vk::RenderPass, subpass: u32, color_format: vk::Format) -> Self {
        Target { pass: TargetPass::RenderPass { render_pass, subpass }, color_format, depth_format: None, samples: 1, frames_in_flight: 1 }
    }

    /// The caller's pass.
    pub fn pass(&self) -> TargetPass {
        self.pass
    }

    /// The format of the colour attachment the draws write (attachment 0 of the subpass).
    pub fn color_format(&self) -> vk::Format {
        self.color_format
    }

    /// The depth attachment's format, where the subpass has one: then vkshade's draws test and
    /// write depth. A scene whose objects can hide each other needs one.
    pub fn depth_format(&self) -> Option<vk::Format> {
        self.depth_format
    }

    /// The subpass's sample count: 1, 2, 4 or 8.
    pub fn samples(&self) -> u32 {
        self.samples
    }

    /// How many frames may be in flight at once: each has its own uniform buffers and
    /// descriptor sets, so [`super::Drawable::update`] of frame `i` never touches what the GPU
    /// may still read for another.
    pub fn frames_in_flight(&self) -> usize {
        self.frames_in_flight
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

    /// With `frames` frames in flight (1 to [`MAX_FRAMES_IN_FLIGHT`]; others are refused when
    /// prepared).
    pub fn with_frames_in_flight(mut self, frames: usize) -> Self {
        self.frames_in_flight = frames;
        self
    }

    /// What the pipelines depend on: everything but the frames in flight.
    pub(crate) fn pipeline_key(&self) -> Target {
        Target { frames_in_flight: 1, ..*self }
    }
}
