//! Where the model itself jumps: the specular term is cut where l.n falls to 0 (the lecture's
//! equation gates it on the diffuse term), and wherever the specular factor is not 0 there,
//! the image has a hard edge along the light's terminator. No tessellation places it exactly
//! (a pixel whose centre lies between the true terminator and the mesh's takes the whole
//! jump), so the error budget says it and does not hold its pixels, as for a hard cone edge.
//! Not a function of glsl/lighting.glsl: what the prediction and the exact image's measure
//! agree on.

use glam::DVec3;

use super::{safe_normalize, LightType, Shader};
use crate::scene::Model;

/// A cut whose jump is larger than this, in 8-bit steps (linear), is a hard edge.
pub const CUT_STEPS: f64 = 0.1;

impl Shader<'_> {
    /// What light `i`'s specular term would add at `p` with unit normal `n`, seen along `v`,
    /// were it not cut at l.n = 0 (linear; attenuation and spot falloff included): near the
    /// terminator, the jump there. Zero for the models without the cut (toon's specular has a
    /// cutoff of its own; Gooch and unlit have none).
    pub fn specular_cut(&self, i: usize, p: DVec3, n: DVec3, v: DVec3) -> DVec3 {
        if !matches!(self.u.MODEL, Model::Phong | Model::BlinnPhong) {
            return DVec3::ZERO;
        }
        let (l, att, spot) = self.light_factors(i, p);
        let light = &self.u.uLight[i];
        att * spot * light.Ls * self.uMaterial.Ks * self.specular_factor(l, n, v)
    }

    /// The unit vector l from `p` to light `i`, as [`Shader::light_factors`] makes it (without
    /// its attenuation and falloff, which a side does not need).
    pub fn light_direction(&self, i: usize, p: DVec3) -> DVec3 {
        let light = &self.u.uLight[i];
        if light.kind == LightType::Directional { -light.dir } else { safe_normalize(light.pos - p) }
    }

    /// Whether p with unit normal n lies on light `i`'s lit side (l.n > 0).
    pub fn lit_side(&self, i: usize, p: DVec3, n: DVec3) -> bool {
        self.light_direction(i, p).dot(n) > 0.0
    }

    /// For each light (bit i), whether p with unit normal n lies on its lit side (l.n > 0).
    pub fn lit_sides(&self, p: DVec3, n: DVec3) -> u8 {
        (0..self.u.uLight.len().min(8)).fold(0, |sides, i| sides | (self.lit_side(i, p, n) as u8) << i)
    }

    /// For each light (bit i), whether p lies on its lit side ([`Shader::lit_sides`]), and
    /// whether its cut there would be more than [`CUT_STEPS`]: two points on different sides
    /// of a light that either marks lie across a hard edge.
    pub fn cut_sides(&self, p: DVec3, n: DVec3, v: DVec3) -> (u8, u8) {
        let marks = (0..self.u.uLight.len().min(8)).fold(0, |marks, i| marks | ((self.specular_cut(i, p, n, v).max_element() * 255.0 > CUT_STEPS) as u8) << i);
        (self.lit_sides(p, n), marks)
    }
}
