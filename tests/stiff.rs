//! The stability suite: every scene in tests/stiff/ (stiff and extreme inputs of every kind the
//! lighting meets) rendered in RGBA32F and in 8 bits and compared with the exact reference: no
//! non-finite pixel, no speckle, no black hole, a mean error of at most 1/255 and at most 32
//! pixels off by more than 8/255. The ill-posed ones (tests/stiff/ill-posed/) are measured and
//! printed, and must stay finite. Every case again at each other sample count the device offers,
//! held to the same bounds against the exact image at those samples, and with Gouraud and flat
//! interpolation: no non-finite pixel, speckle or hole.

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
    let samples = outcomes.iter().filter(|(o, _)| o.variant().is_some_and(|v| v.ends_with("samples"))).count();
    let interpolations = outcomes.iter().filter(|(_, held)| *held == stiff::Held::Stability).count();
    assert_eq!((samples, interpolations), (cases.len() * (offered - 1), cases.len() * 2), "{table}");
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

/// With MSAA a pixel inside an object shows what it shows at one sample, within 1 step: a
/// triangle that covers some of its samples is shaded at the pixel's centre where the centre
/// lies in their hull or the triangle goes on to it as the surface does (glsl/msaa.glsl), and at
/// those samples' mean only at an outline or a grazing view. Shaded at the mean wherever the
/// centre is outside the hull, interior pixels of these scenes were off by 3 to 7 steps.
#[test]
fn msaa_agrees_with_one_sample_inside_objects() {
    let Some(mut renderer) = common::renderer() else { return };
    let log = renderer.validation_log();
    let study = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes").join("study");
    for &samples in renderer.sample_counts().iter().filter(|&&n| n > 1) {
        for name in ["ellipsoid_seven_lights", "torus", "shininess_200"] {
            let scene = vkshade::scene::from_path(&study.join(format!("{name}.toml"))).unwrap();
            let exact = vkshade::reference::Exact::new(&scene).unwrap().image(renderer.sample_positions(1).unwrap());
            let one = renderer.render(&scene).unwrap();
            let mut msaa = scene.clone();
            msaa.output.samples = samples;
            let many = renderer.render(&msaa).unwrap();
            let mut interior = 0;
            for y in 0..one.height() {
                for x in 0..one.width() {
                    if !exact.is_interior(x, y, 2) {
                        continue;
                    }
                    interior += 1;
                    let (a, b) = (one.pixel(x, y).unwrap(), many.pixel(x, y).unwrap());
                    let d = (0..3).map(|c| a[c].abs_diff(b[c])).max().unwrap();
                    assert!(d <= 1, "{name} at {samples} samples: ({x}, {y}) is {b:?}, at one sample {a:?}: {d} steps apart");
                }
            }
            assert!(interior > 10_000, "{name}: only {interior} interior pixels");
        }
    }
    drop(renderer);
    common::assert_validation_clean(&log);
}
