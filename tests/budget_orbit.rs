//! A moving view keeps its choice: a turntable under an error budget is chosen once for all
//! its cameras (eight of them predicted, the frames between held by the margins of what lies
//! between), prepared once and drawn with only its camera moved, and every frame is held to
//! the budget at its own camera, against the exact image.

use crate::common;

use std::path::Path;

use vkshade::render::accuracy::{Choice, Views};
use vkshade::scene::{Camera, Cone, LightKind, PixelFormat, Scene};
use vkshade::study::budget::{against_exact, ExactOf, BUDGETS};

/// `frames` cameras turning `degrees` about the target.
fn turntable(scene: &Scene, frames: u32, degrees: f64) -> Vec<Camera> {
    (0..frames).map(|k| vkshade::capture::orbit(&scene.camera, degrees * k as f64 / frames as f64)).collect()
}

/// Each frame of the turntable of `scene` at each budget, each frame's exact image made once for
/// the three (it reads nothing a choice changes): the lines of the frames that broke a budget
/// their prediction held.
fn held(renderer: &mut vkshade::Renderer, scene: &Scene, frames: u32, degrees: f64) -> Vec<String> {
    let cameras = turntable(scene, frames, degrees);
    let mut broken = Vec::new();
    // Each budget chosen once for the whole turntable, and prepared once.
    let mut budgets = Vec::new();
    for b in BUDGETS {
        let mut scene = scene.clone();
        scene.output.error_budget = Some(b);
        scene.output.format = PixelFormat::Rgba32F;
        let choice = Choice::new(&scene, Views::Cameras(cameras.clone()), Some(frames as u64)).expect("the prediction does not fail").unwrap();
        let prepared = renderer.prepare_chosen(&scene, Some(choice.clone())).unwrap();
        let pipelines = prepared.drawable().draws();
        budgets.push((b, scene, choice, prepared, pipelines));
    }
    for (k, camera) in cameras.iter().enumerate() {
        let mut at = scene.clone();
        at.camera = camera.clone();
        let exact = ExactOf::new(&at).unwrap();
        for (b, scene, choice, prepared, _) in &mut budgets {
            at.output = scene.output.clone();
            prepared.update(&at).unwrap_or_else(|e| panic!("frame {k} at {b}: {e}"));
            let frame = prepared.draw().unwrap();
            let held = against_exact(&frame, &exact).unwrap();
            let line = format!(
                "budget {b:>3}, frame {k:>2}: {} predicted {:.3}, measured {:.3} steps ({} px), outline {:.2} px",
                choice.objects.iter().map(|o| format!("{} {} seg", o.interpolation.name(), o.segments)).collect::<Vec<_>>().join(" + "),
                choice.objects.iter().map(|o| o.interior).fold(f64::NAN, f64::max),
                held.interior,
                held.interior_pixels,
                held.outline
            );
            eprintln!("{line}");
            let within = choice.objects.iter().all(|o| o.within);
            if within && (held.interior > *b || held.outline > scene.output.silhouette_budget) {
                broken.push(line);
            }
        }
    }
    // Prepared once: every camera moved into the same draws.
    for (_, _, _, prepared, pipelines) in &budgets {
        assert_eq!(prepared.drawable().draws(), *pipelines);
    }
    broken
}

/// `scene` with each spot's hard cutoff taken away (its exponent's falloff kept): a hard cone
/// edge is said and placed per fragment, its pixels not held to the budget (docs/accuracy.md).
fn softened(mut scene: Scene) -> Scene {
    for light in &mut scene.lights {
        if let LightKind::Spot { cone: Cone::Exponent { cutoff, .. }, .. } = &mut light.kind {
            *cutoff = 180.0;
        }
    }
    scene
}

#[test]
fn every_frame_of_a_turntable_keeps_its_budget() {
    let Some(mut renderer) = common::renderer() else { return };
    let log = renderer.validation_log();
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut broken = Vec::new();
    for (name, frames, degrees) in [("ellipsoid_seven_lights", 20, 360.0), ("torus", 12, 120.0)] {
        let mut scene = softened(vkshade::scene::from_path(&root.join("scenes").join("study").join(format!("{name}.toml"))).unwrap());
        (scene.output.width, scene.output.height) = (200, 150);
        broken.extend(held(&mut renderer, &scene, frames, degrees).into_iter().map(|l| format!("{name}: {l}")));
    }
    drop(renderer);
    common::assert_validation_clean(&log);
    assert!(broken.is_empty(), "over the budget:\n{}", broken.join("\n"));
}
