//! Golden images in tests/golden/: a pixel differs when any channel is off by more than 2/255,
//! and at most 0.1% of pixels may differ (silhouette pixels, where rasterisation rules of other
//! drivers may differ). On failure the render and a difference image are written beside the
//! golden as NAME-actual.png and NAME-difference.png. `VKSHADE_UPDATE_GOLDEN=1` writes new
//! goldens instead.

use std::path::{Path, PathBuf};

use vkshade::Frame;

use vkshade::compare::{Comparison, Tolerance};

fn golden_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests").join("golden")
}

/// Compares `frame` (as its PNG holds it) with tests/golden/NAME.png (see the module).
pub fn compare(name: &str, frame: &Frame) {
    let golden_path = golden_dir().join(format!("{name}.png"));
    if std::env::var_os("VKSHADE_UPDATE_GOLDEN").is_some() {
        frame.save(&golden_path).unwrap();
        return;
    }
    let golden = vkshade::compare::open(&golden_path).unwrap_or_else(|e| panic!("{e} (VKSHADE_UPDATE_GOLDEN=1 writes it)"));
    assert_eq!((golden.width(), golden.height()), (frame.width(), frame.height()), "golden size");
    // What the PNG holds: 8 bits, encoded; the golden's alpha is not compared.
    let stored = Frame::from_rgba8(frame.width(), frame.height(), frame.rgb().chunks_exact(3).flat_map(|p| [p[0], p[1], p[2], 255]).collect()).unwrap();
    let comparison = Comparison::of(&stored, &golden, Tolerance::GOLDEN).unwrap();
    if !comparison.matches() {
        let actual_path = golden_dir().join(format!("{name}-actual.png"));
        let difference_path = golden_dir().join(format!("{name}-difference.png"));
        frame.save(&actual_path).unwrap();
        comparison.difference_image().save(&difference_path).unwrap();
        panic!(
            "{name} against {}: {comparison}; see {} and {}",
            golden_path.display(),
            actual_path.display(),
            difference_path.display()
        );
    }
}
