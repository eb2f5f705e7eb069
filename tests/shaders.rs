//! `--shaders DIR`: GLSL compiled at run time. The repository's own glsl/ draws what the
//! built-in SPIR-V draws, bit for bit; a folder with only an edited lighting.glsl changes every
//! stage; a GLSL error is bad input with its file and line, and writes nothing.

use crate::common;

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

/// `lighting.glsl` with a loop of `iterations` in every fragment's `finish()`: a shader that
/// takes minutes over a frame of 800 x 600 (lavapipe runs at most 65 535 iterations of a loop,
/// so the time is in the fragments: a tenth of a second at 8 x 8, two seconds at 64 x 64).
fn slow_lighting(iterations: u64) -> String {
    let finish = "vec3 finish(vec3 color) {\n";
    let slow = vkshade::vk::shaders::LIGHTING_GLSL.replacen(
        finish,
        &format!("{finish}    for (uint i = 0u; i < {iterations}u; i++) {{ color = sin(color + vec3(float(i))); }}\n"),
        1,
    );
    assert_ne!(slow, vkshade::vk::shaders::LIGHTING_GLSL);
    slow
}

#[test]
fn a_frame_that_does_not_finish_ends_the_run_at_its_timeout() {
    if common::renderer().is_none() {
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    std::fs::create_dir(dir.path().join("slow")).unwrap();
    std::fs::write(dir.path().join("slow/lighting.glsl"), slow_lighting(4_000_000_000)).unwrap();
    let start = std::time::Instant::now();
    let out = render(dir.path(), &["--shaders", "slow", "--timeout", "2"], "out.png");
    let took = start.elapsed();
    assert_eq!(out.status.code(), Some(1), "{}", common::stderr(&out));
    assert!(common::stderr(&out).contains("the GPU has not finished the frame after 2 s"), "{}", common::stderr(&out));
    // The shader, and the program, took it for a second or two before the timeout; then nothing
    // waits for the GPU (before, vkDeviceWaitIdle did, for as long as the shader ran).
    assert!(took < std::time::Duration::from_secs(30), "the run took {took:?} after a 2 s timeout");
    assert!(!dir.path().join("out.png").exists(), "a frame was written");
}

/// The library after a frame's timeout, in a process of its own (run by the test below): the GPU
/// goes on with the frame that timed out until the process ends, which must not slow the tests
/// beside it.
#[test]
#[ignore = "run by after_a_timeout_the_device_takes_no_more_work_and_nothing_waits, in a process of its own"]
fn a_timeout_in_this_process() {
    use std::time::{Duration, Instant};
    let options = vkshade::Options::default().with_validation(vkshade::Validation::Required).with_frame_timeout(Some(Duration::from_millis(300)));
    let Some(mut renderer) = common::renderer_with(options) else { return };
    let log = renderer.validation_log();
    let dir = tempfile::tempdir().unwrap();
    // The GPU is still at it when the frame's call returns, and goes on until the process ends.
    std::fs::write(dir.path().join("lighting.glsl"), slow_lighting(4_000_000_000)).unwrap();
    // SAFETY: glsl/'s lighting.glsl with a loop added: the same interface.
    unsafe { renderer.set_shaders(Some(vkshade::vk::Folder::new(dir.path()).unwrap())) };
    let scene = common::load_scene("directional.toml");
    let prepared = renderer.prepare(&scene).unwrap();
    let timed = |f: &mut dyn FnMut()| {
        let start = Instant::now();
        f();
        start.elapsed()
    };
    let took = timed(&mut || match prepared.draw() {
        Err(vkshade::Error::Timeout { .. }) => {}
        other => panic!("expected Error::Timeout, got {other:?}"),
    });
    assert!(took < Duration::from_secs(5), "the timed-out frame took {took:?} to return");
    assert!(renderer.device().is_lost());
    // Every call that would submit is refused at once, and dropping waits for nothing.
    let took = timed(&mut || assert!(matches!(prepared.draw(), Err(vkshade::Error::DeviceLost { .. }))));
    assert!(took < Duration::from_secs(1), "{took:?}");
    let took = timed(&mut || assert!(matches!(renderer.render(&scene), Err(vkshade::Error::DeviceLost { .. }))));
    assert!(took < Duration::from_secs(1), "{took:?}");
    let took = timed(&mut || {
        drop(std::mem::replace(&mut renderer, common::renderer().unwrap()));
    });
    drop(prepared);
    assert!(took < Duration::from_secs(10), "dropping took {took:?} (a new renderer's start included)");
    // Nothing was destroyed under the GPU (which the layer would report), and nothing else.
    common::assert_validation_clean(&log);
}

#[test]
fn after_a_timeout_the_device_takes_no_more_work_and_nothing_waits() {
    if common::renderer().is_none() {
        return;
    }
    let start = std::time::Instant::now();
    let child = std::process::Command::new(std::env::current_exe().unwrap())
        .args(["--ignored", "--exact", "shaders::a_timeout_in_this_process", "--test-threads", "1"])
        .output()
        .unwrap();
    let (stdout, stderr) = (String::from_utf8_lossy(&child.stdout), String::from_utf8_lossy(&child.stderr));
    assert!(child.status.success() && stdout.contains("1 passed"), "{stdout}{stderr}");
    // The process ended with its frame still running: nothing waited for it at exit either.
    assert!(start.elapsed() < std::time::Duration::from_secs(60), "{:?}", start.elapsed());
}
