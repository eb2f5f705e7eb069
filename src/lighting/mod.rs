//! The f64 twin of `glsl/lighting.glsl`: the same structs, the same functions in the same order,
//! evaluated in double precision. It is the oracle the GPU is tested against.
//!
//! Names follow the lecture (and the GLSL): `La`, `Ld`, `Ls` for a light's intensities, `Ka`,
//! `Kd`, `Ks` for a material's coefficients.
#![allow(non_snake_case)]

use glam::DVec3;

use crate::scene;

pub use crate::scene::MAX_LIGHTS;

/// `uLight[i].type`, as in the lecture's switch.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum LightType {
    Point = 1,
    Directional = 2,
    Spot = 3,
}

/// `uLight[i].spotMode`: the lecture's two spotlight approaches.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SpotMode {
    InnerOuter = 0,
    Exponent = 1,
}

/// The GLSL `Light` (angles in radians).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Light {
    pub La: DVec3,
    pub kind: LightType,
    pub Ld: DVec3,
    pub innerAngle: f64,
    pub Ls: DVec3,
    pub outerAngle: f64,
    pub att: DVec3,
    pub cosCutoff: f64,
    pub pos: DVec3,
    pub exponent: f64,
    pub dir: DVec3,
    pub spotMode: SpotMode,
}

/// The GLSL `Material`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Material {
    pub Ka: DVec3,
    pub shininess: f64,
    pub Kd: DVec3,
    pub Ks: DVec3,
    pub Ke: DVec3,
}

impl Light {
    /// The uniform a scene light becomes. A spot light with `cutoff = 180` is a point light, as
    /// the lecture says (and as OpenGL's fixed pipeline did).
    pub fn from_scene(light: &scene::Light) -> Light {
        let mut out = Light {
            La: light.ambient,
            kind: LightType::Point,
            Ld: light.diffuse,
            innerAngle: 0.0,
            Ls: light.specular,
            outerAngle: 0.0,
            att: light.attenuation,
            cosCutoff: -1.0,
            pos: DVec3::ZERO,
            exponent: 0.0,
            dir: DVec3::ZERO,
            spotMode: SpotMode::InnerOuter,
        };
        match light.kind {
            scene::LightKind::Point { position } => out.pos = position,
            scene::LightKind::Directional { direction } => {
                out.kind = LightType::Directional;
                out.dir = direction;
            }
            scene::LightKind::Spot { position, cone: scene::Cone::Exponent { cutoff: 180.0, .. }, .. } => {
                out.pos = position;
            }
            scene::LightKind::Spot { position, direction, cone } => {
                out.kind = LightType::Spot;
                out.pos = position;
                out.dir = direction;
                match cone {
                    scene::Cone::InnerOuter { inner, outer } => {
                        out.innerAngle = inner.to_radians();
                        out.outerAngle = outer.to_radians();
                    }
                    scene::Cone::Exponent { cutoff, exponent } => {
                        out.spotMode = SpotMode::Exponent;
                        out.cosCutoff = cutoff.to_radians().cos();
                        out.exponent = exponent;
                    }
                }
            }
        }
        out
    }
}

impl Material {
    pub fn from_scene(m: &scene::Material) -> Material {
        Material { Ka: m.ambient, shininess: m.shininess, Kd: m.diffuse, Ks: m.specular, Ke: m.emission }
    }
}

/// `normalize()` of a zero vector is NaN: a light or the eye exactly on the surface gives one.
pub fn safe_normalize(x: DVec3) -> DVec3 {
    let len2 = x.dot(x);
    if len2 > 1e-30 { x / len2.sqrt() } else { DVec3::ZERO }
}

/// `pow(0, 0)` is undefined in GLSL: shininess 0 (or spot exponent 0) means the factor is 1.
pub fn clamped_pow(x: f64, e: f64) -> f64 {
    if e == 0.0 { 1.0 } else { x.max(0.0).powf(e) }
}

/// 1/(a + b d + c d^2); a = 0 with the light on the surface would divide by zero.
pub fn attenuation(light: &Light, d: f64) -> f64 {
    let k = light.att;
    1.0 / (k.x + k.y * d + k.z * d * d).max(1e-6)
}

/// GLSL's `reflect(i, n) = i - 2 (n.i) n`.
pub fn reflect(i: DVec3, n: DVec3) -> DVec3 {
    i - 2.0 * n.dot(i) * n
}

/// (Ia, Id, Is) = (Ka La, Kd Ld max(l.n, 0), Ks Ls max(r.v, 0)^alpha) for the unit vector l.
pub fn phong_terms(light: &Light, m: &Material, l: DVec3, n: DVec3, v: DVec3) -> (DVec3, DVec3, DVec3) {
    let dotLN = l.dot(n);
    let Ia = light.La * m.Ka;
    let Id = light.Ld * m.Kd * dotLN.max(0.0);
    let mut Is = DVec3::ZERO;
    // The slide lets specular leak onto the side facing away from the light: gate it on l.n > 0.
    if dotLN > 0.0 {
        let r = reflect(-l, n); // r = 2 (l.n) n - l
        Is = light.Ls * m.Ks * clamped_pow(r.dot(v), m.shininess);
    }
    (Ia, Id, Is)
}

pub fn point_light(light: &Light, m: &Material, p: DVec3, n: DVec3, v: DVec3) -> DVec3 {
    let l = safe_normalize(light.pos - p);
    let (Ia, Id, Is) = phong_terms(light, m, l, n, v);
    let dist = (light.pos - p).length();
    attenuation(light, dist) * (Id + Is) + Ia
}

pub fn directional_light(light: &Light, m: &Material, _p: DVec3, n: DVec3, v: DVec3) -> DVec3 {
    let l = safe_normalize(-light.dir);
    let (Ia, Id, Is) = phong_terms(light, m, l, n, v);
    Id + Is + Ia
}

/// The spotlight's falloff for the unit vector l from the point to the light.
pub fn spot_falloff(light: &Light, l: DVec3) -> f64 {
    let cosAngle = l.dot(safe_normalize(-light.dir));
    if light.spotMode == SpotMode::Exponent {
        return if cosAngle >= light.cosCutoff { clamped_pow(cosAngle, light.exponent) } else { 0.0 };
    }
    // acos is undefined outside [-1, 1], where rounding can put cosAngle.
    let angle = cosAngle.clamp(-1.0, 1.0).acos();
    let (inner, outer) = (light.innerAngle, light.outerAngle);
    // inner == outer divides zero by zero: the cone gets a hard edge.
    if outer <= inner {
        return if angle <= outer { 1.0 } else { 0.0 };
    }
    ((outer - angle) / (outer - inner)).clamp(0.0, 1.0)
}

pub fn spotlight(light: &Light, m: &Material, p: DVec3, n: DVec3, v: DVec3) -> DVec3 {
    let l = safe_normalize(light.pos - p);
    let (Ia, Id, Is) = phong_terms(light, m, l, n, v);
    let dist = (light.pos - p).length();
    attenuation(light, dist) * spot_falloff(light, l) * (Id + Is) + Ia
}

/// I = Ke + Ka I_a' + the sum over lights, clamped to [0, 1]; n and v are unit vectors.
pub fn phong_illumination(lights: &[Light], global_ambient: DVec3, m: &Material, p: DVec3, n: DVec3, v: DVec3) -> DVec3 {
    let mut color = m.Ke + m.Ka * global_ambient;
    for light in lights {
        color += match light.kind {
            LightType::Point => point_light(light, m, p, n, v),
            LightType::Directional => directional_light(light, m, p, n, v),
            LightType::Spot => spotlight(light, m, p, n, v),
        };
    }
    color.clamp(DVec3::ZERO, DVec3::ONE)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn light(kind: LightType) -> Light {
        Light {
            La: DVec3::splat(0.1),
            kind,
            Ld: DVec3::ONE,
            innerAngle: 0.2,
            Ls: DVec3::ONE,
            outerAngle: 0.3,
            att: DVec3::X,
            cosCutoff: -1.0,
            pos: DVec3::new(0.0, 2.0, 0.0),
            exponent: 0.0,
            dir: DVec3::NEG_Y,
            spotMode: SpotMode::InnerOuter,
        }
    }

    const M: Material = Material { Ka: DVec3::ONE, shininess: 10.0, Kd: DVec3::splat(0.5), Ks: DVec3::splat(0.5), Ke: DVec3::ZERO };

    #[test]
    fn head_on_point_light_is_ambient_plus_diffuse_plus_full_specular() {
        let c = point_light(&light(LightType::Point), &M, DVec3::ZERO, DVec3::Y, DVec3::Y);
        assert!((c - DVec3::splat(0.1 + 0.5 + 0.5)).length() < 1e-12, "{c}");
    }

    #[test]
    fn no_specular_leak_behind_the_light() {
        // Light below the surface, eye along the mirror direction of the slide's leaking r.
        let mut l = light(LightType::Point);
        l.pos = DVec3::new(0.0, -2.0, 0.0);
        let c = point_light(&l, &M, DVec3::ZERO, DVec3::Y, DVec3::Y);
        assert!((c - DVec3::splat(0.1)).length() < 1e-12, "{c}");
    }

    #[test]
    fn stiff_inputs_stay_finite() {
        let mut l = light(LightType::Spot);
        l.pos = DVec3::ZERO; // light on the surface
        l.att = DVec3::new(0.0, 1.0, 0.0); // a = 0
        l.innerAngle = 0.3; // inner == outer
        let mut m = M;
        for shininess in [0.0, 1e-9, 1e9, f64::MAX] {
            m.shininess = shininess;
            for p in [DVec3::ZERO, DVec3::new(0.0, 1e-300, 0.0), DVec3::new(1e300, 0.0, 0.0)] {
                let c = phong_illumination(&[l, light(LightType::Point)], DVec3::ZERO, &m, p, DVec3::Y, DVec3::ZERO);
                assert!(c.is_finite(), "{c} for shininess {shininess} at {p}");
            }
        }
    }

    #[test]
    fn spot_inner_outer_is_linear_in_the_angle() {
        let l = light(LightType::Spot);
        let at = |angle: f64| spot_falloff(&l, DVec3::new(angle.sin(), angle.cos(), 0.0));
        assert_eq!(at(0.1), 1.0);
        assert!((at(0.25) - 0.5).abs() < 1e-12);
        assert_eq!(at(0.35), 0.0);
    }
}
