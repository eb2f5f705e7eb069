//! The lecture's switches, as `vkshade render`'s options set them (`--model`, `--interpolation`,
//! `--term`, `--light`, `--segments`, `--samples`, `--literal`), and the keys that change them.
//! The window draws the scene it was given (its file, with the panel's edits) with the
//! switches applied on top, so a reload of the file keeps what the keys chose.

use crate::scene::{Choices, Scene, INTERPOLATIONS, MAX_SEGMENTS, MODELS, TERMS};

/// What the keys chose: `vkshade render`'s switches ([`Choices`]); None: as the scene says.
pub(crate) type Switches = Choices;

/// What a key does.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Action {
    NextModel,
    NextInterpolation,
    NextTerm,
    NextLight,
    MoreSegments,
    FewerSegments,
    NextSamples,
    ToggleLiteral,
    ResetCamera,
    SaveScene,
    SaveImage,
    TogglePanel,
    Quit,
}

/// The keys, as docs/viewer.md lists them.
pub(crate) const KEYS: &[(&str, Action, &str)] = &[
    ("M", Action::NextModel, "next model: phong, blinn-phong, toon, gooch, unlit"),
    ("I", Action::NextInterpolation, "next interpolation: flat, gouraud, phong"),
    ("T", Action::NextTerm, "next term of the equation (full, emission, ... normal)"),
    ("L", Action::NextLight, "only the next light (all, 1, 2, ...), as --light"),
    ("+", Action::MoreSegments, "double the built-in meshes' segments"),
    ("-", Action::FewerSegments, "halve the built-in meshes' segments"),
    ("A", Action::NextSamples, "next MSAA sample count: 1, 2, 4, 8"),
    ("G", Action::ToggleLiteral, "the slide's code as written (literal) on and off"),
    ("R", Action::ResetCamera, "back to the scene's camera"),
    ("S", Action::SaveScene, "save the scene as shown, as a scene file"),
    ("P", Action::SaveImage, "save the frame as a PNG, with the scene that renders it"),
    ("H", Action::TogglePanel, "hide or show the panel"),
    ("Q", Action::Quit, "quit (Escape too)"),
];

/// The action of a key's text (as typed: `m` and `M` alike), if any.
pub(crate) fn action(text: &str) -> Option<Action> {
    match text {
        "=" => Some(Action::MoreSegments),
        "_" => Some(Action::FewerSegments),
        _ => KEYS.iter().find(|k| k.0.eq_ignore_ascii_case(text)).map(|k| k.1),
    }
}

fn next<T: Copy + PartialEq>(list: &[(&str, T)], now: T) -> T {
    let at = list.iter().position(|e| e.1 == now).unwrap_or(0);
    list[(at + 1) % list.len()].1
}

/// Changes the switch `action` is for, given the scene as the switches show it; false for an
/// action that is not a switch.
pub(crate) fn apply_action(switches: &mut Switches, action: Action, shown: &Scene, lights: usize, samples: &[u32]) -> bool {
    match action {
        Action::NextModel => switches.model = Some(next(MODELS, shown.shading.model)),
        Action::NextInterpolation => switches.interpolation = Some(next(INTERPOLATIONS, shown.shading.interpolation)),
        Action::NextTerm => switches.term = Some(next(TERMS, shown.output.term)),
        Action::NextLight => {
            switches.light = match switches.light {
                None if lights > 0 => Some(0),
                Some(k) if k + 1 < lights => Some(k + 1),
                _ => None,
            };
        }
        Action::MoreSegments | Action::FewerSegments => {
            let now = switches.segments.unwrap_or_else(|| shown.objects.iter().map(|o| o.segments).max().unwrap_or(64));
            let wanted = if action == Action::MoreSegments { now.saturating_mul(2) } else { now / 2 };
            // At least what every built-in mesh needs (a torus 6).
            switches.segments = Some(wanted.clamp(6, MAX_SEGMENTS.min(1024)));
        }
        Action::NextSamples => {
            let now = shown.output.samples;
            let at = samples.iter().position(|&s| s == now);
            switches.samples = Some(at.map_or(1, |i| samples[(i + 1) % samples.len()]));
        }
        Action::ToggleLiteral => switches.literal = Some(!shown.shading.literal),
        _ => return false,
    }
    true
}

/// `scene` with the switches applied: what the window draws. A light chosen past the scene's
/// last (the file lost lights since) is dropped from the choice.
pub(crate) fn applied(switches: &mut Switches, scene: &Scene) -> Scene {
    if switches.light.is_some_and(|k| k >= scene.lights.len()) {
        switches.light = None;
    }
    // The keys keep the segments at 6 or more, which every mesh takes, and the light in range.
    switches.apply(scene).unwrap_or_else(|_| scene.clone())
}

/// One line saying what the switches show, as `vkshade render`'s options would.
pub(crate) fn describe(shown: &Scene, light: Option<usize>) -> String {
    let term = TERMS.iter().find(|t| t.1 == shown.output.term).map_or("full", |t| t.0);
    let light = light.map_or("all lights".to_string(), |k| format!("light {}", k + 1));
    let segments = shown.objects.iter().filter(|o| !matches!(o.mesh, crate::scene::MeshSource::Model(_))).map(|o| o.segments).max();
    let segments = segments.map_or(String::new(), |s| format!(", {s} segments"));
    format!(
        "{}, {}, term {term}, {light}{segments}, {} sample{}{}",
        shown.shading.model.name(),
        shown.shading.interpolation.name(),
        shown.output.samples,
        if shown.output.samples == 1 { "" } else { "s" },
        if shown.shading.literal { ", literal" } else { "" }
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_model_key_walks_the_lecture_s_models_and_comes_back() {
        let scene = Scene::default_scene();
        let mut switches = Switches::default();
        let mut seen = vec![scene.shading.model];
        for _ in 0..MODELS.len() {
            let shown = applied(&mut switches, &scene);
            apply_action(&mut switches, Action::NextModel, &shown, scene.lights.len(), &[1, 2, 4, 8]);
            seen.push(applied(&mut switches, &scene).shading.model);
        }
        assert_eq!(seen.first(), seen.last());
        assert_eq!(seen[1], crate::scene::Model::BlinnPhong);
    }

    #[test]
    fn the_light_key_draws_one_light_then_all_again() {
        let scene = Scene::default_scene();
        let mut switches = Switches::default();
        let mut counts = Vec::new();
        for _ in 0..=scene.lights.len() {
            let shown = applied(&mut switches, &scene);
            apply_action(&mut switches, Action::NextLight, &shown, scene.lights.len(), &[1]);
            counts.push(applied(&mut switches, &scene).lights.len());
        }
        assert_eq!(counts, [1, 1, 1, scene.lights.len()]);
    }

    #[test]
    fn the_interpolation_key_sets_every_object_s_own_too() {
        let mut scene = Scene::default_scene();
        scene.objects[0].interpolation = Some(crate::scene::Interpolation::Gouraud);
        let mut switches = Switches::default();
        let shown = applied(&mut switches, &scene);
        assert_eq!(shown.objects[0].interpolation(&shown.shading), crate::scene::Interpolation::Gouraud);
        apply_action(&mut switches, Action::NextInterpolation, &shown, scene.lights.len(), &[1]);
        let shown = applied(&mut switches, &scene);
        // Phong's next is flat: the object's own gave way.
        assert_eq!(shown.objects[0].interpolation(&shown.shading), crate::scene::Interpolation::Flat);
    }

    #[test]
    fn keys_are_found_by_their_text_in_either_case() {
        assert_eq!(action("m"), Some(Action::NextModel));
        assert_eq!(action("M"), Some(Action::NextModel));
        assert_eq!(action("="), Some(Action::MoreSegments));
        assert_eq!(action("z"), None);
    }
}
