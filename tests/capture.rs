//! The frame-capture tool: batches, sequences (orbits), shards in separate processes that
//! together write every frame once, one JSON line per frame, and a failed frame that stops the
//! run with its name.

use crate::common;

use std::collections::BTreeSet;
use std::path::Path;

use common::vkshade;

fn scene(name: &str) -> String {
    common::scene_path(name).to_str().unwrap().to_string()
}

fn pixels(path: &Path) -> Vec<u8> {
    image::open(path).unwrap_or_else(|e| panic!("{}: {e}", path.display())).to_rgb8().into_raw()
}

const SMALL: [&str; 4] = ["--width", "48", "--height", "32"];

#[test]
fn a_batch_writes_each_scene_into_the_folder() {
    if common::renderer().is_none() {
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    let (a, b) = (scene("diffuse.toml"), scene("toon.toml"));
    let out = vkshade(dir.path(), &[&["render", &a, &b, "-o", "frames/"][..], &SMALL].concat());
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    assert!(String::from_utf8_lossy(&out.stdout).starts_with("2 frames ("), "{}", String::from_utf8_lossy(&out.stdout));
    for name in ["diffuse", "toon"] {
        let single = vkshade(dir.path(), &[&["render", &scene(&format!("{name}.toml")), "-o", "one.png"][..], &SMALL].concat());
        assert!(single.status.success());
        assert_eq!(pixels(&dir.path().join(format!("frames/{name}.png"))), pixels(&dir.path().join("one.png")), "{name}");
    }
}

#[test]
fn a_sequence_orbits_the_camera_and_needs_a_pattern() {
    let Some(mut renderer) = common::renderer() else { return };
    let dir = tempfile::tempdir().unwrap();
    let path = scene("multiple_lights.toml");
    let refused = vkshade(dir.path(), &[&["render", &path, "--frames", "3", "-o", "out.png"][..], &SMALL].concat());
    assert_eq!(refused.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&refused.stderr).contains("a sequence needs a file pattern with %d"));
    assert!(std::fs::read_dir(dir.path()).unwrap().next().is_none(), "nothing written");

    let out = vkshade(dir.path(), &[&["render", &path, "--frames", "4", "--orbit", "90", "-o", "seq/f_%03d.png", "--json"][..], &SMALL].concat());
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let lines: Vec<String> = String::from_utf8(out.stdout).unwrap().lines().map(String::from).collect();
    assert_eq!(lines.len(), 4, "one JSON line per frame: {lines:?}");
    for line in &lines {
        for key in ["\"frame\": ", "\"path\": \"seq/f_0", "\"width\": 48", "\"height\": 32", "\"gpu_ms\": ", "\"render_ms\": ", "\"encode_ms\": ", "\"total\": 4"] {
            assert!(line.contains(key), "{key:?} in {line}");
        }
    }
    // Frame k is the scene with its camera turned by 90 k / 4 degrees.
    let mut base = vkshade::scene::from_path(Path::new(&path)).unwrap();
    base.output.width = 48;
    base.output.height = 32;
    for k in 0..4u32 {
        let mut turned = base.clone();
        turned.camera = vkshade::capture::orbit(&base.camera, 90.0 * k as f64 / 4.0);
        let want = renderer.render(&turned).unwrap().rgb();
        assert_eq!(pixels(&dir.path().join(format!("seq/f_{k:03}.png"))), want, "frame {k}");
    }
    assert_ne!(pixels(&dir.path().join("seq/f_000.png")), pixels(&dir.path().join("seq/f_002.png")), "the camera moved");
}

#[test]
fn shards_in_separate_processes_write_every_frame_exactly_once() {
    if common::renderer().is_none() {
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    let path = scene("attenuation.toml");
    let shards = 3;
    let children: Vec<_> = (0..shards)
        .map(|i| {
            common::command()
                .args([&["render", &path, "--frames", "10", "--orbit", "360", "--shard", &format!("{i}/{shards}"), "-o", "out/%02d.png", "--json", "--workers", "1"][..], &SMALL].concat())
                .current_dir(dir.path())
                .stdout(std::process::Stdio::piped())
                .stderr(std::process::Stdio::piped())
                .spawn()
                .unwrap()
        })
        .collect();
    let mut written: Vec<u32> = Vec::new();
    for child in children {
        let out = child.wait_with_output().unwrap();
        assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
        for line in String::from_utf8(out.stdout).unwrap().lines() {
            let frame = line.split("\"frame\": ").nth(1).unwrap().split(',').next().unwrap().parse().unwrap();
            written.push(frame);
        }
    }
    written.sort();
    assert_eq!(written, (0..10).collect::<Vec<u32>>(), "each frame once");
    let files: BTreeSet<String> = std::fs::read_dir(dir.path().join("out")).unwrap().map(|e| e.unwrap().file_name().to_string_lossy().into_owned()).collect();
    assert_eq!(files, (0..10).map(|k| format!("{k:02}.png")).collect::<BTreeSet<_>>());
    let bad = vkshade(dir.path(), &["render", &path, "--frames", "10", "--shard", "3/3", "-o", "x%d.png"]);
    assert_eq!(bad.status.code(), Some(2), "a shard index must be below the count");
}

#[test]
fn a_frame_that_cannot_be_written_stops_the_run_with_its_name() {
    if common::renderer().is_none() {
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    // A folder where frame 2's file should go is found before anything renders.
    std::fs::create_dir_all(dir.path().join("out/f2.png")).unwrap();
    let args = ["render", &scene("diffuse.toml"), "--frames", "40", "-o", "out/f%d.png", "--workers", "1"];
    let out = vkshade(dir.path(), &[&args[..], &SMALL].concat());
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(err.contains("out/f2.png: is a folder"), "{err}");
    assert!(!dir.path().join("out/f0.png").exists(), "nothing rendered");
    // A full device there fails only when frame 2 is written.
    std::fs::remove_dir(dir.path().join("out/f2.png")).unwrap();
    std::os::unix::fs::symlink("/dev/full", dir.path().join("out/f2.png")).unwrap();
    let out = vkshade(dir.path(), &[&args[..], &SMALL].concat());
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{err}");
    assert!(err.contains("frame 2 (out/f2.png)"), "{err}");
    assert!(dir.path().join("out/f1.png").is_file());
    assert!(!dir.path().join("out/f39.png").exists(), "the run stopped");
}

#[test]
fn a_sequence_too_long_to_hold_is_refused_before_rendering_and_a_shard_of_it_is_not() {
    let dir = tempfile::tempdir().unwrap();
    let path = scene("diffuse.toml");
    let start = std::time::Instant::now();
    let out = vkshade(dir.path(), &["render", &path, "--frames", "10000000", "-o", "out/%08d.png"]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(err.contains("10000000 frames to render take about") && err.contains("split the sequence with --shard I/N"), "{err}");
    assert!(start.elapsed() < std::time::Duration::from_secs(5));
    assert!(!dir.path().join("out").exists() || std::fs::read_dir(dir.path().join("out")).unwrap().next().is_none());
    let out = vkshade(dir.path(), &[&["render", &path, "--frames", "10000000", "--shard", "0/2000000", "-o", "out/%08d.png"][..], &SMALL].concat());
    assert_eq!(out.status.code(), Some(0), "{}", String::from_utf8_lossy(&out.stderr));
    assert_eq!(std::fs::read_dir(dir.path().join("out")).unwrap().count(), 5);
}
