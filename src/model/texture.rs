//! A glTF material's `baseColorTexture`: the image decoded (PNG or JPEG, with `image`), its mip
//! chain made on the CPU (so the GPU and the twin sample the very same texels), and the file's
//! sampler.

use std::io::Cursor;

use super::Failure;

/// How a texture coordinate outside [0, 1] wraps.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Wrap {
    /// Tiles: the coordinate's fraction.
    Repeat,
    /// Clamped to the edge texel.
    Clamp,
    /// Tiles, every other tile mirrored.
    Mirror,
}

/// Between mip levels: none (level 0 only), the nearest level, or a blend of the two nearest.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Mipmap {
    /// Level 0 only.
    None,
    /// The nearest level.
    Nearest,
    /// A blend of the two nearest levels (trilinear).
    Linear,
}

/// The file's sampler (glTF's defaults where it has none: linear, trilinear, repeat).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct Sampler {
    /// Magnification blends the four nearest texels (else the nearest).
    pub mag_linear: bool,
    /// Minification blends the four nearest texels (else the nearest).
    pub min_linear: bool,
    /// Between mip levels.
    pub mipmap: Mipmap,
    /// s (u) and t (v).
    pub wrap: [Wrap; 2],
}

/// One mip level: sRGB-encoded RGBA8, row 0 at v = 0.
#[derive(Debug, PartialEq)]
pub struct Level {
    /// Texels across.
    pub width: u32,
    /// Texels down.
    pub height: u32,
    /// The texels, 4 bytes each.
    pub rgba: Vec<u8>,
}

/// A base colour texture: its mip chain (level 0 the image), its sampler, and which
/// TEXCOORD_n it reads.
#[derive(Debug, PartialEq)]
pub struct Texture {
    /// Level 0 (the image) and its mips, each half the last.
    pub levels: Vec<Level>,
    /// How it is sampled.
    pub sampler: Sampler,
    /// The `n` of the `TEXCOORD_n` it reads.
    pub tex_coord: u32,
    /// "/textures/0 (image 0, 512x512)"
    pub label: String,
}

impl Sampler {
    pub(super) fn of(sampler: &gltf::texture::Sampler) -> Sampler {
        use gltf::texture::{MagFilter, MinFilter, WrappingMode};
        let wrap = |mode: WrappingMode| match mode {
            WrappingMode::Repeat => Wrap::Repeat,
            WrappingMode::ClampToEdge => Wrap::Clamp,
            WrappingMode::MirroredRepeat => Wrap::Mirror,
        };
        let (min_linear, mipmap) = match sampler.min_filter() {
            Some(MinFilter::Nearest) => (false, Mipmap::None),
            Some(MinFilter::Linear) => (true, Mipmap::None),
            Some(MinFilter::NearestMipmapNearest) => (false, Mipmap::Nearest),
            Some(MinFilter::LinearMipmapNearest) => (true, Mipmap::Nearest),
            Some(MinFilter::NearestMipmapLinear) => (false, Mipmap::Linear),
            Some(MinFilter::LinearMipmapLinear) | None => (true, Mipmap::Linear),
        };
        Sampler {
            mag_linear: sampler.mag_filter() != Some(MagFilter::Nearest),
            min_linear,
            mipmap,
            wrap: [wrap(sampler.wrap_s()), wrap(sampler.wrap_t())],
        }
    }
}

/// Decodes `bytes` (PNG or JPEG), refusing an image whose decoded mip chain would exceed
/// `budget` bytes before decoding it, and makes its mip chain.
pub(super) fn decode(bytes: &[u8], budget: u64, pointer: &str, fail: &Failure) -> Result<Vec<Level>, crate::Error> {
    let reader = image::ImageReader::new(Cursor::new(bytes))
        .with_guessed_format()
        .map_err(|e| fail.at(pointer, format!("cannot read the image: {e}")))?;
    let (width, height) = reader.into_dimensions().map_err(|e| fail.at(pointer, format!("not a PNG or JPEG image vkshade can read: {e}")))?;
    // RGBA8, and a third more for the mip chain.
    let needed = width as u64 * height as u64 * 4 * 4 / 3;
    if needed > budget {
        return Err(fail.at(pointer, format!("a {width}x{height} image needs {needed} bytes, over what is left of the memory budget ({budget} bytes)")));
    }
    let image = image::ImageReader::new(Cursor::new(bytes))
        .with_guessed_format()
        .map_err(|e| fail.at(pointer, format!("cannot read the image: {e}")))?
        .decode()
        .map_err(|e| fail.at(pointer, format!("cannot decode the image: {e}")))?
        .to_rgba8();
    Ok(mip_chain(Level { width, height, rgba: image.into_raw() }))
}

/// sRGB to linear, for each 8-bit value.
fn decode_table() -> [f32; 256] {
    std::array::from_fn(|i| crate::pixel::srgb_decode(i as f64 / 255.0) as f32)
}

/// Each level half the one before (rounded down, at least 1), down to 1x1, each texel the mean
/// of the 2x2 (or fewer, at an odd edge) texels below it, in linear light (alpha as it is).
fn mip_chain(base: Level) -> Vec<Level> {
    let table = decode_table();
    let mut levels = vec![base];
    loop {
        let last = levels.last().expect("the base level");
        if last.width == 1 && last.height == 1 {
            return levels;
        }
        let (w, h) = ((last.width / 2).max(1), (last.height / 2).max(1));
        let mut rgba = Vec::with_capacity((w * h * 4) as usize);
        for y in 0..h {
            for x in 0..w {
                let mut sum = [0.0f32; 4];
                let mut n = 0.0;
                for (dx, dy) in [(0, 0), (1, 0), (0, 1), (1, 1)] {
                    let (sx, sy) = ((2 * x + dx).min(last.width - 1), (2 * y + dy).min(last.height - 1));
                    let texel = &last.rgba[((sy * last.width + sx) * 4) as usize..][..4];
                    for c in 0..3 {
                        sum[c] += table[texel[c] as usize];
                    }
                    sum[3] += texel[3] as f32 / 255.0;
                    n += 1.0;
                }
                for (c, total) in sum.iter().enumerate() {
                    let mean = total / n;
                    let encoded = if c < 3 { crate::pixel::srgb_encode(mean as f64) as f32 } else { mean };
                    rgba.push(crate::pixel::unorm8(encoded));
                }
            }
        }
        levels.push(Level { width: w, height: h, rgba });
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_mip_chain_halves_down_to_one_texel_averaging_in_linear_light() {
        // 3x2: black and white columns; the 1x1 level is their mean in linear light (0.5 linear
        // is 188 in sRGB), not the mean of the codes (128).
        let rgba = [0u8, 0, 0, 255, 255, 255, 255, 255, 0, 0, 0, 255].repeat(2);
        let levels = mip_chain(Level { width: 3, height: 2, rgba });
        let sizes: Vec<(u32, u32)> = levels.iter().map(|l| (l.width, l.height)).collect();
        assert_eq!(sizes, vec![(3, 2), (1, 1)]);
        assert_eq!(&levels[1].rgba, &[188, 188, 188, 255]);
    }
}
