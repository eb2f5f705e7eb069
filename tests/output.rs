//! Output options: MSAA (with the device's fallback), sRGB encoding, sizes, and an empty scene.

mod common;

use common::{assert_agrees, render_clean, renderer, scene};

fn text(output: &str) -> String {
    format!(
        r#"
format = 1
[output]
{output}
[camera]
eye = [0.0, 0.0, 3.0]
target = [0.0, 0.0, 0.0]
[[lights]]
type = "point"
position = [2.0, 2.0, 3.0]
[[objects]]
mesh = "cube"
material = "turquoise"
rotation = [30.0, 40.0, 0.0]
"#
    )
}

#[test]
fn msaa_blends_silhouettes_and_keeps_interiors_exact() {
    let mut frames = Vec::new();
    for samples in [1, 4] {
        let Some(r) = renderer() else { return };
        let scene = scene(&text(&format!("width = 120\nheight = 90\nsamples = {samples}\nbackground = [0.0, 0.0, 0.0]")));
        let plan = r.plan(&scene);
        assert_eq!(plan.samples, samples, "lavapipe offers 1 and 4");
        let frame = render_clean(r, &scene);
        assert_agrees(&scene, &frame, 3, 2.0, 100);
        frames.push(frame);
    }
    // MSAA changes edge pixels only: silhouettes and the cube's creases, none of them interior.
    let reference = vkshade::reference::Reference::new(&scene(&text("width = 120\nheight = 90")));
    let mut changed = 0;
    for y in 0..90 {
        for x in 0..120 {
            if frames[0].pixel(x, y) != frames[1].pixel(x, y) {
                changed += 1;
                assert!(!reference.is_interior(x, y), "MSAA changed interior pixel ({x}, {y})");
            }
        }
    }
    assert!(changed > 100, "4x MSAA should blend the edges: {changed} pixels changed");
}

#[test]
fn unsupported_sample_counts_fall_back_to_the_most_offered_below() {
    let Some(r) = renderer() else { return };
    let scene = scene(&text("width = 40\nheight = 30\nsamples = 8"));
    let plan = r.plan(&scene);
    assert_eq!((plan.requested_samples, plan.samples), (8, 4));
    render_clean(r, &scene);
}

#[test]
fn srgb_output_is_encoded_on_store() {
    let Some(r) = renderer() else { return };
    let srgb = scene(&text("width = 96\nheight = 72\ncolor = \"srgb\"\nbackground = [0.2, 0.2, 0.2]"));
    let frame = render_clean(r, &srgb);
    // The twin encodes too, so interiors agree; the background 0.2 encodes to 124/255.
    assert_agrees(&srgb, &frame, 3, 2.0, 100);
    assert_eq!(frame.pixel(0, 0)[..3], [124, 124, 124]);
}

#[test]
fn odd_sizes_and_an_empty_scene() {
    let Some(r) = renderer() else { return };
    let empty = scene("format = 1\n[output]\nwidth = 1\nheight = 333\nbackground = [1.0, 0.5, 0.0]\n[camera]\neye = [0.0, 0.0, 1.0]\ntarget = [0.0, 0.0, 0.0]\n");
    let frame = render_clean(r, &empty);
    assert_eq!((frame.width, frame.height), (1, 333));
    // Nothing covers it: the background, with alpha (the covered share) 0.
    assert!(frame.rgb().chunks_exact(3).all(|p| p == [255, 128, 0]), "{:?}", frame.pixel(0, 0));
    assert_eq!(frame.coverage(0, 0), 0.0);
}

#[test]
fn one_renderer_renders_many_frames_and_variants() {
    let Some(mut r) = renderer() else { return };
    let log = r.validation_log();
    let a = scene(&text("width = 50\nheight = 40"));
    let b = scene(&text("width = 64\nheight = 48\nsamples = 4\ncolor = \"srgb\""));
    let first = r.render(&a).unwrap();
    r.render(&b).unwrap();
    assert_eq!(r.render(&a).unwrap().pixels, first.pixels, "the same scene renders the same pixels");
    drop(r);
    common::assert_validation_clean(&log);
}
