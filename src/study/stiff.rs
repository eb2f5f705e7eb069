//! The stability suite: stiff and extreme scenes rendered in RGBA32F and in 8 bits, each compared
//! with the exact reference. A case passes when its float frame has no non-finite pixel, no
//! speckle and no black hole, and its 8-bit frame is off by at most 1 step (1/255) on average
//! with at most 32 pixels off by more than 8 steps. Each case is rendered again at every other
//! sample count the device offers, held to the same bounds against the exact image at those
//! samples as MSAA shades it, and with every other interpolation ([`variants`]), held to the
//! stability criteria only (Gouraud or flat shading is not the exact picture, but must never be
//! garbage).

use std::fmt::Write as _;

use crate::error::Result;
use crate::reference::{Exact, ExactImage, Reference};
use crate::frame::Frame;
use crate::render::Renderer;
use crate::scene::{Interpolation, PixelFormat, Scene};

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

/// What a row of the suite is held to.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Held {
    /// Every bound: stability and accuracy.
    Bounds,
    /// Ill-posed by nature: measured and shown, held to nothing but staying finite.
    IllPosed,
    /// A variant of a case with another interpolation: the stability criteria (no non-finite
    /// pixel, speckle or hole), not the accuracy bounds.
    Stability,
}

impl Outcome {
    /// What a variant of a case changed (`4 samples`, `gouraud`); None for the case itself.
    pub fn variant(&self) -> Option<&str> {
        self.name.split_once(" @ ").map(|(_, what)| what)
    }

    /// Whether the row keeps what it is held to.
    pub fn holds(&self, held: Held) -> bool {
        match held {
            Held::Bounds => self.passed(),
            Held::IllPosed => self.nonfinite == 0 && self.speckles == 0,
            Held::Stability => self.nonfinite == 0 && self.speckles == 0 && self.holes == 0,
        }
    }
}

/// Renders `scene` in both formats and measures it against the exact reference, as MSAA draws
/// it at the scene's samples ([`Exact::msaa_image`]; at one sample, the pixels' centres).
pub fn check(renderer: &mut Renderer, name: &str, scene: &Scene) -> Result<Outcome> {
    against_exact(renderer, &Exact::new(scene)?, name, scene)
}

/// `scene` rendered in both formats and measured against `reference`'s image at its samples,
/// as MSAA draws it.
fn against_exact(renderer: &mut Renderer, reference: &Exact, name: &str, scene: &Scene) -> Result<Outcome> {
    let exact = reference.msaa_image(renderer.sample_positions(scene.output.samples)?);
    check_against(renderer, name, scene, &exact, true)
}

/// `scene` rendered in float (and in 8 bits where `bytes`: else the 8-bit figures are the
/// float frame's) and measured against `exact`.
fn check_against(renderer: &mut Renderer, name: &str, scene: &Scene, exact: &dyn Expected, bytes: bool) -> Result<Outcome> {
    let with = |format| {
        let mut s = scene.clone();
        s.output.format = format;
        s
    };
    let float = renderer.render(&with(PixelFormat::Rgba32F))?;
    let (mean_f32, max_f32, over8_f32) = errors(&float, exact);
    let (mean, max, over8) = if bytes { errors(&renderer.render(&with(PixelFormat::Rgba8))?, exact) } else { (mean_f32, max_f32, over8_f32) };
    let (speckles, holes) = speckles_and_holes(&float, exact);
    let pixels = (0..scene.output.height)
        .flat_map(|y| (0..scene.output.width).map(move |x| (x, y)))
        .filter(|&(x, y)| covered(&float, exact, x, y))
        .count();
    Ok(Outcome { name: name.to_string(), pixels, nonfinite: float.non_finite(), speckles, holes, mean, max, over8, mean_f32, max_f32 })
}

/// The variants of `scene` the suite also renders: at each of `sample_counts` other than its
/// own, and with each interpolation other than its own. Each is named by what changed.
pub fn variants(scene: &Scene, sample_counts: &[u32]) -> Vec<(String, Scene)> {
    let mut out = Vec::new();
    for &samples in sample_counts.iter().filter(|&&n| n != scene.output.samples) {
        let mut s = scene.clone();
        s.output.samples = samples;
        out.push((format!("{samples} samples"), s));
    }
    for (interpolation, name) in INTERPOLATIONS {
        if interpolation != scene.shading.interpolation {
            let mut s = scene.clone();
            s.shading.interpolation = interpolation;
            out.push((name.to_string(), s));
        }
    }
    out
}

const INTERPOLATIONS: [(Interpolation, &str); 3] = [(Interpolation::Phong, "phong"), (Interpolation::Gouraud, "gouraud"), (Interpolation::Flat, "flat")];

/// Every case, and each of its [`variants`] at the sample counts `renderer` offers: a row per
/// rendering, with what it is held to. A variant at another sample count is measured against
/// the exact image at its own sample positions as MSAA shades it ([`Exact::msaa_image`]), and
/// held to what the case is; one with another interpolation against the f64 twin of the same
/// triangles so interpolated (flat shading of a sliver shows the colour of its far corner: that
/// is flat shading, not an error, and the twin shows it too), at one sample per pixel, and held
/// to the stability criteria. `progress` is
/// told each row's name before it renders. A variant the device cannot draw (flat shading
/// without `geometryShader`) is left out.
pub fn run(renderer: &mut Renderer, cases: &[Case], progress: &mut dyn FnMut(&str)) -> Result<Vec<(Outcome, Held)>> {
    let sample_counts = renderer.sample_counts();
    let threads = std::thread::available_parallelism().map_or(1, |n| n.get());
    let mut rows = Vec::new();
    for case in cases {
        progress(&case.name);
        let reference = Exact::new(&case.scene)?;
        let held = if case.ill_posed { Held::IllPosed } else { Held::Bounds };
        rows.push((against_exact(renderer, &reference, &case.name, &case.scene)?, held));
        let mut float = case.scene.clone();
        (float.output.format, float.output.samples) = (PixelFormat::Rgba32F, 1);
        let mut twin = None;
        for (what, scene) in variants(&case.scene, &sample_counts) {
            let name = format!("{} @ {what}", case.name);
            progress(&name);
            let outcome = if scene.output.samples != case.scene.output.samples {
                against_exact(renderer, &reference, &name, &scene).map(|o| (o, held))
            } else {
                if twin.is_none() {
                    twin = Some(Reference::new(&float)?);
                }
                let triangles = twin.as_mut().expect("made above");
                triangles.set_interpolation(scene.shading.interpolation);
                check_against(renderer, &name, &scene, &Twin(triangles.image(threads)), false).map(|o| (o, Held::Stability))
            };
            match outcome {
                Err(crate::Error::Unsupported { .. }) => continue,
                outcome => rows.push(outcome?),
            }
        }
    }
    Ok(rows)
}

/// What a frame is measured against: per pixel, the value it should store, in steps, and how
/// much of the pixel a surface covers.
trait Expected {
    fn value(&self, float: bool, x: u32, y: u32) -> [f64; 3];
    fn coverage(&self, x: u32, y: u32) -> f64;
}

impl Expected for ExactImage {
    fn value(&self, float: bool, x: u32, y: u32) -> [f64; 3] {
        self.steps_at(x, y, float).to_array()
    }

    fn coverage(&self, x: u32, y: u32) -> f64 {
        self.pixel(x, y).coverage
    }
}

/// The f64 twin's float image: the same triangles, interpolated as the frame's, at the pixel
/// centres. Only float frames are measured against it.
struct Twin(Frame);

impl Expected for Twin {
    fn value(&self, _: bool, x: u32, y: u32) -> [f64; 3] {
        self.0.steps_at(x, y)
    }

    fn coverage(&self, x: u32, y: u32) -> f64 {
        self.0.value_at(x, y)[3] as f64
    }
}

fn covered(frame: &Frame, exact: &dyn Expected, x: u32, y: u32) -> bool {
    exact.coverage(x, y) > 0.0 || frame.value_at(x, y)[3] > 0.0 || !frame.value_at(x, y)[3].is_finite()
}

fn want(frame: &Frame, exact: &dyn Expected, x: u32, y: u32) -> [f64; 3] {
    exact.value(frame.is_float(), x, y)
}

/// Mean and largest per-pixel error (largest channel; non-finite counts as 255) and the count of
/// pixels over 8 steps, over the covered pixels.
fn errors(frame: &Frame, exact: &dyn Expected) -> (f64, f64, usize) {
    let (mut sum, mut max, mut over8, mut n) = (0.0, 0.0f64, 0, 0);
    for y in 0..frame.height {
        for x in 0..frame.width {
            if !covered(frame, exact, x, y) {
                continue;
            }
            let (got, want) = (frame.steps_at(x, y), want(frame, exact, x, y));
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

fn speckles_and_holes(frame: &Frame, exact: &dyn Expected) -> (usize, usize) {
    let (w, h) = (frame.width as i64, frame.height as i64);
    let (mut speckles, mut holes) = (0, 0);
    for y in 0..h {
        for x in 0..w {
            let (px, py) = (x as u32, y as u32);
            let (got, wanted) = (frame.steps_at(px, py), want(frame, exact, px, py));
            let full = frame.value_at(px, py)[3] >= 1.0 && exact.coverage(px, py) >= 1.0;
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
                let d = largest_difference(frame.steps_at(nx, ny), got);
                d > SPECKLE || !d.is_finite()
            });
            speckles += (smooth && isolated) as usize;
        }
    }
    (speckles, holes)
}

/// The suite's table, one line per row, with PASS or FAIL (`ill-posed`: measured only; an
/// interpolation's variant `stable` or `UNSTABLE`, its error columns the float frame's).
pub fn table(outcomes: &[(Outcome, Held)]) -> String {
    let mut out = String::new();
    let _ = writeln!(
        out,
        "{:<40} {:>7} {:>9} {:>8} {:>5} {:>8} {:>8} {:>6} {:>9} {:>9}  result",
        "case", "pixels", "nonfinite", "speckles", "holes", "mean", "max", ">8", "mean f32", "max f32"
    );
    for (o, held) in outcomes {
        let result = match (held, o.holds(*held)) {
            (Held::IllPosed, true) => "ill-posed (measured)",
            (Held::IllPosed, false) => "ill-posed: NOT FINITE",
            (Held::Stability, true) => "stable",
            (Held::Stability, false) => "UNSTABLE",
            (Held::Bounds, true) => "PASS",
            (Held::Bounds, false) => "FAIL",
        };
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
