//! A rendered frame in host memory, 8-bit or float, and writing it as PNG or OpenEXR, whole or
//! not at all.

use std::path::Path;
use std::time::Duration;

use image::codecs::openexr::OpenExrEncoder;
use image::codecs::png::{CompressionType, FilterType, PngEncoder};
use image::{ExtendedColorType, ImageEncoder};

use crate::error::{Error, Result};
use crate::output::{Destination, FileFormat};
use crate::pixel::{srgb_encode, unorm8, ColorEncoding, PixelFormat};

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

/// A rendered frame in host memory: its pixels, how they are encoded, and the GPU time. Its
/// pixels always make its size (the constructors check it), so no accessor can index past them.
#[derive(Clone, Debug, PartialEq)]
pub struct Frame {
    pub(crate) width: u32,
    pub(crate) height: u32,
    pub(crate) pixels: Pixels,
    pub(crate) color: ColorEncoding,
    pub(crate) gpu_time: Option<Duration>,
}

impl Frame {
    /// An 8-bit frame from RGBA8 bytes (linear encoding), for pictures composed on the CPU;
    /// refused (`Error::InvalidArgument`) unless there are `4 * width * height` bytes.
    pub fn from_rgba8(width: u32, height: u32, pixels: Vec<u8>) -> Result<Frame> {
        check_len(width, height, 4, pixels.len(), "bytes")?;
        Ok(Frame { width, height, pixels: Pixels::Rgba8(pixels), color: ColorEncoding::Linear, gpu_time: None })
    }

    /// A float frame from linear RGBA32F values (an OpenEXR file's); refused unless there are
    /// `4 * width * height` values.
    pub fn from_rgba32f(width: u32, height: u32, pixels: Vec<f32>) -> Result<Frame> {
        check_len(width, height, 4, pixels.len(), "values")?;
        Ok(Frame { width, height, pixels: Pixels::Rgba32F(pixels), color: ColorEncoding::Linear, gpu_time: None })
    }

    /// An empty frame (0 x 0) for [`crate::render::Prepared::draw_into`] to fill.
    pub fn empty() -> Frame {
        Frame { width: 0, height: 0, pixels: Pixels::Rgba8(Vec::new()), color: ColorEncoding::Linear, gpu_time: None }
    }

    /// The same pixels, their values read as `color` encodes them (`pixel`, `rgb`, PNG).
    pub fn with_color(mut self, color: ColorEncoding) -> Frame {
        self.color = color;
        self
    }

    /// Pixels across.
    pub fn width(&self) -> u32 {
        self.width
    }

    /// Pixels down.
    pub fn height(&self) -> u32 {
        self.height
    }

    /// RGBA8 or RGBA32F, row 0 at the top.
    pub fn pixels(&self) -> &Pixels {
        &self.pixels
    }

    /// The pixels, taken out of the frame.
    pub fn into_pixels(self) -> Pixels {
        self.pixels
    }

    /// How float values become 8-bit ones (`pixel`, `rgb`, PNG): the scene's colour encoding.
    /// An 8-bit target has applied it already.
    pub fn color(&self) -> ColorEncoding {
        self.color
    }

    /// GPU time of the render pass (timestamps), where the device can tell.
    pub fn gpu_time(&self) -> Option<Duration> {
        self.gpu_time
    }

    /// Whether the pixels are float (RGBA32F).
    pub fn is_float(&self) -> bool {
        matches!(self.pixels, Pixels::Rgba32F(_))
    }

    /// Where (x, y) starts in the pixels, or why there is no such pixel.
    fn index(&self, x: u32, y: u32) -> Result<usize> {
        if x >= self.width || y >= self.height {
            return Err(Error::InvalidArgument {
                message: format!("pixel ({x}, {y}) is outside the {}x{} frame", self.width, self.height),
            });
        }
        Ok(4 * (y as usize * self.width as usize + x as usize))
    }

    /// The RGBA8 value at (x, y), y = 0 at the top: a float frame encoded and rounded to nearest.
    /// A pixel outside the frame is `Error::InvalidArgument`.
    pub fn pixel(&self, x: u32, y: u32) -> Result<[u8; 4]> {
        Ok(self.rgba8_of(self.index(x, y)?))
    }

    /// The value at (x, y) as stored: linear floats, or 8-bit values / 255.
    pub fn value(&self, x: u32, y: u32) -> Result<[f32; 4]> {
        Ok(self.value_of(self.index(x, y)?))
    }

    /// The share of the pixel the scene's objects cover (its alpha: the target is cleared to
    /// alpha 0 and every object writes 1, so with MSAA it is the covered share of samples).
    pub fn coverage(&self, x: u32, y: u32) -> Result<f32> {
        Ok(self.value(x, y)?[3])
    }

    /// [`Frame::pixel`] of a pixel the caller knows is inside the frame.
    pub(crate) fn pixel_at(&self, x: u32, y: u32) -> [u8; 4] {
        self.rgba8_of(4 * (y as usize * self.width as usize + x as usize))
    }

    /// [`Frame::value`] of a pixel the caller knows is inside the frame.
    pub(crate) fn value_at(&self, x: u32, y: u32) -> [f32; 4] {
        self.value_of(4 * (y as usize * self.width as usize + x as usize))
    }

    /// The colour at (x, y), inside the frame, in 8-bit steps (its values times 255: whole
    /// steps in an 8-bit frame, as stored).
    pub(crate) fn steps_at(&self, x: u32, y: u32) -> [f64; 3] {
        let v = self.value_at(x, y);
        [0, 1, 2].map(|c| v[c] as f64 * 255.0)
    }

    /// The pixel at index `i` (4 values each) as RGBA8; `i` is in range.
    fn rgba8_of(&self, i: usize) -> [u8; 4] {
        match &self.pixels {
            Pixels::Rgba8(p) => [p[i], p[i + 1], p[i + 2], p[i + 3]],
            Pixels::Rgba32F(p) => {
                let c = |k: usize| unorm8(if self.color == ColorEncoding::Srgb { srgb_encode(p[i + k]) } else { p[i + k] });
                [c(0), c(1), c(2), unorm8(p[i + 3])]
            }
        }
    }

    /// The pixel at index `i` as stored; `i` is in range.
    fn value_of(&self, i: usize) -> [f32; 4] {
        match &self.pixels {
            Pixels::Rgba8(p) => [0, 1, 2, 3].map(|k| p[i + k] as f32 / 255.0),
            Pixels::Rgba32F(p) => [p[i], p[i + 1], p[i + 2], p[i + 3]],
        }
    }

    /// Every pixel's RGBA8 value ([`Frame::pixel`]), row by row, top first.
    pub fn rgba8_pixels(&self) -> impl Iterator<Item = [u8; 4]> + '_ {
        (0..self.len()).map(move |p| self.rgba8_of(4 * p))
    }

    /// Every pixel's value as stored ([`Frame::value`]), row by row, top first.
    pub fn values(&self) -> impl Iterator<Item = [f32; 4]> + '_ {
        (0..self.len()).map(move |p| self.value_of(4 * p))
    }

    /// How many pixels.
    fn len(&self) -> usize {
        self.width as usize * self.height as usize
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
        self.rgba8_pixels().flat_map(|p| [p[0], p[1], p[2]]).collect()
    }

    /// Opaque RGBA32F rows, top first, linear (8-bit sRGB values are decoded).
    pub fn rgba32f(&self) -> Vec<f32> {
        match &self.pixels {
            Pixels::Rgba32F(p) => p.chunks_exact(4).flat_map(|c| [c[0], c[1], c[2], 1.0]).collect(),
            Pixels::Rgba8(p) => p
                .chunks_exact(4)
                .flat_map(|c| {
                    let f = |v: u8| self.color.decode::<f32>(v);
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
}

/// Refuses `len` values for a `width` x `height` frame of `per_pixel` values a pixel unless they
/// make it exactly.
fn check_len(width: u32, height: u32, per_pixel: u64, len: usize, what: &str) -> Result<()> {
    let want = width as u64 * height as u64 * per_pixel;
    if want != len as u64 {
        return Err(Error::InvalidArgument { message: format!("a {width}x{height} frame takes {want} {what}, not {len}") });
    }
    Ok(())
}
