//! The renderer's shader stages: the SPIR-V of every stage in `glsl/`, compiled by build.rs and
//! embedded in the binary, or (feature `runtime-glsl`) GLSL read from a folder at run time and
//! compiled in the process (`vk::Folder`), so that an edited `lighting.glsl` needs no rebuild.

include!(concat!(env!("OUT_DIR"), "/shaders.rs"));

/// `glsl/lighting.glsl`, the lecture's model with vkshade's uniform blocks and specialisation
/// constants, for an engine's own shaders to include (`docs/engine.md`).
pub const LIGHTING_GLSL: &str = include_str!("../../glsl/lighting.glsl");

/// The embedded SPIR-V of a stage of `glsl/` by its file name (`phong.frag`).
pub fn embedded(name: &str) -> Option<&'static [u32]> {
    STAGES.iter().find(|s| s.0 == name).map(|s| s.1)
}
