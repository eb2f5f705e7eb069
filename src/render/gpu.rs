//! The `#[repr(C)]` twins of the uniform blocks in `glsl/lighting.glsl`, with std140 padding
//! written out and their sizes and offsets checked at compile time. `tests/gpu_layout.rs` reads
//! them back through the GPU to check that the shader sees each field where it is written here.

use std::mem::{offset_of, size_of};

use bytemuck::{Pod, Zeroable};
use glam::{DMat4, DVec3};

use super::Bounds;
use crate::lighting::{self, MAX_LIGHTS};
use crate::scene::Object;
use crate::scene::GoochMix;

fn v3(v: DVec3) -> [f32; 3] {
    v.as_vec3().to_array()
}

/// GLSL `Light` (112 bytes: six rows of vec3 + scalar, then the three cosines).
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Pod, Zeroable)]
pub struct LightStd140 {
    /// `La`, offset 0.
    pub la: [f32; 3],
    /// `type`: 1 point, 2 directional, 3 spot (`LightType`).
    pub kind: i32,
    /// `Ld`, offset 16.
    pub ld: [f32; 3],
    /// `innerAngle`, radians.
    pub inner_angle: f32,
    /// `Ls`, offset 32.
    pub ls: [f32; 3],
    /// `outerAngle`, radians.
    pub outer_angle: f32,
    /// `att`: a, b, c of 1/(a + b d + c d^2), for distances in the object's lighting frame.
    pub att: [f32; 3],
    /// `cutoff`, radians.
    pub cutoff: f32,
    /// `pos`, in the object's lighting frame ([`LightingFrame`]).
    pub pos: [f32; 3],
    /// `exponent`.
    pub exponent: f32,
    /// `dir`: the unit direction the light travels.
    pub dir: [f32; 3],
    /// `spotMode`: 0 inner/outer, 1 exponent (`SpotMode`).
    pub spot_mode: i32,
    /// `cosInner`: cos of `innerAngle`, in f64 on the host.
    pub cos_inner: f32,
    /// `cosOuter`.
    pub cos_outer: f32,
    /// `cosCutoff`.
    pub cos_cutoff: f32,
    /// Padding to a 16-byte multiple.
    pub _pad: f32,
}

/// GLSL `SceneBlock`, binding 0: the lights and the models' parameters.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Pod, Zeroable)]
pub struct SceneBlock {
    /// `uLight[MAX_LIGHTS]`: slot i is the object's i-th lit light (its plan's slots), offset 0.
    pub lights: [LightStd140; MAX_LIGHTS],
    /// `uGlobalAmbient`, offset 784.
    pub global_ambient: [f32; 3],
    /// `uNumLights`: the slots in use.
    pub num_lights: i32,
    /// `uCoolColour` (Gooch).
    pub cool_colour: [f32; 3],
    /// `uAlpha` (Gooch).
    pub alpha: f32,
    /// `uWarmColour` (Gooch).
    pub warm_colour: [f32; 3],
    /// `uBeta` (Gooch).
    pub beta: f32,
    /// `uEdgeThickness` (toon).
    pub edge_thickness: f32,
    /// `uSpecularCutoff` (toon).
    pub specular_cutoff: f32,
    /// `uNumOfThresholds` (toon bands).
    pub num_of_thresholds: f32,
    /// `uGoochMix`: 0 the paper's t = (1 + l.n) / 2, 1 the lecture's max(l.n, 0).
    pub gooch_mix: i32,
}

/// GLSL `Material` (80 bytes).
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Pod, Zeroable)]
pub struct MaterialStd140 {
    /// `Ka`, offset 0.
    pub ka: [f32; 3],
    /// `shininess`: Phong's alpha.
    pub shininess: f32,
    /// `Kd`, offset 16.
    pub kd: [f32; 3],
    /// `blinnShininess`: Blinn-Phong's beta.
    pub blinn_shininess: f32,
    /// `Ks`, offset 32.
    pub ks: [f32; 3],
    /// Padding.
    pub _pad0: f32,
    /// `Ke`, offset 48.
    pub ke: [f32; 3],
    /// Padding.
    pub _pad1: f32,
    /// `surfaceColour`, offset 64.
    pub surface_colour: [f32; 3],
    /// Padding.
    pub _pad2: f32,
}

/// GLSL `ObjectBlock`, binding 1. A std140 mat3 is three vec4 columns.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Pod, Zeroable)]
pub struct ObjectBlock {
    /// `uModelViewProjectionMatrix`: object to clip space (reversed Z), offset 0.
    pub model_view_projection: [[f32; 4]; 4],
    /// `uModelMatrix`: object to its lighting frame, offset 64.
    pub model: [[f32; 4]; 4],
    /// `uNormalMatrix`: transpose(inverse(M)), scaled to a largest entry of 1, offset 128.
    pub normal: [[f32; 4]; 3],
    /// `uViewpoint`: the eye in the lighting frame, offset 176.
    pub viewpoint: [f32; 3],
    /// Padding.
    pub _pad0: f32,
    /// `uMaterial`, offset 192.
    pub material: MaterialStd140,
    /// `uAmbient`: Ke + Ka I_a' + Σᵢ Ka Laᵢ, folded in f64, offset 272.
    pub ambient: [f32; 3],
    /// Padding.
    pub _pad1: f32,
    /// `uAmbientKa`: the same without Ke (what a vertex colour multiplies), offset 288.
    pub ambient_ka: [f32; 3],
    /// Padding.
    pub _pad2: f32,
    /// Per light slot, Kd Ld and Ks Ls (a std140 vec3 array: 16 bytes an element).
    pub kd_ld: [[f32; 4]; MAX_LIGHTS],
    /// `uKsLs[MAX_LIGHTS]`: per slot, Ks Ls, offset 416.
    pub ks_ls: [[f32; 4]; MAX_LIGHTS],
}

const _: () = {
    assert!(size_of::<LightStd140>() == 112);
    assert!(offset_of!(LightStd140, ld) == 16);
    assert!(offset_of!(LightStd140, dir) == 80);
    assert!(offset_of!(LightStd140, spot_mode) == 92);
    assert!(offset_of!(LightStd140, cos_inner) == 96);
    assert!(offset_of!(LightStd140, cos_cutoff) == 104);
    assert!(offset_of!(SceneBlock, global_ambient) == 112 * MAX_LIGHTS);
    assert!(offset_of!(SceneBlock, num_lights) == 112 * MAX_LIGHTS + 12);
    assert!(offset_of!(SceneBlock, cool_colour) == 112 * MAX_LIGHTS + 16);
    assert!(offset_of!(SceneBlock, edge_thickness) == 112 * MAX_LIGHTS + 48);
    assert!(size_of::<SceneBlock>() == 112 * MAX_LIGHTS + 64);
    assert!(offset_of!(MaterialStd140, blinn_shininess) == 28);
    assert!(offset_of!(MaterialStd140, surface_colour) == 64);
    assert!(size_of::<MaterialStd140>() == 80);
    assert!(offset_of!(ObjectBlock, model) == 64);
    assert!(offset_of!(ObjectBlock, normal) == 128);
    assert!(offset_of!(ObjectBlock, viewpoint) == 176);
    assert!(offset_of!(ObjectBlock, material) == 192);
    assert!(offset_of!(ObjectBlock, ambient) == 272);
    assert!(offset_of!(ObjectBlock, ambient_ka) == 288);
    assert!(offset_of!(ObjectBlock, kd_ld) == 304);
    assert!(offset_of!(ObjectBlock, ks_ls) == 304 + 16 * MAX_LIGHTS);
    assert!(size_of::<ObjectBlock>() == 304 + 32 * MAX_LIGHTS);
};

impl From<&lighting::Light> for LightStd140 {
    fn from(l: &lighting::Light) -> Self {
        LightStd140 {
            la: v3(l.La),
            kind: l.kind as i32,
            ld: v3(l.Ld),
            inner_angle: l.innerAngle as f32,
            ls: v3(l.Ls),
            outer_angle: l.outerAngle as f32,
            att: v3(l.att),
            cutoff: l.cutoff as f32,
            pos: v3(l.pos),
            exponent: l.exponent as f32,
            dir: v3(l.dir),
            spot_mode: l.spotMode as i32,
            cos_inner: l.cosInner as f32,
            cos_outer: l.cosOuter as f32,
            cos_cutoff: l.cosCutoff as f32,
            _pad: 0.0,
        }
    }
}

/// An object's lighting frame: world axes, the origin at the object's own origin, and lengths in
/// units of the power of two nearest the object's size (a scaling that is exact in floating
/// point). There the object's points, and the vectors to its lights and the eye, are numbers
/// near 1 however large, small or far from the world origin the scene is, so the shader can
/// square them in f32. The renderer moves everything there in f64.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LightingFrame {
    /// The frame's origin (world): the object's bounding sphere's centre.
    pub origin: DVec3,
    /// World length of one unit of the frame.
    pub unit: f64,
}

impl LightingFrame {
    /// The lighting frame of `object`.
    pub fn of(object: &Object) -> LightingFrame {
        let bounds = Bounds::of(object);
        LightingFrame { origin: bounds.centre, unit: 2f64.powi(bounds.radius.log2().round() as i32) }
    }

    /// A world point in the frame.
    pub fn point(&self, p: DVec3) -> DVec3 {
        (p - self.origin) / self.unit
    }

    /// World to frame.
    pub fn matrix(&self) -> DMat4 {
        DMat4::from_scale(DVec3::splat(1.0 / self.unit)) * DMat4::from_translation(-self.origin)
    }

    /// A light's a, b, c for distances in frame units (d_world = unit d), kept finite in f32
    /// (a sum that overflows is an attenuation of 0 either way).
    pub fn attenuation(&self, k: DVec3) -> DVec3 {
        let f32_max = f32::MAX as f64;
        DVec3::new(k.x, (k.y * self.unit).min(f32_max), (k.z * self.unit * self.unit).min(f32_max))
    }
}

impl SceneBlock {
    /// The block of one object: the scene's lights `lights` (indices, in slot order) in the
    /// object's lighting frame, moved there in f64 before they are rounded to f32.
    pub fn new(u: &lighting::SceneUniforms, lights: &[usize], frame: &LightingFrame) -> Self {
        let mut block = SceneBlock {
            global_ambient: v3(u.uGlobalAmbient),
            num_lights: lights.len() as i32,
            cool_colour: v3(u.uCoolColour),
            alpha: u.uAlpha as f32,
            warm_colour: v3(u.uWarmColour),
            beta: u.uBeta as f32,
            edge_thickness: u.uEdgeThickness as f32,
            specular_cutoff: u.uSpecularCutoff as f32,
            num_of_thresholds: u.uNumOfThresholds as f32,
            gooch_mix: match u.uGoochMix {
                GoochMix::Paper => 0,
                GoochMix::Lecture => 1,
            },
            ..Default::default()
        };
        for (slot, &index) in block.lights.iter_mut().zip(lights) {
            let light = &u.uLight[index];
            *slot = (&lighting::Light { pos: frame.point(light.pos), att: frame.attenuation(light.att), ..*light }).into();
        }
        block
    }
}

impl From<&lighting::Material> for MaterialStd140 {
    fn from(m: &lighting::Material) -> Self {
        MaterialStd140 {
            ka: v3(m.Ka),
            shininess: m.shininess as f32,
            kd: v3(m.Kd),
            blinn_shininess: m.blinnShininess as f32,
            ks: v3(m.Ks),
            ke: v3(m.Ke),
            surface_colour: v3(m.surfaceColour),
            ..Default::default()
        }
    }
}

impl ObjectBlock {
    /// The block of one object, in its lighting frame: the model matrix and the eye are moved
    /// there in f64, and the normal matrix is scaled to a largest entry of 1 (only its
    /// directions matter, and extreme scales would otherwise push normals towards f32's limits).
    /// `ambient`: all ambient light folded, with the emission; `ambient_ka`: without it (what
    /// a vertex colour multiplies); `lights`: the object's light slots, for Kd Ld and Ks Ls.
    pub fn new(
        object: &Object,
        view_projection: DMat4,
        eye: DVec3,
        material: &lighting::Material,
        (ambient, ambient_ka): (DVec3, DVec3),
        lights: &[&lighting::Light],
    ) -> Self {
        let (mut kd_ld, mut ks_ls) = ([[0.0; 4]; MAX_LIGHTS], [[0.0; 4]; MAX_LIGHTS]);
        for ((kd, ks), light) in kd_ld.iter_mut().zip(&mut ks_ls).zip(lights) {
            *kd = (material.Kd * light.Ld).as_vec3().extend(0.0).to_array();
            *ks = (material.Ks * light.Ls).as_vec3().extend(0.0).to_array();
        }
        let (model, normal) = (object.model_matrix(), object.normal_matrix());
        let largest = normal.to_cols_array().iter().fold(0.0f64, |m, x| m.max(x.abs()));
        let n = (normal * (1.0 / largest)).as_mat3();
        let frame = LightingFrame::of(object);
        let model_in_frame = frame.matrix() * model;
        ObjectBlock {
            model_view_projection: (view_projection * model).as_mat4().to_cols_array_2d(),
            model: model_in_frame.as_mat4().to_cols_array_2d(),
            normal: [n.x_axis.extend(0.0).to_array(), n.y_axis.extend(0.0).to_array(), n.z_axis.extend(0.0).to_array()],
            viewpoint: v3(frame.point(eye)),
            material: material.into(),
            ambient: v3(ambient),
            ambient_ka: v3(ambient_ka),
            kd_ld,
            ks_ls,
            ..Default::default()
        }
    }
}
