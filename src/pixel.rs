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

    /// Whether the pixel's centre lies in the closed hull of `points`: at one of them, on a
    /// segment between two, or in a triangle of three (exact: the positions are sixteenths).
    fn centre_in_hull(points: &[(f64, f64)]) -> bool {
        let c = (0.5, 0.5);
        let cross = |o: (f64, f64), a: (f64, f64), b: (f64, f64)| (a.0 - o.0) * (b.1 - o.1) - (a.1 - o.1) * (b.0 - o.0);
        let between = |a: (f64, f64), b: (f64, f64)| cross(a, b, c) == 0.0 && a.0.min(b.0) <= c.0 && c.0 <= a.0.max(b.0) && a.1.min(b.1) <= c.1 && c.1 <= a.1.max(b.1);
        let n = points.len();
        (0..n).any(|i| points[i] == c)
            || (0..n).any(|i| (i + 1..n).any(|j| between(points[i], points[j])))
            || (0..n).any(|i| {
                (i + 1..n).any(|j| {
                    (j + 1..n).any(|k| {
                        let (a, b, d) = (points[i], points[j], points[k]);
                        let s = [cross(a, b, c), cross(b, d, c), cross(d, a, c)];
                        cross(a, b, d) != 0.0 && (s.iter().all(|&x| x >= 0.0) || s.iter().all(|&x| x <= 0.0))
                    })
                })
            })
    }

    /// glsl/msaa.glsl's sample positions are these, and its tables say for each mask of
    /// covered samples whether the pixel's centre lies in their hull (where it shades a
    /// fragment at the centre: inside the triangle).
    #[test]
    fn the_shaders_msaa_tables_are_the_standard_positions() {
        let glsl = include_str!("../glsl/msaa.glsl");
        let declaration = |start: &str| {
            let from = glsl.find(start).unwrap_or_else(|| panic!("{start}: not in msaa.glsl"));
            glsl[from..from + glsl[from..].find(';').expect("a declaration ends")].to_string()
        };
        let numbers = |text: &str, after: &str| -> Vec<String> {
            let body = &text[text.find(after).expect("its initialiser") + after.len()..];
            body.split(|c: char| !(c.is_ascii_hexdigit() || c == '.' || c == 'x')).filter(|t| !t.is_empty() && t.chars().next().is_some_and(|c| c.is_ascii_digit())).map(str::to_string).collect()
        };
        for samples in [2u32, 4, 8] {
            let positions = standard_sample_positions(samples).unwrap();
            let declared: Vec<f64> = numbers(&declaration(&format!("const vec2 SAMPLES_{samples}[")), "vec2[](").iter().map(|t| t.parse().unwrap()).collect();
            let expected: Vec<f64> = positions.iter().flat_map(|&(x, y)| [x, y]).collect();
            assert_eq!(declared, expected, "SAMPLES_{samples}");
            let words: Vec<u32> = numbers(&declaration(&format!("const uint CENTRE_IN_HULL_{samples}")), "=").iter().map(|t| u32::from_str_radix(t.trim_start_matches("0x"), 16).unwrap()).collect();
            let masks = 1u32 << samples;
            let mut table = vec![0u32; (masks as usize).div_ceil(32)];
            for mask in 1..masks {
                let covered: Vec<(f64, f64)> = (0..samples as usize).filter(|&i| mask >> i & 1 == 1).map(|i| positions[i]).collect();
                if centre_in_hull(&covered) {
                    table[(mask / 32) as usize] |= 1 << (mask % 32);
                }
            }
            assert_eq!(words, table, "CENTRE_IN_HULL_{samples}");
        }
        // Every covered sample: the centre (the positions are centred); one alone: never.
        assert!(centre_in_hull(standard_sample_positions(4).unwrap()));
        assert!(!centre_in_hull(&standard_sample_positions(4).unwrap()[..1]));
    }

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
