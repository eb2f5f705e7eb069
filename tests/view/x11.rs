//! A real X server for the window's tests: Xvfb on a display of its own choosing, xdotool for
//! the mouse and keyboard (XTEST, as a person's would arrive), xwd for what the server shows
//! in the window (presenting, not only rendering), and `vkshade view` run on it.

use std::io::{BufRead, BufReader, Read};
use std::path::Path;
use std::process::{Child, Command, Stdio};
use std::sync::mpsc::{self, Receiver};
use std::time::{Duration, Instant};

use crate::common;

/// An Xvfb server, stopped when dropped.
pub struct Display {
    child: Child,
    pub name: String,
}

impl Drop for Display {
    fn drop(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

/// A new Xvfb (1280x1024, 24 bits, no autorepeat within 30 s). Where Xvfb or xdotool is not installed this says so and
/// returns None (the test skips), except under CI, where it fails.
pub fn display() -> Option<Display> {
    let missing: Vec<&str> = ["Xvfb", "xdotool", "xwd"].into_iter().filter(|t| Command::new("sh").arg("-c").arg(format!("command -v {t}")).output().map_or(true, |o| !o.status.success())).collect();
    if !missing.is_empty() {
        assert!(std::env::var_os("CI").is_none(), "{} missing: CI installs xvfb, xdotool and x11-apps", missing.join(", "));
        let _ = writeln_stderr(&format!("SKIPPED: {} not installed (apt-get install xvfb xauth xdotool x11-apps)", missing.join(", ")));
        return None;
    }
    let mut child = Command::new("Xvfb")
        // No autorepeat for 30 s: a key press whose release a loaded machine delays is one press.
        .args(["-displayfd", "1", "-screen", "0", "1280x1024x24", "-nolisten", "tcp", "-ardelay", "30000"])
        .stdout(Stdio::piped())
        .stderr(Stdio::null())
        .spawn()
        .expect("start Xvfb");
    let mut number = String::new();
    BufReader::new(child.stdout.take().unwrap()).read_line(&mut number).expect("Xvfb's display number");
    Some(Display { child, name: format!(":{}", number.trim()) })
}

fn writeln_stderr(text: &str) -> std::io::Result<()> {
    use std::io::Write as _;
    writeln!(std::io::stderr(), "{text}")
}

/// `vkshade view` on a display: its output lines as they come, its X11 window.
pub struct Viewer {
    child: Child,
    lines: Receiver<String>,
    pub seen: Vec<String>,
    pub window: String,
    display: String,
}

impl Viewer {
    /// `vkshade view ARGS` in `dir`, validation required, once its window is open and its scene
    /// prepared.
    pub fn start(display: &Display, dir: &Path, args: &[&str]) -> Viewer {
        let mut child = common::command()
            .arg("view")
            .args(args)
            .env("DISPLAY", &display.name)
            .current_dir(dir)
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .expect("start vkshade view");
        let (send, lines) = mpsc::channel();
        for stream in [Box::new(child.stdout.take().unwrap()) as Box<dyn Read + Send>, Box::new(child.stderr.take().unwrap())] {
            let send = send.clone();
            std::thread::spawn(move || {
                for line in BufReader::new(stream).lines().map_while(Result::ok) {
                    let _ = send.send(line);
                }
            });
        }
        let mut viewer = Viewer { child, lines, seen: Vec::new(), window: String::new(), display: display.name.clone() };
        let line = viewer.wait_for("vkshade view: window 0x");
        viewer.window = line.split_whitespace().nth(3).unwrap().trim_end_matches(',').to_string();
        viewer.xdotool(&["windowfocus", "--sync", &viewer.window.clone()]);
        viewer.wait_for("prepared in");
        viewer
    }

    /// The next line that contains `needle` (those before it kept in `seen`), within a minute.
    pub fn wait_for(&mut self, needle: &str) -> String {
        let deadline = Instant::now() + Duration::from_secs(60);
        loop {
            let left = deadline.saturating_duration_since(Instant::now());
            match self.lines.recv_timeout(left) {
                Ok(line) => {
                    self.seen.push(line.clone());
                    if line.contains(needle) {
                        return line;
                    }
                }
                Err(_) => panic!("no line with {needle:?} within a minute; seen: {:#?}", self.seen),
            }
        }
    }

    pub fn xdotool(&self, args: &[&str]) {
        let out = Command::new("xdotool").args(args).env("DISPLAY", &self.display).output().expect("run xdotool");
        assert!(out.status.success(), "xdotool {args:?}: {}", String::from_utf8_lossy(&out.stderr));
    }

    /// Presses and releases `key` (an X keysym name: `m`, `p`, `q`).
    pub fn key(&self, key: &str) {
        self.xdotool(&["key", key]);
    }

    /// A drag with `button` from the window's centre by (dx, dy) pixels, in steps.
    pub fn drag(&self, button: &str, dx: i32, dy: i32) {
        let w = self.window.clone();
        self.xdotool(&["mousemove", "--window", &w, "200", "150"]);
        self.xdotool(&["mousedown", button]);
        for _ in 0..10 {
            self.xdotool(&["mousemove_relative", "--", &(dx / 10).to_string(), &(dy / 10).to_string()]);
            std::thread::sleep(Duration::from_millis(30));
        }
        self.xdotool(&["mouseup", button]);
    }

    /// What the X server shows in the window now: width, height and RGB rows from the top.
    pub fn xwd(&self) -> (u32, u32, Vec<u8>) {
        let out = Command::new("xwd").args(["-id", &self.window, "-silent"]).env("DISPLAY", &self.display).output().expect("run xwd");
        assert!(out.status.success(), "xwd: {}", String::from_utf8_lossy(&out.stderr));
        parse_xwd(&out.stdout)
    }

    /// The process's resident memory, KiB; None once it has ended.
    pub fn resident_kib(&mut self) -> Option<u64> {
        if self.child.try_wait().ok().flatten().is_some() {
            return None;
        }
        let status = std::fs::read_to_string(format!("/proc/{}/status", self.child.id())).ok()?;
        let line = status.lines().find(|l| l.starts_with("VmRSS:"))?;
        line.split_whitespace().nth(1)?.parse().ok()
    }

    /// Waits for the process to end (within a minute); its exit status and every line it said.
    pub fn finish(mut self) -> (std::process::ExitStatus, String) {
        let deadline = Instant::now() + Duration::from_secs(60);
        let status = loop {
            if let Some(status) = self.child.try_wait().unwrap() {
                break status;
            }
            assert!(Instant::now() < deadline, "vkshade view did not end; seen: {:#?}", self.seen);
            std::thread::sleep(Duration::from_millis(50));
        };
        // The readers end with the pipes.
        while let Ok(line) = self.lines.recv_timeout(Duration::from_secs(5)) {
            self.seen.push(line);
        }
        let text = self.seen.join("\n");
        assert!(!text.contains("validation layer reported") && !text.contains("vulkan validation:"), "{text}");
        (status, text)
    }
}

impl Drop for Viewer {
    fn drop(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

/// An XWD image (xwd's output) as RGB: 24 or 32 bits a pixel, either byte order, any masks.
pub fn parse_xwd(data: &[u8]) -> (u32, u32, Vec<u8>) {
    let field = |i: usize| u32::from_be_bytes(data[i * 4..i * 4 + 4].try_into().unwrap());
    let (header, width, height, byte_order, bpp, stride, ncolors) = (field(0), field(4), field(5), field(7), field(11), field(12), field(19));
    let masks = [field(14), field(15), field(16)];
    assert!(bpp == 32 || bpp == 24, "xwd: {bpp} bits a pixel");
    let start = header as usize + ncolors as usize * 12;
    let bytes = (bpp / 8) as usize;
    let mut rgb = Vec::with_capacity((width * height * 3) as usize);
    for y in 0..height as usize {
        for x in 0..width as usize {
            let at = start + y * stride as usize + x * bytes;
            let mut raw = [0u8; 4];
            raw[..bytes].copy_from_slice(&data[at..at + bytes]);
            let value = if byte_order == 0 { u32::from_le_bytes(raw) } else { u32::from_be_bytes(raw) >> (32 - bpp) };
            for mask in masks {
                rgb.push(((value & mask) >> mask.trailing_zeros()) as u8);
            }
        }
    }
    (width, height, rgb)
}
