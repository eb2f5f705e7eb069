//! The `vkshade` command line: exit codes (0 ok, 2 bad usage or input, 1 runtime failure),
//! file:line:col messages for every class of invalid scene, and output written whole or not
//! at all.

use crate::common;

use std::path::Path;

const VALID: &str = r#"format = 1
[output]
width = 64
height = 48
[camera]
eye = [0.0, 0.0, 3.0]
target = [0.0, 0.0, 0.0]
[[lights]]
type = "point"
position = [2.0, 2.0, 2.0]
[[objects]]
mesh = "sphere"
segments = 16
material = "brass"
"#;

use common::{stderr, vkshade};


/// Renders `text` as a scene file; asserts exit code 2, that stderr names `scene.toml:LINE:COL`
/// and contains `message`, and that no output file appeared.
fn rejects(text: &str, line_col: &str, message: &str) {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("scene.toml"), text).unwrap();
    let out = vkshade(dir.path(), &["render", "scene.toml", "-o", "out.png"]);
    let err = stderr(&out);
    assert_eq!(out.status.code(), Some(2), "exit code; stderr: {err}");
    assert!(err.contains(&format!("scene.toml:{line_col}: ")), "want scene.toml:{line_col} in: {err}");
    assert!(err.contains(message), "want {message:?} in: {err}");
    assert!(!dir.path().join("out.png").exists(), "an output file appeared");
    let left: Vec<_> = std::fs::read_dir(dir.path()).unwrap().map(|e| e.unwrap().file_name()).collect();
    assert_eq!(left.len(), 1, "only the scene file is left: {left:?}");
}

/// VALID with `from` replaced by `to` (which must occur).
fn valid_with(from: &str, to: &str) -> String {
    assert!(VALID.contains(from), "{from}");
    VALID.replacen(from, to, 1)
}

#[test]
fn toml_syntax_error() {
    rejects(&valid_with("width = 64", "width = = 64"), "3:9", "");
}

#[test]
fn unknown_key() {
    rejects(&valid_with("width = 64", "widht = 64"), "3:1", "unknown field \"widht\" (did you mean \"width\"?)");
}

#[test]
fn wrong_type() {
    rejects(&valid_with("width = 64", "width = \"wide\""), "3:9", "expected an integer, got the string \"wide\"");
}

#[test]
fn integer_out_of_range() {
    rejects(&valid_with("width = 64", "width = 0"), "3:9", "width must be in 1..=16384, got 0");
    rejects(&valid_with("height = 48", "height = 48\nsamples = 3"), "5:11", "samples must be 1, 2, 4 or 8, got 3");
}

#[test]
fn number_out_of_range() {
    rejects(&valid_with("target = [0.0, 0.0, 0.0]", "target = [0.0, 0.0, 0.0]\nfov_y = 180"), "8:9", "fov_y must be in (0, 180)");
    rejects(&valid_with("target = [0.0, 0.0, 0.0]", "target = [0.0, 0.0, 0.0]\nnear = 0.0"), "8:8", "near must be > 0");
    rejects(&valid_with("target = [0.0, 0.0, 0.0]", "target = [0.0, 0.0, 0.0]\nfar = 0.05"), "8:7", "far must be greater than near");
}

#[test]
fn not_finite() {
    rejects(&valid_with("position = [2.0, 2.0, 2.0]", "position = [nan, 2.0, 2.0]"), "10:12", "must be three finite numbers");
}

#[test]
fn values_beyond_f32() {
    // The GPU computes in f32: 1e39 would upload as inf (and inf * 0 is NaN), 1e-39 as 0.
    rejects(&valid_with("position = [2.0, 2.0, 2.0]", "position = [1e39, 2.0, 2.0]"), "10:12", "position components must be 0 or of magnitude 1.2e-38 to 3.4e38");
    let near = valid_with("target = [0.0, 0.0, 0.0]", "target = [0.0, 0.0, 0.0]\nnear = 1e-39");
    rejects(&near, "8:8", "near must be 0 or of magnitude 1.2e-38 to 3.4e38 (the GPU computes in f32), got 1e-39");
    let m = "[materials.big]\nambient = [0.1, 0.1, 0.1]\ndiffuse = [0.5, 0.5, 0.5]\nspecular = [1.0, 1.0, 1.0]\nshininess = 4e38\n[[objects]]";
    rejects(&valid_with("[[objects]]", m), "15:13", "shininess must be 0 or of magnitude");
    // A colour's product with another must stay finite: at most 1e18.
    let bright = valid_with("position = [2.0, 2.0, 2.0]", "position = [2.0, 2.0, 2.0]\ndiffuse = [1e19, 1.0, 1.0]");
    rejects(&bright, "11:11", "diffuse components must be at most 1e18");
}

#[test]
fn unknown_pixel_format() {
    rejects(&valid_with("height = 48", "height = 48\nformat = \"rgba16\""), "5:10", "unknown pixel format \"rgba16\"; expected one of: rgba8, rgba32f");
}

#[test]
fn vector_of_wrong_length() {
    rejects(&valid_with("eye = [0.0, 0.0, 3.0]", "eye = [0.0, 3.0]"), "6:7", "expected three numbers [x, y, z], got 2");
}

#[test]
fn missing_required_field() {
    rejects(&valid_with("format = 1\n", ""), "1:1", "missing field `format`");
    rejects(&valid_with("eye = [0.0, 0.0, 3.0]\n", ""), "5:1", "missing field `eye`");
}

#[test]
fn unsupported_format() {
    rejects(&valid_with("format = 1", "format = 2"), "1:10", "unsupported format 2");
}

#[test]
fn unknown_enum_value() {
    rejects(&valid_with("type = \"point\"", "type = \"area\""), "9:8", "unknown light type \"area\"; expected one of: point, directional, spot");
    rejects(&valid_with("[[lights]]", "[shading]\nmodel = \"fong\"\n[[lights]]"), "9:9", "unknown shading model \"fong\"; expected one of: phong, blinn-phong, toon, gooch, unlit");
    rejects(&valid_with("height = 48", "height = 48\ncolor = \"cmyk\""), "5:9", "unknown color encoding \"cmyk\"");
    rejects(&valid_with("[[lights]]", "[shading]\ninterpolation = \"smooth\"\n[[lights]]"), "9:17", "unknown interpolation \"smooth\"; expected one of: flat, gouraud, phong");
    rejects(&valid_with("[[lights]]", "[shading.gooch]\nmix = \"half\"\n[[lights]]"), "9:7", "unknown Gooch mix \"half\"; expected one of: paper, lecture");
}

#[test]
fn toon_and_gooch_parameters() {
    rejects(&valid_with("[[lights]]", "[shading.toon]\nbands = 0\n[[lights]]"), "9:9", "toon bands must be in 1..=256, got 0");
    rejects(&valid_with("[[lights]]", "[shading.toon]\nedge_thickness = 1.5\n[[lights]]"), "9:18", "edge_thickness must be in [0, 1], got 1.5");
    rejects(&valid_with("[[lights]]", "[shading.gooch]\nbeta = -0.5\n[[lights]]"), "9:8", "beta must be in [0, 1], got -0.5");
    let m = "[materials.mine]\nambient = [0.1, 0.1, 0.1]\ndiffuse = [0.5, 0.5, 0.5]\nspecular = [1.0, 1.0, 1.0]\nshininess = 8.0\nblinn_shininess = -2.0\n[[objects]]";
    rejects(&valid_with("[[objects]]", m), "16:19", "blinn_shininess must be >= 0, got -2");
}

#[test]
fn orthographic_camera_fields() {
    let ortho = |extra: &str| valid_with("target = [0.0, 0.0, 0.0]", &format!("target = [0.0, 0.0, 0.0]\nprojection = \"orthographic\"\n{extra}"));
    rejects(&ortho("far = 10.0"), "8:14", "an orthographic camera needs `ymag`, half the height it sees");
    rejects(&ortho("ymag = 2.0"), "8:14", "an orthographic camera needs `far`");
    rejects(&ortho("ymag = -2.0\nfar = 10.0"), "9:8", "ymag must be > 0");
    rejects(&ortho("ymag = 2.0\nfar = 10.0\nfov_y = 30.0"), "11:9", "`fov_y` does not apply to an orthographic camera");
    rejects(&valid_with("target = [0.0, 0.0, 0.0]", "target = [0.0, 0.0, 0.0]\nymag = 2.0"), "8:8", "`ymag` applies to an orthographic camera");
    rejects(&valid_with("target = [0.0, 0.0, 0.0]", "target = [0.0, 0.0, 0.0]\nprojection = \"fisheye\""), "8:14", "unknown projection \"fisheye\"");
}

#[test]
fn a_gltf_mesh_that_is_not_there() {
    rejects(&valid_with("mesh = \"sphere\"\nsegments = 16", "mesh = \"duck.gltf\""), "12:8", "cannot read");
}

#[test]
fn light_fields_that_do_not_apply() {
    let directional = valid_with("type = \"point\"", "type = \"directional\"");
    rejects(&directional, "10:12", "`position` does not apply to a directional light");
    rejects(&valid_with("position = [2.0, 2.0, 2.0]", "position = [2.0, 2.0, 2.0]\ncutoff = 20.0"), "11:10", "`cutoff` does not apply to a point light");
}

#[test]
fn spot_cone_errors() {
    let spot = |cone: &str| valid_with("type = \"point\"\nposition = [2.0, 2.0, 2.0]", &format!("type = \"spot\"\nposition = [2.0, 2.0, 2.0]\ndirection = [-1.0, -1.0, -1.0]\n{cone}"));
    rejects(&spot(""), "9:8", "a spot light needs `outer_angle`");
    rejects(&spot("outer_angle = 20.0\ncutoff = 20.0"), "13:10", "either outer_angle/inner_angle or cutoff/exponent, not both");
    rejects(&spot("inner_angle = 30.0\nouter_angle = 20.0"), "12:15", "inner_angle (30) must not exceed outer_angle (20)");
    rejects(&spot("outer_angle = 95.0"), "12:15", "outer_angle must be in [0, 90]");
    rejects(&spot("cutoff = 100.0"), "12:10", "cutoff must be in [0, 90] degrees, or 180");
    rejects(&spot("cutoff = 30.0\nexponent = -1.0"), "13:12", "exponent must be >= 0, got -1");
    rejects(&valid_with("type = \"point\"", "type = \"spot\""), "9:8", "a spot light needs `direction`");
}

#[test]
fn attenuation_errors() {
    let with = |att: &str| valid_with("position = [2.0, 2.0, 2.0]", &format!("position = [2.0, 2.0, 2.0]\nattenuation = {att}"));
    rejects(&with("[0.0, 0.0, 0.0]"), "11:15", "must not all be zero");
    rejects(&with("[1.0, -0.1, 0.0]"), "11:15", "must each be >= 0");
}

#[test]
fn negative_colour() {
    rejects(&valid_with("position = [2.0, 2.0, 2.0]", "position = [2.0, 2.0, 2.0]\ndiffuse = [1.0, -1.0, 1.0]"), "11:11", "diffuse components must be >= 0");
    rejects(&valid_with("height = 48", "height = 48\nbackground = [2.0, 0.0, 0.0]"), "5:14", "background components must be in [0, 1]");
}

#[test]
fn too_many_lights() {
    let light = "[[lights]]\ntype = \"point\"\nposition = [2.0, 2.0, 2.0]\n";
    let text = format!("{VALID}{}", light.repeat(7));
    rejects(&text, "33:1", "at most 7 lights (MAX_LIGHTS); this is light 8");
}

#[test]
fn unknown_material() {
    rejects(&valid_with("material = \"brass\"", "material = \"brasss\""), "14:12", "unknown material \"brasss\" (did you mean \"brass\"?); known: brass, bronze");
}

#[test]
fn incomplete_material() {
    let text = valid_with("[[objects]]", "[materials.mine]\nambient = [0.1, 0.1, 0.1]\ndiffuse = [0.5, 0.5, 0.5]\nspecular = [1.0, 1.0, 1.0]\n[[objects]]");
    rejects(&text, "11:1", "missing field `shininess`");
}

#[test]
fn object_errors() {
    rejects(&valid_with("segments = 16", "segments = 2"), "13:12", "segments of a sphere must be in 4..=4096, got 2");
    rejects(&valid_with("material = \"brass\"", "material = \"brass\"\nscale = [1.0, 0.0, 1.0]"), "15:9", "scale components must be non-zero");
    rejects(&valid_with("mesh = \"sphere\"", "mesh = \"teapot\""), "12:8", "unknown mesh \"teapot\"");
    rejects(&valid_with("material = \"brass\"\n", ""), "12:8", "this object needs a `material`");
}

#[test]
fn camera_errors() {
    rejects(&valid_with("target = [0.0, 0.0, 0.0]", "target = [0.0, 0.0, 3.0]"), "7:10", "target must differ from eye");
    rejects(&valid_with("target = [0.0, 0.0, 0.0]", "target = [0.0, 0.0, 0.0]\nup = [0.0, 0.0, 1.0]"), "8:6", "up must not be parallel");
}

#[test]
fn missing_scene_file_is_bad_input() {
    let dir = tempfile::tempdir().unwrap();
    let out = vkshade(dir.path(), &["render", "nope.toml", "-o", "out.png"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(stderr(&out).contains("nope.toml: No such file"), "{}", stderr(&out));
    assert!(!dir.path().join("out.png").exists());
}

#[test]
fn bad_usage_exits_2() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("scene.toml"), VALID).unwrap();
    for args in [&["render", "scene.toml", "--width", "0"][..], &["render", "scene.toml", "--samples", "3"], &["render"], &["frobnicate"], &["render", "scene.toml", "--bogus"]] {
        let out = vkshade(dir.path(), args);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {}", stderr(&out));
        assert!(!dir.path().join("frame.png").exists());
    }
}

#[test]
fn help_for_every_subcommand() {
    let dir = tempfile::tempdir().unwrap();
    for args in [&["--help"][..], &["render", "--help"], &["plan", "--help"], &["sheet", "--help"], &["help", "render"]] {
        let out = vkshade(dir.path(), args);
        assert_eq!(out.status.code(), Some(0), "{args:?}");
        assert!(String::from_utf8_lossy(&out.stdout).contains("Usage:"), "{args:?}");
    }
}

#[test]
fn bad_input_leaves_an_existing_output_untouched() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("scene.toml"), valid_with("width = 64", "width = -1")).unwrap();
    std::fs::write(dir.path().join("out.png"), b"previous").unwrap();
    let out = vkshade(dir.path(), &["render", "scene.toml", "-o", "out.png"]);
    assert_eq!(out.status.code(), Some(2));
    assert_eq!(std::fs::read(dir.path().join("out.png")).unwrap(), b"previous");
}

#[test]
fn no_vulkan_driver_is_a_runtime_failure_that_says_what_to_install() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("scene.toml"), VALID).unwrap();
    for validation in ["off", "auto"] {
        let out = common::command()
            .args(["render", "scene.toml", "-o", "out.png", "--validation", validation])
            .current_dir(dir.path())
            .env("VK_DRIVER_FILES", dir.path().join("no-such-icd.json"))
            .env("VK_ICD_FILENAMES", dir.path().join("no-such-icd.json"))
            .output()
            .unwrap();
        let err = stderr(&out);
        assert_eq!(out.status.code(), Some(1), "{err}");
        assert!(err.contains("no Vulkan device") && err.contains("apt-get install"), "{err}");
        // The variable is named as the likely cause; the loader's own lines are not called validation.
        assert!(err.contains("VK_DRIVER_FILES=") && err.contains("no-such-icd.json limits the Vulkan loader"), "{err}");
        assert!(!err.contains("validation"), "{err}");
        assert!(!dir.path().join("out.png").exists());
    }
}

#[test]
fn renders_the_default_scene_with_no_arguments() {
    if common::renderer().is_none() {
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    let out = vkshade(dir.path(), &[]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(stdout.contains("frame.png: 800x600, 1 sample, on "), "{stdout}");
    let png = image::open(dir.path().join("frame.png")).unwrap().to_rgb8();
    assert_eq!(png.dimensions(), (800, 600));
    // The brass sphere fills the centre; the corners are background.
    assert_ne!(png.get_pixel(400, 300), png.get_pixel(2, 2));
}

#[test]
fn render_overrides_and_replaces_the_output_whole() {
    if common::renderer().is_none() {
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("scene.toml"), VALID).unwrap();
    std::fs::write(dir.path().join("out.png"), b"previous").unwrap();
    let out = vkshade(dir.path(), &["render", "scene.toml", "-o", "out.png", "--width", "40", "--height", "30", "--samples", "4", "--validation", "on"]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    assert!(!stderr(&out).contains("validation"), "{}", stderr(&out));
    assert_eq!(image::open(dir.path().join("out.png")).unwrap().to_rgb8().dimensions(), (40, 30));
    let left: Vec<_> = std::fs::read_dir(dir.path()).unwrap().map(|e| e.unwrap().file_name()).collect();
    assert_eq!(left.len(), 2, "no temporary file is left: {left:?}");
}

#[test]
fn plan_says_what_is_left_out() {
    if common::renderer().is_none() {
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("scene.toml"), VALID).unwrap();
    let out = vkshade(dir.path(), &["plan", "scene.toml"]);
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    assert!(stdout.contains("spotlight code (no object is lit by such a light)"), "{stdout}");
    assert!(stdout.contains("directional-light code"), "{stdout}");
    assert!(!stdout.contains("point-light code"), "{stdout}");
}

#[test]
fn sheet_writes_labelled_grids() {
    let dir = tempfile::tempdir().unwrap();
    let out = vkshade(dir.path(), &["sheet", "nope"]);
    assert_eq!(out.status.code(), Some(2), "an unknown sheet is bad usage: {}", stderr(&out));
    if common::renderer().is_none() {
        return;
    }
    let out = vkshade(dir.path(), &["sheet", "toon", "lighting", "-o", "pictures"]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    for name in ["toon", "lighting"] {
        let png = image::open(dir.path().join("pictures").join(format!("{name}.png"))).unwrap();
        assert!(png.width() > 400 && png.height() > 300, "{name}: {}x{}", png.width(), png.height());
    }
    assert!(!dir.path().join("pictures").join("gooch.png").exists(), "only the sheets asked for");
}

#[test]
fn the_command_reference_shows_what_the_program_prints() {
    if common::renderer().is_none() {
        return;
    }
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let readme = std::fs::read_to_string(root.join("docs/commands.md")).unwrap();
    let command = "$ vkshade plan scenes/spot_exponent.toml\n";
    let start = readme.find(command).expect("docs/commands.md shows a plan") + command.len();
    let shown = &readme[start..start + readme[start..].find("```").unwrap()];
    let out = vkshade(root, &["plan", "scenes/spot_exponent.toml"]);
    let printed = String::from_utf8_lossy(&out.stdout);
    // All but the device's name, which depends on the driver's version, and the time the error
    // budget's choice took.
    let timed = |line: &str| match line.split_once("chosen     in ") {
        Some((head, rest)) => format!("{head}chosen     in ? ms{}", rest.split_once(" ms").map_or("", |(_, tail)| tail)),
        None => line.to_string(),
    };
    let body = |text: &str| text.lines().skip(1).map(timed).collect::<Vec<_>>();
    assert_eq!(body(shown), body(&printed), "docs/commands.md's plan example is not what `vkshade plan` prints");
}

#[test]
fn a_vector_has_exactly_three_components() {
    rejects(&valid_with("position = [2.0, 2.0, 2.0]", "position = [2.0, 2.0, 2.0, 1.0]"), "10:12", "expected three numbers [x, y, z], got 4");
    rejects(&valid_with("eye = [0.0, 0.0, 3.0]", "eye = [0.0, 3.0]"), "6:7", "expected three numbers [x, y, z], got 2");
}

#[test]
fn messages_speak_of_the_format_not_of_its_parser() {
    // A table where a number belongs, a date, a number where a table belongs.
    rejects(&valid_with("[[lights]]", "[materials]\nx = 5\n[[lights]]"), "9:5", "expected a table, got the integer 5");
    rejects(&valid_with("target = [0.0, 0.0, 0.0]", "target = [0.0, 0.0, 0.0]\nnear = 1979-05-27"), "8:8", "expected a number, got a table (or a date or time)");
    rejects(&valid_with("segments = 16", "segments = 1.5"), "13:12", "expected an integer, got the number 1.5");
    for text in [valid_with("[[lights]]", "[materials]\nx = 5\n[[lights]]"), valid_with("segments = 16", "segments = \"x\"")] {
        let dir = tempfile::tempdir().unwrap();
        std::fs::write(dir.path().join("scene.toml"), text).unwrap();
        let err = stderr(&vkshade(dir.path(), &["render", "scene.toml"]));
        for internal in ["Raw", "struct", "f64", "i64", "invalid type"] {
            assert!(!err.contains(internal), "{internal} in: {err}");
        }
    }
}

#[test]
fn near_misses_are_named() {
    rejects(&valid_with("material = \"brass\"", "material = \"bras\""), "14:12", "unknown material \"bras\" (did you mean \"brass\"?)");
    rejects(&valid_with("mesh = \"sphere\"", "mesh = \"spere\""), "12:8", "unknown mesh \"spere\" (did you mean \"sphere\"?)");
    rejects(&valid_with("type = \"point\"", "type = \"piont\""), "9:8", "unknown light type \"piont\" (did you mean \"point\"?)");
    rejects(&valid_with("segments = 16", "segmnets = 16"), "13:1", "unknown field \"segmnets\" (did you mean \"segments\"?)");
}

#[test]
fn echoed_strings_are_escaped_and_cut() {
    rejects(&valid_with("mesh = \"sphere\"", "mesh = \"a\\u001b[31mb\""), "12:8", "unknown mesh \"a\\u{1b}[31mb\"");
    let long = "m".repeat(500);
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("scene.toml"), valid_with("mesh = \"sphere\"", &format!("mesh = \"{long}\""))).unwrap();
    let err = stderr(&vkshade(dir.path(), &["render", "scene.toml"]));
    assert!(err.contains(&format!("\"{}...\"", "m".repeat(60))) && !err.contains(&"m".repeat(61)), "{err}");
    assert!(!err.contains('\u{1b}'));
}

#[test]
fn views_that_f32_cannot_draw_are_refused_with_the_reason() {
    let with_camera = |lines: &str| valid_with("eye = [0.0, 0.0, 3.0]\ntarget = [0.0, 0.0, 0.0]", lines);
    rejects(&with_camera("eye = [0.0, 0.0, 3.0]\ntarget = [0.0, 0.0, 0.0]\nfov_y = 1e-30"), "8:9", "fov_y = 1e-30 degrees over 48 pixels is finer than f32 resolves");
    rejects(&with_camera("eye = [1e10, 0.0, 3.0]\ntarget = [1e10, 0.0, 3.00001]"), "7:10", "too close for points 1e10 from the origin");
    // The same narrowness reached by --height.
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("scene.toml"), with_camera("eye = [0.0, 0.0, 3.0]\ntarget = [0.0, 0.0, 0.0]\nfov_y = 1e-4")).unwrap();
    assert_eq!(vkshade(dir.path(), &["render", "scene.toml", "-o", "a.png"]).status.code(), Some(0));
    let out = vkshade(dir.path(), &["render", "scene.toml", "-o", "b.png", "--height", "2048"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(stderr(&out).contains("--height 2048: the camera's fov_y = 1e-4 degrees is finer than f32 resolves"), "{}", stderr(&out));
}

#[test]
fn the_format_version_is_checked_first_and_a_missing_camera_named() {
    rejects("format = 2\n", "1:10", "unsupported format 2; this vkshade reads format = 1");
    rejects("format = 1\n", "1:1", "missing table [camera]");
}

#[test]
fn an_output_folder_that_cannot_be_made_is_bad_input() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("afile"), "x").unwrap();
    let study = common::scene_path("study");
    let study = study.to_str().unwrap();
    for args in [&["sheet", "-o", "afile"][..], &["sheet", "-o", "afile/sub"], &["study", "--quick", "--scenes", study, "-o", "afile"]] {
        let out = common::command().args(args).current_dir(dir.path()).output().unwrap();
        assert_eq!(out.status.code(), Some(2), "{args:?}: {}", stderr(&out));
        assert!(stderr(&out).contains("cannot be made a folder"), "{args:?}: {}", stderr(&out));
    }
}

#[test]
fn vkshade_device_chooses_the_device_and_names_those_there_are() {
    if common::renderer().is_none() {
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("scene.toml"), VALID).unwrap();
    let run = |wanted: &str| common::command().args(["render", "scene.toml", "-o", "out.png"]).env("VKSHADE_DEVICE", wanted).current_dir(dir.path()).output().unwrap();
    let out = run("no such device");
    // The same bad value as --device's: the same exit status.
    assert_eq!(out.status.code(), Some(2), "{}", stderr(&out));
    assert!(stderr(&out).contains("VKSHADE_DEVICE: no Vulkan device: the device \"no such device\" matches none of: 0: "), "{}", stderr(&out));
    let out = run("0");
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
}
