//! Stiff and extreme inputs: no NaN, no black holes, no garbage. Each scene is rendered on the
//! GPU and must agree with the f64 twin at interior pixels (a NaN on the GPU stores as 0 and
//! would differ), and no interior pixel may be black where the twin says it is lit.

mod common;

use common::{agreement, render_clean, renderer, scene};
use vkshade::reference::Reference;

fn sphere_scene(material: &str, lights: &str, camera: &str, object: &str) -> vkshade::Scene {
    scene(&format!(
        r#"
format = 1
[output]
width = 96
height = 72
[camera]
{camera}
[shading]
global_ambient = [0.2, 0.2, 0.2]
[materials.m]
{material}
[[objects]]
mesh = "sphere"
segments = 32
material = "m"
{object}
{lights}
"#
    ))
}

const CAMERA: &str = "eye = [0.0, 0.0, 3.0]\ntarget = [0.0, 0.0, 0.0]";
const POINT: &str = "[[lights]]\ntype = \"point\"\nposition = [1.0, 1.0, 2.0]";

fn material(shininess: &str) -> String {
    format!("ambient = [0.3, 0.2, 0.1]\ndiffuse = [0.6, 0.5, 0.4]\nspecular = [1.0, 1.0, 1.0]\nshininess = {shininess}")
}

fn check(scene: &vkshade::Scene) {
    let Some(r) = renderer() else { return };
    let frame = render_clean(r, scene);
    let a = agreement(scene, &frame, 2);
    assert!(a.pixels > 100, "{a:?}");
    assert!(a.max <= 2.0, "GPU and f64 twin differ: {a:?}");
    let reference = Reference::new(scene);
    for y in (0..frame.height).step_by(2) {
        for x in (0..frame.width).step_by(2) {
            if reference.is_interior(x, y) && Reference::to_unorm(reference.pixel(x, y)) != [0, 0, 0] {
                assert_ne!(frame.pixel(x, y)[..3], [0, 0, 0], "black hole at ({x}, {y})");
            }
        }
    }
}

#[test]
fn zero_shininess_is_a_factor_of_one_not_pow_0_0() {
    check(&sphere_scene(&material("0.0"), POINT, CAMERA, ""));
}

#[test]
fn huge_shininess_gives_a_pinpoint_not_noise() {
    for shininess in ["1e6", "1e30"] {
        check(&sphere_scene(&material(shininess), POINT, CAMERA, ""));
    }
}

#[test]
fn light_on_the_surface_with_no_constant_attenuation() {
    // The light sits on the sphere where the eye looks; a = 0, so 1/(b d) grows without bound.
    let light = "[[lights]]\ntype = \"point\"\nposition = [0.0, 0.0, 1.0]\nattenuation = [0.0, 1.0, 0.0]";
    check(&sphere_scene(&material("30.0"), light, CAMERA, ""));
}

#[test]
fn degenerate_spot_cones() {
    let spot = |cone: &str| {
        format!("[[lights]]\ntype = \"spot\"\nposition = [0.0, 0.0, 2.5]\ndirection = [0.0, 0.0, -1.0]\n{cone}")
    };
    for cone in [
        "inner_angle = 20.0\nouter_angle = 20.0", // inner == outer: a hard edge
        "inner_angle = 0.0\nouter_angle = 0.0",   // a cone of nothing
        "outer_angle = 90.0",                     // a hemisphere
        "cutoff = 0.0\nexponent = 5.0",
        "cutoff = 90.0\nexponent = 0.0", // cos^0 at the edge: pow(0, 0)
        "cutoff = 180.0\nexponent = 3.0", // a point light
    ] {
        check(&sphere_scene(&material("30.0"), &spot(cone), CAMERA, ""));
    }
}

#[test]
fn extreme_scales_and_depth_ranges() {
    // Tiny object, tiny near plane, infinite far plane.
    let tiny_camera = "eye = [0.0, 0.0, 3e-3]\ntarget = [0.0, 0.0, 0.0]\nnear = 1e-6";
    let tiny_light = "[[lights]]\ntype = \"point\"\nposition = [1e-3, 1e-3, 2e-3]";
    check(&sphere_scene(&material("30.0"), tiny_light, tiny_camera, "scale = [1e-3, 1e-3, 1e-3]"));
    // Huge object far away, with a near plane a million times closer.
    let huge_camera = "eye = [0.0, 0.0, 3e4]\ntarget = [0.0, 0.0, 0.0]\nnear = 0.01";
    let huge_light = "[[lights]]\ntype = \"directional\"\ndirection = [-1.0, -1.0, -2.0]";
    check(&sphere_scene(&material("30.0"), huge_light, huge_camera, "scale = [1e4, 1e4, 1e4]"));
    // A squashed ellipsoid: the normal matrix with scales 1000 apart.
    check(&sphere_scene(&material("30.0"), POINT, CAMERA, "scale = [1.0, 1e-3, 1.0]\nrotation = [70.0, 0.0, 0.0]"));
}

#[test]
fn blinn_phong_halfway_vector_when_the_light_faces_the_eye() {
    // Seen from below, lit from above: at the centre l = -v, and h = (l + v)/|l + v| is 0/0.
    for model in ["blinn-phong", "toon"] {
        let text = format!(
            "format = 1\n[output]\nwidth = 64\nheight = 64\n[camera]\neye = [0.0, -3.0, 0.0]\ntarget = [0.0, 0.0, 0.0]\nup = [0.0, 0.0, 1.0]\n\
             [shading]\nmodel = \"{model}\"\nglobal_ambient = [0.3, 0.3, 0.3]\n[[lights]]\ntype = \"directional\"\ndirection = [0.0, -1.0, 0.0]\n\
             [[objects]]\nmesh = \"plane\"\nsegments = 4\nmaterial = \"chrome\"\nscale = [2.0, 1.0, 2.0]\n"
        );
        let Some(r) = renderer() else { return };
        let scene = scene(&text);
        let frame = render_clean(r, &scene);
        let centre = frame.pixel(32, 32);
        // (Toon draws its outline here, dot(v, n) < 0: black by design.)
        if model == "blinn-phong" {
            assert!(centre[..3].iter().all(|&c| c > 0), "{model}: black hole at the centre: {centre:?}");
        }
        let a = agreement(&scene, &frame, 2);
        assert!(a.max <= 2.0, "{model}: {a:?}");
    }
}
