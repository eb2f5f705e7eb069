//! The stability suite: stiff and extreme scenes rendered in RGBA32F and in 8 bits, each compared
//! with the exact reference. A case passes when its float frame has no non-finite pixel, no
//! speckle and no black hole, and its 8-bit frame is off by at most 1 step (1/255) on average
//! with at most 32 pixels off by more than 8 steps.

use std::fmt::Write as _;

use crate::error::Result;
use crate::reference::{Exact, ExactImage};
use crate::frame::Frame;
use crate::render::Renderer;
use crate::scene::{PixelFormat, Scene};

/// The bounds a case must keep: the largest mean error, in 8-bit steps.
pub const MEAN_LIMIT: f64 = 1.0;
/// The most pixels a case may have off by more than 8 steps.
pub const OVER8_LIMIT: usize = 32;
/// A speckle: a pixel off from all 8 neighbours by more than this many steps where the exact
/// image is smooth (its 3 x 3 neighbourhood within `SMOOTH` steps of its centre).
pub const SPECKLE: f64 = 64.0;
/// See `SPECKLE`.
pub const SMOOTH: f64 = 32.0;
/// A black hole: a pixel below 1 step in every channel, fully covered in the frame and in the
/// exact image, where the exact colour reaches at least this many steps.
pub const HOLE: f64 = 8.0;

/// What one stiff scene measured.
#[derive(Clone, Debug, PartialEq)]
pub struct Outcome {
    /// The case's file stem.
    pub name: String,
    /// Pixels either image covers.
    pub pixels: usize,
    /// Non-finite pixels of the float frame.
    pub nonfinite: usize,
    /// Speckles (see [`SPECKLE`]).
    pub speckles: usize,
    /// Black holes (see [`HOLE`]).
    pub holes: usize,
    /// The 8-bit frame: mean and largest per-pixel error (the largest channel), in steps, and
    /// the count of pixels off by more than 8 steps.
    pub mean: f64,
    /// See `mean`.
    pub max: f64,
    /// See `mean`.
    pub over8: usize,
    /// The float frame's mean and largest error, in steps.
    pub mean_f32: f64,
    /// See `mean_f32`.
    pub max_f32: f64,
}

impl Outcome {
    /// Whether every bound holds.
    pub fn passed(&self) -> bool {
        self.nonfinite == 0 && self.speckles == 0 && self.holes == 0 && self.mean <= MEAN_LIMIT && self.over8 <= OVER8_LIMIT
    }
}

/// Renders `scene` in both formats and measures it against the exact reference.
pub fn check(renderer: &mut Renderer, name: &str, scene: &Scene) -> Result<Outcome> {
    let with = |format| {
        let mut s = scene.clone();
        s.output.format = format;
        s
    };
    let float = renderer.render(&with(PixelFormat::Rgba32F))?;
    let bytes = renderer.render(&with(PixelFormat::Rgba8))?;
    let exact = Exact::new(scene)?.image(renderer.sample_positions(scene.output.samples)?);
    let (mean_f32, max_f32, _) = errors(&float, &exact);
    let (mean, max, over8) = errors(&bytes, &exact);
    let (speckles, holes) = speckles_and_holes(&float, &exact);
    let pixels = (0..scene.output.height)
        .flat_map(|y| (0..scene.output.width).map(move |x| (x, y)))
        .filter(|&(x, y)| covered(&float, &exact, x, y))
        .count();
    Ok(Outcome { name: name.to_string(), pixels, nonfinite: float.non_finite(), speckles, holes, mean, max, over8, mean_f32, max_f32 })
}

fn covered(frame: &Frame, exact: &ExactImage, x: u32, y: u32) -> bool {
    exact.pixel(x, y).coverage > 0.0 || frame.value_at(x, y)[3] > 0.0 || !frame.value_at(x, y)[3].is_finite()
}

/// The frame's value at (x, y) in steps, as the exact image's is compared with it.
fn steps(frame: &Frame, x: u32, y: u32) -> [f64; 3] {
    let v = frame.value_at(x, y);
    [0, 1, 2].map(|c| v[c] as f64 * 255.0)
}

fn want(frame: &Frame, exact: &ExactImage, x: u32, y: u32) -> [f64; 3] {
    let linear = exact.pixel(x, y).linear;
    let w = if frame.is_float() { linear } else { exact.color.encode(linear) };
    (w * 255.0).to_array()
}

/// Mean and largest per-pixel error (largest channel; non-finite counts as 255) and the count of
/// pixels over 8 steps, over the covered pixels.
fn errors(frame: &Frame, exact: &ExactImage) -> (f64, f64, usize) {
    let (mut sum, mut max, mut over8, mut n) = (0.0, 0.0f64, 0, 0);
    for y in 0..frame.height {
        for x in 0..frame.width {
            if !covered(frame, exact, x, y) {
                continue;
            }
            let (got, want) = (steps(frame, x, y), want(frame, exact, x, y));
            let e = (0..3).map(|c| (got[c] - want[c]).abs()).map(|e| if e.is_finite() { e } else { 255.0 }).fold(0.0, f64::max);
            sum += e;
            max = max.max(e);
            over8 += (e > 8.0) as usize;
            n += 1;
        }
    }
    (if n == 0 { 0.0 } else { sum / n as f64 }, max, over8)
}

fn largest_difference(a: [f64; 3], b: [f64; 3]) -> f64 {
    (0..3).map(|c| (a[c] - b[c]).abs()).fold(0.0, f64::max)
}

fn speckles_and_holes(frame: &Frame, exact: &ExactImage) -> (usize, usize) {
    let (w, h) = (frame.width as i64, frame.height as i64);
    let (mut speckles, mut holes) = (0, 0);
    for y in 0..h {
        for x in 0..w {
            let (px, py) = (x as u32, y as u32);
            let (got, wanted) = (steps(frame, px, py), want(frame, exact, px, py));
            let full = frame.value_at(px, py)[3] >= 1.0 && exact.pixel(px, py).coverage >= 1.0;
            if full && got.iter().all(|&c| c < 1.0) && wanted.iter().any(|&c| c >= HOLE) {
                holes += 1;
            }
            if x == 0 || y == 0 || x == w - 1 || y == h - 1 {
                continue;
            }
            let neighbours = || {
                (-1..=1i64)
                    .flat_map(|dy| (-1..=1i64).map(move |dx| (dx, dy)))
                    .filter(|&d| d != (0, 0))
                    .map(|(dx, dy)| ((x + dx) as u32, (y + dy) as u32))
            };
            let smooth = neighbours().all(|(nx, ny)| largest_difference(want(frame, exact, nx, ny), wanted) <= SMOOTH);
            let isolated = neighbours().all(|(nx, ny)| {
                let d = largest_difference(steps(frame, nx, ny), got);
                d > SPECKLE || !d.is_finite()
            });
            speckles += (smooth && isolated) as usize;
        }
    }
    (speckles, holes)
}

/// The suite's table, one line per case, with PASS or FAIL (or `ill-posed`, measured only).
pub fn table(outcomes: &[(Outcome, bool)]) -> String {
    let mut out = String::new();
    let _ = writeln!(
        out,
        "{:<40} {:>7} {:>9} {:>8} {:>5} {:>8} {:>8} {:>6} {:>9} {:>9}  result",
        "case", "pixels", "nonfinite", "speckles", "holes", "mean", "max", ">8", "mean f32", "max f32"
    );
    for (o, ill_posed) in outcomes {
        let result = if *ill_posed { "ill-posed (measured)" } else if o.passed() { "PASS" } else { "FAIL" };
        let _ = writeln!(
            out,
            "{:<40} {:>7} {:>9} {:>8} {:>5} {:>8.3} {:>8.2} {:>6} {:>9.4} {:>9.3}  {result}",
            o.name, o.pixels, o.nonfinite, o.speckles, o.holes, o.mean, o.max, o.over8, o.mean_f32, o.max_f32
        );
    }
    out
}

/// A stiff scene file, and whether it is ill-posed by nature (measured and shown, not held to
/// the bounds).
pub struct Case {
    /// The file's stem.
    pub name: String,
    /// The scene.
    pub scene: Scene,
    /// Ill-posed by nature (shown, not held to the bounds).
    pub ill_posed: bool,
}

/// Every `*.toml` in `dir`, and in its `ill-posed/` folder the ill-posed ones, by name.
pub fn load_cases(dir: &std::path::Path) -> Result<Vec<Case>> {
    let mut cases = Vec::new();
    for (folder, ill_posed) in [(dir.to_path_buf(), false), (dir.join("ill-posed"), true)] {
        if ill_posed && !folder.is_dir() {
            continue;
        }
        for s in super::StudyScene::load_dir(&folder)? {
            cases.push(Case { name: s.name, scene: s.scene, ill_posed });
        }
    }
    Ok(cases)
}
