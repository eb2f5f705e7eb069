//! Every shading model and interpolation against the f64 twin, with every light type.
//!
//! Tolerance: 2/255 per channel at interior pixels. For toon and flat shading, whose images
//! are discontinuous by design (bands, outlines, polygon edges), pixels within a quarter pixel
//! of a discontinuity are left out: there the GPU and the twin may fall on either side.

use crate::common;

use common::{agreement, agreement_away_from_edges, check_agreement, render_clean, renderer, scene};
use vkshade::reference::Reference;

const TOLERANCE: f64 = 2.0;

const LIGHTS: &str = r#"
[[lights]]
type = "point"
position = [2.0, 2.0, 2.5]
ambient = [0.05, 0.05, 0.05]
diffuse = [0.7, 0.7, 0.6]
attenuation = [1.0, 0.05, 0.01]
[[lights]]
type = "directional"
direction = [0.6, -0.5, -0.6]
diffuse = [0.2, 0.2, 0.35]
specular = [0.4, 0.4, 0.5]
[[lights]]
type = "spot"
position = [-1.5, 3.0, 2.0]
direction = [0.4, -1.0, -0.5]
diffuse = [0.7, 0.5, 0.3]
inner_angle = 15.0
outer_angle = 30.0
[[lights]]
type = "spot"
position = [1.0, -2.0, 3.0]
direction = [-0.3, 0.6, -1.0]
diffuse = [0.3, 0.6, 0.3]
cutoff = 40.0
exponent = 4.0
"#;

/// A sphere, a squashed torus and a plane under four lights of all types.
fn shaded(shading: &str, segments: u32) -> vkshade::Scene {
    scene(&format!(
        r#"
format = 1
[output]
width = 160
height = 120
background = [0.1, 0.1, 0.15]
[camera]
eye = [0.0, 1.0, 4.0]
target = [0.0, 0.0, 0.0]
fov_y = 50.0
[shading]
global_ambient = [0.05, 0.05, 0.05]
{shading}
[[objects]]
mesh = "sphere"
segments = {segments}
material = "polished_copper"
translation = [-0.7, 0.0, 0.0]
[[objects]]
mesh = "torus"
segments = {segments}
material = "emerald"
translation = [1.2, 0.0, 0.3]
rotation = [60.0, 0.0, 20.0]
scale = [0.8, 1.6, 0.8]
[[objects]]
mesh = "plane"
segments = 6
material = "pewter"
translation = [0.0, -1.1, 0.0]
scale = [3.0, 1.0, 2.0]
{LIGHTS}
"#
    ))
}

fn check(shading: &str, discontinuous: bool) {
    let Some(r) = renderer() else { return };
    let scene = shaded(shading, 24);
    let frame = render_clean(r, &scene);
    let a = if discontinuous { agreement_away_from_edges(&scene, &frame, 3) } else { agreement(&scene, &frame, 3) };
    let a = check_agreement(a, TOLERANCE, 300);
    eprintln!("[{}] {a:?}", shading.replace('\n', " "));
}

#[test]
fn phong_interpolation_with_every_model() {
    for model in ["phong", "blinn-phong", "gooch", "unlit"] {
        check(&format!("model = \"{model}\"\ninterpolation = \"phong\""), false);
    }
    check("model = \"toon\"\ninterpolation = \"phong\"", true);
}

#[test]
fn gouraud_interpolation_with_every_model() {
    for model in ["phong", "blinn-phong", "gooch", "unlit", "toon"] {
        check(&format!("model = \"{model}\"\ninterpolation = \"gouraud\""), false);
    }
}

#[test]
fn flat_interpolation_with_every_model() {
    for model in ["phong", "blinn-phong", "toon", "gooch", "unlit"] {
        check(&format!("model = \"{model}\"\ninterpolation = \"flat\""), true);
    }
}

#[test]
fn two_sided_gouraud_and_flat() {
    for interpolation in ["gouraud", "flat"] {
        check(&format!("interpolation = \"{interpolation}\"\ntwo_sided = true"), interpolation == "flat");
    }
}

#[test]
fn toon_and_gooch_parameters() {
    check("model = \"toon\"\n[shading.toon]\nbands = 2\nedge_thickness = 0.35\nspecular_cutoff = 0.8", true);
    check("model = \"toon\"\n[shading.toon]\nbands = 7\nedge_thickness = 0.0\nspecular_cutoff = 0.1", true);
    check("model = \"gooch\"\n[shading.gooch]\nmix = \"lecture\"\ncool = [0.1, 0.1, 0.5]\nwarm = [0.5, 0.3, 0.0]\nalpha = 0.4\nbeta = 0.3", false);
}

#[test]
fn flat_shading_gives_a_cube_exactly_one_colour_per_face() {
    let Some(r) = renderer() else { return };
    // A point light close by and a shiny material: per-pixel lighting would vary a lot.
    let scene = scene(
        r#"
format = 1
[output]
width = 160
height = 120
[camera]
eye = [2.5, 2.0, 3.0]
target = [0.0, 0.0, 0.0]
[shading]
interpolation = "flat"
[[lights]]
type = "point"
position = [1.5, 2.5, 1.8]
attenuation = [1.0, 0.3, 0.3]
[[objects]]
mesh = "cube"
material = "polished_gold"
rotation = [10.0, 20.0, 0.0]
scale = [1.0, 0.8, 1.2]
"#,
    );
    let frame = render_clean(r, &scene);
    let reference = Reference::new(&scene).unwrap();
    // Pixels whose centre and 4 neighbours lie on one face (2 triangles), grouped by face.
    let mut colours: std::collections::BTreeMap<usize, std::collections::BTreeSet<[u8; 4]>> = Default::default();
    for y in 1..frame.height() - 1 {
        for x in 1..frame.width() - 1 {
            let face = |dx: i32, dy: i32| {
                reference.hit(x as f64 + 0.5 + dx as f64, y as f64 + 0.5 + dy as f64).map(|h| h.triangle / 2)
            };
            let Some(f) = face(0, 0) else { continue };
            if [(1, 0), (-1, 0), (0, 1), (0, -1)].iter().all(|&(dx, dy)| face(dx, dy) == Some(f)) {
                colours.entry(f).or_default().insert(frame.pixel(x, y).unwrap());
            }
        }
    }
    assert_eq!(colours.len(), 3, "three faces are in view: {colours:?}");
    for (face, set) in &colours {
        assert_eq!(set.len(), 1, "face {face} has {} colours: {set:?}", set.len());
    }
    let distinct: std::collections::BTreeSet<_> = colours.values().flatten().collect();
    assert_eq!(distinct.len(), 3, "each face its own colour");
}

/// Blinn-Phong with its default beta = 4 alpha against Phong, on a sphere under one light:
/// the highlight has nearly the same size, so the images stay close.
#[test]
fn blinn_phong_at_its_default_beta_is_close_to_phong() {
    let scene_with = |model: &str| {
        scene(&format!(
            r#"
format = 1
[output]
width = 200
height = 150
[camera]
eye = [0.0, 0.0, 3.2]
target = [0.0, 0.0, 0.0]
[shading]
model = "{model}"
[[lights]]
type = "point"
position = [2.0, 2.0, 3.0]
[[objects]]
mesh = "sphere"
material = "polished_silver"
"#
        ))
    };
    let mut frames = Vec::new();
    for model in ["phong", "blinn-phong"] {
        let Some(r) = renderer() else { return };
        let scene = scene_with(model);
        let frame = render_clean(r, &scene);
        common::assert_agrees(&scene, &frame, 3, TOLERANCE, 300);
        frames.push((scene, frame));
    }
    let reference = Reference::new(&frames[0].0).unwrap();
    let (mut n, mut sum, mut max) = (0usize, 0.0f64, 0u8);
    for y in 0..150 {
        for x in 0..200 {
            if reference.is_interior(x, y) {
                let (a, b) = (frames[0].1.pixel(x, y).unwrap(), frames[1].1.pixel(x, y).unwrap());
                for c in 0..3 {
                    let d = a[c].abs_diff(b[c]);
                    sum += d as f64;
                    max = max.max(d);
                }
                n += 1;
            }
        }
    }
    let mean = sum / (3 * n) as f64;
    eprintln!("Blinn-Phong (beta = 4 alpha) against Phong: mean {mean:.2}/255, max {max}/255 over {n} pixels");
    // Measured on lavapipe: mean 0.14/255, max 20/255 (at the rim of the highlight).
    assert!(mean < 0.5, "mean difference {mean:.2}/255");
    assert!(max < 32, "max difference {max}/255");
}

#[test]
fn toon_diffuse_has_at_most_bands_levels() {
    let Some(r) = renderer() else { return };
    let scene = scene(
        r#"
format = 1
[output]
width = 120
height = 120
[camera]
eye = [0.0, 0.0, 3.0]
target = [0.0, 0.0, 0.0]
[shading]
model = "toon"
[shading.toon]
bands = 3
edge_thickness = 0.25
[[lights]]
type = "directional"
direction = [-1.0, -1.0, -1.0]
specular = [0.0, 0.0, 0.0]
[materials.matte]
ambient = [0.0, 0.0, 0.0]
diffuse = [0.9, 0.6, 0.3]
specular = [0.0, 0.0, 0.0]
shininess = 1.0
[[objects]]
mesh = "sphere"
material = "matte"
"#,
    );
    let frame = render_clean(r, &scene);
    let reference = Reference::new(&scene).unwrap();
    let mut levels = std::collections::BTreeSet::new();
    for y in 0..120 {
        for x in 0..120 {
            if reference.is_interior(x, y) {
                levels.insert(frame.pixel(x, y).unwrap());
            }
        }
    }
    // 0, 1/3, 2/3 of the diffuse colour (and 1 only where l.n = 1 exactly), plus the black outline.
    assert!(levels.len() <= 4, "{levels:?}");
    assert!(levels.len() >= 3, "{levels:?}");
    assert!(levels.contains(&[0, 0, 0, 255]), "the outline is black: {levels:?}");
}
