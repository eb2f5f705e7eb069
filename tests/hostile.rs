//! What a user's shell can hand the command line: standard output closed early (its files are
//! still all written, and the exit status says so), arguments out of range refused as
//! arguments, numbers out of range named with their place, shader files that are devices,
//! FIFOs or folders, and watches no edit can mend.

use crate::common;

use std::io::{BufRead, BufReader};
use std::path::Path;
use std::process::{Output, Stdio};
use std::time::{Duration, Instant};

use common::{stderr, vkshade};

use common::SPHERE_SCENE as SCENE;

fn setup() -> tempfile::TempDir {
    common::folder_with_scene()
}

/// vkshade `args` in `dir` with its standard output's reader gone after `keep` lines.
fn with_reader_gone_after(dir: &Path, args: &[&str], keep: usize) -> Output {
    let mut child = common::command().args(args).current_dir(dir).stdout(Stdio::piped()).stderr(Stdio::piped()).spawn().unwrap();
    let mut stdout = BufReader::new(child.stdout.take().unwrap());
    for _ in 0..keep {
        let mut line = String::new();
        stdout.read_line(&mut line).unwrap();
        assert!(!line.is_empty(), "fewer than {keep} lines");
    }
    drop(stdout);
    child.wait_with_output().unwrap()
}

#[test]
fn a_closed_standard_output_costs_no_file_asked_for() {
    if common::renderer().is_none() {
        return;
    }
    let dir = setup();
    let out = with_reader_gone_after(dir.path(), &["render", "scene.toml", "--plan", "-o", "out.png"], 0);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    assert_eq!(image::image_dimensions(dir.path().join("out.png")).unwrap(), (64, 48));
    let out = with_reader_gone_after(dir.path(), &["sheet", "toon", "gooch", "-o", "sheets"], 0);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    for name in ["toon", "gooch"] {
        assert!(image::open(dir.path().join(format!("sheets/{name}.png"))).is_ok(), "{name}.png");
    }
    let out = with_reader_gone_after(dir.path(), &["render", "scene.toml", "--frames", "6", "-o", "seq/f_%d.png", "--json"], 1);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    for k in 0..6 {
        assert!(image::open(dir.path().join(format!("seq/f_{k}.png"))).is_ok(), "frame {k}");
    }
    // A failure to write a file is still a failure, whatever became of standard output.
    let out = with_reader_gone_after(dir.path(), &["render", "scene.toml", "--plan", "-o", "/proc/version.png"], 0);
    assert_eq!(out.status.code(), Some(2), "{}", stderr(&out));
}

#[test]
fn arguments_out_of_range_are_refused_as_arguments() {
    let dir = setup();
    for orbit in ["nan", "inf", "-inf", "1e300"] {
        let start = Instant::now();
        let out = vkshade(dir.path(), &["render", "scene.toml", "--frames", "3", &format!("--orbit={orbit}"), "-o", "f_%d.png"]);
        assert_eq!(out.status.code(), Some(2), "{orbit}: {}", stderr(&out));
        assert!(stderr(&out).contains(&format!("invalid value '{orbit}' for '--orbit <ORBIT>'")), "{}", stderr(&out));
        assert!(start.elapsed() < Duration::from_secs(5), "refused before the device starts");
    }
    assert!(std::fs::read_dir(dir.path()).unwrap().count() == 1, "nothing written");
    // --device on every command that renders; one that matches none is bad input.
    for command in ["render", "plan", "sheet", "study", "bench", "watch"] {
        let out = vkshade(dir.path(), &[command, "--help"]);
        assert!(String::from_utf8_lossy(&out.stdout).contains("--device <INDEX|NAME>"), "{command} --help");
    }
    let out = vkshade(dir.path(), &["render", "scene.toml", "--device", "no such device", "-o", "x.png"]);
    assert_eq!(out.status.code(), Some(2), "{}", stderr(&out));
    assert!(stderr(&out).contains("--device: no Vulkan device: the device \"no such device\" matches none of: 0: "), "{}", stderr(&out));
    if common::renderer().is_some() {
        let out = vkshade(dir.path(), &["plan", "scene.toml", "--device", "0"]);
        assert!(out.status.success(), "{}", stderr(&out));
    }
}

#[test]
fn numbers_too_large_for_the_gpu_are_named_with_their_place() {
    let dir = setup();
    let cases = [
        ("eye = [0.0, 0.5, 3.2]", "eye = [0, 1e200, 1e200]", ":6:7: eye components must be 0 or of magnitude 1.2e-38 to 3.4e38"),
        ("target = [0.0, 0.0, 0.0]", "target = [0.0, 0.0, 0.0]\nup = [0, 1e300, 0]", ":8:6: up components must be 0 or of magnitude 1.2e-38 to 3.4e38"),
    ];
    for (from, to, message) in cases {
        std::fs::write(dir.path().join("far.toml"), SCENE.replace(from, to)).unwrap();
        let out = vkshade(dir.path(), &["plan", "far.toml"]);
        assert_eq!(out.status.code(), Some(2), "{}", stderr(&out));
        assert!(stderr(&out).contains(&format!("far.toml{message}")), "{}", stderr(&out));
    }
}

#[test]
fn shader_files_that_are_not_regular_files_are_refused() {
    let dir = setup();
    let folder = |name: &str| {
        let path = dir.path().join(name);
        std::fs::create_dir(&path).unwrap();
        path.join("lighting.glsl")
    };
    std::os::unix::fs::symlink("/dev/zero", folder("zero")).unwrap();
    assert!(std::process::Command::new("mkfifo").arg(folder("fifo")).status().unwrap().success());
    std::fs::create_dir(folder("folder")).unwrap();
    std::fs::write(folder("huge"), vec![b' '; (vkshade::vk::MAX_GLSL_BYTES + 1) as usize]).unwrap();
    for (name, message) in [
        ("zero", "is not a regular file (a folder, a device or a FIFO)"),
        ("fifo", "is not a regular file (a folder, a device or a FIFO)"),
        ("folder", "is not a regular file (a folder, a device or a FIFO)"),
        ("huge", "a GLSL file is at most 4194304 bytes (4 MiB)"),
    ] {
        let error = vkshade::vk::Folder::new(&dir.path().join(name)).err().expect(name).to_string();
        assert!(error.contains(message), "{name}: {error}");
        for command in ["render", "watch"] {
            let out = common::command()
                .args([command, "scene.toml", "--shaders", name, "-o", "x.png"])
                .current_dir(dir.path())
                .output()
                .unwrap();
            assert_eq!(out.status.code(), Some(2), "{command} {name}: {}", stderr(&out));
            assert!(stderr(&out).contains(&format!("--shaders: {name}/lighting.glsl: {message}")), "{}", stderr(&out));
        }
    }
}

#[test]
fn a_watch_no_edit_can_mend_ends_at_once() {
    let dir = setup();
    for (args, message) in [
        (&["watch", "missing.toml"][..], "missing.toml: No such file or directory (os error 2); watch needs a scene file to start from"),
        (&["watch", "scene.toml", "-o", "scene.toml"][..], "scene.toml: is an input of this run; it is not overwritten"),
        (&["watch", "scene.toml", "-o", "no/such/folder.png"][..], "no/such/folder.png: the folder no/such does not exist"),
    ] {
        let out = common::command().args(args).current_dir(dir.path()).output().unwrap();
        assert_eq!(out.status.code(), Some(2), "{args:?}: {}", stderr(&out));
        assert!(stderr(&out).contains(message), "{}", stderr(&out));
        assert!(!stderr(&out).contains("keeps the last good frame"), "{}", stderr(&out));
    }
    assert_eq!(std::fs::read_to_string(dir.path().join("scene.toml")).unwrap(), SCENE);
}
