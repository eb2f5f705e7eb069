//! The SPIR-V of every stage in `glsl/`, compiled by build.rs and embedded in the binary.

include!(concat!(env!("OUT_DIR"), "/shaders.rs"));
