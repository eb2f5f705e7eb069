//! The arguments the commands share: the device's options, the options that override a scene
//! file, and `render`'s (which the capture of batches and sequences takes too).

use std::path::PathBuf;

use clap::builder::PossibleValuesParser;
use clap::{Args, ValueEnum};
use vkshade::scene::{INTERPOLATIONS, MAX_LIGHTS, MAX_SEGMENTS, MODELS, TERMS};

#[derive(Args, Default)]
pub(crate) struct DeviceArgs {
    /// The Vulkan device to render on: its index in the list the error for a wrong one prints,
    /// or part of its name (any case) [default: $VKSHADE_DEVICE, else a discrete GPU before an
    /// integrated one, a virtual one and a CPU].
    #[arg(long, value_name = "INDEX|NAME", value_parser = parse_device)]
    pub(crate) device: Option<String>,
    /// Khronos validation layer: off, required (on), or on when installed (auto) [default: off,
    /// or on where the environment has VKSHADE_VALIDATION=1]. It about doubles a small render's time.
    #[arg(long, value_enum)]
    pub(crate) validation: Option<ValidationArg>,
    /// Draw with the uniform-driven pipeline (the lecture's loop over uNumLights with its type
    /// switch) and leave nothing out: to measure what the specialised plan is worth.
    #[arg(long)]
    pub(crate) uber: bool,
    /// Neither read nor write the pipeline cache ($XDG_CACHE_HOME/vkshade, else ~/.cache/vkshade).
    #[arg(long)]
    pub(crate) no_pipeline_cache: bool,
    /// Give up on a frame the GPU has not finished after this many seconds [default: a minute
    /// and more, scaled to the frame's triangles, pixels and lights].
    #[arg(long, value_parser = parse_timeout)]
    pub(crate) timeout: Option<f64>,
    /// Compile the GLSL of this folder at run time instead of the shaders built in (a file it
    /// lacks is glsl/'s own): edit a copy of lighting.glsl and see it without a rebuild.
    #[arg(long, value_name = "DIR")]
    pub(crate) shaders: Option<PathBuf>,
}

fn parse_device(s: &str) -> Result<String, String> {
    if s.trim().is_empty() {
        return Err("must be a device's index or part of its name, got nothing".into());
    }
    Ok(s.to_string())
}

fn parse_timeout(s: &str) -> Result<f64, String> {
    match s.parse::<f64>() {
        Ok(x) if x > 0.0 && x <= 1e6 => Ok(x),
        _ => Err(format!("must be a number of seconds in (0, 1000000], got {s}")),
    }
}

#[derive(Clone, Copy, ValueEnum)]
pub(crate) enum ValidationArg {
    Auto,
    On,
    Off,
}

#[derive(Args)]
pub(crate) struct Overrides {
    /// Image width in pixels (overrides [output] width).
    #[arg(long, value_parser = clap::value_parser!(u32).range(1..=16384))]
    pub(crate) width: Option<u32>,
    /// Image height in pixels (overrides [output] height).
    #[arg(long, value_parser = clap::value_parser!(u32).range(1..=16384))]
    pub(crate) height: Option<u32>,
    /// MSAA samples: 1, 2, 4 or 8 (overrides [output] samples).
    #[arg(long, value_parser = parse_samples)]
    pub(crate) samples: Option<u32>,
    /// The shading model (overrides [shading] model).
    #[arg(long, value_parser = PossibleValuesParser::new(MODELS.iter().map(|m| m.0)))]
    pub(crate) model: Option<String>,
    /// Where the model is evaluated (overrides [shading] interpolation and each object's own).
    #[arg(long, value_parser = PossibleValuesParser::new(INTERPOLATIONS.iter().map(|m| m.0)))]
    pub(crate) interpolation: Option<String>,
    /// Tessellation of every built-in mesh (overrides each object's segments).
    #[arg(long, value_parser = clap::value_parser!(u32).range(1..=MAX_SEGMENTS as i64))]
    pub(crate) segments: Option<u32>,
    /// Leave a light out of an object where all such lights together add at most this many
    /// 8-bit steps to any of its pixels (overrides [shading] light_cull_threshold; 0: only
    /// lights that add nothing).
    #[arg(long, value_parser = parse_threshold)]
    pub(crate) light_cull_threshold: Option<f64>,
    /// Choose each object's interpolation and segments, and the samples, as the cheapest whose
    /// predicted error inside objects is at most STEPS 8-bit steps from the exact image
    /// (overrides [output] error_budget; `plan` says what it chose); `off` draws exactly what
    /// the scene says. A scene file without error_budget has 0.5, which chooses only what the
    /// scene leaves open.
    #[arg(long, value_name = "STEPS|off", value_parser = parse_error_budget)]
    pub(crate) error_budget: Option<Budget>,
    /// Under an error budget, how far the outline may lie from the true one, in pixels
    /// (overrides [output] silhouette_budget) [default: 0.5].
    #[arg(long, value_name = "PX", value_parser = parse_silhouette_budget)]
    pub(crate) silhouette_budget: Option<f64>,
    /// Render one term of the equation instead of all of it (overrides [output] term): the sums
    /// emission, global-ambient, ambient, diffuse and specular add up to the full image (in
    /// float, unclamped); attenuation, spot, n.l, r.v and n.h are factors of one light (grey);
    /// normal is 0.5 + 0.5 n.
    #[arg(long, value_parser = PossibleValuesParser::new(TERMS.iter().map(|t| t.0)))]
    pub(crate) term: Option<String>,
    /// Draw only light K, counted from 1 in the scene's order (overrides [output] light).
    #[arg(long, value_name = "K", value_parser = clap::value_parser!(u32).range(1..=MAX_LIGHTS as i64))]
    pub(crate) light: Option<u32>,
    /// Run the slide's code as written, without lighting.glsl's guards (as [shading] literal =
    /// true): NaN where the slide is undefined.
    #[arg(long)]
    pub(crate) literal: bool,
    /// For a glTF file: its camera to look through, by index or name [default: its first].
    #[arg(long)]
    pub(crate) camera: Option<String>,
    /// Let glTF files read external URIs outside their own folder (absolute paths, `..`).
    #[arg(long)]
    pub(crate) allow_outside_uris: bool,
    /// The most memory a glTF file and what it decodes to may take, in MiB [default: a quarter
    /// of the machine's memory].
    #[arg(long, value_parser = clap::value_parser!(u64).range(1..))]
    pub(crate) memory_budget: Option<u64>,
}

impl Overrides {
    /// How to read the glTF files of a scene (or the one given directly).
    pub(crate) fn model_options(&self) -> vkshade::model::LoadOptions {
        vkshade::model::LoadOptions { allow_outside_uris: self.allow_outside_uris, memory_budget: self.budget(), ..Default::default() }
    }

    /// --memory-budget in bytes, else the default.
    pub(crate) fn budget(&self) -> u64 {
        self.memory_budget.map_or_else(default_memory_budget, |mib| mib << 20)
    }
}

/// A quarter of the machine's memory (`MemTotal` in /proc/meminfo), else 4 GiB.
pub(crate) fn default_memory_budget() -> u64 {
    let total = std::fs::read_to_string("/proc/meminfo").ok().and_then(|info| {
        let line = info.lines().find(|l| l.starts_with("MemTotal:"))?;
        line.split_whitespace().nth(1)?.parse::<u64>().ok()
    });
    total.map_or(4 << 30, |kib| kib * 1024 / 4)
}

/// Degrees of a turn: finite and at most a million turns either way.
pub(crate) fn parse_orbit(s: &str) -> Result<f64, String> {
    match s.parse::<f64>() {
        Ok(x) if x.is_finite() && x.abs() <= 3.6e8 => Ok(x),
        _ => Err(format!("must be a number of degrees in [-360000000, 360000000], got {s}")),
    }
}

/// `--error-budget`: steps, or `off`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) enum Budget {
    Off,
    Steps(f64),
}

/// `s` as a number of `unit` within `(lo, hi)` (inclusive, the scene format's range for the
/// same field); `or` says what else it may be.
fn parse_within(s: &str, (lo, hi): (f64, f64), unit: &str, or: &str) -> Result<f64, String> {
    match s.parse::<f64>() {
        Ok(x) if (lo..=hi).contains(&x) => Ok(x),
        _ => Err(format!("must be a number of {unit} in [{lo}, {hi}]{or}, got {s}")),
    }
}

pub(crate) fn parse_error_budget(s: &str) -> Result<Budget, String> {
    if s == "off" {
        return Ok(Budget::Off);
    }
    parse_within(s, vkshade::scene::ERROR_BUDGET_RANGE, "8-bit steps", ", or off").map(Budget::Steps)
}

fn parse_silhouette_budget(s: &str) -> Result<f64, String> {
    parse_within(s, vkshade::scene::SILHOUETTE_BUDGET_RANGE, "pixels", "")
}

pub(crate) fn parse_threshold(s: &str) -> Result<f64, String> {
    parse_within(s, vkshade::scene::LIGHT_CULL_THRESHOLD_RANGE, "8-bit steps", "")
}

pub(crate) fn parse_samples(s: &str) -> Result<u32, String> {
    match s.parse::<u32>() {
        Ok(n @ (1 | 2 | 4 | 8)) => Ok(n),
        _ => Err(format!("must be 1, 2, 4 or 8, got {s}")),
    }
}

#[derive(Args)]
pub(crate) struct RenderArgs {
    /// The scene files (TOML, format 1) or glTF files (.gltf, .glb); several are a batch,
    /// written into the folder -o names.
    #[arg(required = true)]
    pub(crate) scenes: Vec<PathBuf>,
    /// Where to write the frame: .png (8-bit) or .exr (RGBA32F, linear), replaced only by a
    /// complete file; a folder (DIR/) for several scenes (DIR/NAME.png); a pattern with %d for a
    /// sequence (out/frame_%04d.png).
    #[arg(short, long, default_value = "frame.png")]
    pub(crate) output: PathBuf,
    /// Render a sequence of this many frames (needs a pattern for -o).
    #[arg(long, default_value_t = 1, value_parser = clap::value_parser!(u32).range(1..=10_000_000))]
    pub(crate) frames: u32,
    /// Turn the camera this many degrees about its target, around its up axis, over the sequence.
    #[arg(long, default_value_t = 0.0, allow_negative_numbers = true, value_parser = parse_orbit)]
    pub(crate) orbit: f64,
    /// Render only every N-th frame of the sequence from frame I (I/N, 0 <= I < N): shards
    /// together write every frame once.
    #[arg(long, value_parser = vkshade::capture::Shard::parse)]
    pub(crate) shard: Option<vkshade::capture::Shard>,
    /// Leave out the frames whose file is already there and whole (it decodes, at the frame's
    /// size and format): a retried or resumed capture renders only what is missing.
    #[arg(long)]
    pub(crate) skip_existing: bool,
    /// Print one JSON line per written frame (instead of the progress bar and the summary).
    #[arg(long)]
    pub(crate) json: bool,
    /// Threads encoding and writing frames while the next renders [default: the CPU count].
    #[arg(long, value_parser = clap::value_parser!(u32).range(1..=256))]
    pub(crate) workers: Option<u32>,
    #[command(flatten)]
    pub(crate) overrides: Overrides,
    /// Also print the plan: what the scene needs and what is left out.
    #[arg(long)]
    pub(crate) plan: bool,
    /// For a glTF file: print the scene made from it (a scene file to start editing from) and
    /// render nothing.
    #[arg(long)]
    pub(crate) print_scene: bool,
    #[command(flatten)]
    pub(crate) device: DeviceArgs,
}
