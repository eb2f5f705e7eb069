//! Resource limits: a scene's memory estimated from the scene alone and refused over the budget
//! before anything is built, identical meshes shared, images larger than the device makes, scene
//! files too large or not UTF-8, and a frame that is not finished in its time.

use crate::common;

use std::time::{Duration, Instant};

use common::{stderr, vkshade};

const HEAD: &str = r#"format = 1
[output]
width = 64
height = 48
[camera]
eye = [0.0, 0.5, 3.2]
target = [0.0, 0.0, 0.0]
[[lights]]
type = "point"
position = [3.0, 3.0, 3.0]
"#;


fn planes(count: u32, segments: impl Fn(u32) -> u32) -> String {
    let objects: String = (0..count).map(|i| format!("[[objects]]\nmesh = \"plane\"\nsegments = {}\nmaterial = \"brass\"\n", segments(i))).collect();
    format!("{HEAD}{objects}")
}

#[test]
fn a_scene_over_the_memory_budget_is_refused_with_its_figure_before_anything_is_built() {
    let dir = tempfile::tempdir().unwrap();
    // Six different 4096-segment planes: about 16 GB of meshes, from 500 bytes of scene.
    std::fs::write(dir.path().join("planes.toml"), planes(6, |i| 4096 - i)).unwrap();
    for command in ["plan", "render", "bench"] {
        let start = Instant::now();
        let out = vkshade(dir.path(), &[command, "planes.toml", "--memory-budget", "4096"]);
        assert_eq!(out.status.code(), Some(2), "{command}: {}", stderr(&out));
        let message = stderr(&out);
        assert!(message.contains("planes.toml: the scene needs about 16113 MiB (meshes 16113 MiB"), "{message}");
        assert!(message.contains("over the memory budget of 4096 MiB; --memory-budget MIB raises it"), "{message}");
        assert!(start.elapsed() < Duration::from_secs(10), "refused before tessellating");
    }
    assert!(!dir.path().join("frame.png").exists());
}

#[test]
fn the_estimate_is_the_meshes_sizes() {
    // 4096 segments: 4097^2 vertices of 4 x 24 bytes and 2 x 4096^2 triangles of 3 x 12.
    let scene = common::scene(&planes(1, |_| 4096));
    let estimate = vkshade::memory::MemoryEstimate::of(&scene);
    assert_eq!(estimate.meshes, 4097 * 4097 * 96 + 2 * 4096 * 4096 * 36);
    // The same mesh six times is one mesh.
    let six = vkshade::memory::MemoryEstimate::of(&common::scene(&planes(6, |_| 4096)));
    assert_eq!(six.meshes, estimate.meshes);
    let built = vkshade::scene::Mesh::plane(64);
    assert_eq!(vkshade::scene::MeshSource::Plane.size(64), (built.positions.len() as u64, built.triangle_count() as u64));
    let sphere = vkshade::scene::Mesh::sphere(64);
    let (vertices, triangles) = vkshade::scene::MeshSource::Sphere.size(64);
    assert_eq!(vertices, sphere.positions.len() as u64);
    assert!(triangles >= sphere.triangle_count() as u64 && triangles <= sphere.triangle_count() as u64 + 128, "at most the poles' cells more");
}

#[test]
fn the_library_refuses_a_scene_over_its_budget() {
    let Some(mut renderer) = common::renderer_with_budget(64 << 20) else { return };
    match renderer.prepare(&common::scene(&planes(1, |_| 1024))) {
        Err(vkshade::Error::OverBudget { estimate, budget }) => {
            assert_eq!(budget, 64 << 20);
            assert!(estimate.total() > budget);
        }
        other => panic!("expected OverBudget, got {:?}", other.map(|_| ())),
    }
}

#[test]
fn an_image_larger_than_the_device_makes_says_the_size_and_the_limit() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("s.toml"), planes(1, |_| 1)).unwrap();
    let args = ["render", "s.toml", "--width", "16384", "--height", "16384", "--samples", "4", "--memory-budget", "100000", "-o", "x.png"];
    let out = vkshade(dir.path(), &args);
    assert_eq!(out.status.code(), Some(1), "{}", stderr(&out));
    let message = stderr(&out);
    assert!(message.contains("a 16384x16384 image at 4 sample(s) takes 4096 MiB, more than its largest image"), "{message}");
    assert!(message.contains("use fewer samples (--samples 1)"), "{message}");
    assert!(!dir.path().join("x.png").exists());
}

#[test]
fn scene_files_are_bounded_and_utf8() {
    let dir = tempfile::tempdir().unwrap();
    let mut text = planes(1, |_| 1);
    text.push_str(&"\n".repeat(17 << 20));
    std::fs::write(dir.path().join("big.toml"), text).unwrap();
    let out = vkshade(dir.path(), &["plan", "big.toml"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(stderr(&out).contains("big.toml:1:1: a scene file is at most 16777216 bytes (16 MiB; put large geometry in a glTF file), this one is 17826"), "{}", stderr(&out));
    let mut bytes = HEAD.as_bytes().to_vec();
    bytes.extend(b"# caf\xe9\n");
    std::fs::write(dir.path().join("latin1.toml"), bytes).unwrap();
    let out = vkshade(dir.path(), &["plan", "latin1.toml"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(stderr(&out).contains("latin1.toml:11:6: the file is not UTF-8 text here"), "{}", stderr(&out));
}

#[test]
fn a_frame_not_finished_in_its_time_says_so() {
    let dir = tempfile::tempdir().unwrap();
    // Tens of millions of triangles: seconds on a CPU device, more than the 0.01 s allowed.
    std::fs::write(dir.path().join("s.toml"), planes(3, |i| 2048 - i)).unwrap();
    let out = vkshade(dir.path(), &["render", "s.toml", "--timeout", "0.01", "-o", "x.png"]);
    assert_eq!(out.status.code(), Some(1), "{}", stderr(&out));
    assert!(stderr(&out).contains("the GPU has not finished the frame after 0 s"), "{}", stderr(&out));
    assert!(!dir.path().join("x.png").exists());
}
