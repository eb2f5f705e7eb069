//! The stability suite: every scene in tests/stiff/ (stiff and extreme inputs of every kind the
//! lighting meets) rendered in RGBA32F and in 8 bits and compared with the exact reference: no
//! non-finite pixel, no speckle, no black hole, a mean error of at most 1/255 and at most 32
//! pixels off by more than 8/255. The ill-posed ones (tests/stiff/ill-posed/) are measured and
//! printed, and must stay finite. Every case again at each other sample count the device offers
//! and with Gouraud and flat interpolation: no non-finite pixel, speckle or hole.

use crate::common;

use std::path::Path;

use vkshade::scene::LightKind;
use vkshade::study::stiff;

fn stiff_dir() -> std::path::PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests").join("stiff")
}

#[test]
fn every_stiff_scene_keeps_the_bounds() {
    let cases = stiff::load_cases(&stiff_dir()).unwrap_or_else(|e| panic!("{e}"));
    let held = cases.iter().filter(|c| !c.ill_posed).count();
    assert!(held >= 40, "only {held} stiff scenes");
    let Some(mut renderer) = common::renderer() else { return };
    let log = renderer.validation_log();
    let outcomes = stiff::run(&mut renderer, &cases, &mut |_| {}).unwrap_or_else(|e| panic!("{e}"));
    let offered = renderer.sample_counts().len();
    drop(renderer);
    common::assert_validation_clean(&log);
    let table = stiff::table(&outcomes);
    eprintln!("{table}");
    let failed: Vec<&str> = outcomes.iter().filter(|(o, held)| !o.holds(*held)).map(|(o, _)| o.name.as_str()).collect();
    assert!(failed.is_empty(), "stiff rows failed: {failed:?}\n{table}");
    // Every case at every sample count the device offers and with all three interpolations.
    let variants = outcomes.iter().filter(|(_, held)| *held == stiff::Held::Stability).count();
    assert_eq!(variants, cases.len() * (offered - 1 + 2), "{table}");
    // The suite looks at what it claims to: every row shows something besides the background.
    for (o, _) in &outcomes {
        assert!(o.pixels > 0, "{}: nothing covered", o.name);
    }
}

/// A light direction of any length is normalised in f64 before upload: the frame equals the one
/// with the unit direction (the twin normalises too, so this checks the GPU on its own).
#[test]
fn the_length_of_a_light_direction_does_not_matter() {
    let Some(mut renderer) = common::renderer() else { return };
    let log = renderer.validation_log();
    let names = ["directional_length_1e-30", "directional_length_1e-16", "directional_length_1e20", "directional_length_1e30", "spot_direction_1e-16", "spot_direction_1e20"];
    for name in names {
        let scene = vkshade::scene::from_path(&stiff_dir().join(format!("{name}.toml"))).unwrap();
        let mut unit = scene.clone();
        for light in &mut unit.lights {
            match &mut light.kind {
                LightKind::Directional { direction } | LightKind::Spot { direction, .. } => *direction = direction.normalize(),
                _ => {}
            }
        }
        let (a, b) = (renderer.render(&scene).unwrap(), renderer.render(&unit).unwrap());
        let worst = a.rgb().iter().zip(b.rgb()).map(|(x, y)| x.abs_diff(y)).max().unwrap();
        assert!(worst <= 1, "{name}: differs from the unit direction by {worst}/255");
    }
    drop(renderer);
    common::assert_validation_clean(&log);
}
