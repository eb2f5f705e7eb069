//! Sampling a base colour texture in f64, as a Vulkan sampler does: the level of detail from
//! how fast the texture coordinates change from one pixel to the next (found by intersecting
//! the neighbouring pixels' rays with the triangle's plane), the level or the two levels it
//! falls between, and in each the nearest texel or the bilinear blend of four, each decoded
//! from sRGB before it is filtered, with the sampler's wrap modes.

use glam::{DVec2, DVec3};

use super::rays::Rays;
use crate::model::texture::{Level, Mipmap, Texture, Wrap};

/// The triangle a hit lies on: its world corners and their texture coordinates.
pub(crate) struct Triangle {
    pub corners: [DVec3; 3],
    pub uvs: [DVec2; 3],
}

impl Triangle {
    /// The texture coordinates where the ray through image point (x, y) meets the triangle's
    /// plane (outside the triangle too), if it does.
    fn uv_at(&self, rays: &Rays, x: f64, y: f64) -> Option<DVec2> {
        let (_, u, v) = super::rays::triangle_plane(rays.origin(x, y), rays.dir(x, y), self.corners)?;
        Some(self.uvs[0] * (1.0 - u - v) + self.uvs[1] * u + self.uvs[2] * v)
    }
}

/// The texture's linear colour at image point (x, y) on `triangle`, where the coordinates are
/// `uv`.
pub(crate) fn sample(texture: &Texture, triangle: &Triangle, uv: DVec2, rays: &Rays, x: f64, y: f64) -> DVec3 {
    let base = &texture.levels[0];
    let size = DVec2::new(base.width as f64, base.height as f64);
    // Derivatives by a pixel's step right and down, in texels of level 0, taken as GPUs take
    // them: once per 2x2 block of pixels, from its top-left pixel to its neighbours.
    let (qx, qy) = ((x / 2.0).floor() * 2.0 + 0.5, (y / 2.0).floor() * 2.0 + 0.5);
    let corner = triangle.uv_at(rays, qx, qy).unwrap_or(uv);
    let step = |dx: f64, dy: f64| triangle.uv_at(rays, qx + dx, qy + dy).map_or(DVec2::ZERO, |other| (other - corner) * size);
    let rho = step(1.0, 0.0).length().max(step(0.0, 1.0).length());
    let lambda = if rho > 0.0 { rho.log2() } else { f64::NEG_INFINITY };
    let s = texture.sampler;
    let linear = if lambda <= 0.0 { s.mag_linear } else { s.min_linear };
    let last = (texture.levels.len() - 1) as f64;
    let filtered = |level: usize| filter(&texture.levels[level], uv, linear, s.wrap);
    match s.mipmap {
        Mipmap::None => filtered(0),
        Mipmap::Nearest => filtered((lambda.clamp(0.0, last) + 0.5).floor() as usize),
        Mipmap::Linear => {
            let d = lambda.clamp(0.0, last);
            let (low, t) = (d.floor(), d - d.floor());
            let high = (low + 1.0).min(last);
            filtered(low as usize) * (1.0 - t) + filtered(high as usize) * t
        }
    }
}

/// One level sampled at `uv`: the nearest texel, or the bilinear blend of the four nearest.
fn filter(level: &Level, uv: DVec2, linear: bool, wrap: [Wrap; 2]) -> DVec3 {
    let (w, h) = (level.width as i64, level.height as i64);
    let texel = |i: i64, j: i64| {
        let (i, j) = (wrapped(i, w, wrap[0]), wrapped(j, h, wrap[1]));
        let rgba = &level.rgba[((j * w + i) * 4) as usize..][..3];
        DVec3::new(decode(rgba[0]), decode(rgba[1]), decode(rgba[2]))
    };
    let (u, v) = (uv.x * w as f64, uv.y * h as f64);
    if !linear {
        return texel(u.floor() as i64, v.floor() as i64);
    }
    let (u, v) = (u - 0.5, v - 0.5);
    let (i, j) = (u.floor(), v.floor());
    let (a, b) = (u - i, v - j);
    let (i, j) = (i as i64, j as i64);
    let top = texel(i, j) * (1.0 - a) + texel(i + 1, j) * a;
    let bottom = texel(i, j + 1) * (1.0 - a) + texel(i + 1, j + 1) * a;
    top * (1.0 - b) + bottom * b
}

/// A texel index folded into [0, size) by the wrap mode.
fn wrapped(i: i64, size: i64, wrap: Wrap) -> i64 {
    match wrap {
        Wrap::Repeat => i.rem_euclid(size),
        Wrap::Clamp => i.clamp(0, size - 1),
        Wrap::Mirror => {
            let period = i.rem_euclid(2 * size);
            if period < size {
                period
            } else {
                2 * size - 1 - period
            }
        }
    }
}

fn decode(code: u8) -> f64 {
    crate::pixel::srgb_decode(code as f64 / 255.0)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn wrap_modes_fold_as_vulkan_does() {
        assert_eq!([-1, 0, 3, 4, 7].map(|i| wrapped(i, 4, Wrap::Repeat)), [3, 0, 3, 0, 3]);
        assert_eq!([-1, 0, 3, 4, 7].map(|i| wrapped(i, 4, Wrap::Clamp)), [0, 0, 3, 3, 3]);
        assert_eq!([-1, 0, 3, 4, 7, 8].map(|i| wrapped(i, 4, Wrap::Mirror)), [0, 0, 3, 3, 0, 0]);
    }
}
