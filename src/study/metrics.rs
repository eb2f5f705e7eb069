//! Error of a frame against the exact image, in 8-bit steps (1/255).
//!
//! Two sets of pixels: **all** the pixels the exact image or the frame covers (silhouette error
//! included: a tessellated outline, MSAA's coverage), and the **interior**, pixels whose 5 x 5
//! neighbourhood of pixel centres lies on one smooth piece of one object in the exact image
//! (only shading error: interpolation, tessellation of the normals and positions). Per pixel,
//! the error is the largest of its three channel errors; RMSE runs over every channel value.

use crate::reference::ExactImage;
use crate::error::{Error, Result};
use crate::frame::Frame;
use crate::pixel::unorm8;

/// The half-width of the interior's neighbourhood: 2 makes it 5 x 5.
pub const INTERIOR_RADIUS: u32 = 2;

/// Error figures over one set of pixels, in 8-bit steps.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Errors {
    /// How many pixels.
    pub pixels: usize,
    /// Root mean square error over their channels.
    pub rmse: f64,
    /// The largest per-pixel error (its largest channel).
    pub max: f64,
    /// 99th percentile of the per-pixel error.
    pub p99: f64,
    /// Shares (0..1) of pixels whose error exceeds 2 and 8 steps.
    pub over2: f64,
    /// See `over2`.
    pub over8: f64,
}

impl Errors {
    /// 20 log10(255 / RMSE); infinite for an exact match.
    pub fn psnr_db(&self) -> f64 {
        crate::compare::psnr_db(self.rmse)
    }

    fn of(mut per_pixel: Vec<f64>, sum_squares: f64) -> Errors {
        let pixels = per_pixel.len();
        if pixels == 0 {
            return Errors::default();
        }
        per_pixel.sort_by(f64::total_cmp);
        let share = |limit: f64| per_pixel.iter().filter(|&&e| e > limit).count() as f64 / pixels as f64;
        // Nearest rank: the smallest error that at least 99 % of pixels do not exceed.
        let rank = ((0.99 * pixels as f64).ceil() as usize).clamp(1, pixels) - 1;
        Errors {
            pixels,
            rmse: (sum_squares / (3 * pixels) as f64).sqrt(),
            max: per_pixel[pixels - 1],
            p99: per_pixel[rank],
            over2: share(2.0),
            over8: share(8.0),
        }
    }
}

/// A frame's error over all covered pixels and over the interior.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Measured {
    /// Over every covered pixel.
    pub all: Errors,
    /// Over the interior: pixels whose 5 x 5 neighbourhood of pixel centres lies on one smooth
    /// piece of one object in the exact image ([`INTERIOR_RADIUS`]).
    pub interior: Errors,
}

/// The frame's error against the exact image. An 8-bit frame is compared as stored (encoded
/// where the scene asks for sRGB); a float frame in linear values. A non-finite channel counts
/// as the largest error there is (255 steps). Images of two sizes are refused
/// (`Error::Incomparable`).
pub fn measure(frame: &Frame, exact: &ExactImage) -> Result<Measured> {
    same_size(frame, exact)?;
    let (mut all, mut interior) = ((Vec::new(), 0.0), (Vec::new(), 0.0));
    for (i, got) in frame.values().enumerate() {
        let (x, y) = ((i % frame.width as usize) as u32, (i / frame.width as usize) as u32);
        let pixel = exact.pixel(x, y);
        if pixel.coverage == 0.0 && got[3] <= 0.0 {
            continue;
        }
        let (got, want) = (frame.steps_at(x, y), exact.steps_at(x, y, frame.is_float()));
        let (mut worst, mut squares) = (0.0f64, 0.0);
        for c in 0..3 {
            let e = (got[c] - want[c]).abs();
            let e = if e.is_finite() { e } else { 255.0 };
            worst = worst.max(e);
            squares += e * e;
        }
        all.0.push(worst);
        all.1 += squares;
        if exact.is_interior(x, y, INTERIOR_RADIUS) {
            interior.0.push(worst);
            interior.1 += squares;
        }
    }
    Ok(Measured { all: Errors::of(all.0, all.1), interior: Errors::of(interior.0, interior.1) })
}

fn same_size(frame: &Frame, exact: &ExactImage) -> Result<()> {
    if (frame.width, frame.height) != (exact.width, exact.height) {
        return Err(Error::Incomparable {
            message: format!("the frame is {}x{} and the exact image {}x{}", frame.width, frame.height, exact.width, exact.height),
        });
    }
    Ok(())
}

/// FLIP ([`crate::compare::flip_map`]) between the 8-bit frame and the exact image rounded to 8
/// bits, averaged over the pixels either covers. Images of two sizes are refused.
pub fn flip_mean(frame: &Frame, exact: &ExactImage) -> Result<f64> {
    same_size(frame, exact)?;
    let (w, h) = (frame.width, frame.height);
    let reference: Vec<u8> = (0..h)
        .flat_map(|y| (0..w).map(move |x| (x, y)))
        .flat_map(|(x, y)| exact.color.encode(exact.pixel(x, y).linear).to_array().map(unorm8))
        .collect();
    let map = crate::compare::flip_map(&reference, &frame.rgb(), (w, h));
    let (mut sum, mut n) = (0.0, 0usize);
    for ((value, pixel), exact) in map.iter().zip(frame.values()).zip(&exact.pixels) {
        if exact.coverage > 0.0 || pixel[3] > 0.0 {
            sum += *value as f64;
            n += 1;
        }
    }
    Ok(if n == 0 { 0.0 } else { sum / n as f64 })
}
