//! Resuming and ending captures: `--skip-existing` renders exactly the frames that are missing
//! or not whole; a run removes the temporary files that killed runs left beside its frames, and
//! never a live process's; SIGTERM and SIGINT end a capture saying where it stands.

use crate::common;

use std::collections::BTreeSet;
use std::os::unix::fs::MetadataExt;
use std::path::Path;
use std::process::Stdio;
use std::time::{Duration, Instant};

use common::{stderr, vkshade};

fn scene() -> String {
    common::scene_path("multiple_lights.toml").to_str().unwrap().to_string()
}

const SEQUENCE: [&str; 10] = ["--frames", "12", "--orbit", "90", "-o", "seq/f_%02d.png", "--width", "48", "--height", "32"];

/// The frames a `--json` run rendered (not skipped), and those it skipped.
fn rendered_and_skipped(stdout: &[u8]) -> (BTreeSet<u32>, BTreeSet<u32>) {
    let (mut rendered, mut skipped) = (BTreeSet::new(), BTreeSet::new());
    for line in String::from_utf8_lossy(stdout).lines() {
        let frame: u32 = line.split("\"frame\": ").nth(1).and_then(|r| r.split(',').next()).and_then(|n| n.parse().ok()).expect(line);
        assert!(line.contains("\"total\": 12"), "{line}");
        if line.contains("\"skipped\": true") { skipped.insert(frame) } else { rendered.insert(frame) };
    }
    (rendered, skipped)
}

#[test]
fn skip_existing_renders_exactly_the_missing_and_broken_frames() {
    if common::renderer().is_none() {
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    let out = vkshade(dir.path(), &[&["render", &scene()][..], &SEQUENCE].concat());
    assert!(out.status.success(), "{}", stderr(&out));
    let file = |k: u32| dir.path().join(format!("seq/f_{k:02}.png"));
    let original: Vec<Vec<u8>> = (0..12).map(|k| std::fs::read(file(k)).unwrap()).collect();
    for k in [2, 5, 9] {
        std::fs::remove_file(file(k)).unwrap();
    }
    // Cut short: its header says the right size, its image data ends early.
    std::fs::write(file(7), &original[7][..original[7].len() / 2]).unwrap();
    // Whole, but of another size: rendered again too.
    let other = vkshade(dir.path(), &["render", &scene(), "-o", "seq/f_10.png", "--width", "40", "--height", "32"]);
    assert!(other.status.success(), "{}", stderr(&other));
    let inode = |k: u32| std::fs::metadata(file(k)).unwrap().ino();
    let kept: Vec<(u32, u64)> = [0, 1, 3, 4, 6, 8, 11].iter().map(|&k| (k, inode(k))).collect();

    let out = vkshade(dir.path(), &[&["render", &scene(), "--skip-existing", "--json"][..], &SEQUENCE].concat());
    assert!(out.status.success(), "{}", stderr(&out));
    let (rendered, skipped) = rendered_and_skipped(&out.stdout);
    assert_eq!(rendered, BTreeSet::from([2, 5, 7, 9, 10]));
    assert_eq!(skipped, BTreeSet::from([0, 1, 3, 4, 6, 8, 11]));
    for (k, ino) in kept {
        assert_eq!(inode(k), ino, "frame {k} was not written again");
    }
    for k in 0..12 {
        assert_eq!(std::fs::read(file(k)).unwrap(), original[k as usize], "frame {k} is the frame an unbroken run writes");
    }
    // Nothing left to do: said, and the device is not even started.
    let out = vkshade(dir.path(), &[&["render", &scene(), "--skip-existing"][..], &SEQUENCE].concat());
    assert!(out.status.success(), "{}", stderr(&out));
    assert_eq!(String::from_utf8_lossy(&out.stdout).trim(), "nothing to render: all 12 frames are there already, whole (--skip-existing)");
    // One frame to one file: the same.
    let one = ["render", &scene(), "-o", "one.png", "--width", "48", "--height", "32", "--skip-existing"];
    let first = vkshade(dir.path(), &one);
    assert!(String::from_utf8_lossy(&first.stdout).starts_with("1 frame (one.png) on "), "{}", String::from_utf8_lossy(&first.stdout));
    let again = vkshade(dir.path(), &one);
    assert_eq!(String::from_utf8_lossy(&again.stdout).trim(), "nothing to render: the frame is there already, whole (--skip-existing)");
}

#[test]
fn temporaries_of_runs_that_are_gone_are_removed_and_a_live_ones_kept() {
    if common::renderer().is_none() {
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    std::fs::create_dir(dir.path().join("seq")).unwrap();
    let host = std::fs::read_to_string("/proc/sys/kernel/hostname").unwrap().trim().to_string();
    // A process that lives while the capture runs, started before its temporary file changed.
    let mut live = std::process::Command::new("sleep").arg("120").spawn().unwrap();
    std::thread::sleep(Duration::from_millis(50));
    let dead = {
        let mut child = std::process::Command::new("true").spawn().unwrap();
        child.wait().unwrap();
        child.id()
    };
    let names = [
        (format!(".f_03.png.{dead}-0@{host}.part"), false),
        (format!(".f_04.png.{dead}-7.part"), false),
        (format!(".f_05.png.{}-1@{host}.part", live.id()), true),
        // Another host's, changed just now: its writer may be alive.
        (format!(".f_06.png.{dead}-2@elsewhere.part"), true),
        // Not one of this capture's frames.
        (format!(".notes.txt.{dead}-3@{host}.part"), true),
    ];
    for (name, _) in &names {
        std::fs::write(dir.path().join("seq").join(name), b"partial").unwrap();
    }
    let out = vkshade(dir.path(), &[&["render", &scene()][..], &SEQUENCE].concat());
    live.kill().unwrap();
    live.wait().unwrap();
    assert!(out.status.success(), "{}", stderr(&out));
    assert!(stderr(&out).contains("removed 2 temporary file(s) that runs which are gone left beside this capture's frames"), "{}", stderr(&out));
    for (name, kept) in &names {
        assert_eq!(dir.path().join("seq").join(name).exists(), *kept, "{name}");
    }
}

/// Starts a long capture, waits for its third frame, sends `signal`, and returns its exit status
/// and standard error.
fn interrupt(signal: &str, dir: &Path) -> (std::process::ExitStatus, String) {
    let mut child = common::command()
        .args(["render", &scene(), "--frames", "2000", "-o", "long/f_%04d.png", "--width", "160", "--height", "120", "--workers", "1"])
        .current_dir(dir)
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let start = Instant::now();
    while !dir.join("long/f_0002.png").exists() {
        assert!(start.elapsed() < Duration::from_secs(120), "no third frame");
        assert!(child.try_wait().unwrap().is_none(), "the capture ended early");
        std::thread::sleep(Duration::from_millis(5));
    }
    assert!(std::process::Command::new("kill").args([signal, &child.id().to_string()]).status().unwrap().success());
    let out = child.wait_with_output().unwrap();
    (out.status, stderr(&out))
}

#[test]
fn sigterm_and_sigint_end_a_capture_saying_where_it_stands() {
    use std::os::unix::process::ExitStatusExt;
    if common::renderer().is_none() {
        return;
    }
    for (signal, number, name) in [("-TERM", 15, "SIGTERM"), ("-INT", 2, "SIGINT")] {
        let dir = tempfile::tempdir().unwrap();
        let (status, stderr) = interrupt(signal, dir.path());
        assert_eq!(status.signal(), Some(number), "ends by the signal (shell status 128 + {number}): {status:?} {stderr}");
        let lines: Vec<&str> = stderr.lines().filter(|l| !l.contains("validation")).collect();
        assert_eq!(lines.len(), 1, "{stderr}");
        let written = std::fs::read_dir(dir.path().join("long")).unwrap().count();
        let partial = std::fs::read_dir(dir.path().join("long")).unwrap().filter(|e| e.as_ref().unwrap().file_name().to_string_lossy().ends_with(".part")).count();
        assert_eq!(partial, 0, "no temporary file is left");
        // The line names the last frame written and how many are missing.
        let prefix = format!("vkshade: stopped by {name}: the last frame written was ");
        assert!(lines[0].starts_with(&prefix), "{}", lines[0]);
        let missing: usize = lines[0].split("; ").nth(1).and_then(|r| r.split(' ').next()).and_then(|n| n.parse().ok()).expect(lines[0]);
        assert_eq!(missing, 2000 - written, "{}", lines[0]);
        let last = format!("the last frame written was {} (long/f_{:04}.png)", written - 1, written - 1);
        assert!(lines[0].contains(&last), "{last:?} in {}", lines[0]);
        assert!(lines[0].ends_with(" of the 2000 frames are missing (rerun with --skip-existing to render only those)"), "{}", lines[0]);
    }
}
