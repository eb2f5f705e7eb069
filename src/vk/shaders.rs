//! The SPIR-V of every stage in `glsl/`, compiled by build.rs and embedded in the binary.

include!(concat!(env!("OUT_DIR"), "/shaders.rs"));

/// `glsl/lighting.glsl`, the lecture's model with vkshade's uniform blocks and specialisation
/// constants, for an engine's own shaders to include (`docs/engine.md`).
pub const LIGHTING_GLSL: &str = include_str!("../../glsl/lighting.glsl");
