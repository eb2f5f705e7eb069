//! Pixels and colours, the ground the GPU renderer, the CPU references, the study and the glTF
//! reader share: the pixel formats and colour encodings of a frame, the sRGB transfer function,
//! rounding to 8 bits as a GPU stores a value, and where MSAA puts its samples.

use glam::DVec3;

/// How the lecture's linear values become 8-bit pixels.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[non_exhaustive]
pub enum ColorEncoding {
    /// Linear values straight into 8-bit UNORM (classic OpenGL, no gamma).
    Linear,
    /// Encoded to sRGB on store.
    Srgb,
}

impl ColorEncoding {
    /// A linear colour as an image with this encoding stores it.
    pub fn encode(self, linear: DVec3) -> DVec3 {
        match self {
            ColorEncoding::Linear => linear,
            ColorEncoding::Srgb => DVec3::from_array(linear.to_array().map(srgb_encode)),
        }
    }

    /// An 8-bit value of an image with this encoding, as the linear value it stores.
    pub fn decode<T: Channel + From<u8> + std::ops::Div<Output = T>>(self, value: u8) -> T {
        let v = T::from(value) / T::from(255);
        match self {
            ColorEncoding::Linear => v,
            ColorEncoding::Srgb => srgb_decode(v),
        }
    }
}

/// What a frame is rendered into and read back as.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[non_exhaustive]
pub enum PixelFormat {
    /// 8 bits per channel (PNG).
    Rgba8,
    /// 32-bit float per channel, linear (OpenEXR): errors below 1/255 and NaN stay visible.
    Rgba32F,
}

impl PixelFormat {
    /// Bytes of one RGBA pixel.
    pub fn bytes_per_pixel(self) -> u64 {
        match self {
            PixelFormat::Rgba8 => 4,
            PixelFormat::Rgba32F => 16,
        }
    }
}

/// A channel value, `f32` or `f64`: each function below computes in the caller's own precision
/// (a float frame's values and a texture's mips are `f32`, the references' `f64`), from the one
/// definition in `channel!`.
pub trait Channel: Copy + private::Sealed {
    /// See [`srgb_encode`].
    fn srgb_encode(self) -> Self;
    /// See [`srgb_decode`].
    fn srgb_decode(self) -> Self;
    /// See [`unorm8`].
    fn unorm8(self) -> u8;
}

mod private {
    pub trait Sealed {}
    impl Sealed for f32 {}
    impl Sealed for f64 {}
}

macro_rules! channel {
    ($t:ty) => {
        impl Channel for $t {
            fn srgb_encode(self) -> $t {
                let c = self.clamp(0.0, 1.0);
                if c <= 0.0031308 { 12.92 * c } else { 1.055 * c.powf(1.0 / 2.4) - 0.055 }
            }
            fn srgb_decode(self) -> $t {
                let c = self.clamp(0.0, 1.0);
                if c <= 0.04045 { c / 12.92 } else { ((c + 0.055) / 1.055).powf(2.4) }
            }
            fn unorm8(self) -> u8 {
                (self.clamp(0.0, 1.0) * 255.0).round() as u8
            }
        }
    };
}
channel!(f32);
channel!(f64);

/// The sRGB transfer function (IEC 61966-2-1), as an `_SRGB` attachment applies it on store;
/// the value is clamped to [0, 1] first.
pub fn srgb_encode<T: Channel>(linear: T) -> T {
    linear.srgb_encode()
}

/// Its inverse, as sampling an `_SRGB` texture applies it to each texel; clamped to [0, 1] first.
pub fn srgb_decode<T: Channel>(encoded: T) -> T {
    encoded.srgb_decode()
}

/// A value in [0, 1] as 8-bit UNORM, rounded to nearest as a GPU stores it (clamped first; NaN
/// is 0).
pub fn unorm8<T: Channel>(v: T) -> u8 {
    v.unorm8()
}

/// Vulkan's standard sample positions for `samples` samples per pixel (x right, y down, in
/// [0, 1)), which a device uses when its `standardSampleLocations` limit is true; None for a
/// count Vulkan gives no standard positions for.
pub fn standard_sample_positions(samples: u32) -> Option<&'static [(f64, f64)]> {
    const ONE: [(f64, f64); 1] = [(0.5, 0.5)];
    const TWO: [(f64, f64); 2] = [(0.75, 0.75), (0.25, 0.25)];
    const FOUR: [(f64, f64); 4] = [(0.375, 0.125), (0.875, 0.375), (0.125, 0.625), (0.625, 0.875)];
    const EIGHT: [(f64, f64); 8] = [
        (0.5625, 0.3125),
        (0.4375, 0.6875),
        (0.8125, 0.5625),
        (0.3125, 0.1875),
        (0.1875, 0.8125),
        (0.0625, 0.4375),
        (0.6875, 0.9375),
        (0.9375, 0.0625),
    ];
    match samples {
        1 => Some(&ONE),
        2 => Some(&TWO),
        4 => Some(&FOUR),
        8 => Some(&EIGHT),
        _ => None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn srgb_round_trips_and_clamps() {
        for i in 0..=255u8 {
            assert_eq!(unorm8(srgb_encode(ColorEncoding::Srgb.decode::<f64>(i))), i);
            assert_eq!(unorm8(srgb_encode(ColorEncoding::Srgb.decode::<f32>(i))), i);
        }
        assert_eq!(srgb_encode(-1.0), 0.0);
        assert_eq!(srgb_encode(2.0), srgb_encode(1.0));
        assert_eq!(srgb_decode(2.0f32), srgb_decode(1.0f32));
        assert_eq!(unorm8(f64::NAN), 0);
        assert_eq!(unorm8(0.5), 128);
    }
}
