//! The default error budget: a scene file without `error_budget` has 0.5 steps, which chooses
//! what the file leaves open (an object's segments, the interpolation) and keeps what it names;
//! `error_budget = "off"` and `--error-budget off` draw exactly what the file says, and a switch
//! always wins.

use crate::common;

use std::path::Path;

use vkshade::render::accuracy::{Choice, Views};
use vkshade::scene::{Given, Interpolation, DEFAULT_ERROR_BUDGET};

const OPEN: &str = "format = 1\n[output]\nwidth = 160\nheight = 120\n[camera]\neye = [0.0, 0.4, 3.2]\ntarget = [0.0, 0.0, 0.0]\n\
    [[lights]]\ntype = \"point\"\nposition = [2.0, 2.0, 3.0]\n[[objects]]\nmesh = \"sphere\"\nmaterial = \"brass\"\n";

fn plan(dir: &Path, args: &[&str]) -> String {
    let out = common::vkshade(dir, &[&["plan"], args].concat());
    assert!(out.status.success(), "{args:?}: {}", common::stderr(&out));
    String::from_utf8_lossy(&out.stdout).into_owned()
}

#[test]
fn a_file_without_a_budget_has_the_default_which_chooses_what_it_leaves_open() {
    let open = vkshade::scene::from_str(OPEN, "open.toml").unwrap();
    assert_eq!((open.output.error_budget, open.output.budget()), (None, Some(DEFAULT_ERROR_BUDGET)));
    assert!(open.output.is_default_budget());
    assert_eq!((open.objects[0].segments_given, open.shading.interpolation_given), (Given::Open, Given::Open));
    let choice = Choice::new(&open, Views::Camera, Some(1)).expect("the prediction does not fail").expect("something is open");
    assert!(choice.objects[0].predicted && choice.objects[0].within, "{choice}");
    // What the file names stays: its segments, and its interpolation (no mixed rate then).
    let named = vkshade::scene::from_str(&OPEN.replace("material = \"brass\"", "material = \"brass\"\nsegments = 24"), "s.toml").unwrap();
    assert_eq!(Choice::new(&named, Views::Camera, Some(1)).expect("the prediction does not fail").unwrap().objects[0].segments, 24);
    let flat = vkshade::scene::from_str(&OPEN.replace("[[lights]]", "[shading]\ninterpolation = \"flat\"\n[[lights]]"), "f.toml").unwrap();
    let chosen = Choice::new(&flat, Views::Camera, Some(1)).expect("the prediction does not fail").unwrap();
    assert_eq!(chosen.objects[0].interpolation, Interpolation::Flat, "{chosen}");
    assert!(chosen.objects[0].mixed_rate().is_none());
    // Nothing open: no choice at all, the scene as it says.
    let both = OPEN.replace("material = \"brass\"", "material = \"brass\"\nsegments = 24").replace("[[lights]]", "[shading]\ninterpolation = \"gouraud\"\n[[lights]]");
    assert!(Choice::new(&vkshade::scene::from_str(&both, "b.toml").unwrap(), Views::Camera, Some(1)).expect("the prediction does not fail").is_none());
    // Off, and a named budget, which chooses what the file names too (but a switch).
    let off = vkshade::scene::from_str(&OPEN.replace("height = 120\n", "height = 120\nerror_budget = \"off\"\n"), "o.toml").unwrap();
    assert_eq!(off.output.budget(), None);
    assert!(Choice::new(&off, Views::Camera, Some(1)).expect("the prediction does not fail").is_none());
    let mut named_budget = named.clone();
    named_budget.output.error_budget = Some(2.0);
    assert_ne!(Choice::new(&named_budget, Views::Camera, Some(1)).expect("the prediction does not fail").unwrap().objects[0].segments, 24, "a named budget chooses the segments");
    let mut switch = vkshade::scene::Choices::default();
    switch.segments = Some(24);
    let switched = switch.apply(&named_budget).unwrap();
    assert_eq!(Choice::new(&switched, Views::Camera, Some(1)).expect("the prediction does not fail").unwrap().objects[0].segments, 24, "a switch always wins");
    // A word that is not "off" is refused where it stands.
    let wrong = vkshade::scene::from_str(&OPEN.replace("height = 120\n", "height = 120\nerror_budget = \"of\"\n"), "w.toml").unwrap_err().to_string();
    assert!(wrong.contains("w.toml:5:16") && wrong.contains("\"off\""), "{wrong}");
}

#[test]
fn the_command_line_says_the_default_and_off_draws_what_the_file_says() {
    if common::renderer().is_none() {
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("open.toml"), OPEN).unwrap();
    let default = plan(dir.path(), &["open.toml"]);
    assert!(default.contains("the default: it chooses what the scene leaves open") && default.contains("chosen     in "), "{default}");
    let off = plan(dir.path(), &["open.toml", "--error-budget", "off"]);
    assert!(!off.contains("error budget"), "{off}");
    assert!(off.contains("(3968 triangles)"), "64 segments, as the format says without a budget: {off}");
    let flat = plan(dir.path(), &["open.toml", "--interpolation", "flat"]);
    assert!(flat.contains("1 flat, "), "the switch's interpolation: {flat}");
    // A sequence's plan is chosen once for all its cameras.
    let sequence = plan(dir.path(), &["open.toml", "--frames", "12", "--orbit", "90"]);
    assert!(sequence.contains("for 12 cameras and 12 frames"), "{sequence}");
    // The frame drawn off is the frame of the file's own values.
    let frames: Vec<Vec<u8>> = [&["--error-budget", "off"][..], &["--error-budget", "off", "--segments", "64"][..]]
        .iter()
        .enumerate()
        .map(|(k, args)| {
            let name = format!("f{k}.png");
            let out = common::vkshade(dir.path(), &[&["render", "open.toml", "-o", &name][..], args].concat());
            assert!(out.status.success(), "{}", common::stderr(&out));
            std::fs::read(dir.path().join(name)).unwrap()
        })
        .collect();
    assert_eq!(frames[0], frames[1]);
    // The bench says the choice's time.
    let out = common::vkshade(dir.path(), &["bench", "open.toml", "--frames", "1", "--warmup", "0", "--json"]);
    let json = String::from_utf8_lossy(&out.stdout);
    assert!(json.contains("\"choose_ms\": ") && !json.contains("\"choose_ms\": null"), "{json}");
}

/// Every example scene: under the default budget each object keeps what its file names, and a
/// scene that leaves nothing open is planned exactly as with the budget off.
#[test]
fn the_example_scenes_keep_what_they_name_under_the_default() {
    let Some(renderer) = common::renderer() else { return };
    let mut scenes: Vec<_> = std::fs::read_dir(common::scene_path("")).unwrap().map(|e| e.unwrap().path()).filter(|p| p.extension().is_some_and(|e| e == "toml")).collect();
    scenes.sort();
    for path in &scenes {
        let scene = vkshade::scene::from_path(path).unwrap();
        let mut off = scene.clone();
        off.output.default_budget = false;
        let choice = renderer.choose(&scene, Views::Camera, Some(1)).expect("the prediction does not fail");
        let Some(choice) = choice else {
            assert_eq!(renderer.plan_chosen(&scene, None).unwrap(), renderer.plan(&off).unwrap(), "{}", path.display());
            continue;
        };
        for (object, chosen) in scene.objects.iter().zip(&choice.objects) {
            if object.segments_given == Given::Scene && chosen.predicted {
                assert_eq!(chosen.segments, object.segments, "{}: its segments", path.display());
            }
            if object.interpolation.is_some() || scene.shading.interpolation_given == Given::Scene {
                assert_eq!(chosen.interpolation, object.interpolation(&scene.shading), "{}: its interpolation", path.display());
                assert!(chosen.mixed_rate().is_none(), "{}: mixed rate where an interpolation is named", path.display());
            }
        }
    }
}
