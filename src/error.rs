//! The library's one error type.

use std::path::PathBuf;

use ash::vk;

/// Everything that can go wrong in vkshade, with enough context to act on it.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// A scene file (or a value in it) is invalid; `line` and `col` are 1-based.
    #[error("{path}:{line}:{col}: {message}")]
    Scene {
        /// The scene file, as named.
        path: String,
        /// 1-based line.
        line: usize,
        /// 1-based column, in characters.
        col: usize,
        /// What is wrong, and what is expected.
        message: String,
    },

    /// A scene built in code breaks a rule of the scene format ([`crate::Scene::validate`]);
    /// `field` is its path in the scene (`lights[1].attenuation`).
    #[error("scene {field}: {message}")]
    Invalid {
        /// Where in the scene (`objects[0].material.shininess`).
        field: String,
        /// The rule broken, in the file loader's words.
        message: String,
    },

    /// A glTF file (or what it points to) is invalid or unsafe to load; `pointer` is the JSON
    /// pointer of the offending part (`/accessors/3`), empty for the file as a whole.
    #[error("{path}: {}{message}", if pointer.is_empty() { String::new() } else { format!("{pointer}: ") })]
    Model {
        /// The glTF file, as named.
        path: String,
        /// The JSON pointer of the offending part.
        pointer: String,
        /// What is wrong.
        message: String,
    },

    /// A Vulkan call failed.
    #[error("{call} failed: {result}")]
    Vulkan {
        /// The Vulkan function.
        call: &'static str,
        /// What it returned.
        result: vk::Result,
    },

    /// No usable Vulkan loader, driver or device.
    #[error("no Vulkan device: {0}")]
    NoDevice(String),

    /// The Khronos validation layer was required but is not installed.
    #[error("the Khronos validation layer (VK_LAYER_KHRONOS_validation) is not installed; on Debian: apt-get install vulkan-validationlayers")]
    NoValidationLayer,

    /// The device cannot do what the scene asks (and there is no fallback).
    #[error("unsupported by {device}: {what}")]
    Unsupported {
        /// The device's name and kind.
        device: String,
        /// What it cannot do, and what to do instead.
        what: String,
    },

    /// The GPU had not finished a submission when its time was up.
    #[error("the GPU has not finished the frame after {seconds:.0} s; a larger frame may need a longer timeout")]
    Timeout {
        /// How long it waited.
        seconds: f64,
    },

    /// An earlier submission did not finish within its timeout ([`Error::Timeout`]) and the GPU
    /// may still be running it: the device takes no more work from vkshade, and nothing on it is
    /// destroyed.
    #[error("{device}: an earlier frame did not finish in time and may still be running; this device takes no more work: start a new renderer (a process that exits frees it)")]
    DeviceLost {
        /// The device's name.
        device: String,
    },

    /// A prepared scene was updated with a scene its pipelines or meshes cannot draw; nothing
    /// was written, and the scene needs preparing again.
    #[error("the scene no longer fits what was prepared: {what}; prepare it again")]
    Changed {
        /// What differs from what was prepared.
        what: String,
    },

    /// The scene would take more memory than the budget allows; nothing was allocated.
    #[error("the scene needs {estimate}, over the memory budget of {}", crate::memory::mib(*budget))]
    OverBudget {
        /// What the scene would take.
        estimate: crate::memory::MemoryEstimate,
        /// The budget, bytes.
        budget: u64,
    },

    /// GPU memory could not be allocated.
    #[error("GPU memory allocation failed: {0}")]
    Allocation(#[from] gpu_allocator::AllocationError),

    /// Reading or writing a file failed; `path` is the one the user named.
    #[error("{}: {error}", path.display())]
    Io {
        /// The file, as the user named it.
        path: PathBuf,
        /// The system's error.
        error: std::io::Error,
    },

    /// An output path vkshade will not write (an input, a folder, an unknown format, a missing
    /// folder), found before anything is rendered.
    #[error("{}: {message}", path.display())]
    Output {
        /// The output path, as given.
        path: PathBuf,
        /// Why it is refused.
        message: String,
    },

    /// A float frame holds NaN or infinite pixels: every accepted scene has finite, bounded
    /// colours, so this is the renderer's fault, never the scene's.
    #[error("{count} pixels are not finite (NaN or infinity); that is a bug in vkshade, not in the scene: please report it with the scene")]
    NonFinite {
        /// How many pixels.
        count: usize,
    },

    /// GLSL read at run time (`vk::Folder`, feature `runtime-glsl`) does not compile; each line is
    /// shaderc's `file:line: error: ...`.
    #[error("GLSL does not compile:\n{}", lines.join("\n"))]
    Glsl {
        /// The compiler's messages, each with its file and line.
        lines: Vec<String>,
    },

    /// A call's argument the function cannot take: an index past the end, pixels that do not
    /// make the size given, an empty input. Nothing was changed.
    #[error("{message}")]
    InvalidArgument {
        /// What is wrong with it.
        message: String,
    },

    /// Two images that cannot be compared (their sizes differ).
    #[error("{message}")]
    Incomparable {
        /// Why.
        message: String,
    },

    /// The error budget's prediction failed on this scene (a fault of vkshade's, not of the
    /// scene): draw it with what it names (`error_budget = "off"`, `--error-budget off`), and
    /// report it with the scene.
    #[error("the error budget's prediction failed: {0}; draw it as the scene names it (--error-budget off), and report this scene")]
    Prediction(String),

    /// The window (`vkshade::view`, feature `viewer`) cannot be opened or drawn: no display, a
    /// surface the device cannot present to, the panel's renderer failing.
    #[error("window: {0}")]
    Window(String),

    /// Encoding an image failed (other than in writing it: that is `Io`).
    #[error("{}: cannot encode the image: {error}", path.display())]
    Image {
        /// The file being written.
        path: PathBuf,
        /// The encoder's error.
        error: image::ImageError,
    },
}

/// vkshade's result: [`Error`] unless said otherwise.
pub type Result<T, E = Error> = std::result::Result<T, E>;

impl Error {
    /// An encoder's failure at `path`: a write that failed is an I/O error, said as one.
    pub(crate) fn image(path: &std::path::Path, error: image::ImageError) -> Error {
        match error {
            image::ImageError::IoError(error) => Error::Io { path: path.to_path_buf(), error },
            error => Error::Image { path: path.to_path_buf(), error },
        }
    }
}

/// Names the Vulkan call that produced an error result.
pub(crate) trait VkResultExt<T> {
    fn vk(self, call: &'static str) -> Result<T>;
}

impl<T> VkResultExt<T> for std::result::Result<T, vk::Result> {
    fn vk(self, call: &'static str) -> Result<T> {
        self.map_err(|result| Error::Vulkan { call, result })
    }
}
