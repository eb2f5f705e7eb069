//! Loading a scene (or a glTF file) with the options that override it.

use std::path::Path;

use vkshade::scene::{INTERPOLATIONS, MODELS, TERMS};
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
