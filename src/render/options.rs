//! How a [`super::Renderer`] is set up.

use std::path::PathBuf;
use std::time::Duration;

use crate::vk::Validation;

/// How to set up a [`super::Renderer`]: `Options::default()` and the `with_*` methods (fields may be
/// added, so it is not built literally outside vkshade).
#[derive(Clone, Debug, Default)]
#[non_exhaustive]
pub struct Options {
    /// The Khronos validation layer: off unless asked for.
    pub validation: Validation,
    /// Draw with the uniform-driven pipeline (the lecture's loop over `uNumLights`), leaving
    /// nothing out that the specialised plan would: to measure what the plan is worth.
    pub uber: bool,
    /// A folder for the pipeline cache (`pipelines-<driver's cache UUID>.bin`): read when the
    /// renderer starts, written by [`super::Renderer::save_pipeline_cache`].
    pub pipeline_cache_dir: Option<PathBuf>,
    /// The most bytes (host and device together) a scene may take: a larger one is refused by
    /// [`super::Renderer::check_memory`] and [`super::Renderer::prepare`] before anything is allocated.
    pub memory_budget: Option<u64>,
    /// How long to wait for a frame before giving up with `Error::Timeout`; None: scaled to the
    /// frame's work ([`super::Plan::frame_timeout`]).
    pub frame_timeout: Option<Duration>,
    /// The device: its index in enumeration order or part of its name; None: discrete >
    /// integrated > virtual > CPU.
    pub device: Option<String>,
}

impl Options {
    /// With the validation layer as `validation` says.
    pub fn with_validation(mut self, validation: Validation) -> Self {
        self.validation = validation;
        self
    }

    /// With the uniform-driven pipeline (`uber`).
    pub fn with_uber(mut self, uber: bool) -> Self {
        self.uber = uber;
        self
    }

    /// With the pipeline cache kept in `folder`.
    pub fn with_pipeline_cache_dir(mut self, folder: Option<PathBuf>) -> Self {
        self.pipeline_cache_dir = folder;
        self
    }

    /// With a memory budget of `bytes`.
    pub fn with_memory_budget(mut self, bytes: Option<u64>) -> Self {
        self.memory_budget = bytes;
        self
    }

    /// With a frame timeout.
    pub fn with_frame_timeout(mut self, timeout: Option<Duration>) -> Self {
        self.frame_timeout = timeout;
        self
    }

    /// With the device chosen by its index or part of its name.
    pub fn with_device(mut self, device: Option<String>) -> Self {
        self.device = device;
        self
    }
}
