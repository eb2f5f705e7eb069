//! A rendered frame in host memory, 8-bit or float, and writing it as PNG or OpenEXR, whole or
//! not at all.

use std::path::Path;
use std::time::Duration;

use image::codecs::openexr::OpenExrEncoder;
use image::codecs::png::{CompressionType, FilterType, PngEncoder};
use image::{ExtendedColorType, ImageEncoder};

use crate::output::{Destination, FileFormat};
use crate::error::{Error, Result};
use crate::scene::{ColorEncoding, PixelFormat};

/// A frame's pixels, row 0 at the top, in the format of the target they were read back from.
#[derive(Clone, Debug, PartialEq)]
pub enum Pixels {
    /// RGBA8 as the target stored it (sRGB-encoded where the scene asks for it).
    Rgba8(Vec<u8>),
    /// RGBA32F, linear: errors below 1/255 and non-finite values stay visible.
    Rgba32F(Vec<f32>),
}

impl Pixels {
    /// Room for `len` bytes of `format`, as bytes: this allocation where it holds that format
    /// already (a frame drawn again), else a new one.
    pub(crate) fn reuse_as(&mut self, format: PixelFormat, len: usize) -> &mut [u8] {
        match (format, &*self) {
            (PixelFormat::Rgba8, Pixels::Rgba32F(_)) => *self = Pixels::Rgba8(Vec::new()),
            (PixelFormat::Rgba32F, Pixels::Rgba8(_)) => *self = Pixels::Rgba32F(Vec::new()),
            _ => {}
        }
        match self {
            Pixels::Rgba8(bytes) => {
                bytes.resize(len, 0);
                bytes
            }
            Pixels::Rgba32F(floats) => {
                floats.resize(len / 4, 0.0);
                bytemuck::cast_slice_mut(floats)
            }
        }
    }
}

/// A rendered frame in host memory: its pixels, how they are encoded, and the GPU time.
#[derive(Clone, Debug, PartialEq)]
pub struct Frame {
    /// Pixels across.
    pub width: u32,
    /// Pixels down.
    pub height: u32,
    /// RGBA8 or RGBA32F, row 0 at the top.
    pub pixels: Pixels,
    /// How float values become 8-bit ones (`pixel`, `rgb`, PNG): the scene's colour encoding.
    /// An 8-bit target has applied it already.
    pub color: ColorEncoding,
    /// GPU time of the render pass (timestamps), where the device can tell.
    pub gpu_time: Option<Duration>,
}

impl Frame {
    /// An 8-bit frame from RGBA8 bytes (linear encoding), for pictures composed on the CPU.
    pub fn from_rgba8(width: u32, height: u32, pixels: Vec<u8>) -> Frame {
        Frame { width, height, pixels: Pixels::Rgba8(pixels), color: ColorEncoding::Linear, gpu_time: None }
    }

    /// A float frame from linear RGBA32F values (an OpenEXR file's).
    pub fn from_rgba32f(width: u32, height: u32, pixels: Vec<f32>) -> Frame {
        Frame { width, height, pixels: Pixels::Rgba32F(pixels), color: ColorEncoding::Linear, gpu_time: None }
    }

    /// Whether the pixels are float (RGBA32F).
    pub fn is_float(&self) -> bool {
        matches!(self.pixels, Pixels::Rgba32F(_))
    }

    fn index(&self, x: u32, y: u32) -> usize {
        4 * (y as usize * self.width as usize + x as usize)
    }

    /// The RGBA8 value at (x, y), y = 0 at the top: a float frame encoded and rounded to nearest.
    pub fn pixel(&self, x: u32, y: u32) -> [u8; 4] {
        let i = self.index(x, y);
        match &self.pixels {
            Pixels::Rgba8(p) => [p[i], p[i + 1], p[i + 2], p[i + 3]],
            Pixels::Rgba32F(p) => {
                let c = |k: usize, encode: bool| {
                    let v = if encode && self.color == ColorEncoding::Srgb { srgb_encode(p[i + k]) } else { p[i + k] };
                    unorm8(v)
                };
                [c(0, true), c(1, true), c(2, true), c(3, false)]
            }
        }
    }

    /// The value at (x, y) as stored: linear floats, or 8-bit values / 255.
    pub fn value(&self, x: u32, y: u32) -> [f32; 4] {
        let i = self.index(x, y);
        match &self.pixels {
            Pixels::Rgba8(p) => [0, 1, 2, 3].map(|k| p[i + k] as f32 / 255.0),
            Pixels::Rgba32F(p) => [p[i], p[i + 1], p[i + 2], p[i + 3]],
        }
    }

    /// The share of the pixel the scene's objects cover (its alpha: the target is cleared to
    /// alpha 0 and every object writes 1, so with MSAA it is the covered share of samples).
    pub fn coverage(&self, x: u32, y: u32) -> f32 {
        self.value(x, y)[3]
    }

    /// Pixels with a NaN or infinite channel (never any in an 8-bit frame).
    pub fn non_finite(&self) -> usize {
        match &self.pixels {
            Pixels::Rgba8(_) => 0,
            Pixels::Rgba32F(p) => p.chunks_exact(4).filter(|c| c.iter().any(|x| !x.is_finite())).count(),
        }
    }

    /// RGB8 rows, top first.
    pub fn rgb(&self) -> Vec<u8> {
        (0..self.height).flat_map(|y| (0..self.width).map(move |x| (x, y))).flat_map(|(x, y)| {
            let p = self.pixel(x, y);
            [p[0], p[1], p[2]]
        })
        .collect()
    }

    /// Opaque RGBA32F rows, top first, linear (8-bit sRGB values are decoded).
    pub fn rgba32f(&self) -> Vec<f32> {
        match &self.pixels {
            Pixels::Rgba32F(p) => p.chunks_exact(4).flat_map(|c| [c[0], c[1], c[2], 1.0]).collect(),
            Pixels::Rgba8(p) => p
                .chunks_exact(4)
                .flat_map(|c| {
                    let f = |v: u8| {
                        let v = v as f32 / 255.0;
                        if self.color == ColorEncoding::Srgb { srgb_decode(v) } else { v }
                    };
                    [f(c[0]), f(c[1]), f(c[2]), 1.0]
                })
                .collect(),
        }
    }

    /// Writes the frame in the format its extension names (`.png`, `.exr`), as
    /// [`Destination::resolve`] allows (`-` is standard output).
    pub fn save(&self, path: &Path) -> Result<()> {
        self.save_to(&Destination::resolve(path, &[])?)
    }

    /// Writes the frame to a checked destination, in its format: a file whole or not at all.
    pub fn save_to(&self, destination: &Destination) -> Result<()> {
        let path = &destination.path;
        match destination.format {
            FileFormat::Png => {
                let rgb = self.rgb();
                destination.write(false, |w| {
                    PngEncoder::new_with_quality(w, CompressionType::Fast, FilterType::Adaptive)
                        .write_image(&rgb, self.width, self.height, ExtendedColorType::Rgb8)
                        .map_err(|e| Error::image(path, e))
                })
            }
            FileFormat::Exr => {
                let data = self.rgba32f();
                destination.write(true, |w| {
                    OpenExrEncoder::new(w)
                        .write_image(bytemuck::cast_slice(&data), self.width, self.height, ExtendedColorType::Rgba32F)
                        .map_err(|e| Error::image(path, e))
                })
            }
        }
    }

    /// The frame as an RGB PNG (fast compression), in memory.
    pub fn encode_png(&self) -> Result<Vec<u8>> {
        let mut png = Vec::new();
        PngEncoder::new_with_quality(&mut png, CompressionType::Fast, FilterType::Adaptive)
            .write_image(&self.rgb(), self.width, self.height, ExtendedColorType::Rgb8)
            .map_err(|e| Error::image(Path::new("<memory>"), e))?;
        Ok(png)
    }

    /// An RGB PNG (fast compression), written whole or not at all.
    pub fn save_png(&self, path: &Path) -> Result<()> {
        let mut destination = Destination::resolve(path, &[])?;
        destination.format = FileFormat::Png;
        self.save_to(&destination)
    }
}

/// A value in [0, 1] as 8-bit UNORM, rounded to nearest as a GPU stores it.
pub fn unorm8(v: f32) -> u8 {
    (v.clamp(0.0, 1.0) * 255.0).round() as u8
}

/// The sRGB transfer function (IEC 61966-2-1).
pub fn srgb_encode(linear: f32) -> f32 {
    let c = linear.clamp(0.0, 1.0);
    if c <= 0.0031308 { 12.92 * c } else { 1.055 * c.powf(1.0 / 2.4) - 0.055 }
}

fn srgb_decode(encoded: f32) -> f32 {
    if encoded <= 0.04045 { encoded / 12.92 } else { ((encoded + 0.055) / 1.055).powf(2.4) }
}
