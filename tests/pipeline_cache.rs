//! The pipeline cache file: written after a run, read by the next, and a corrupt or foreign one
//! ignored with a note, never trusted.

use crate::common;

use std::path::Path;
use std::process::Output;

fn render(cache_home: &Path, extra: &[&str]) -> Output {
    let scene = common::scene_path("diffuse.toml");
    let out = cache_home.join("out.png");
    common::command()
        .args(["render", scene.to_str().unwrap(), "--width", "32", "--height", "24", "-o", out.to_str().unwrap()])
        .args(extra)
        .env("XDG_CACHE_HOME", cache_home)
        .output()
        .unwrap()
}

fn cache_files(cache_home: &Path) -> Vec<std::path::PathBuf> {
    match std::fs::read_dir(cache_home.join("vkshade")) {
        Ok(entries) => entries.map(|e| e.unwrap().path()).collect(),
        Err(_) => Vec::new(),
    }
}

#[test]
fn the_cache_is_saved_reused_and_a_bad_one_ignored() {
    if common::renderer().is_none() {
        return;
    }
    let home = tempfile::tempdir().unwrap();
    let first = render(home.path(), &[]);
    assert!(first.status.success(), "{}", String::from_utf8_lossy(&first.stderr));
    let files = cache_files(home.path());
    assert_eq!(files.len(), 1, "{files:?}");
    let name = files[0].file_name().unwrap().to_string_lossy().into_owned();
    assert!(name.starts_with("pipelines-") && name.ends_with(".bin"), "{name}");
    let saved = std::fs::read(&files[0]).unwrap();
    assert!(saved.len() >= 32, "at least a header: {} bytes", saved.len());

    // The next run reads it without a word.
    let second = render(home.path(), &[]);
    assert!(second.status.success());
    assert!(!String::from_utf8_lossy(&second.stderr).contains("pipeline cache"), "{}", String::from_utf8_lossy(&second.stderr));

    // Garbage, or another device's cache: ignored with a note, the frame still made, the file replaced.
    let mut foreign = saved.clone();
    foreign[16] ^= 0xff; // the pipeline-cache UUID
    for (bad, why) in [(b"not a cache at all".to_vec(), "shorter than a pipeline cache header"), (foreign, "made by another driver or device")] {
        std::fs::write(&files[0], &bad).unwrap();
        let run = render(home.path(), &[]);
        let err = String::from_utf8_lossy(&run.stderr);
        assert!(run.status.success(), "{err}");
        assert!(err.contains(&format!("{why}: ignored")), "{err}");
        assert_eq!(std::fs::read(&files[0]).unwrap(), saved, "replaced by this device's cache");
    }

    // --no-pipeline-cache neither reads nor writes it.
    let elsewhere = tempfile::tempdir().unwrap();
    assert!(render(elsewhere.path(), &["--no-pipeline-cache"]).status.success());
    assert!(cache_files(elsewhere.path()).is_empty());
}
