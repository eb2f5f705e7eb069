//! Sustained use: one renderer, a thousand frames of changing scenes (each scene's camera turned
//! a little every frame, the scene changing every few frames), every frame byte for byte the one
//! a fresh renderer makes of it alone, resident memory flat after the warm-up, and the
//! validation layer (synchronization validation included) silent throughout.
//!
//! The suite runs a thousand frames (about 10 s here); `cargo test --release --test soak --
//! --ignored` runs ten thousand.

mod common;

use vkshade::Scene;

const SCENES: [&str; 6] = ["multiple_lights.toml", "spot_inner_outer.toml", "materials.toml", "toon.toml", "gouraud.toml", "duck_spot.toml"];
/// Distinct frames: each scene at this many camera angles.
const ANGLES: usize = 5;

fn frame_scene(k: usize) -> Scene {
    let name = SCENES[(k / 3) % SCENES.len()];
    let mut scene = common::load_scene(name);
    scene.output.width = 80;
    scene.output.height = 60;
    let angle = (k % ANGLES) as f64 * 0.3;
    let offset = scene.camera.eye - scene.camera.target;
    let turned = glam::DQuat::from_axis_angle(scene.camera.up.normalize(), angle) * offset;
    scene.camera.eye = scene.camera.target + turned;
    scene
}


fn soak(frames: usize) {
    // The frames as a fresh renderer makes each alone.
    let distinct = SCENES.len() * 3;
    let mut alone = Vec::new();
    for k in 0..distinct {
        let Some(renderer) = common::renderer() else { return };
        alone.push(common::render_clean(renderer, &frame_scene(k)).into_pixels());
    }
    let Some(mut renderer) = common::renderer() else { return };
    let log = renderer.validation_log();
    // Resident memory swings by some 10 % from frame to frame (the driver's and the layer's
    // transient allocations): the warm-up's is the most it reached over its last half.
    let (mut settled, mut peak) = (0, 0);
    for k in 0..frames {
        let frame = renderer.render(&frame_scene(k % distinct)).unwrap();
        assert!(*frame.pixels() == alone[k % distinct], "frame {k} differs from the same scene rendered alone");
        if (frames / 10..=frames / 5).contains(&k) {
            settled = settled.max(common::resident_kib());
        } else if k > frames / 5 {
            peak = peak.max(common::resident_kib());
        }
        assert!(log.messages().is_empty(), "frame {k}: {:?}", log.messages());
    }
    drop(renderer);
    common::assert_validation_clean(&log);
    eprintln!("resident memory: {settled} KiB after the warm-up, at most {peak} KiB after it, over {frames} frames");
    assert!(peak <= settled + settled / 20 + 8192, "resident memory grew: {settled} KiB after the warm-up, {peak} KiB at most");
}

#[test]
fn a_thousand_frames_of_changing_scenes() {
    soak(1000);
}

#[test]
#[ignore = "the long soak: cargo test --release --test soak -- --ignored"]
fn ten_thousand_frames_of_changing_scenes() {
    soak(10_000);
}
