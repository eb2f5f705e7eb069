//! The specialised pipelines (light count and kinds as constants, ambient folded, lights culled
//! per object, no depth attachment where nothing can hide anything) against the uniform-driven
//! uber pipeline and the f64 twin, on every example scene; and culled lights changing no pixel
//! by more than the bound they were culled within.

use crate::common;

use std::path::Path;

use vkshade::scene::{PixelFormat, Scene};
use vkshade::{Frame, Renderer};

fn example_scenes() -> Vec<(String, Scene)> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes");
    let mut out: Vec<(String, Scene)> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "toml"))
        .map(|p| (p.file_stem().unwrap().to_string_lossy().into_owned(), vkshade::scene::from_path(&p).unwrap()))
        .collect();
    out.sort_by(|a, b| a.0.cmp(&b.0));
    out
}

fn float(scene: &Scene) -> Scene {
    let mut s = scene.clone();
    s.output.format = PixelFormat::Rgba32F;
    s
}

/// The largest channel difference between two float frames, in 8-bit steps, at the pixels
/// `keep` admits.
fn largest_difference_where(a: &Frame, b: &Frame, keep: impl Fn(u32, u32) -> bool) -> (f64, (u32, u32)) {
    let mut worst = (0.0, (0, 0));
    for y in 0..a.height() {
        for x in (0..a.width()).filter(|&x| keep(x, y)) {
            let (p, q) = (a.value(x, y).unwrap(), b.value(x, y).unwrap());
            for c in 0..3 {
                let d = (p[c] as f64 - q[c] as f64).abs() * 255.0;
                if d > worst.0 {
                    worst = (d, (x, y));
                }
            }
        }
    }
    worst
}

fn largest_difference(a: &Frame, b: &Frame) -> (f64, (u32, u32)) {
    largest_difference_where(a, b, |_, _| true)
}

fn render(renderer: &mut Renderer, scene: &Scene) -> Frame {
    renderer.render(scene).unwrap_or_else(|e| panic!("{e}"))
}

#[test]
fn specialised_and_uber_pipelines_agree_with_each_other_and_the_twin_on_every_example_scene() {
    let (Some(mut specialised), Some(mut uber)) = (common::renderer(), common::uber_renderer()) else { return };
    let logs = [specialised.validation_log(), uber.validation_log()];
    for (name, scene) in example_scenes() {
        let frame = render(&mut uber, &scene);
        let agreement = common::check_against_twin(&scene, &frame, 5);
        let (s, u) = (render(&mut specialised, &float(&scene)), render(&mut uber, &float(&scene)));
        // Where the image is continuous (a hard spot edge or a toon band may fall on either
        // side of a pixel centre when the angle is computed another way), on a grid of 3.
        let reference = vkshade::reference::Reference::new(&scene).unwrap();
        let keep = |x: u32, y: u32| x % 3 == 1 && y % 3 == 1 && reference.is_interior(x, y) && reference.is_continuous(x, y, 2.0 / 255.0);
        let (difference, at) = largest_difference_where(&s, &u, keep);
        // Culled lights may add up to the threshold; the rest is f32 rounding (ambient folded in
        // f64 instead of summed per light, the slide's pow where the exponent allows it).
        let bound = scene.shading.light_cull_threshold + 0.05;
        eprintln!("{name}: uber against the twin {agreement:?}; specialised against uber {difference:.4}/255");
        assert!(difference <= bound, "{name}: specialised and uber differ by {difference:.3}/255 at {at:?} (bound {bound})");
    }
    drop((specialised, uber));
    logs.iter().for_each(common::assert_validation_clean);
}

#[test]
fn culled_lights_change_no_pixel_beyond_the_bound() {
    let Some(mut renderer) = common::renderer() else { return };
    let log = renderer.validation_log();
    let scene = vkshade::scene::from_path(&Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes/culling.toml")).unwrap();
    let plan = renderer.plan(&scene).unwrap();
    let culled: Vec<Vec<usize>> = plan.objects.iter().map(|o| o.culled.iter().map(|c| c.light).collect()).collect();
    // The sphere loses the spot whose cone misses it, the faint far light and the ambient-only
    // one; the plane the light below it, the far one and the ambient-only one. The dim light
    // above the sphere (light 5) adds more than 0.5/255 to both, and stays.
    assert_eq!(culled, vec![vec![1, 3, 5], vec![2, 3, 5]], "{plan}");
    for threshold in [0.5, 2.0, 8.0] {
        let mut culling = float(&scene);
        culling.shading.light_cull_threshold = threshold;
        let mut none = float(&scene);
        none.shading.light_cull_threshold = 0.0; // only lights that add nothing
        let (a, b) = (render(&mut renderer, &culling), render(&mut renderer, &none));
        let (difference, at) = largest_difference(&a, &b);
        assert!(difference <= threshold + 0.01, "threshold {threshold}: a pixel changed by {difference:.3}/255 at {at:?}");
        let bounds: Vec<f64> = renderer.plan(&culling).unwrap().objects.iter().map(|o| o.culled.iter().map(|c| c.bound).sum()).collect();
        assert!(bounds.iter().all(|&b| b <= threshold), "{bounds:?}");
    }
    drop(renderer);
    common::assert_validation_clean(&log);
}

#[test]
fn a_depth_attachment_only_where_something_can_hide_something() {
    let Some(renderer) = common::renderer() else { return };
    let with = |objects: &str, extra: &str| {
        common::scene(&format!(
            "format = 1\n[camera]\neye = [0.0, 0.0, 4.0]\ntarget = [0.0, 0.0, 0.0]\n{extra}\n[[lights]]\ntype = \"point\"\nposition = [1.0, 2.0, 3.0]\n{objects}"
        ))
    };
    let object = |mesh: &str| format!("[[objects]]\nmesh = \"{mesh}\"\nmaterial = \"gold\"\n");
    for (objects, extra, depth) in [
        (object("sphere"), "", false),
        (object("cube"), "", false),
        (object("plane"), "", false),
        (object("torus"), "", true),
        (object("sphere"), "[shading]\ntwo_sided = true", true),
        (object("sphere") + &object("cube"), "", true),
    ] {
        assert_eq!(renderer.plan(&with(&objects, extra)).unwrap().depth, depth, "{objects}{extra}");
    }
}
