//! Nothing to call: depending on this crate (and naming it, `use vkshade_shaderc_link as _;`)
//! links the system's shaderc with what it needs, where a distribution ships it in pieces.
//!
//! shaderc-sys, without building from source, links the system's `libshaderc_combined.a`
//! (with `prefer-static-linking`). Debian's and Ubuntu's hold shaderc alone: glslang's and
//! SPIRV-Tools' archives (`glslang-dev`, `spirv-tools`) must follow it on the link line. Where
//! they are there, this crate's build script names them, after the combined library again (so
//! that the order holds wherever rustc places this crate's libraries); elsewhere it names
//! nothing, and shaderc-sys's own search (or its build from source) is what links.

extern crate link_cplusplus;
