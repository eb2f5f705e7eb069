//! The GPU against the f64 twin of the lighting (src/lighting), at interior pixels: within
//! 2/255 per channel, for each light type, for mixed lights, and under transforms.

use crate::common;

use common::{assert_agrees, render_clean, renderer, scene};

const TOLERANCE: f64 = 2.0;

/// A sphere over a plane, 160x120, with the given lights and extra TOML.
fn lit(lights: &str, extra_objects: &str) -> vkshade::Scene {
    scene(&format!(
        r#"
format = 1
[output]
width = 160
height = 120
background = [0.1, 0.2, 0.3]
[camera]
eye = [0.0, 1.2, 3.5]
target = [0.0, 0.0, 0.0]
fov_y = 50.0
[shading]
global_ambient = [0.05, 0.05, 0.05]
[materials.shiny_red]
ambient = [0.2, 0.05, 0.05]
diffuse = [0.7, 0.2, 0.2]
specular = [0.9, 0.9, 0.9]
shininess = 60.0
emission = [0.02, 0.0, 0.03]
[[objects]]
mesh = "sphere"
segments = 48
material = "shiny_red"
[[objects]]
mesh = "plane"
segments = 8
material = "jade"
translation = [0.0, -1.0, 0.0]
scale = [3.0, 1.0, 3.0]
{extra_objects}
{lights}
"#
    ))
}

fn check(lights: &str, extra: &str) {
    let Some(r) = renderer() else { return };
    let scene = lit(lights, extra);
    let frame = render_clean(r, &scene);
    let a = assert_agrees(&scene, &frame, 3, TOLERANCE, 300);
    eprintln!("{a:?}");
}

#[test]
fn point_light_matches_the_twin() {
    check(
        r#"[[lights]]
type = "point"
position = [1.5, 2.0, 2.0]
ambient = [0.1, 0.1, 0.1]
diffuse = [0.9, 0.9, 0.8]
specular = [1.0, 1.0, 1.0]
attenuation = [1.0, 0.09, 0.032]"#,
        "",
    );
}

#[test]
fn directional_light_matches_the_twin() {
    check(
        r#"[[lights]]
type = "directional"
direction = [-0.4, -1.0, -0.5]
ambient = [0.05, 0.05, 0.05]
diffuse = [0.8, 0.8, 0.8]
specular = [0.7, 0.7, 0.7]"#,
        "",
    );
}

#[test]
fn spot_inner_outer_matches_the_twin() {
    check(
        r#"[[lights]]
type = "spot"
position = [0.5, 3.0, 1.0]
direction = [-0.2, -1.0, -0.3]
diffuse = [1.0, 0.9, 0.7]
attenuation = [1.0, 0.045, 0.0075]
inner_angle = 15.0
outer_angle = 30.0"#,
        "",
    );
}

#[test]
fn spot_exponent_matches_the_twin() {
    check(
        r#"[[lights]]
type = "spot"
position = [-0.5, 3.0, 1.0]
direction = [0.2, -1.0, -0.3]
diffuse = [0.8, 0.9, 1.0]
cutoff = 35.0
exponent = 6.0"#,
        "",
    );
}

#[test]
fn seven_mixed_lights_match_the_twin() {
    check(
        r#"
[[lights]]
type = "point"
position = [2.0, 2.0, 2.0]
ambient = [0.02, 0.02, 0.02]
diffuse = [0.5, 0.5, 0.5]
attenuation = [1.0, 0.09, 0.032]
[[lights]]
type = "point"
position = [-2.0, 1.0, 1.0]
diffuse = [0.2, 0.2, 0.6]
specular = [0.5, 0.5, 1.0]
[[lights]]
type = "directional"
direction = [0.3, -1.0, -0.2]
diffuse = [0.2, 0.2, 0.2]
specular = [0.3, 0.3, 0.3]
[[lights]]
type = "directional"
direction = [1.0, 0.0, -1.0]
diffuse = [0.1, 0.2, 0.1]
[[lights]]
type = "spot"
position = [0.0, 4.0, 2.0]
direction = [0.0, -1.0, -0.5]
diffuse = [0.6, 0.5, 0.3]
inner_angle = 12.5
outer_angle = 17.5
[[lights]]
type = "spot"
position = [2.0, 3.0, -1.0]
direction = [-0.5, -1.0, 0.3]
diffuse = [0.3, 0.6, 0.3]
cutoff = 40.0
exponent = 3.0
[[lights]]
type = "spot"
position = [0.0, 3.0, 0.0]
direction = [0.0, -1.0, 0.0]
diffuse = [0.3, 0.3, 0.3]
cutoff = 180.0
exponent = 50.0
"#,
        "",
    );
}

#[test]
fn non_uniform_scale_rotation_and_mirroring_use_the_normal_matrix() {
    check(
        r#"[[lights]]
type = "point"
position = [1.0, 2.5, 2.5]
diffuse = [0.9, 0.9, 0.9]"#,
        r#"[[objects]]
mesh = "torus"
segments = 48
material = "gold"
translation = [1.2, 0.3, 0.8]
rotation = [60.0, 20.0, 10.0]
scale = [0.6, 1.8, -0.9]
[[objects]]
mesh = "cube"
material = "emerald"
translation = [-1.4, -0.5, 0.5]
rotation = [10.0, 35.0, 0.0]
scale = [0.3, 0.5, 0.6]"#,
    );
}

#[test]
fn two_sided_lighting_flips_back_face_normals() {
    // The camera sees the plane from below; only its back face is visible.
    let text = |two_sided: bool| {
        format!(
            r#"
format = 1
[output]
width = 96
height = 72
[camera]
eye = [0.0, -2.0, 0.5]
target = [0.0, 0.0, 0.0]
[shading]
two_sided = {two_sided}
[[lights]]
type = "point"
position = [0.0, -1.5, 0.5]
[[objects]]
mesh = "plane"
segments = 4
material = "white_plastic"
scale = [3.0, 1.0, 3.0]
"#
        )
    };
    for two_sided in [false, true] {
        let Some(r) = renderer() else { return };
        let scene = scene(&text(two_sided));
        let frame = render_clean(r, &scene);
        assert_agrees(&scene, &frame, 3, TOLERANCE, 200);
        let centre = frame.pixel(48, 36).unwrap();
        if two_sided {
            assert!(centre[0] > 100, "a lit back face, got {centre:?}");
        } else {
            assert_eq!(centre[..3], [0, 0, 0], "the unflipped normal faces away from the light");
        }
    }
}

#[test]
fn an_orthographic_camera_draws_a_sphere_as_its_true_disc() {
    // ymag 2 over 200 rows: 50 pixels a unit, so the unit sphere is a disc of radius 50 px
    // (a closed form, not the twin), and its shading agrees with the twin's parallel rays.
    let scene = scene(
        r#"
format = 1
[output]
width = 300
height = 200
[camera]
eye = [0.0, 0.0, 10.0]
target = [0.0, 0.0, 0.0]
projection = "orthographic"
ymag = 2.0
near = 1.0
far = 20.0
[[lights]]
type = "point"
position = [3.0, 3.0, 5.0]
[[objects]]
mesh = "sphere"
segments = 256
material = "chrome"
"#,
    );
    let Some(renderer) = renderer() else { return };
    let frame = render_clean(renderer, &scene);
    let covered: f64 = (0..frame.height()).flat_map(|y| (0..frame.width()).map(move |x| (x, y))).map(|(x, y)| frame.coverage(x, y).unwrap() as f64).sum();
    let disc = std::f64::consts::PI * 50.0 * 50.0;
    assert!((covered - disc).abs() < 0.01 * disc, "covered {covered} pixels, the disc is {disc}");
    assert!(frame.coverage(150 + 48, 100).unwrap() > 0.0 && frame.coverage(150 + 52, 100).unwrap() == 0.0);
    assert_agrees(&scene, &frame, 3, TOLERANCE, 500);
}
