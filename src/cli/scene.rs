//! What the commands share about scenes: the options that override a scene file, and loading
//! a scene (or a glTF file) with them.

use std::path::Path;

use clap::builder::PossibleValuesParser;
use clap::Args;
use vkshade::scene::{INTERPOLATIONS, MAX_LIGHTS, MAX_SEGMENTS, MODELS, TERMS};
use vkshade::Scene;

use super::{bad_input, Failure};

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
    /// Where the model is evaluated (overrides [shading] interpolation).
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
    fn model_options(&self) -> vkshade::model::LoadOptions {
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

pub(crate) fn parse_threshold(s: &str) -> Result<f64, String> {
    match s.parse::<f64>() {
        Ok(x) if (0.0..=255.0).contains(&x) => Ok(x),
        _ => Err(format!("must be a number of 8-bit steps in [0, 255], got {s}")),
    }
}

pub(crate) fn parse_samples(s: &str) -> Result<u32, String> {
    match s.parse::<u32>() {
        Ok(n @ (1 | 2 | 4 | 8)) => Ok(n),
        _ => Err(format!("must be 1, 2, 4 or 8, got {s}")),
    }
}

/// Whether `path` names a glTF file (rendered as a scene made from it) rather than a scene file.
pub(crate) fn is_model(path: &Path) -> bool {
    path.extension().is_some_and(|e| e.eq_ignore_ascii_case("gltf") || e.eq_ignore_ascii_case("glb"))
}

/// The scene text of a glTF file's scene (see `vkshade::scene::model_scene_text`).
pub(crate) fn model_scene(path: &Path, overrides: &Overrides) -> Result<String, Failure> {
    vkshade::scene::model_scene_text(path, overrides.camera.as_deref(), &overrides.model_options()).map_err(bad_input)
}

pub(crate) fn load(path: &Path, overrides: &Overrides) -> Result<Scene, Failure> {
    let mut scene = if is_model(path) {
        // Parsed as written, so what is drawn is what --print-scene prints; its mesh path is
        // relative to the model's folder, as the scene text's own would be.
        vkshade::scene::from_str_with(&model_scene(path, overrides)?, &path.display().to_string(), &overrides.model_options())
            .map_err(bad_input)?
    } else {
        if overrides.camera.is_some() {
            return Err(bad_input(anyhow::anyhow!("--camera chooses a glTF file's camera; {} is a scene file", path.display())));
        }
        vkshade::scene::from_path_with(path, &overrides.model_options()).map_err(bad_input)?
    };
    if let Some(w) = overrides.width {
        scene.output.width = w;
    }
    if let Some(h) = overrides.height {
        scene.output.height = h;
    }
    if let Some(s) = overrides.samples {
        scene.output.samples = s;
    }
    if let Some(name) = &overrides.model {
        scene.shading.model = MODELS.iter().find(|m| m.0 == name).expect("clap checked the name").1;
    }
    if let Some(name) = &overrides.interpolation {
        scene.shading.interpolation = INTERPOLATIONS.iter().find(|m| m.0 == name).expect("clap checked the name").1;
    }
    if let Some(threshold) = overrides.light_cull_threshold {
        scene.shading.light_cull_threshold = threshold;
    }
    if let Some(name) = &overrides.term {
        scene.output.term = TERMS.iter().find(|t| t.0 == name).expect("clap checked the name").1;
    }
    if let Some(k) = overrides.light {
        scene.only_light(k as usize - 1).map_err(|e| bad_input(anyhow::anyhow!("--light {k}: {}", invalid_message(e))))?;
    }
    scene.shading.literal |= overrides.literal;
    if let Some(segments) = overrides.segments {
        for object in &mut scene.objects {
            let min = object.mesh.min_segments();
            if segments < min {
                return Err(bad_input(anyhow::anyhow!("--segments {segments}: a {} needs at least {min}", object.mesh.name())));
            }
            object.segments = segments;
        }
    }
    let narrowest = vkshade::scene::Camera::narrowest_fov_y(scene.output.height);
    if scene.camera.projection == vkshade::scene::Projection::Perspective && scene.camera.fov_y < narrowest {
        return Err(bad_input(anyhow::anyhow!(
            "--height {}: the camera's fov_y = {:e} degrees is finer than f32 resolves over that many pixels (at least {narrowest:e})",
            scene.output.height,
            scene.camera.fov_y
        )));
    }
    // An override can break a rule across fields (--model gooch with a file's term).
    scene.validate().map_err(|e| bad_input(anyhow::anyhow!("{}: {}", path.display(), invalid_message(e))))?;
    // Before anything is built: the plan alone would tessellate every mesh.
    if let Err(error) = vkshade::render::MemoryEstimate::check(&scene, Some(overrides.budget())) {
        return Err(bad_input(anyhow::anyhow!("{}: {error}; --memory-budget MIB raises it", path.display())));
    }
    Ok(scene)
}

/// What an `Error::Invalid` says, without the field it names.
fn invalid_message(error: vkshade::Error) -> String {
    match error {
        vkshade::Error::Invalid { message, .. } => message,
        other => other.to_string(),
    }
}
