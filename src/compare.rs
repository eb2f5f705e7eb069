//! Two images compared the way the golden tests compare a render with its golden image: per
//! pixel, the largest channel difference in 8-bit steps; a pixel differs when that exceeds the
//! tolerance's steps, and the images match while at most its share of pixels differ. Besides:
//! the mean, largest and RMS difference, PSNR, and (feature `study`) the mean FLIP (nv-flip) of
//! the 8-bit images.
//!
//! Values are compared as stored: an 8-bit image's bytes, a float image's values times 255.

use std::fmt;
use std::path::Path;

use crate::error::{Error, Result};
use crate::frame::Frame;

/// When two images count as the same.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Tolerance {
    /// A pixel differs when a channel is off by more than this many 8-bit steps.
    pub steps: f64,
    /// The images match while at most this share (0..1) of pixels differ.
    pub differing: f64,
}

impl Tolerance {
    /// The golden tests': 2 steps, at most 0.1 % of pixels (silhouettes, where other
    /// rasterisers may decide a pixel the other way).
    pub const GOLDEN: Tolerance = Tolerance { steps: 2.0, differing: 0.001 };
}

/// What comparing two images of one size found.
#[derive(Clone, Debug, PartialEq)]
pub struct Comparison {
    /// The images' width and height.
    pub size: (u32, u32),
    /// Per pixel, the largest channel difference (R, G, B), 8-bit steps: the mean over pixels.
    pub mean: f64,
    /// The largest.
    pub max: f64,
    /// Root mean square over every channel, steps.
    pub rmse: f64,
    /// The mean FLIP of the two 8-bit images (0: the same to the eye, 1: as different as can be);
    /// None without the feature `study`.
    pub flip: Option<f64>,
    /// Pixels off by more than the tolerance's steps.
    pub differing: usize,
    /// What it was measured against.
    pub tolerance: Tolerance,
    /// Per pixel, each channel's difference times 16 (a step shows as 16), opaque.
    difference: Vec<u8>,
}

impl Comparison {
    /// Compares `a` with `b` under `tolerance`; images of two sizes are refused.
    pub fn of(a: &Frame, b: &Frame, tolerance: Tolerance) -> Result<Comparison> {
        if (a.width, a.height) != (b.width, b.height) {
            return Err(Error::Incomparable {
                message: format!("the images are {}x{} and {}x{}: only images of one size compare", a.width, a.height, b.width, b.height),
            });
        }
        let (w, h) = (a.width, a.height);
        // Two 8-bit images differ by whole steps, exactly; a float one by its values times 255.
        let exact = !a.is_float() && !b.is_float();
        let channel = |frame: &Frame, x: u32, y: u32| -> [f64; 3] {
            if exact {
                let p = frame.pixel_at(x, y);
                [p[0] as f64, p[1] as f64, p[2] as f64]
            } else {
                frame.steps_at(x, y)
            }
        };
        let (mut sum, mut max, mut squares, mut differing) = (0.0f64, 0.0f64, 0.0f64, 0usize);
        let mut difference = Vec::with_capacity(4 * (w * h) as usize);
        for y in 0..h {
            for x in 0..w {
                let (p, q) = (channel(a, x, y), channel(b, x, y));
                let d: [f64; 3] = [0, 1, 2].map(|c| (p[c] - q[c]).abs());
                let largest = d.iter().fold(0.0f64, |m, &v| if v.is_nan() { f64::INFINITY } else { m.max(v) });
                sum += largest;
                max = max.max(largest);
                squares += d.iter().map(|v| v * v).sum::<f64>();
                if largest > tolerance.steps {
                    differing += 1;
                }
                difference.extend(d.map(|v| (v * 16.0).round().min(255.0) as u8));
                difference.push(255);
            }
        }
        let pixels = (w as u64 * h as u64).max(1) as f64;
        #[cfg(feature = "study")]
        let flip = Some(if w == 0 || h == 0 { 0.0 } else { flip_map(&b.rgb(), &a.rgb(), (w, h)).iter().map(|&v| v as f64).sum::<f64>() / pixels });
        #[cfg(not(feature = "study"))]
        let flip = None;
        Ok(Comparison { size: (w, h), mean: sum / pixels, max, rmse: (squares / (3.0 * pixels)).sqrt(), flip, differing, tolerance, difference })
    }

    /// The share (0..1) of pixels that differ.
    pub fn differing_share(&self) -> f64 {
        self.differing as f64 / (self.size.0 as u64 * self.size.1 as u64).max(1) as f64
    }

    /// Whether the images match under the tolerance.
    pub fn matches(&self) -> bool {
        self.differing_share() <= self.tolerance.differing
    }

    /// 20 log10(255 / RMSE), decibels; infinite for identical images.
    pub fn psnr_db(&self) -> f64 {
        psnr_db(self.rmse)
    }

    /// The difference image: each channel's difference times 16, opaque.
    pub fn difference_image(&self) -> Frame {
        Frame::from_rgba8(self.size.0, self.size.1, self.difference.clone()).expect("4 bytes for each pixel compared")
    }
}

impl fmt::Display for Comparison {
    /// `mean 0.00, max 1, RMSE 0.04 steps (PSNR 76.4 dB), FLIP 0.0003; 0 pixels (0.000 %) over 2 steps (0.100 % allowed): match`
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let psnr = self.psnr_db();
        let psnr = if psnr.is_finite() { format!("{psnr:.1} dB") } else { "inf".into() };
        let flip = self.flip.map_or(String::new(), |flip| format!(", FLIP {flip:.4}"));
        write!(
            f,
            "mean {:.2}, max {}, RMSE {:.2} steps (PSNR {psnr}){flip}; {} pixels ({:.3} %) over {} steps ({:.3} % allowed): {}",
            self.mean,
            trim(self.max),
            self.rmse,
            self.differing,
            100.0 * self.differing_share(),
            trim(self.tolerance.steps),
            100.0 * self.tolerance.differing,
            if self.matches() { "match" } else { "DIFFER" }
        )
    }
}

/// 20 log10(255 / RMSE) for an RMSE in 8-bit steps: decibels, infinite for an exact match.
pub fn psnr_db(rmse: f64) -> f64 {
    20.0 * (255.0 / rmse).log10()
}

/// Per pixel, FLIP (NVIDIA's perceptual difference, LDR, at 67 pixels per degree) between two
/// RGB8 images of `size`, `reference` first, their 8-bit values taken as sRGB, as displayed.
#[cfg(feature = "study")]
pub fn flip_map(reference: &[u8], test: &[u8], (width, height): (u32, u32)) -> Vec<f32> {
    nv_flip::flip(
        nv_flip::FlipImageRgb8::with_data(width, height, reference),
        nv_flip::FlipImageRgb8::with_data(width, height, test),
        nv_flip::DEFAULT_PIXELS_PER_DEGREE,
    )
    .to_vec()
}

/// A number of steps without trailing zeros (2, 0.5, 3.25).
fn trim(x: f64) -> String {
    let text = format!("{x:.2}");
    text.trim_end_matches('0').trim_end_matches('.').to_string()
}

/// Reads a PNG (8-bit, as stored) or an OpenEXR file (float) as a frame to compare.
pub fn open(path: &Path) -> Result<Frame> {
    let image = image::open(path).map_err(|error| Error::image(path, error))?;
    let (width, height) = (image.width(), image.height());
    Ok(match image {
        image::DynamicImage::ImageRgba32F(_) | image::DynamicImage::ImageRgb32F(_) => {
            Frame::from_rgba32f(width, height, image.into_rgba32f().into_raw())?
        }
        other => Frame::from_rgba8(width, height, other.into_rgba8().into_raw())?,
    })
}
