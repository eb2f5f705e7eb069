//! `--shaders DIR`: GLSL compiled at run time. The repository's own glsl/ draws what the
//! built-in SPIR-V draws, bit for bit; a folder with only an edited lighting.glsl changes every
//! stage; a GLSL error is bad input with its file and line, and writes nothing.

mod common;

use std::path::Path;

fn render(dir: &Path, extra: &[&str], output: &str) -> std::process::Output {
    let scene = common::scene_path("terms.toml");
    let mut args = vec!["render", scene.to_str().unwrap(), "-o", output, "--no-pipeline-cache"];
    args.extend_from_slice(extra);
    common::vkshade(dir, &args)
}

#[test]
fn glsl_read_at_run_time_draws_what_the_built_in_shaders_draw() {
    if common::renderer().is_none() {
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    let glsl = Path::new(env!("CARGO_MANIFEST_DIR")).join("glsl");
    std::fs::create_dir(dir.path().join("empty")).unwrap();
    for (extra, output) in [(vec![], "built_in.png"), (vec!["--shaders", glsl.to_str().unwrap()], "glsl.png"), (vec!["--shaders", "empty"], "empty.png")] {
        let out = render(dir.path(), &extra, output);
        assert!(out.status.success(), "{output}: {}", common::stderr(&out));
    }
    let read = |name: &str| image::open(dir.path().join(name)).unwrap().to_rgba8().into_raw();
    assert_eq!(read("glsl.png"), read("built_in.png"), "glsl/ compiled at run time is not the built-in SPIR-V");
    assert_eq!(read("empty.png"), read("built_in.png"), "a folder without files falls back to glsl/'s");

    // Only lighting.glsl, edited: the diffuse term doubled.
    std::fs::create_dir(dir.path().join("edited")).unwrap();
    let edited = vkshade::vk::shaders::LIGHTING_GLSL.replace("    if (TERM == TERM_DIFFUSE) return att * spot * Id;", "    if (TERM == TERM_DIFFUSE) return 2.0 * att * spot * Id;");
    assert_ne!(edited, vkshade::vk::shaders::LIGHTING_GLSL);
    std::fs::write(dir.path().join("edited/lighting.glsl"), edited).unwrap();
    for (extra, output) in [(vec!["--term", "diffuse"], "diffuse.png"), (vec!["--term", "diffuse", "--shaders", "edited"], "doubled.png")] {
        let out = render(dir.path(), &extra, output);
        assert!(out.status.success(), "{output}: {}", common::stderr(&out));
    }
    let (once, twice) = (read("diffuse.png"), read("doubled.png"));
    let brighter = once.chunks(4).zip(twice.chunks(4)).filter(|(a, b)| b[0] as u32 > a[0] as u32 + 10).count();
    assert!(brighter > 10_000, "the edited lighting.glsl did not show: {brighter} pixels brighter");
}

#[test]
fn a_glsl_error_is_bad_input_with_its_file_and_line() {
    if common::renderer().is_none() {
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    std::fs::create_dir(dir.path().join("broken")).unwrap();
    let original = vkshade::vk::shaders::LIGHTING_GLSL;
    let line = original.lines().position(|l| l.starts_with("float attenuation(")).unwrap() + 1;
    let broken = original.replace("float attenuation(int i, float d) {", "float attenuation(int i, float d) { undeclared();");
    std::fs::write(dir.path().join("broken/lighting.glsl"), broken).unwrap();
    let out = render(dir.path(), &["--shaders", "broken"], "out.png");
    assert_eq!(out.status.code(), Some(2), "{}", common::stderr(&out));
    let stderr = common::stderr(&out);
    assert!(stderr.contains(&format!("broken/lighting.glsl:{line}: error: 'undeclared' : no matching overloaded function found")), "{stderr}");
    assert!(!dir.path().join("out.png").exists(), "a frame was written");

    let out = render(dir.path(), &["--shaders", "missing"], "out.png");
    assert_eq!(out.status.code(), Some(2));
    assert!(common::stderr(&out).contains("--shaders: missing: not a folder of GLSL files"), "{}", common::stderr(&out));
}
