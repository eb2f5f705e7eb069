//! Shared by the integration tests: a renderer with validation required (and fatal), comparison
//! against the f64 reference, and golden images.
#![allow(dead_code)]

pub mod golden;

use std::io::Write as _;
use std::path::{Path, PathBuf};
use std::sync::{Arc, Once};

use vkshade::reference::Reference;
use vkshade::vk::ValidationLog;
use vkshade::{Error, Frame, Options, Renderer, Scene, Validation};

const LAVAPIPE_ICD: &str = "/usr/share/vulkan/icd.d/lvp_icd.x86_64.json";

/// A renderer with the Khronos validation layer required. Where no Vulkan device exists this
/// says so and returns None (the test then skips), except under CI, where it fails.
pub fn renderer() -> Option<Renderer> {
    renderer_with(Options::default().with_validation(Validation::Required))
}

/// The uniform-driven uber pipeline, with the validation layer required.
pub fn uber_renderer() -> Option<Renderer> {
    renderer_with(Options::default().with_validation(Validation::Required).with_uber(true))
}

/// A renderer with the validation layer required and a memory budget of `bytes`.
pub fn renderer_with_budget(bytes: u64) -> Option<Renderer> {
    renderer_with(Options::default().with_validation(Validation::Required).with_memory_budget(Some(bytes)))
}

pub fn renderer_with(options: Options) -> Option<Renderer> {
    static ICD: Once = Once::new();
    ICD.call_once(|| {
        // Only lavapipe answers, as in CI, unless the caller chose a driver.
        if std::env::var_os("VK_DRIVER_FILES").is_none() && Path::new(LAVAPIPE_ICD).exists() {
            // SAFETY (of set_var): runs once, before any test thread starts Vulkan.
            unsafe { std::env::set_var("VK_DRIVER_FILES", LAVAPIPE_ICD) };
        }
    });
    match Renderer::new(options) {
        Ok(r) => Some(r),
        Err(Error::NoDevice(why)) if std::env::var_os("CI").is_none() => {
            // Straight to stderr, past the test harness's capture, so a skip is never silent.
            let _ = writeln!(std::io::stderr(), "SKIPPED: no Vulkan device ({why}); set CI=1 to make this a failure");
            None
        }
        Err(e) => panic!("cannot start Vulkan: {e}"),
    }
}

/// The vkshade command, with the validation layer required (the CLI's default is off).
pub fn command() -> std::process::Command {
    let mut command = std::process::Command::new(env!("CARGO_BIN_EXE_vkshade"));
    command.env("VKSHADE_VALIDATION", "1");
    command
}

/// Runs vkshade with `args` in `dir`, validation required, and fails if the validation layer
/// reported anything.
pub fn vkshade(dir: &Path, args: &[&str]) -> std::process::Output {
    let out = command().args(args).current_dir(dir).output().expect("run vkshade");
    assert_cli_validation_clean(&out);
    out
}

/// A run's standard error, as text.
pub fn stderr(out: &std::process::Output) -> String {
    String::from_utf8_lossy(&out.stderr).into_owned()
}

/// Resident memory of this process, in KiB (`VmRSS`).
pub fn resident_kib() -> u64 {
    let status = std::fs::read_to_string("/proc/self/status").unwrap();
    let line = status.lines().find(|l| l.starts_with("VmRSS:")).unwrap();
    line.split_whitespace().nth(1).unwrap().parse().unwrap()
}

/// Fails where a vkshade run's stderr says the validation layer reported something.
pub fn assert_cli_validation_clean(out: &std::process::Output) {
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(!stderr.contains("validation layer reported") && !stderr.contains("vulkan validation:"), "{stderr}");
}

/// Fails on any warning or error the validation layer reported.
pub fn assert_validation_clean(log: &Arc<ValidationLog>) {
    let messages = log.messages();
    assert!(messages.is_empty(), "validation layer reported {} message(s):\n{}", messages.len(), messages.join("\n"));
}

/// Renders and drops the renderer, then checks the validation log (leaks are reported at
/// destruction, so the check comes after the drop).
pub fn render_clean(mut renderer: Renderer, scene: &Scene) -> Frame {
    let log = renderer.validation_log();
    let frame = renderer.render(scene).expect("render");
    drop(renderer);
    assert_validation_clean(&log);
    frame
}

pub fn scene_path(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes").join(name)
}

pub fn load_scene(name: &str) -> Scene {
    vkshade::scene::from_path(&scene_path(name)).unwrap_or_else(|e| panic!("{e}"))
}

pub fn scene(text: &str) -> Scene {
    vkshade::scene::from_str(text, "<test>").unwrap_or_else(|e| panic!("{e}"))
}

/// GPU against the f64 reference at interior pixels on a grid of `step`.
#[derive(Debug)]
pub struct Agreement {
    pub pixels: usize,
    /// Largest and mean per-channel difference, in 1/255 units.
    pub max: f64,
    pub mean: f64,
    pub worst: (u32, u32),
}

pub fn agreement(scene: &Scene, frame: &Frame, step: u32) -> Agreement {
    agreement_where(scene, frame, step, |_, _, _| true)
}

/// As [`agreement`], skipping pixels next to a discontinuity of the image (toon bands, flat
/// shading's polygon edges): there a GPU and the reference may fall on either side.
pub fn agreement_away_from_edges(scene: &Scene, frame: &Frame, step: u32) -> Agreement {
    agreement_where(scene, frame, step, |r, x, y| r.is_continuous(x, y, 2.0 / 255.0))
}

fn agreement_where(scene: &Scene, frame: &Frame, step: u32, keep: impl Fn(&Reference, u32, u32) -> bool) -> Agreement {
    let reference = Reference::new(scene).unwrap();
    let (mut pixels, mut max, mut sum, mut worst) = (0, 0.0f64, 0.0, (0, 0));
    for y in (step / 2..frame.height()).step_by(step as usize) {
        for x in (step / 2..frame.width()).step_by(step as usize) {
            if !reference.is_interior(x, y) || !keep(&reference, x, y) {
                continue;
            }
            let want = reference.pixel(x, y) * 255.0;
            let got = frame.pixel(x, y).unwrap();
            for c in 0..3 {
                let d = (got[c] as f64 - want[c]).abs();
                sum += d;
                if d > max {
                    max = d;
                    worst = (x, y);
                }
            }
            pixels += 1;
        }
    }
    Agreement { pixels, max, mean: sum / (3 * pixels.max(1)) as f64, worst }
}

/// Asserts the GPU agrees with the f64 twin within `tolerance`/255 at every sampled interior
/// pixel, and that there were enough of them to mean something.
pub fn assert_agrees(scene: &Scene, frame: &Frame, step: u32, tolerance: f64, min_pixels: usize) -> Agreement {
    check_agreement(agreement(scene, frame, step), tolerance, min_pixels)
}

pub fn check_agreement(a: Agreement, tolerance: f64, min_pixels: usize) -> Agreement {
    assert!(a.pixels >= min_pixels, "only {} interior pixels sampled (want {min_pixels})", a.pixels);
    assert!(
        a.max <= tolerance,
        "GPU differs from the f64 twin by {:.2}/255 at {:?} (mean {:.3}/255 over {} pixels); tolerance {tolerance}/255",
        a.max,
        a.worst,
        a.mean,
        a.pixels
    );
    a
}

/// Checks a render against the f64 twin at interior pixels within 2/255 (away from the edges of
/// flat and toon shading, which are discontinuous by design; see tests/models.rs), or 6/255
/// where a texture is drawn.
pub fn check_against_twin(scene: &Scene, frame: &Frame, step: u32) -> Agreement {
    use vkshade::scene::{Interpolation, Model};
    let discontinuous = scene.shading.interpolation == Interpolation::Flat || scene.shading.model == Model::Toon;
    if scene.objects.iter().any(|o| o.texture.is_some()) {
        // A texture's level of detail is the GPU's own approximation (tests/gltf.rs).
        check_agreement(agreement(scene, frame, step), 6.0, 100)
    } else if discontinuous {
        check_agreement(agreement_away_from_edges(scene, frame, step), 2.0, 100)
    } else {
        assert_agrees(scene, frame, step, 2.0, 100)
    }
}

/// A small scene (64 x 48, a brass sphere under a point light) for the command line's tests.
pub const SPHERE_SCENE: &str = r#"format = 1
[output]
width = 64
height = 48
[camera]
eye = [0.0, 0.5, 3.2]
target = [0.0, 0.0, 0.0]
[[lights]]
type = "point"
position = [3.0, 3.0, 3.0]
[[objects]]
mesh = "sphere"
material = "brass"
"#;

/// A temporary folder holding [`SPHERE_SCENE`] as `scene.toml`.
pub fn folder_with_scene() -> tempfile::TempDir {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("scene.toml"), SPHERE_SCENE).unwrap();
    dir
}
