//! Output options: MSAA (with the device's fallback), sRGB encoding, sizes, and an empty scene.

use crate::common;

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
fn msaa_blends_silhouettes_and_changes_interiors_by_two_steps_at_most() {
    let mut frames = Vec::new();
    for samples in [1, 4] {
        let Some(r) = renderer() else { return };
        let scene = scene(&text(&format!("width = 120\nheight = 90\nsamples = {samples}\nbackground = [0.0, 0.0, 0.0]")));
        let plan = r.plan(&scene).unwrap();
        assert_eq!(plan.samples, samples, "lavapipe offers 1 and 4");
        let frame = render_clean(r, &scene);
        assert_agrees(&scene, &frame, 3, 2.0, 100);
        frames.push(frame);
    }
    // MSAA blends edge pixels: silhouettes and the cube's creases. An interior pixel changes
    // only where it straddles an edge between two triangles of one face, each shaded at its
    // centroid (a point inside it) rather than at the pixel centre: by 2 steps at most here.
    let reference = vkshade::reference::Reference::new(&scene(&text("width = 120\nheight = 90"))).unwrap();
    let (mut changed, mut interior_worst) = (0, 0);
    for y in 0..90 {
        for x in 0..120 {
            let (a, b) = (frames[0].pixel(x, y).unwrap(), frames[1].pixel(x, y).unwrap());
            if a != b {
                changed += 1;
                if reference.is_interior(x, y) {
                    interior_worst = interior_worst.max((0..3).map(|c| a[c].abs_diff(b[c])).max().unwrap());
                }
            }
        }
    }
    assert!(interior_worst <= 2, "MSAA changed an interior pixel by {interior_worst} steps");
    assert!(changed > 100, "4x MSAA should blend the edges: {changed} pixels changed");
}

#[test]
fn unsupported_sample_counts_fall_back_to_the_most_offered_below() {
    let Some(r) = renderer() else { return };
    let scene = scene(&text("width = 40\nheight = 30\nsamples = 8"));
    let plan = r.plan(&scene).unwrap();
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
    assert_eq!(frame.pixel(0, 0).unwrap()[..3], [124, 124, 124]);
}

#[test]
fn odd_sizes_and_an_empty_scene() {
    let Some(r) = renderer() else { return };
    let empty = scene("format = 1\n[output]\nwidth = 1\nheight = 333\nbackground = [1.0, 0.5, 0.0]\n[camera]\neye = [0.0, 0.0, 1.0]\ntarget = [0.0, 0.0, 0.0]\n");
    let frame = render_clean(r, &empty);
    assert_eq!((frame.width(), frame.height()), (1, 333));
    // Nothing covers it: the background, with alpha (the covered share) 0.
    assert!(frame.rgb().chunks_exact(3).all(|p| p == [255, 128, 0]), "{:?}", frame.pixel(0, 0).unwrap());
    assert_eq!(frame.coverage(0, 0).unwrap(), 0.0);
}

#[test]
fn one_renderer_renders_many_frames_and_variants() {
    let Some(mut r) = renderer() else { return };
    let log = r.validation_log();
    let a = scene(&text("width = 50\nheight = 40"));
    let b = scene(&text("width = 64\nheight = 48\nsamples = 4\ncolor = \"srgb\""));
    let first = r.render(&a).unwrap();
    r.render(&b).unwrap();
    assert_eq!(r.render(&a).unwrap().pixels(), first.pixels(), "the same scene renders the same pixels");
    drop(r);
    common::assert_validation_clean(&log);
}

/// Runs the vkshade binary in `dir`.
use common::vkshade;

#[test]
fn float_output_is_an_openexr_that_the_8_bit_frame_rounds() {
    if renderer().is_none() {
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("scene.toml"), text("width = 96\nheight = 72\nsamples = 4")).unwrap();
    let out = vkshade(dir.path(), &["render", "scene.toml", "-o", "frame.exr"]);
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    assert!(stdout.contains("frame.exr: 96x72, 4 samples, rgba32f, 0 non-finite pixels, on "), "{stdout}");
    assert!(vkshade(dir.path(), &["render", "scene.toml", "-o", "frame.png"]).status.success());
    // Read back by an independent decoder (the exr crate behind image), as a viewer would.
    let exr = image::open(dir.path().join("frame.exr")).unwrap();
    assert_eq!(exr.color(), image::ColorType::Rgba32F);
    let (exr, png) = (exr.to_rgba32f(), image::open(dir.path().join("frame.png")).unwrap().to_rgb8());
    assert_eq!(exr.dimensions(), (96, 72));
    let mut below_a_step = 0;
    for (f, b) in exr.pixels().zip(png.pixels()) {
        assert_eq!(f[3], 1.0, "opaque");
        for c in 0..3 {
            let d = (f[c] * 255.0 - b[c] as f32).abs();
            assert!(d <= 1.0, "the 8-bit frame is the float one rounded: {f:?} against {b:?}");
            below_a_step += (d > 0.0 && d < 0.5) as usize;
        }
    }
    assert!(below_a_step > 1000, "the float frame holds what 8 bits cannot: {below_a_step}");
}

#[test]
fn a_non_finite_pixel_is_counted() {
    let frame = vkshade::Frame::from_rgba32f(2, 1, vec![0.5, f32::NAN, 0.0, 1.0, 0.1, 0.2, f32::INFINITY, 1.0]).unwrap();
    assert_eq!(frame.non_finite(), 2);
    assert_eq!(vkshade::Frame::from_rgba32f(2, 1, vec![0.5; 8]).unwrap().non_finite(), 0);
    assert_eq!(vkshade::Frame::from_rgba8(2, 1, vec![0; 8]).unwrap().non_finite(), 0);
}

#[test]
fn the_extension_decides_the_format_and_an_unknown_one_is_refused_before_rendering() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("scene.toml"), text("width = 8\nheight = 8")).unwrap();
    for name in ["frame.jpg", "frame", "frame.png.tmp"] {
        let out = vkshade(dir.path(), &["render", "scene.toml", "-o", name]);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{name}: {err}");
        assert!(err.contains(&format!("{name}: unknown image format; the extension decides: .png (8-bit) or .exr (RGBA32F)")), "{err}");
        assert!(!dir.path().join(name).exists());
    }
}

#[test]
fn command_line_overrides_reach_the_plan() {
    if renderer().is_none() {
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    let scene = text("width = 64\nheight = 48").replace("mesh = \"cube\"", "mesh = \"sphere\"\nsegments = 64");
    std::fs::write(dir.path().join("scene.toml"), scene).unwrap();
    let args = ["plan", "scene.toml", "--model", "blinn-phong", "--interpolation", "gouraud", "--segments", "8", "--samples", "4"];
    let out = vkshade(dir.path(), &args);
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    // 8 slices x 4 stacks x 2, less one triangle per slice at each pole.
    assert!(stdout.contains("BlinnPhong model, Gouraud interpolation") && stdout.contains("(48 triangles)"), "{stdout}");
    assert!(stdout.contains("  samples    4\n"), "{stdout}");
    let torus = text("width = 8\nheight = 8").replace("mesh = \"cube\"", "mesh = \"torus\"");
    std::fs::write(dir.path().join("torus.toml"), torus).unwrap();
    let out = vkshade(dir.path(), &["render", "torus.toml", "--segments", "4", "-o", "x.png"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("--segments 4: a torus needs at least 6"));
    assert!(!dir.path().join("x.png").exists());
}
