//! `vkshade watch`: an edit to the scene file shows in the next frame, written whole; a broken
//! edit prints its `file:line:col` and leaves the last good frame; an edit saved by renaming a
//! new file into place (as editors do) is seen too.

use crate::common;

use std::io::{BufRead, BufReader};
use std::process::{Child, Stdio};
use std::sync::mpsc::{self, Receiver};
use std::time::Duration;

/// The watcher's lines, standard output and standard error together, as they come.
struct Watch {
    child: Child,
    lines: Receiver<String>,
    seen: Vec<String>,
}

impl Watch {
    /// The next line that contains `needle` (earlier ones are kept in `seen`), within a minute.
    fn wait_for(&mut self, needle: &str) -> String {
        loop {
            match self.lines.recv_timeout(Duration::from_secs(60)) {
                Ok(line) if line.contains(needle) => return line,
                Ok(line) => self.seen.push(line),
                Err(_) => panic!("no line with {needle:?} within a minute; seen: {:#?}", self.seen),
            }
        }
    }
}

impl Drop for Watch {
    fn drop(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

impl Watch {
    /// `vkshade watch ARGS` in `dir`, its output lines collected.
    fn start(dir: &std::path::Path, args: &[&str]) -> Watch {
        let mut child = common::command()
            .arg("watch")
            .args(args)
            .current_dir(dir)
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .unwrap();
        let (send, lines) = mpsc::channel();
        for stream in [Box::new(child.stdout.take().unwrap()) as Box<dyn std::io::Read + Send>, Box::new(child.stderr.take().unwrap())] {
            let send = send.clone();
            std::thread::spawn(move || {
                for line in BufReader::new(stream).lines().map_while(Result::ok) {
                    let _ = send.send(line);
                }
            });
        }
        Watch { child, lines, seen: Vec::new() }
    }
}

#[test]
fn an_edit_shows_in_the_next_frame_and_a_broken_one_keeps_the_last() {
    if common::renderer().is_none() {
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    let scene = dir.path().join("s.toml");
    let original = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/scenes/spot_inner_outer.toml")).unwrap();
    std::fs::write(&scene, &original).unwrap();
    let mut watch = Watch::start(dir.path(), &["s.toml", "-o", "out.png"]);
    let read = || image::open(dir.path().join("out.png")).unwrap().to_rgba8().into_raw();

    watch.wait_for("s.toml -> out.png: 640x360");
    let first = read();
    // An edit in place: the light turns green.
    std::fs::write(&scene, original.replace("diffuse = [1.0, 0.9, 0.7]", "diffuse = [0.2, 0.9, 0.2]")).unwrap();
    watch.wait_for("s.toml -> out.png: 640x360");
    let green = read();
    assert_ne!(first, green, "the edit did not show");
    // A broken edit: its place in the file, and the frame stays.
    std::fs::write(&scene, original.replace("inner_angle = 10.0", "inner_angle = 40.0")).unwrap();
    let error = watch.wait_for("must not exceed");
    assert!(error.contains("s.toml:20:15: inner_angle (40) must not exceed outer_angle (25)"), "{error}");
    assert!(error.contains("keeps the last good frame"), "{error}");
    assert_eq!(read(), green, "a broken edit changed the frame");
    // Saved by renaming a new file into place: seen, and drawn.
    let renamed = dir.path().join("s.toml.new");
    std::fs::write(&renamed, &original).unwrap();
    std::fs::rename(&renamed, &scene).unwrap();
    watch.wait_for("s.toml -> out.png: 640x360");
    assert_eq!(read(), first, "the original scene again, the original frame again");
    let seen = watch.seen.join("\n");
    assert!(!seen.contains("validation"), "{seen}");
}

/// `watch --shaders DIR`: an edit to DIR's lighting.glsl shows in the next frame with no
/// rebuild, and a broken one prints the file and line of the GLSL error and keeps the frame.
#[test]
fn a_glsl_edit_shows_in_the_next_frame_and_a_broken_one_keeps_the_last() {
    if common::renderer().is_none() {
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    std::fs::create_dir(dir.path().join("glsl")).unwrap();
    let lighting = dir.path().join("glsl/lighting.glsl");
    let original = vkshade::vk::shaders::LIGHTING_GLSL;
    std::fs::write(&lighting, original).unwrap();
    let scene = concat!(env!("CARGO_MANIFEST_DIR"), "/scenes/terms.toml");
    let mut watch = Watch::start(dir.path(), &[scene, "-o", "out.png", "--shaders", "glsl"]);
    let read = || image::open(dir.path().join("out.png")).unwrap().to_rgba8();
    watch.wait_for("-> out.png: 480x360");
    let first = read();
    // The sphere's centre is lit, and not pure green.
    let centre = first.get_pixel(240, 150).0;
    assert_ne!(&centre[..3], &[0, 255, 0]);

    // Every point lit pure green: the edit is compiled and drawn.
    let green = original.replace("vec3 illuminate(vec3 p, vec3 n, vec3 v) {\n", "vec3 illuminate(vec3 p, vec3 n, vec3 v) {\n    return vec3(0.0, 1.0, 0.0);\n");
    assert_ne!(green, original);
    std::fs::write(&lighting, &green).unwrap();
    watch.wait_for("-> out.png: 480x360");
    let edited = read();
    assert_eq!(&edited.get_pixel(240, 150).0[..3], &[0, 255, 0], "the GLSL edit did not show");

    // A broken edit: the file and line of the error, and the frame stays.
    let line = original.lines().position(|l| l.starts_with("vec3 illuminate(")).unwrap() + 2;
    let broken = green.replace("    return vec3(0.0, 1.0, 0.0);\n", "    return vec3(0.0, 1.0, 0.0) +;\n");
    std::fs::write(&lighting, &broken).unwrap();
    let error = watch.wait_for("error");
    let at = format!("lighting.glsl:{line}: error");
    let rest = watch.wait_for(&at);
    assert!(watch.seen.iter().chain([&error, &rest]).any(|l| l.contains("keeps the last good frame")), "{:#?}", watch.seen);
    assert_eq!(read(), edited, "a broken GLSL edit changed the frame");

    // Mended: drawn again as the built-in shaders draw it.
    std::fs::write(&lighting, original).unwrap();
    watch.wait_for("-> out.png: 480x360");
    assert_eq!(read(), first, "the original GLSL again, the original frame again");
}
