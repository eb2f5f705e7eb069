//! What a caller's target decides: the projection's aspect ratio is the area's drawn into, not
//! the scene's `[output]`; the plan says the target's samples and formats as the target's.

use super::app::{App, COLOUR, DEPTH};
use super::{lit_difference, scene};
use crate::common;

use vkshade::ash::vk;
use vkshade::{Error, Renderer, Target};

#[test]
fn the_projection_takes_the_aspect_of_the_area_drawn_into() {
    let Some(mut reference) = common::renderer() else { return };
    let app = App::new();
    // The scene says 640x360 (16:9); the window is 200x200 (1:1).
    let scene = scene("scenes/spot_inner_outer.toml");
    let (width, height) = (200, 200);
    let mut square = scene.clone();
    (square.output.width, square.output.height) = (width, height);
    let expected = reference.render(&square).unwrap();

    // SAFETY: the app's handles outlive the renderer (dropped before the app).
    let mut renderer = unsafe { Renderer::from_raw(app.raw().with_features(false, true), Default::default()) }.unwrap();
    let mut drawable = renderer.prepare_for(&scene, &Target::dynamic(COLOUR).with_depth(DEPTH)).unwrap();
    let area = vk::Rect2D { offset: vk::Offset2D::default(), extent: vk::Extent2D { width, height } };
    let empty = drawable.update(0, &scene, vk::Extent2D { width: 0, height }).unwrap_err();
    assert!(matches!(empty, Error::InvalidArgument { .. }), "{empty}");
    drawable.update(0, &scene, area.extent).unwrap();
    // SAFETY: recording, inside dynamic rendering of the target's formats; the drawable outlives the frame.
    let frames = app.draw_frames(&renderer, (width, height), 1, |cmd, frame| unsafe { drawable.record(cmd, frame, area) });
    let (worst, lit) = lit_difference(&expected, &frames[0], [0; 4]);
    assert!(lit > 5_000, "{lit} lit pixels");
    assert_eq!(worst, 0, "the frame differs from the library's 200x200 render by up to {worst} steps");
}

#[test]
fn the_plan_of_a_callers_target_says_what_the_target_decides() {
    let Some(_) = common::renderer() else { return };
    let app = App::new();
    // The scene asks for 1 sample; the target has 4.
    let scene = scene("scenes/spot_inner_outer.toml");
    assert_eq!(scene.output.samples, 1);
    // SAFETY: as above.
    let mut renderer = unsafe { Renderer::from_raw(app.raw().with_features(false, true), Default::default()) }.unwrap();
    if !renderer.sample_counts().contains(&4) {
        return;
    }
    let target = Target::dynamic(COLOUR).with_depth(DEPTH).with_samples(4).with_frames_in_flight(3);
    let drawable = renderer.prepare_for(&scene, &target).unwrap();
    let text = drawable.plan().to_string();
    assert!(text.contains(&format!("  target     the caller's (dynamic rendering): {COLOUR:?}, depth {DEPTH:?} (reversed Z), 3 frames in flight, at the size of the area drawn into\n")), "{text}");
    assert!(text.contains("  samples    4 (the target's)\n"), "{text}");
    assert!(!text.contains("asked for") && !text.contains("640x360"), "{text}");
    assert_eq!(drawable.plan().target, Some(target));
}
