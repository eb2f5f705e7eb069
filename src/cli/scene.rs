//! Loading a scene (or a glTF file) with the options that override it.

use std::path::Path;

use vkshade::scene::{Choices, INTERPOLATIONS, MODELS, TERMS};
use vkshade::Scene;

use super::args::Overrides;
use super::{bad_input, Failure};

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
    if let Some(threshold) = overrides.light_cull_threshold {
        scene.shading.light_cull_threshold = threshold;
    }
    match overrides.error_budget {
        Some(super::args::Budget::Steps(steps)) => scene.output.error_budget = Some(steps),
        Some(super::args::Budget::Off) => (scene.output.error_budget, scene.output.default_budget) = (None, false),
        None => {}
    }
    if let Some(px) = overrides.silhouette_budget {
        scene.output.silhouette_budget = px;
    }
    // The switches, as the window's keys apply them too.
    let mut choices = Choices::default();
    choices.samples = overrides.samples;
    choices.model = overrides.model.as_ref().map(|name| MODELS.iter().find(|m| &m.0 == name).expect("clap checked the name").1);
    choices.interpolation = overrides.interpolation.as_ref().map(|name| INTERPOLATIONS.iter().find(|m| &m.0 == name).expect("clap checked the name").1);
    choices.term = overrides.term.as_ref().map(|name| TERMS.iter().find(|t| &t.0 == name).expect("clap checked the name").1);
    choices.light = overrides.light.map(|k| k as usize - 1);
    choices.literal = overrides.literal.then_some(true);
    choices.segments = overrides.segments;
    let scene = choices.apply(&scene).map_err(|e| match e {
        vkshade::Error::Invalid { field, message } if field == "output.light" => {
            bad_input(anyhow::anyhow!("--light {}: {message}", overrides.light.unwrap_or_default()))
        }
        vkshade::Error::Invalid { field, message } if field.ends_with(".segments") => {
            bad_input(anyhow::anyhow!("--segments {}: {message}", overrides.segments.unwrap_or_default()))
        }
        other => bad_input(other),
    })?;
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
    if let Err(error) = vkshade::memory::MemoryEstimate::check(&scene, Some(overrides.budget())) {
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
