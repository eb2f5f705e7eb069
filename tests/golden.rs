//! The example scenes in scenes/ and the comparison sheets against golden images in
//! tests/golden/.
//!
//! Each render is first checked against the f64 reference at interior pixels (so a golden can
//! only ever hold a picture the oracle agrees with), then compared with its golden: a pixel
//! differs when any channel is off by more than 2/255, and at most 0.1% of pixels may differ
//! (silhouette pixels, where rasterisation rules of other drivers may differ). On failure the
//! render and a difference image are written beside the golden as NAME-actual.png and
//! NAME-difference.png. `VKSHADE_UPDATE_GOLDEN=1` writes new goldens instead.

mod common;

use std::path::{Path, PathBuf};

use vkshade::Frame;

const CHANNEL_TOLERANCE: u8 = 2;
const MAX_DIFFERING_FRACTION: f64 = 0.001;

fn golden_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests").join("golden")
}

fn check(name: &str) {
    let scene = common::load_scene(&format!("{name}.toml"));
    let Some(renderer) = common::renderer() else { return };
    let frame = common::render_clean(renderer, &scene);
    let agreement = common::check_against_twin(&scene, &frame, 5);
    eprintln!("{name}: against the f64 twin {agreement:?}");
    compare_with_golden(name, &frame);
}

/// The comparison sheets: every cell against the twin, then the whole sheet against its golden.
fn check_sheet(name: &str) {
    let Some(mut renderer) = common::renderer() else { return };
    let log = renderer.validation_log();
    let sheet = vkshade::sheet::by_name(name).unwrap();
    let frames = sheet.render_cells(&mut renderer).expect("render");
    drop(renderer);
    common::assert_validation_clean(&log);
    for (cell, frame) in sheet.cells.iter().zip(&frames) {
        common::check_against_twin(&cell.scene, frame, 4);
    }
    compare_with_golden(&format!("sheet-{name}"), &sheet.compose(&frames));
}

fn compare_with_golden(name: &str, frame: &Frame) {
    let golden_path = golden_dir().join(format!("{name}.png"));
    if std::env::var_os("VKSHADE_UPDATE_GOLDEN").is_some() {
        frame.save_png(&golden_path).unwrap();
        return;
    }
    let golden = image::open(&golden_path)
        .unwrap_or_else(|e| panic!("{}: {e} (VKSHADE_UPDATE_GOLDEN=1 writes it)", golden_path.display()))
        .to_rgb8();
    assert_eq!((golden.width(), golden.height()), (frame.width, frame.height), "golden size");
    let actual = frame.rgb();
    let mut difference = vec![0u8; actual.len()];
    let mut differing = 0;
    for (i, (a, g)) in actual.chunks_exact(3).zip(golden.as_raw().chunks_exact(3)).enumerate() {
        let d: Vec<u8> = a.iter().zip(g).map(|(a, g)| a.abs_diff(*g)).collect();
        if d.iter().any(|&d| d > CHANNEL_TOLERANCE) {
            differing += 1;
        }
        for c in 0..3 {
            difference[3 * i + c] = d[c].saturating_mul(16);
        }
    }
    let fraction = differing as f64 / (frame.width * frame.height) as f64;
    if fraction > MAX_DIFFERING_FRACTION {
        let actual_path = golden_dir().join(format!("{name}-actual.png"));
        let difference_path = golden_dir().join(format!("{name}-difference.png"));
        frame.save_png(&actual_path).unwrap();
        Frame::from_rgba8(frame.width, frame.height, difference.chunks_exact(3).flat_map(|p| [p[0], p[1], p[2], 255]).collect())
            .save_png(&difference_path)
            .unwrap();
        panic!(
            "{name}: {differing} pixels ({:.3}%) differ from {} by more than {CHANNEL_TOLERANCE}/255 (allowed {}%); \
             see {} and {}",
            fraction * 100.0,
            golden_path.display(),
            MAX_DIFFERING_FRACTION * 100.0,
            actual_path.display(),
            difference_path.display()
        );
    }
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
