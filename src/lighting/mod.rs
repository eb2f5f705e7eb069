//! The f64 twin of `glsl/lighting.glsl`: the same structs, the same functions in the same order,
//! evaluated in double precision. It is the oracle the GPU is tested against.
//!
//! Names follow the lecture (and the GLSL): `La`, `Ld`, `Ls` for a light's intensities, `Ka`,
//! `Kd`, `Ks` for a material's coefficients.
#![allow(non_snake_case)]

use glam::DVec3;

use crate::scene::{self, GoochMix, Model, Term};

pub use crate::scene::MAX_LIGHTS;

/// `uLight[i].type`, as in the lecture's switch.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum LightType {
    /// `POINT_LIGHT`.
    Point = 1,
    /// `DIRECTIONAL_LIGHT`.
    Directional = 2,
    /// `SPOT_LIGHT`.
    Spot = 3,
}

/// `uLight[i].spotMode`: the lecture's two spotlight approaches.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SpotMode {
    /// Full inside the inner angle, none outside the outer, linear between.
    InnerOuter = 0,
    /// `cos^exponent` inside the cutoff.
    Exponent = 1,
}

/// The GLSL `Light` (angles in radians).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Light {
    /// The light's ambient intensity.
    pub La: DVec3,
    /// `type`.
    pub kind: LightType,
    /// The light's diffuse intensity.
    pub Ld: DVec3,
    /// The spot's inner half-angle, radians.
    pub innerAngle: f64,
    /// The light's specular intensity.
    pub Ls: DVec3,
    /// The spot's outer half-angle, radians.
    pub outerAngle: f64,
    /// a, b, c of 1/(a + b d + c d^2).
    pub att: DVec3,
    /// The spot cutoff half-angle (exponent approach), radians.
    pub cutoff: f64,
    /// Position (point, spot).
    pub pos: DVec3,
    /// The spot exponent.
    pub exponent: f64,
    /// The unit direction the light travels (normalised here, in f64).
    pub dir: DVec3,
    /// Which spotlight approach.
    pub spotMode: SpotMode,
    /// The cosines of `innerAngle`, `outerAngle` and `cutoff`, which the shader's faster path
    /// compares with (the twin itself compares the angles).
    pub cosInner: f64,
    /// See `cosInner`.
    pub cosOuter: f64,
    /// See `cosInner`.
    pub cosCutoff: f64,
}

/// The GLSL `Material`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Material {
    /// Ambient reflection coefficient.
    pub Ka: DVec3,
    /// Phong's alpha.
    pub shininess: f64,
    /// Diffuse reflection coefficient.
    pub Kd: DVec3,
    /// Blinn-Phong's beta.
    pub blinnShininess: f64,
    /// Specular reflection coefficient.
    pub Ks: DVec3,
    /// Emission.
    pub Ke: DVec3,
    /// Gooch's (and unlit's) surface colour.
    pub surfaceColour: DVec3,
}

/// The GLSL `SceneBlock`, plus `MODEL`, the specialization constant that picks the model.
#[derive(Clone, Debug, PartialEq)]
pub struct SceneUniforms {
    /// The lights, in the scene's order (a pipeline's slots pick from them).
    pub uLight: Vec<Light>,
    /// The global ambient I_a'.
    pub uGlobalAmbient: DVec3,
    /// Gooch's cool colour.
    pub uCoolColour: DVec3,
    /// Gooch's alpha.
    pub uAlpha: f64,
    /// Gooch's warm colour.
    pub uWarmColour: DVec3,
    /// Gooch's beta.
    pub uBeta: f64,
    /// Toon edge thickness.
    pub uEdgeThickness: f64,
    /// Toon specular cutoff.
    pub uSpecularCutoff: f64,
    /// Toon bands.
    pub uNumOfThresholds: f64,
    /// Gooch's mix of l.n.
    pub uGoochMix: GoochMix,
    /// The model (`MODEL` in the shader).
    pub MODEL: Model,
    /// The whole equation or one part of it (`TERM` in the shader).
    pub TERM: Term,
}

impl SceneUniforms {
    /// The uniforms of `scene`, as the renderer fills them (in f64).
    pub fn from_scene(scene: &scene::Scene) -> SceneUniforms {
        let shading = &scene.shading;
        SceneUniforms {
            uLight: scene.lights.iter().map(Light::from_scene).collect(),
            uGlobalAmbient: shading.global_ambient,
            uCoolColour: shading.gooch.cool,
            uAlpha: shading.gooch.alpha,
            uWarmColour: shading.gooch.warm,
            uBeta: shading.gooch.beta,
            uEdgeThickness: shading.toon.edge_thickness,
            uSpecularCutoff: shading.toon.specular_cutoff,
            uNumOfThresholds: shading.toon.bands as f64,
            uGoochMix: shading.gooch.mix,
            MODEL: shading.model,
            TERM: scene.output.term,
        }
    }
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
            cutoff: std::f64::consts::PI,
            pos: DVec3::ZERO,
            exponent: 0.0,
            dir: DVec3::ZERO,
            spotMode: SpotMode::InnerOuter,
            cosInner: 1.0,
            cosOuter: 1.0,
            cosCutoff: -1.0,
        };
        match light.kind {
            scene::LightKind::Point { position } => out.pos = position,
            scene::LightKind::Directional { direction } => {
                out.kind = LightType::Directional;
                out.dir = direction.normalize();
            }
            scene::LightKind::Spot { position, cone: scene::Cone::Exponent { cutoff: 180.0, .. }, .. } => {
                out.pos = position;
            }
            scene::LightKind::Spot { position, direction, cone } => {
                out.kind = LightType::Spot;
                out.pos = position;
                out.dir = direction.normalize();
                match cone {
                    scene::Cone::InnerOuter { inner, outer } => {
                        out.innerAngle = inner.to_radians();
                        out.outerAngle = outer.to_radians();
                    }
                    scene::Cone::Exponent { cutoff, exponent } => {
                        out.spotMode = SpotMode::Exponent;
                        out.cutoff = cutoff.to_radians();
                        out.exponent = exponent;
                    }
                }
            }
        }
        (out.cosInner, out.cosOuter, out.cosCutoff) = (out.innerAngle.cos(), out.outerAngle.cos(), out.cutoff.cos());
        out
    }
}

impl Material {
    /// The material at a point with vertex colour `c`: GLSL's `material_Ka()`, `material_Kd()`
    /// and `surface_colour()`, Ka, Kd and the surface colour times it.
    pub fn with_vertex_colour(&self, c: DVec3) -> Material {
        Material { Ka: self.Ka * c, Kd: self.Kd * c, surfaceColour: self.surfaceColour * c, ..*self }
    }

    /// The material's coefficients, Blinn-Phong's beta resolved.
    pub fn from_scene(m: &scene::Material) -> Material {
        Material {
            Ka: m.ambient,
            shininess: m.shininess,
            Kd: m.diffuse,
            blinnShininess: m.blinn_phong_exponent(),
            Ks: m.specular,
            Ke: m.emission,
            surfaceColour: m.surface_colour(),
        }
    }
}

/// The smallest normal f32: where the shader's arithmetic ends, and so the twin's guards.
pub const FLT_MIN: f64 = f32::MIN_POSITIVE as f64;

/// `normalize()` of a zero vector is NaN: a light or the eye exactly on the surface gives one.
/// The shader scales `x` by its largest component first, because its f32 `dot(x, x)` under- or
/// overflows for lengths below 1e-19 or above 1e19; the twin does the same.
pub fn safe_normalize(x: DVec3) -> DVec3 {
    let m = x.abs().max_element();
    if m >= FLT_MIN {
        let y = x / m;
        y / y.length()
    } else {
        DVec3::ZERO
    }
}

/// `length()` with the same scaling.
pub fn safe_length(x: DVec3) -> f64 {
    let m = x.abs().max_element();
    if m >= FLT_MIN { m * (x / m).length() } else { 0.0 }
}

/// The second half of `spot_falloff()`: the falloff at `angle` (radians) from the spot's axis,
/// `cos_pow` giving cos(angle)^exponent for the exponent approach. Light culling takes the same
/// rule at the smallest angle an object can be seen at (`render/cull.rs`).
pub fn cone_falloff(light: &Light, angle: f64, cos_pow: impl FnOnce() -> f64) -> f64 {
    if light.spotMode == SpotMode::Exponent {
        return if angle <= light.cutoff { cos_pow() } else { 0.0 };
    }
    let (inner, outer) = (light.innerAngle, light.outerAngle);
    // inner == outer divides zero by zero: the cone gets a hard edge.
    if outer <= inner {
        return if angle <= outer { 1.0 } else { 0.0 };
    }
    ((outer - angle) / (outer - inner)).clamp(0.0, 1.0)
}

/// `max(cos(theta), 0)^e` for the angle theta between `a` and `b` (any lengths, not zero), with
/// `pow(0, 0) = 1`: the slide's `pow(max(dot(a, b), 0), e)`. Near theta = 0 the shader takes
/// sin^2 from the cross product, where a dot product near 1 would step in rings, and
/// cos^e = exp(e/2 log(1 - sin^2)); the twin uses the same form (in f64, `ln_1p` is exact).
pub fn pow_cos(a: DVec3, b: DVec3, e: f64) -> f64 {
    if e == 0.0 {
        return 1.0;
    }
    let ab2 = a.length_squared() * b.length_squared();
    let c = a.dot(b) / ab2.sqrt();
    // Also when c is NaN: a zero vector has no angle (the shader's select does the same).
    if c.is_nan() || c <= 0.0 {
        return 0.0;
    }
    let s2 = (a.cross(b).length_squared() / ab2).min(1.0);
    if s2 < 0.5 { (0.5 * e * (-s2).ln_1p()).exp() } else { c.powf(e) }
}

/// The ambient light of the whole scene on a material, `Ke + Ka I_a' + sum of Ka La` (under a
/// term, that term's part of it): what the specialised pipelines add once (`uAmbient`) instead
/// of per light.
pub fn folded_ambient(u: &SceneUniforms, m: &Material) -> DVec3 {
    let (emission, ka) = ambient_parts(u, m);
    emission + ka
}

/// [`folded_ambient`] without the emission: `uAmbientKa`, what a vertex colour multiplies.
pub fn folded_ambient_ka(u: &SceneUniforms, m: &Material) -> DVec3 {
    ambient_parts(u, m).1
}

/// The emission, and the ambient light that Ka multiplies, of `u.TERM`.
fn ambient_parts(u: &SceneUniforms, m: &Material) -> (DVec3, DVec3) {
    let lights = u.uLight.iter().fold(DVec3::ZERO, |sum, light| sum + light.La * m.Ka);
    match u.TERM {
        Term::Full => (m.Ke, m.Ka * u.uGlobalAmbient + lights),
        Term::Emission => (m.Ke, DVec3::ZERO),
        Term::GlobalAmbient => (DVec3::ZERO, m.Ka * u.uGlobalAmbient),
        Term::Ambient => (DVec3::ZERO, lights),
        _ => (DVec3::ZERO, DVec3::ZERO),
    }
}

/// GLSL's `reflect(i, n) = i - 2 (n.i) n`.
pub fn reflect(i: DVec3, n: DVec3) -> DVec3 {
    i - 2.0 * n.dot(i) * n
}

/// GLSL's `mix(x, y, a)`.
pub fn mix(x: DVec3, y: DVec3, a: f64) -> DVec3 {
    x * (1.0 - a) + y * a
}

/// The shader's view of its uniforms for one object: `uLight[]` and the rest of the scene
/// block in `u`, and `uMaterial`. Its methods are the GLSL functions, in the same order.
pub struct Shader<'a> {
    /// The scene block's uniforms.
    pub u: &'a SceneUniforms,
    /// The object's material.
    pub uMaterial: &'a Material,
}

impl Shader<'_> {
    /// 1/(a + b d + c d^2); a = 0 with the light on the surface makes the sum 0. Below the
    /// smallest normal f32, where the shader's sum underflows, the sum is taken as that.
    pub fn attenuation(&self, i: usize, d: f64) -> f64 {
        let k = self.u.uLight[i].att;
        1.0 / (k.x + k.y * d + k.z * d * d).max(FLT_MIN)
    }

    /// Phong's max(r.v, 0)^alpha, or Blinn-Phong's max(n.h, 0)^beta; toon uses (n.h)^shininess.
    pub fn specular_factor(&self, l: DVec3, n: DVec3, v: DVec3) -> f64 {
        let m = self.uMaterial;
        if matches!(self.u.MODEL, Model::BlinnPhong | Model::Toon) {
            // pow_cos needs only h's direction: l + v itself. l = -v makes it zero: h is
            // undefined, and there is no highlight.
            let h = l + v;
            let exponent = if self.u.MODEL == Model::Toon { m.shininess } else { m.blinnShininess };
            return if h.length_squared() > 0.0 { pow_cos(n, h, exponent) } else if exponent == 0.0 { 1.0 } else { 0.0 };
        }
        let r = reflect(-l, n); // r = 2 (l.n) n - l
        pow_cos(r, v, m.shininess)
    }

    /// (Ia, Id, Is) = (Ka La, Kd Ld max(l.n, 0), Ks Ls (specular factor)) for the unit vector l.
    pub fn phong_terms(&self, i: usize, l: DVec3, n: DVec3, v: DVec3) -> (DVec3, DVec3, DVec3) {
        let (light, m) = (&self.u.uLight[i], self.uMaterial);
        let dotLN = l.dot(n);
        let mut diffuseFactor = dotLN.max(0.0);
        if self.u.MODEL == Model::Toon {
            // The slide's thresholdFactor: the diffuse term in uNumOfThresholds bands.
            diffuseFactor = (diffuseFactor * self.u.uNumOfThresholds).floor() / self.u.uNumOfThresholds;
        }
        let Ia = light.La * m.Ka;
        let Id = light.Ld * m.Kd * diffuseFactor;
        let mut Is = DVec3::ZERO;
        // The slide lets specular leak onto the side facing away from the light: gate it on l.n > 0.
        if dotLN > 0.0 {
            let specularFactor = self.specular_factor(l, n, v);
            if self.u.MODEL != Model::Toon || specularFactor > self.u.uSpecularCutoff {
                Is = light.Ls * m.Ks * specularFactor;
            }
        }
        (Ia, Id, Is)
    }

    /// GLSL `light_terms`: light `i`'s part of the sum, `att spot (Id + Is) + Ia`, or under
    /// `TERM` one term of it.
    pub fn light_terms(&self, att: f64, spot: f64, (l, n, v): (DVec3, DVec3, DVec3), (Ia, Id, Is): (DVec3, DVec3, DVec3)) -> DVec3 {
        match self.u.TERM {
            Term::Full => att * spot * (Id + Is) + Ia,
            Term::Ambient => Ia,
            Term::Diffuse => att * spot * Id,
            Term::Specular => att * spot * Is,
            Term::Attenuation => DVec3::splat(att),
            Term::Spot => DVec3::splat(spot),
            Term::NDotL => DVec3::splat(n.dot(l)),
            Term::RDotV => DVec3::splat(reflect(-l, n).dot(v)),
            Term::NDotH => DVec3::splat(n.dot(safe_normalize(l + v))),
            // Emission, global ambient and the normal are no light's.
            _ => DVec3::ZERO,
        }
    }

    /// GLSL `point_light(i, p, n, v)`: light `i`'s attenuated ambient, diffuse and specular at `p`.
    pub fn point_light(&self, i: usize, p: DVec3, n: DVec3, v: DVec3) -> DVec3 {
        let light = &self.u.uLight[i];
        let l = safe_normalize(light.pos - p);
        let terms = self.phong_terms(i, l, n, v);
        let dist = safe_length(light.pos - p);
        self.light_terms(self.attenuation(i, dist), 1.0, (l, n, v), terms)
    }

    /// GLSL `directional_light(i, p, n, v)`: light `i`'s ambient, diffuse and specular.
    pub fn directional_light(&self, i: usize, _p: DVec3, n: DVec3, v: DVec3) -> DVec3 {
        let l = -self.u.uLight[i].dir; // dir is a unit vector
        let terms = self.phong_terms(i, l, n, v);
        self.light_terms(1.0, 1.0, (l, n, v), terms)
    }

    /// The spotlight's falloff for the unit vector l from the point to the light. The angle to
    /// the axis is atan2(|l x a|, l.a), as in the shader (where acos fails for tiny cones).
    pub fn spot_falloff(&self, i: usize, l: DVec3) -> f64 {
        let light = &self.u.uLight[i];
        let axis = -light.dir; // a unit vector
        // l = 0 (the light at the point) has no angle: taken as on the axis.
        let angle = if l.length_squared() > 0.0 { l.cross(axis).length().atan2(l.dot(axis)) } else { 0.0 };
        cone_falloff(light, angle, || pow_cos(l, axis, light.exponent))
    }

    /// GLSL `spotlight(i, p, n, v)`: light `i`'s attenuated, cone-weighted terms at `p`.
    pub fn spotlight(&self, i: usize, p: DVec3, n: DVec3, v: DVec3) -> DVec3 {
        let light = &self.u.uLight[i];
        let l = safe_normalize(light.pos - p);
        let terms = self.phong_terms(i, l, n, v);
        let dist = safe_length(light.pos - p);
        self.light_terms(self.attenuation(i, dist), self.spot_falloff(i, l), (l, n, v), terms)
    }

    /// GLSL `light_factors(i, p)`: the unit vector l from `p` to light `i`, its attenuation and
    /// its spotlight falloff (what mixed rate evaluates at the vertices).
    pub fn light_factors(&self, i: usize, p: DVec3) -> (DVec3, f64, f64) {
        let light = &self.u.uLight[i];
        if light.kind == LightType::Directional {
            return (-light.dir, 1.0, 1.0);
        }
        let l = safe_normalize(light.pos - p);
        let att = self.attenuation(i, safe_length(light.pos - p));
        let spot = if light.kind == LightType::Spot { self.spot_falloff(i, l) } else { 1.0 };
        (l, att, spot)
    }

    /// I = Ke + Ka I_a' + the sum over lights, clamped to [0, 1] (a term is not clamped); n
    /// and v are unit vectors.
    pub fn phong_illumination(&self, p: DVec3, n: DVec3, v: DVec3) -> DVec3 {
        let m = self.uMaterial;
        let shows = |term: Term| if self.u.TERM == Term::Full || self.u.TERM == term { 1.0 } else { 0.0 };
        let mut color = shows(Term::Emission) * m.Ke + shows(Term::GlobalAmbient) * m.Ka * self.u.uGlobalAmbient;
        for (i, light) in self.u.uLight.iter().enumerate() {
            color += match light.kind {
                LightType::Point => self.point_light(i, p, n, v),
                LightType::Directional => self.directional_light(i, p, n, v),
                LightType::Spot => self.spotlight(i, p, n, v),
            };
        }
        if self.u.TERM == Term::Full { color.clamp(DVec3::ZERO, DVec3::ONE) } else { color }
    }

    /// Gooch's cool-to-warm tone for the key light (light 0; with no light, a headlight).
    pub fn gooch(&self, p: DVec3, n: DVec3, v: DVec3) -> DVec3 {
        let u = self.u;
        let l = match u.uLight.first() {
            None => v,
            Some(light) if light.kind == LightType::Directional => -light.dir,
            Some(light) => safe_normalize(light.pos - p),
        };
        let dotLN = l.dot(n);
        let t = match u.uGoochMix {
            GoochMix::Lecture => dotLN.max(0.0),
            GoochMix::Paper => 0.5 * (1.0 + dotLN),
        };
        let kCool = u.uCoolColour + u.uAlpha * self.uMaterial.surfaceColour;
        let kWarm = u.uWarmColour + u.uBeta * self.uMaterial.surfaceColour;
        mix(kCool, kWarm, t).clamp(DVec3::ZERO, DVec3::ONE)
    }

    /// The scene's model at point p with unit normal n and unit vector v to the eye.
    pub fn illuminate(&self, p: DVec3, n: DVec3, v: DVec3) -> DVec3 {
        match self.u.MODEL {
            _ if self.u.TERM == Term::Normal => 0.5 + 0.5 * n,
            Model::Unlit => self.uMaterial.surfaceColour.clamp(DVec3::ZERO, DVec3::ONE),
            Model::Gooch => self.gooch(p, n, v),
            Model::Toon if self.u.uEdgeThickness > 0.0 && v.dot(n) < self.u.uEdgeThickness => DVec3::ZERO,
            _ => self.phong_illumination(p, n, v),
        }
    }
}

pub mod edges;
#[cfg(test)]
mod tests;
