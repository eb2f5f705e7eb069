//! The example scenes in scenes/ and the comparison sheets against golden images in
//! tests/golden/.
//!
//! Each render is first checked against the f64 reference at interior pixels (so a golden can
//! only ever hold a picture the oracle agrees with), then compared with its golden
//! (`common::golden`: 2/255 a channel, at most 0.1% of pixels differing).

use crate::common;

use std::path::Path;

fn check(name: &str) {
    let scene = common::load_scene(&format!("{name}.toml"));
    let Some(renderer) = common::renderer() else { return };
    let frame = common::render_clean(renderer, &scene);
    let agreement = common::check_against_twin(&scene, &frame, 5);
    eprintln!("{name}: against the f64 twin {agreement:?}");
    common::golden::compare(name, &frame);
}

/// The comparison sheets: every cell against the twin, then the whole sheet against its golden.
fn check_sheet(name: &str) {
    let Some(mut renderer) = common::renderer() else { return };
    let log = renderer.validation_log();
    let sheet = vkshade::sheet::by_name(name).unwrap();
    let frames = sheet.render_cells(&mut renderer).expect("render");
    drop(renderer);
    common::assert_validation_clean(&log);
    // The slide's code as written has no twin (the robustness sheet's top row).
    for (cell, frame) in sheet.cells.iter().zip(&frames).filter(|(cell, _)| !cell.scene.shading.literal) {
        common::check_against_twin(&cell.scene, frame, 4);
    }
    common::golden::compare(&format!("sheet-{name}"), &sheet.compose(&frames).unwrap());
}

macro_rules! golden {
    ($($name:ident),* $(,)?) => {
        $( #[test] fn $name() { check(stringify!($name)); } )*
        const SCENES: &[&str] = &[$(stringify!($name)),*];
    };
}

golden!(
    ambient,
    diffuse,
    specular_sweep,
    attenuation,
    directional,
    spot_exponent,
    spot_inner_outer,
    multiple_lights,
    materials,
    flat,
    gouraud,
    blinn_phong,
    toon,
    gooch,
    unlit,
    culling,
    duck_spot,
    bunny_materials,
    milk_truck_gooch,
    terms,
);

macro_rules! sheets {
    ($($test:ident => $name:literal),* $(,)?) => {
        $( #[test] fn $test() { check_sheet($name); } )*
        const SHEETS: &[&str] = &[$($name),*];
    };
}

sheets!(
    sheet_lighting => "lighting",
    sheet_interpolation => "interpolation",
    sheet_shininess => "shininess",
    sheet_blinn_phong => "blinn-phong",
    sheet_toon => "toon",
    sheet_gooch => "gooch",
    sheet_materials => "materials",
    sheet_terms => "terms",
    sheet_robustness => "robustness",
);

#[test]
fn every_sheet_has_a_golden_test() {
    assert_eq!(SHEETS, vkshade::sheet::NAMES);
}

#[test]
fn every_example_scene_has_a_golden_test() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes");
    for entry in std::fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().is_none_or(|e| e != "toml") {
            continue; // scenes/study/ is the study's set (tests/study.rs)
        }
        let stem = path.file_stem().unwrap().to_string_lossy().into_owned();
        assert!(SCENES.contains(&stem.as_str()), "scenes/{stem}.toml has no golden test");
    }
}
