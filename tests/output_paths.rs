//! Where `-o` may point, and what happens to what is there: devices and FIFOs written into,
//! inputs never replaced, symbolic links followed, standard output, unknown formats and missing
//! folders refused before rendering, temporary files gone after a signal or a size limit, and
//! closed or full standard streams that end a run without a panic.

use crate::common;

use std::os::unix::fs::{FileTypeExt, PermissionsExt};
use std::path::Path;
use std::process::Stdio;
use std::time::{Duration, Instant};

use common::{stderr, vkshade};

use common::SPHERE_SCENE as SCENE;

fn setup() -> tempfile::TempDir {
    common::folder_with_scene()
}

/// No file of `dir` is a temporary one.
fn assert_no_partial_files(dir: &Path) {
    let left: Vec<_> = std::fs::read_dir(dir).unwrap().map(|e| e.unwrap().file_name()).filter(|n| n.to_string_lossy().ends_with(".part")).collect();
    assert!(left.is_empty(), "left behind: {left:?}");
}

fn is_png(bytes: &[u8]) -> bool {
    bytes.starts_with(b"\x89PNG\r\n\x1a\n") && image::load_from_memory(bytes).is_ok()
}

#[test]
fn a_character_device_is_written_into_and_stays_a_device() {
    let dir = setup();
    let out = vkshade(dir.path(), &["render", "scene.toml", "-o", "/dev/null"]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    assert!(std::fs::metadata("/dev/null").unwrap().file_type().is_char_device());
    let out = vkshade(dir.path(), &["render", "scene.toml", "-o", "/dev/full"]);
    assert_eq!(out.status.code(), Some(1), "{}", stderr(&out));
    assert!(stderr(&out).contains("/dev/full: No space left on device"), "{}", stderr(&out));
}

#[test]
fn a_fifo_gets_the_png_as_a_stream() {
    let dir = setup();
    let fifo = dir.path().join("pipe");
    assert!(std::process::Command::new("mkfifo").arg(&fifo).status().unwrap().success());
    let reader = {
        let fifo = fifo.clone();
        std::thread::spawn(move || std::fs::read(fifo).unwrap())
    };
    let out = vkshade(dir.path(), &["render", "scene.toml", "-o", "pipe"]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    assert!(is_png(&reader.join().unwrap()));
    assert!(std::fs::metadata(&fifo).unwrap().file_type().is_fifo());
}

/// Resuming reads the frames there: a FIFO in a frame's place is refused before anything
/// renders, neither read nor written (no reader is there: a write would block).
#[test]
fn skip_existing_refuses_a_fifo_in_a_frames_place() {
    let dir = setup();
    let fifo = dir.path().join("pipe.png");
    assert!(std::process::Command::new("mkfifo").arg(&fifo).status().unwrap().success());
    let mut child = common::command().args(["render", "scene.toml", "--skip-existing", "-o", "pipe.png"]).current_dir(dir.path()).stderr(Stdio::piped()).spawn().unwrap();
    let start = Instant::now();
    while child.try_wait().unwrap().is_none() {
        if start.elapsed() > Duration::from_secs(60) {
            child.kill().unwrap();
            panic!("--skip-existing with a FIFO in the frame's place did not end");
        }
        std::thread::sleep(Duration::from_millis(50));
    }
    let out = child.wait_with_output().unwrap();
    assert_eq!(out.status.code(), Some(2), "{}", stderr(&out));
    assert!(stderr(&out).contains("pipe.png: --skip-existing resumes a capture's files, and this is a FIFO"), "{}", stderr(&out));
    assert!(std::fs::metadata(&fifo).unwrap().file_type().is_fifo());
}

#[test]
fn an_input_is_never_the_output_by_name_hard_link_or_symbolic_link() {
    let dir = setup();
    std::fs::hard_link(dir.path().join("scene.toml"), dir.path().join("hard.png")).unwrap();
    std::os::unix::fs::symlink("scene.toml", dir.path().join("soft.png")).unwrap();
    for output in ["scene.toml", "hard.png", "soft.png"] {
        let out = vkshade(dir.path(), &["render", "scene.toml", "-o", output]);
        assert_eq!(out.status.code(), Some(2), "{output}: {}", stderr(&out));
        assert!(stderr(&out).contains("is an input of this run"), "{}", stderr(&out));
        assert_eq!(std::fs::read_to_string(dir.path().join("scene.toml")).unwrap(), SCENE);
    }
    // A glTF file that a scene names is an input too.
    let model = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/gltf/bunny.glb");
    std::fs::copy(&model, dir.path().join("box.glb")).unwrap();
    std::fs::write(dir.path().join("box.toml"), SCENE.replace("mesh = \"sphere\"", "mesh = \"box.glb\"")).unwrap();
    std::fs::hard_link(dir.path().join("box.glb"), dir.path().join("box.png")).unwrap();
    let out = vkshade(dir.path(), &["render", "box.toml", "-o", "box.png"]);
    assert_eq!(out.status.code(), Some(2), "{}", stderr(&out));
    assert_eq!(std::fs::read(dir.path().join("box.glb")).unwrap(), std::fs::read(&model).unwrap());
}

#[test]
fn a_symbolic_link_is_followed_and_the_replaced_file_keeps_its_permissions() {
    let dir = setup();
    let target = dir.path().join("real.png");
    std::fs::write(&target, b"old").unwrap();
    std::fs::set_permissions(&target, std::fs::Permissions::from_mode(0o640)).unwrap();
    std::os::unix::fs::symlink("real.png", dir.path().join("link.png")).unwrap();
    let out = vkshade(dir.path(), &["render", "scene.toml", "-o", "link.png"]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    assert!(std::fs::symlink_metadata(dir.path().join("link.png")).unwrap().file_type().is_symlink());
    assert!(is_png(&std::fs::read(&target).unwrap()));
    assert_eq!(std::fs::metadata(&target).unwrap().permissions().mode() & 0o777, 0o640);
    // A link to a file not there yet makes it.
    std::os::unix::fs::symlink("new.png", dir.path().join("dangling.png")).unwrap();
    let out = vkshade(dir.path(), &["render", "scene.toml", "-o", "dangling.png"]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    assert!(is_png(&std::fs::read(dir.path().join("new.png")).unwrap()));
    assert_no_partial_files(dir.path());
}

#[test]
fn dash_is_standard_output_and_the_summary_goes_to_standard_error() {
    let dir = setup();
    let out = vkshade(dir.path(), &["render", "scene.toml", "-o", "-", "--plan"]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    assert!(is_png(&out.stdout));
    assert!(stderr(&out).contains("scene.toml -> -: 64x48") && stderr(&out).contains("left out:"), "{}", stderr(&out));
    // /dev/stdout is standard output too, even where that is a regular file.
    let file = std::fs::File::create(dir.path().join("redirected.png")).unwrap();
    let out = common::command().args(["render", "scene.toml", "-o", "/dev/stdout"]).current_dir(dir.path()).stdout(file).output().unwrap();
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    assert!(is_png(&std::fs::read(dir.path().join("redirected.png")).unwrap()));
}

#[test]
fn unknown_formats_and_missing_folders_are_refused_before_rendering() {
    let dir = setup();
    for (output, message) in [
        ("x.jpg", "x.jpg: unknown image format; the extension decides: .png (8-bit) or .exr (RGBA32F)"),
        ("missing/x.png", "missing/x.png: the folder missing does not exist"),
        ("scene.toml/x.png", "scene.toml is not a folder"),
        ("/proc/x.png", "/proc/x.png: cannot be written: No such file or directory"),
    ] {
        let out = vkshade(dir.path(), &["render", "scene.toml", "-o", output]);
        assert_eq!(out.status.code(), Some(2), "{output}: {}", stderr(&out));
        assert!(stderr(&out).contains(message), "{output}: {}", stderr(&out));
        // Refused before the device started: the summary line never came.
        assert!(out.stdout.is_empty());
    }
    assert!(!dir.path().join("x.jpg").exists() && !dir.path().join("missing").exists());
    // Several scenes go into a folder, never into a file-like name made a folder.
    std::fs::copy(dir.path().join("scene.toml"), dir.path().join("other.toml")).unwrap();
    let out = vkshade(dir.path(), &["render", "scene.toml", "other.toml", "-o", "both.png"]);
    assert_eq!(out.status.code(), Some(2), "{}", stderr(&out));
    assert!(stderr(&out).contains("several scenes are written into a folder"), "{}", stderr(&out));
    assert!(!dir.path().join("both.png").exists());
    // A sequence whose folder is a file.
    let out = vkshade(dir.path(), &["render", "scene.toml", "--frames", "2", "-o", "scene.toml/%d.png"]);
    assert_eq!(out.status.code(), Some(2), "{}", stderr(&out));
    assert!(stderr(&out).contains("scene.toml: cannot be made a folder"), "{}", stderr(&out));
}

#[test]
fn a_signal_while_the_file_is_written_leaves_neither_it_nor_a_temporary_file() {
    use std::os::unix::process::ExitStatusExt;
    for (signal, number, name) in [("-TERM", 15, "SIGTERM"), ("-INT", 2, "SIGINT")] {
        let dir = setup();
        // Big enough that encoding into the temporary file takes a while.
        let mut child = common::command()
            .args(["render", "scene.toml", "--width", "8192", "--height", "8192", "-o", "big.png"])
            .current_dir(dir.path())
            .stdout(Stdio::null())
            .stderr(Stdio::piped())
            .spawn()
            .unwrap();
        let start = Instant::now();
        let partial = |dir: &Path| std::fs::read_dir(dir).unwrap().any(|e| e.unwrap().file_name().to_string_lossy().ends_with(".part"));
        while !partial(dir.path()) {
            assert!(start.elapsed() < Duration::from_secs(60), "no temporary file appeared");
            assert!(child.try_wait().unwrap().is_none(), "vkshade ended before its temporary file was seen");
            std::thread::sleep(Duration::from_millis(2));
        }
        assert!(std::process::Command::new("kill").args([signal, &child.id().to_string()]).status().unwrap().success());
        let out = child.wait_with_output().unwrap();
        // Ended by the signal (the shell's 128 + its number), never exit 0 with the file gone.
        assert_eq!(out.status.signal(), Some(number), "{:?}: {}", out.status, stderr(&out));
        assert!(stderr(&out).contains(&format!("vkshade: stopped by {name}: no partial file is left")), "{}", stderr(&out));
        assert_no_partial_files(dir.path());
        assert!(!dir.path().join("big.png").exists());
    }
}

#[test]
fn a_file_size_limit_is_a_failed_write_with_nothing_left() {
    let dir = setup();
    std::fs::write(dir.path().join("old.png"), b"old").unwrap();
    let command = format!("ulimit -f 1; exec {} render scene.toml --width 512 --height 512 -o old.png", env!("CARGO_BIN_EXE_vkshade"));
    let out = std::process::Command::new("bash").args(["-c", &command]).env("VKSHADE_VALIDATION", "1").current_dir(dir.path()).output().unwrap();
    assert_eq!(out.status.code(), Some(1), "{}", stderr(&out));
    assert!(stderr(&out).contains("old.png: File too large"), "{}", stderr(&out));
    assert_eq!(std::fs::read(dir.path().join("old.png")).unwrap(), b"old");
    assert_no_partial_files(dir.path());
}

#[test]
fn a_closed_or_full_standard_stream_is_no_panic() {
    let dir = setup();
    // The reader has gone before anything is written: exit 0, quietly.
    let mut child = common::command().args(["plan", "scene.toml"]).current_dir(dir.path()).stdout(Stdio::piped()).stderr(Stdio::piped()).spawn().unwrap();
    drop(child.stdout.take());
    let out = child.wait_with_output().unwrap();
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    assert!(out.stderr.is_empty(), "{}", stderr(&out));
    // A full standard output is a failure, said on standard error.
    let full = std::fs::OpenOptions::new().write(true).open("/dev/full").unwrap();
    let out = common::command().args(["plan", "scene.toml"]).current_dir(dir.path()).stdout(full).output().unwrap();
    assert_eq!(out.status.code(), Some(1), "{}", stderr(&out));
    assert!(stderr(&out).contains("cannot write to standard output: No space left on device"), "{}", stderr(&out));
    // A full standard error: the exit code still says what happened.
    let full = std::fs::OpenOptions::new().write(true).open("/dev/full").unwrap();
    let out = common::command().args(["render", "missing.toml"]).current_dir(dir.path()).stderr(full).output().unwrap();
    assert_eq!(out.status.code(), Some(2));
}

#[test]
fn an_io_error_is_said_once_with_the_users_path() {
    let dir = setup();
    let out = vkshade(dir.path(), &["render", "missing.toml"]);
    assert_eq!(out.status.code(), Some(2));
    assert_eq!(stderr(&out).trim_end(), "vkshade: error: missing.toml: No such file or directory (os error 2)");
}
