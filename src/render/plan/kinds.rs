//! The kinds of an object's light slots: the specialisation constants that say what each
//! light's code needs (glsl/lighting.glsl's `KIND_*`), and what an error budget's rates set.

use super::super::cull;
use super::super::gpu::LightingFrame;
use crate::lighting::{self, LightType};
use crate::scene::Model;

// The bits of a slot's kind, as in glsl/lighting.glsl.
pub const KIND_EXPONENT: u32 = 4;
pub const KIND_UNATTENUATED: u32 = 8;
pub const KIND_NO_SPECULAR: u32 = 16;
pub const KIND_PRECISE_SPOT: u32 = 32;
pub const KIND_FAR: u32 = 64;
pub const KIND_VERTEX_DIFFUSE: u32 = 128;
pub const KIND_VERTEX_LIGHT: u32 = 256;
pub const KIND_LEFT_OUT: u32 = 512;

/// The specialization constants of glsl/lighting.glsl (`constant_id` 0 to 13) and
/// glsl/msaa.glsl (14).
pub const SPECIALIZATION_CONSTANTS: usize = 15;
/// The constants of the light slots' kinds (`constant_id` 3 to 9): one per light the uniform
/// block holds.
pub(crate) const SLOT_CONSTANTS: std::ops::Range<usize> = 3..3 + crate::scene::MAX_LIGHTS;

/// Above this exponent (specular or spot), f32's rounding of cos near 1 would show in the slide's
/// pow(): the shader takes cos^e from sin^2 instead (glsl/lighting.glsl, pow_cos).
pub const PRECISE_EXPONENT: f64 = 1000.0;
/// Below this cone angle (radians; 2 degrees), acos of a rounded cosine is not exact enough.
pub const PRECISE_CONE: f64 = 2.0 * std::f64::consts::PI / 180.0;
/// Below this ramp between the inner and outer cones (radians; 5 degrees), acos's error of about
/// 1e-4 would show in the falloff.
pub const PRECISE_RAMP: f64 = 5.0 * std::f64::consts::PI / 180.0;

/// A rate's kind bit.
pub(super) fn rate_bits(rate: Option<&super::super::accuracy::Rate>) -> u32 {
    use super::super::accuracy::Rate;
    match rate {
        Some(Rate::Vertex) => KIND_VERTEX_LIGHT,
        Some(Rate::VertexDiffuse) => KIND_VERTEX_DIFFUSE,
        Some(Rate::NoSpecular) => KIND_NO_SPECULAR,
        Some(Rate::LeftOut) => KIND_LEFT_OUT,
        _ => 0,
    }
}

/// Whether specialization constants put a light at mixed rate (a slot's `KIND_VERTEX_*`).
pub(crate) fn mixed_rate(specialization: &[u32; SPECIALIZATION_CONSTANTS]) -> bool {
    specialization[2] as i32 > 0 && specialization[SLOT_CONSTANTS].iter().any(|kind| kind & (KIND_VERTEX_DIFFUSE | KIND_VERTEX_LIGHT) != 0)
}

/// A slot's kind for `light` on an object of `material`: its type, and what it can leave out.
pub(super) fn slot_kind(light: &lighting::Light, material: &lighting::Material, bounds: &cull::Bounds, frame: &LightingFrame) -> u32 {
    let mut kind = light.kind as u32;
    if light.kind == LightType::Spot && light.spotMode == lighting::SpotMode::Exponent {
        kind |= KIND_EXPONENT;
    }
    if light.kind == LightType::Directional || light.att == glam::DVec3::X {
        kind |= KIND_UNATTENUATED;
    }
    if (light.Ls * material.Ks).max_element() == 0.0 {
        kind |= KIND_NO_SPECULAR;
    }
    let narrow = match light.spotMode {
        lighting::SpotMode::Exponent => light.cutoff < PRECISE_CONE || light.exponent > PRECISE_EXPONENT,
        lighting::SpotMode::InnerOuter => {
            let ramp = light.outerAngle - light.innerAngle;
            light.outerAngle < PRECISE_CONE || (ramp > 0.0 && ramp < PRECISE_RAMP)
        }
    };
    if light.kind == LightType::Spot && narrow {
        kind |= KIND_PRECISE_SPOT;
    }
    // Squares of lengths over about 1e19 overflow f32.
    if light.kind != LightType::Directional && (light.pos.distance(bounds.centre) + bounds.radius) / frame.unit > 1e18 {
        kind |= KIND_FAR;
    }
    kind
}

/// Whether an object's specular exponent needs pow_cos (see [`PRECISE_EXPONENT`]).
pub(crate) fn precise_specular(model: Model, material: &lighting::Material) -> bool {
    let exponent = if model == Model::BlinnPhong { material.blinnShininess } else { material.shininess };
    exponent > PRECISE_EXPONENT
}
