//! The `#[repr(C)]` twins of the uniform blocks in `glsl/lighting.glsl`, with std140 padding
//! written out and their sizes and offsets checked at compile time. `tests/gpu_layout.rs` reads
//! them back through the GPU to check that the shader sees each field where it is written here.

use std::mem::{offset_of, size_of};

use bytemuck::{Pod, Zeroable};
use glam::{DMat3, DMat4, DVec3};

use crate::lighting::{self, MAX_LIGHTS};

fn v3(v: DVec3) -> [f32; 3] {
    v.as_vec3().to_array()
}

/// GLSL `Light` (96 bytes: six rows of vec3 + scalar).
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Pod, Zeroable)]
pub struct LightStd140 {
    pub la: [f32; 3],
    pub kind: i32,
    pub ld: [f32; 3],
    pub inner_angle: f32,
    pub ls: [f32; 3],
    pub outer_angle: f32,
    pub att: [f32; 3],
    pub cos_cutoff: f32,
    pub pos: [f32; 3],
    pub exponent: f32,
    pub dir: [f32; 3],
    pub spot_mode: i32,
}

/// GLSL `LightBlock`, binding 0.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Pod, Zeroable)]
pub struct LightBlock {
    pub lights: [LightStd140; MAX_LIGHTS],
    pub global_ambient: [f32; 3],
    pub num_lights: i32,
}

/// GLSL `Material` (64 bytes).
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Pod, Zeroable)]
pub struct MaterialStd140 {
    pub ka: [f32; 3],
    pub shininess: f32,
    pub kd: [f32; 3],
    pub _pad0: f32,
    pub ks: [f32; 3],
    pub _pad1: f32,
    pub ke: [f32; 3],
    pub _pad2: f32,
}

/// GLSL `ObjectBlock`, binding 1. A std140 mat3 is three vec4 columns.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Pod, Zeroable)]
pub struct ObjectBlock {
    pub model_view_projection: [[f32; 4]; 4],
    pub model: [[f32; 4]; 4],
    pub normal: [[f32; 4]; 3],
    pub viewpoint: [f32; 3],
    pub _pad0: f32,
    pub material: MaterialStd140,
}

const _: () = {
    assert!(size_of::<LightStd140>() == 96);
    assert!(offset_of!(LightStd140, ld) == 16);
    assert!(offset_of!(LightStd140, dir) == 80);
    assert!(offset_of!(LightStd140, spot_mode) == 92);
    assert!(offset_of!(LightBlock, global_ambient) == 96 * MAX_LIGHTS);
    assert!(offset_of!(LightBlock, num_lights) == 96 * MAX_LIGHTS + 12);
    assert!(size_of::<LightBlock>() == 96 * MAX_LIGHTS + 16);
    assert!(size_of::<MaterialStd140>() == 64);
    assert!(offset_of!(ObjectBlock, model) == 64);
    assert!(offset_of!(ObjectBlock, normal) == 128);
    assert!(offset_of!(ObjectBlock, viewpoint) == 176);
    assert!(offset_of!(ObjectBlock, material) == 192);
    assert!(size_of::<ObjectBlock>() == 256);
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
            cos_cutoff: l.cosCutoff as f32,
            pos: v3(l.pos),
            exponent: l.exponent as f32,
            dir: v3(l.dir),
            spot_mode: l.spotMode as i32,
        }
    }
}

impl LightBlock {
    pub fn new(lights: &[lighting::Light], global_ambient: DVec3) -> Self {
        let mut block = LightBlock { global_ambient: v3(global_ambient), num_lights: lights.len() as i32, ..Default::default() };
        for (slot, light) in block.lights.iter_mut().zip(lights) {
            *slot = light.into();
        }
        block
    }
}

impl From<&lighting::Material> for MaterialStd140 {
    fn from(m: &lighting::Material) -> Self {
        MaterialStd140 { ka: v3(m.Ka), shininess: m.shininess as f32, kd: v3(m.Kd), ks: v3(m.Ks), ke: v3(m.Ke), ..Default::default() }
    }
}

impl ObjectBlock {
    pub fn new(view_projection: DMat4, model: DMat4, normal: DMat3, viewpoint: DVec3, material: &lighting::Material) -> Self {
        let n = normal.as_mat3();
        ObjectBlock {
            model_view_projection: (view_projection * model).as_mat4().to_cols_array_2d(),
            model: model.as_mat4().to_cols_array_2d(),
            normal: [n.x_axis.extend(0.0).to_array(), n.y_axis.extend(0.0).to_array(), n.z_axis.extend(0.0).to_array()],
            viewpoint: v3(viewpoint),
            material: material.into(),
            ..Default::default()
        }
    }
}
