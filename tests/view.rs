//! `vkshade view` on a real X server (Xvfb), with the validation layer on (synchronisation
//! validation included): the window shows what `vkshade render` writes, both as its own
//! screenshot and as the X server shows it; it lives through resizes and being unmapped; a drag
//! and a key do what docs/viewer.md says, and what it saves renders what it showed; a broken
//! edit of the scene or of the GLSL is shown in the window and the last good frame stays.

#[path = "view/x11.rs"]
mod x11;

use std::path::Path;

use crate::common;
use x11::{display, Viewer};

/// RGB rows from the top, from a PNG file.
fn png_rgb(path: &Path) -> (u32, u32, Vec<u8>) {
    let image = image::open(path).unwrap_or_else(|e| panic!("{}: {e}", path.display())).to_rgb8();
    (image.width(), image.height(), image.into_raw())
}

/// The largest difference of any channel of any pixel, in 8-bit steps, and where.
fn largest_difference(a: &(u32, u32, Vec<u8>), b: &(u32, u32, Vec<u8>)) -> (u8, (u32, u32)) {
    assert_eq!((a.0, a.1), (b.0, b.1), "sizes differ");
    let mut worst = (0u8, (0, 0));
    for (i, (x, y)) in a.2.iter().zip(&b.2).enumerate() {
        let d = x.abs_diff(*y);
        if d > worst.0 {
            let pixel = (i / 3) as u32;
            worst = (d, (pixel % a.0, pixel / a.0));
        }
    }
    worst
}

/// `vkshade render SCENE -o OUT` in `dir` (validation off: rendering is checked with it on
/// elsewhere; here it is the reference).
fn render(dir: &Path, scene: &Path, out: &str) -> (u32, u32, Vec<u8>) {
    render_with(dir, scene, out, &[])
}

fn render_with(dir: &Path, scene: &Path, out: &str, options: &[&str]) -> (u32, u32, Vec<u8>) {
    let run = common::command().args(["render", scene.to_str().unwrap(), "-o", out, "--validation", "off"]).args(options).current_dir(dir).output().unwrap();
    assert!(run.status.success(), "{}", common::stderr(&run));
    png_rgb(&dir.join(out))
}

#[test]
fn the_scripted_screenshot_of_every_example_scene_is_what_render_writes() {
    let Some(display) = display() else { return };
    let dir = tempfile::tempdir().unwrap();
    let mut scenes: Vec<_> = std::fs::read_dir(common::scene_path("")).unwrap().map(|e| e.unwrap().path()).filter(|p| p.extension().is_some_and(|e| e == "toml")).collect();
    scenes.sort();
    assert!(scenes.len() >= 20, "{scenes:?}");
    // No example scene asks for MSAA or sRGB: one that asks for both (the multisampled image
    // resolved into an sRGB swapchain image).
    let text = std::fs::read_to_string(common::scene_path("multiple_lights.toml")).unwrap();
    let msaa = dir.path().join("msaa_srgb.toml");
    std::fs::write(&msaa, text.replace("[output]", "[output]\nsamples = 4\ncolor = \"srgb\"")).unwrap();
    scenes.push(msaa);
    for scene in &scenes {
        let name = scene.file_stem().unwrap().to_str().unwrap();
        let shot = format!("{name}-view.png");
        // As the scene says: under an error budget the window chooses for its orbit, render for
        // its one frame (a_drag_keeps_the_orbits_choice holds the window to its budget).
        let viewer = Viewer::start(&display, dir.path(), &[scene.to_str().unwrap(), "--exit-after", "3", "--screenshot", &shot, "--hide-panel", "--error-budget", "off"]);
        let (status, text) = viewer.finish();
        assert!(status.success() && text.contains(&format!("wrote {shot}")), "{name}: {text}");
        let rendered = render_with(dir.path(), scene, &format!("{name}-render.png"), &["--error-budget", "off"]);
        let (worst, at) = largest_difference(&png_rgb(&dir.path().join(&shot)), &rendered);
        assert!(worst <= 2, "{name}: the window's frame differs from render's by {worst} steps at {at:?}");
    }
}

#[test]
fn the_x_server_shows_in_the_window_what_render_writes() {
    let Some(display) = display() else { return };
    let dir = tempfile::tempdir().unwrap();
    let scene = common::scene_path("multiple_lights.toml");
    let viewer = Viewer::start(&display, dir.path(), &[scene.to_str().unwrap(), "--hide-panel"]);
    std::thread::sleep(std::time::Duration::from_millis(1500));
    let shown = viewer.xwd();
    viewer.key("q");
    let (status, _) = viewer.finish();
    assert!(status.success());
    let (worst, at) = largest_difference(&shown, &render(dir.path(), &scene, "render.png"));
    assert!(worst <= 2, "the window shows {worst} steps off render's frame at {at:?}");
}

#[test]
fn resizes_unmapping_and_hundreds_of_frames_leave_no_validation_message_and_memory_flat() {
    let Some(display) = display() else { return };
    let dir = tempfile::tempdir().unwrap();
    let mut viewer = Viewer::start(&display, dir.path(), &["--size", "400x300", "--exit-after", "300"]);
    let window = viewer.window.clone();
    for (w, h) in [("640", "360"), ("300", "500"), ("800", "600")] {
        viewer.xdotool(&["windowsize", "--sync", &window, w, h]);
        std::thread::sleep(std::time::Duration::from_millis(400));
    }
    // Minimised, a window is unmapped (without a window manager, unmapping is all there is).
    viewer.xdotool(&["windowunmap", "--sync", &window]);
    std::thread::sleep(std::time::Duration::from_millis(600));
    viewer.xdotool(&["windowmap", "--sync", &window]);
    viewer.xdotool(&["windowfocus", "--sync", &window]);
    std::thread::sleep(std::time::Duration::from_millis(300));
    // Then the frames to the 300th, the process's memory read as they go.
    let mut resident = Vec::new();
    while let Some(kib) = viewer.resident_kib() {
        resident.push(kib);
        std::thread::sleep(std::time::Duration::from_millis(100));
    }
    let (status, text) = viewer.finish();
    assert!(status.success() && text.contains("300 frames presented"), "{text}");
    assert!(resident.len() >= 5, "the frames after the resizes went by too fast to measure: {resident:?}");
    // The last reads may be of the process tearing down: the middle ones are compared.
    let settled = &resident[1..resident.len() - 1];
    let (first, last) = (settled[0], *settled.last().unwrap());
    assert!(last < first + (8 << 10), "resident memory grew from {first} to {last} KiB over the frames: {resident:?}");
}

#[test]
fn a_drag_turns_the_camera_a_key_changes_the_model_and_the_saved_scene_renders_the_window() {
    let Some(display) = display() else { return };
    let dir = tempfile::tempdir().unwrap();
    let scene = common::scene_path("multiple_lights.toml");
    let mut viewer = Viewer::start(&display, dir.path(), &[scene.to_str().unwrap(), "--hide-panel", "--size", "400x300"]);
    viewer.drag("1", 120, 40);
    viewer.key("m");
    viewer.wait_for("showing blinn-phong, phong");
    viewer.key("p");
    let saved = viewer.wait_for("wrote multiple_lights-view-1.toml and multiple_lights-view-1.png");
    assert!(saved.contains("`vkshade render multiple_lights-view-1.toml -o multiple_lights-view-1.png`"), "{saved}");
    std::thread::sleep(std::time::Duration::from_millis(300));
    let shown = viewer.xwd();
    viewer.key("q");
    let (status, _) = viewer.finish();
    assert!(status.success());

    let text = std::fs::read_to_string(dir.path().join("multiple_lights-view-1.toml")).unwrap();
    let saved = vkshade::scene::from_str(&text, "saved.toml").unwrap();
    let original = common::load_scene("multiple_lights.toml");
    assert_eq!(saved.shading.model, vkshade::scene::Model::BlinnPhong, "M: the next model after phong");
    assert!((saved.camera.eye - original.camera.eye).length() > 0.1, "the drag moved the eye: {:?}", saved.camera.eye);
    assert!(((saved.camera.eye - saved.camera.target).length() - (original.camera.eye - original.camera.target).length()).abs() < 1e-9, "an orbit keeps the distance");
    assert!(saved.camera.eye.x < original.camera.eye.x, "a drag to the right turns the eye to the left");
    let rendered = render(dir.path(), Path::new("multiple_lights-view-1.toml"), "again.png");
    let image = png_rgb(&dir.path().join("multiple_lights-view-1.png"));
    assert_eq!(largest_difference(&image, &rendered).0, 0, "P's PNG is what the saved scene renders");
    let (worst, at) = largest_difference(&shown, &rendered);
    assert!(worst <= 2, "the window showed {worst} steps off the saved scene's render at {at:?}");
}

/// The largest difference of any channel of a pixel, in 8-bit steps, and where, at the pixels
/// both images show an object more than 2 pixels inside its outline (none of the 5 x 5 about
/// it is `background`).
fn largest_interior_difference(a: &(u32, u32, Vec<u8>), b: &(u32, u32, Vec<u8>), background: [u8; 3]) -> (u8, (u32, u32)) {
    assert_eq!((a.0, a.1), (b.0, b.1), "sizes differ");
    let (w, h) = (a.0 as i64, a.1 as i64);
    let pixel = |image: &(u32, u32, Vec<u8>), x: i64, y: i64| {
        let i = 3 * (y * w + x) as usize;
        [image.2[i], image.2[i + 1], image.2[i + 2]]
    };
    let inside = |x: i64, y: i64| (-2..=2).all(|dy| (-2..=2).all(|dx| {
        let (px, py) = (x + dx, y + dy);
        px >= 0 && py >= 0 && px < w && py < h && pixel(a, px, py) != background && pixel(b, px, py) != background
    }));
    let mut worst = (0u8, (0, 0));
    for y in 0..h {
        for x in 0..w {
            if !inside(x, y) {
                continue;
            }
            let d = pixel(a, x, y).iter().zip(pixel(b, x, y)).map(|(p, q)| p.abs_diff(q)).max().unwrap_or(0);
            if d > worst.0 {
                worst = (d, (x as u32, y as u32));
            }
        }
    }
    worst
}

/// Under an error budget the window chooses for every eye of the orbit about the target: a
/// drag keeps its choice (nothing is prepared again, no frame waits), and what it shows is
/// within the budget of what `vkshade render` writes of the saved scene (each within it of the
/// exact image, inside the objects).
#[test]
fn a_drag_keeps_the_orbits_choice_under_an_error_budget() {
    let Some(display) = display() else { return };
    let dir = tempfile::tempdir().unwrap();
    let text = std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes/study/point_sphere.toml")).unwrap();
    std::fs::write(dir.path().join("budget.toml"), text.replace("[output]\n", "[output]\nerror_budget = 2.0\n").replace("background = [0.05, 0.05, 0.08]", "background = [0.0, 0.0, 0.0]")).unwrap();
    let mut viewer = Viewer::start(&display, dir.path(), &["budget.toml", "--hide-panel", "--size", "400x300"]);
    if !viewer.seen.iter().any(|line| line.contains("prepared in")) {
        viewer.wait_for("prepared in");
    }
    for _ in 0..3 {
        viewer.drag("1", 120, 40);
    }
    viewer.key("p");
    viewer.wait_for("wrote budget-view-1.toml and budget-view-1.png");
    std::thread::sleep(std::time::Duration::from_millis(300));
    let shown = viewer.xwd();
    viewer.key("q");
    let (status, output) = viewer.finish();
    assert!(status.success(), "{output}");
    // Prepared once, at the start: the drags moved the eye on the orbit the choice holds for.
    assert_eq!(output.matches("prepared in").count(), 1, "{output}");
    let longest: f64 = output.split("the longest ").nth(1).and_then(|t| t.split(" ms").next()).and_then(|t| t.parse().ok()).unwrap_or_else(|| panic!("{output}"));
    assert!(longest <= 100.0, "a frame took {longest} ms: {output}");

    let saved = vkshade::scene::from_path(&dir.path().join("budget-view-1.toml")).unwrap();
    assert!(saved.camera.eye.x < -0.1, "the drag moved the eye: {:?}", saved.camera.eye);
    let rendered = render(dir.path(), Path::new("budget-view-1.toml"), "again.png");
    let (worst, at) = largest_interior_difference(&shown, &rendered, [0, 0, 0]);
    assert!(worst <= 5, "the window showed {worst} steps off the saved scene's render at {at:?}, inside the sphere");
}

/// Pixels of the error banner's dark red in an RGB image.
fn banner_pixels(image: &(u32, u32, Vec<u8>)) -> usize {
    image.2.chunks_exact(3).filter(|p| (80..=100).contains(&p[0]) && p[1] < 8 && p[2] < 8).count()
}

#[test]
fn broken_edits_of_the_scene_and_of_the_glsl_are_shown_and_the_last_frame_stays() {
    let Some(display) = display() else { return };
    let dir = tempfile::tempdir().unwrap();
    let scene = dir.path().join("s.toml");
    let good = std::fs::read_to_string(common::scene_path("multiple_lights.toml")).unwrap();
    std::fs::write(&scene, &good).unwrap();
    let shaders = dir.path().join("glsl");
    std::fs::create_dir(&shaders).unwrap();
    let lighting = std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("glsl/lighting.glsl")).unwrap();
    std::fs::write(shaders.join("lighting.glsl"), &lighting).unwrap();
    let mut viewer = Viewer::start(&display, dir.path(), &["s.toml", "--shaders", "glsl", "--hide-panel", "--size", "400x300"]);
    std::thread::sleep(std::time::Duration::from_millis(500));
    assert_eq!(banner_pixels(&viewer.xwd()), 0);

    // A broken scene: its file:line:col, in the window too; the frame is the last good one.
    std::fs::write(&scene, good.replace("model = \"phong\"", "model = \"phong")).unwrap();
    let error = viewer.wait_for("error: s.toml:");
    assert!(error.contains("s.toml:16:15:") && error.contains("keeps the last good frame"), "{error}");
    std::thread::sleep(std::time::Duration::from_millis(500));
    assert!(banner_pixels(&viewer.xwd()) > 1000, "the message is shown in the window");
    viewer.key("p");
    viewer.wait_for("wrote s-view-1.toml and s-view-1.png");
    let kept = png_rgb(&dir.path().join("s-view-1.png"));
    let last_good = render_with(dir.path(), &common::scene_path("multiple_lights.toml"), "good.png", &["--width", "400", "--height", "300"]);
    assert_eq!(largest_difference(&kept, &last_good).0, 0, "the frame kept is the last good scene's");

    // The next good save is drawn.
    std::fs::write(&scene, good.replace("model = \"phong\"", "model = \"toon\"")).unwrap();
    viewer.wait_for("showing toon");
    // Broken GLSL: its file:line; the toon frame stays.
    std::fs::write(shaders.join("lighting.glsl"), format!("{lighting}\nthis is not GLSL\n")).unwrap();
    viewer.wait_for("GLSL does not compile");
    let line = viewer.wait_for("lighting.glsl:");
    assert!(line.contains("glsl/lighting.glsl:") && line.contains("error"), "{line}");
    std::thread::sleep(std::time::Duration::from_millis(500));
    assert!(banner_pixels(&viewer.xwd()) > 1000, "the GLSL message is shown in the window");
    viewer.key("p");
    viewer.wait_for("wrote s-view-2.toml and s-view-2.png");
    let toon = render(dir.path(), Path::new("s-view-2.toml"), "toon.png");
    assert_eq!(largest_difference(&png_rgb(&dir.path().join("s-view-2.png")), &toon).0, 0);
    std::fs::write(shaders.join("lighting.glsl"), &lighting).unwrap();
    viewer.wait_for("the shaders read again: prepared in");
    std::thread::sleep(std::time::Duration::from_millis(500));
    assert_eq!(banner_pixels(&viewer.xwd()), 0, "the message goes with the mended file");
    viewer.key("q");
    let (status, _) = viewer.finish();
    assert!(status.success());
}

#[test]
fn docs_viewer_md_lists_the_window_s_keys_as_they_are() {
    let doc = std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("docs/viewer.md")).unwrap();
    let table = doc.split("| key | what it does |").nth(1).expect("the keys' table").split("\n\n").next().unwrap();
    let rows: Vec<(String, String)> = table
        .lines()
        .filter_map(|l| l.strip_prefix("| `"))
        .map(|l| {
            let (key, rest) = l.split_once("` | ").unwrap();
            (key.to_string(), rest.trim_end_matches(" |").to_string())
        })
        .collect();
    let keys: Vec<(String, String)> = vkshade::view::keys().map(|(k, what)| (k.to_string(), what.to_string())).collect();
    assert_eq!(rows, keys);
}

#[test]
fn a_switch_the_scene_format_refuses_is_said_and_nothing_is_saved_of_it() {
    let Some(display) = display() else { return };
    let dir = tempfile::tempdir().unwrap();
    let scene = common::scene_path("terms.toml");
    let mut viewer = Viewer::start(&display, dir.path(), &[scene.to_str().unwrap(), "--hide-panel", "--size", "320x240"]);
    // full, emission, global-ambient, ambient, diffuse, specular, then attenuation: a factor of
    // one light, and the scene has two.
    for term in ["emission", "global-ambient", "ambient", "diffuse", "specular"] {
        viewer.key("t");
        viewer.wait_for(&format!("term {term},"));
    }
    viewer.key("t");
    let error = viewer.wait_for("error:");
    assert!(error.contains("attenuation") && error.contains("one light"), "{error}");
    viewer.key("s");
    let refused = viewer.wait_for("nothing saved");
    assert!(refused.contains("does not read back"), "{refused}");
    // L draws one light: the factor is that light's, and the scene saves.
    viewer.key("l");
    viewer.wait_for("term attenuation, light 1");
    viewer.key("s");
    viewer.wait_for("wrote terms-view-1.toml");
    viewer.key("q");
    let (status, _) = viewer.finish();
    assert!(status.success());
    let saved = vkshade::scene::from_path(&dir.path().join("terms-view-1.toml")).unwrap();
    assert_eq!((saved.output.term, saved.lights.len()), (vkshade::scene::Term::Attenuation, 1));
    assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 1, "only the one good save");
}
