//! Threads: one renderer's prepared scenes drawn from several threads at once (one queue, behind
//! its lock), and two renderers on two threads, each frame identical to a render made alone,
//! with the validation layer on and silent.

use crate::common;

fn scene(name: &str) -> vkshade::Scene {
    let mut scene = common::load_scene(name);
    scene.output.width = 96;
    scene.output.height = 72;
    scene
}

#[test]
fn prepared_scenes_draw_from_many_threads_at_once() {
    let Some(mut renderer) = common::renderer() else { return };
    let log = renderer.validation_log();
    let scenes = [scene("multiple_lights.toml"), scene("spot_inner_outer.toml"), scene("materials.toml")];
    let alone: Vec<_> = scenes.iter().map(|s| renderer.render(s).unwrap().into_pixels()).collect();
    let prepared: Vec<_> = scenes.iter().map(|s| renderer.prepare(s).unwrap()).collect();
    std::thread::scope(|threads| {
        for (i, p) in prepared.iter().enumerate() {
            // Two threads per prepared scene: its own lock, and the queue's, both contended.
            for _ in 0..2 {
                let want = &alone[i];
                threads.spawn(move || {
                    for _ in 0..15 {
                        assert_eq!(p.draw().unwrap().pixels(), want, "scene {i} drawn on a thread");
                    }
                });
            }
        }
    });
    drop(prepared);
    drop(renderer);
    common::assert_validation_clean(&log);
}

#[test]
fn two_renderers_on_two_threads() {
    let names = ["multiple_lights.toml", "spot_inner_outer.toml"];
    let frames: Vec<_> = std::thread::scope(|threads| {
        let handles: Vec<_> = names
            .iter()
            .map(|name| {
                threads.spawn(move || {
                    let mut renderer = common::renderer()?;
                    let log = renderer.validation_log();
                    let frames: Vec<_> = (0..10).map(|_| renderer.render(&scene(name)).unwrap().into_pixels()).collect();
                    drop(renderer);
                    common::assert_validation_clean(&log);
                    Some(frames)
                })
            })
            .collect();
        handles.into_iter().map(|h| h.join().unwrap()).collect()
    });
    for (name, frames) in names.iter().zip(frames) {
        let Some(frames) = frames else { return };
        assert!(frames.windows(2).all(|w| w[0] == w[1]), "{name}: every frame the same");
        let Some(renderer) = common::renderer() else { return };
        assert_eq!(*common::render_clean(renderer, &scene(name)).pixels(), frames[0], "{name}: as rendered alone");
    }
}
