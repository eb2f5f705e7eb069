//! Golden images in tests/golden/: a pixel differs when any channel is off by more than 2/255,
//! and at most 0.1% of pixels may differ (silhouette pixels, where rasterisation rules of other
//! drivers may differ). On failure the render and a difference image are written beside the
//! golden as NAME-actual.png and NAME-difference.png. `VKSHADE_UPDATE_GOLDEN=1` writes new
//! goldens instead.

use std::path::{Path, PathBuf};

use vkshade::Frame;

const CHANNEL_TOLERANCE: u8 = 2;
const MAX_DIFFERING_FRACTION: f64 = 0.001;

fn golden_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests").join("golden")
}

/// Compares `frame` with tests/golden/NAME.png (see the module).
pub fn compare(name: &str, frame: &Frame) {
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
