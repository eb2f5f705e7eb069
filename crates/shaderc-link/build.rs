//! Finds the system's shaderc pieces (see src/lib.rs) and names them to the linker.

use std::path::{Path, PathBuf};

/// The archives after `libshaderc_combined.a`, in the order they resolve each other.
const ARCHIVES: [&str; 9] =
    ["shaderc_combined", "glslang", "MachineIndependent", "OSDependent", "GenericCodeGen", "OGLCompiler", "SPIRV", "SPIRV-Tools-opt", "SPIRV-Tools"];

fn main() {
    println!("cargo:rerun-if-env-changed=SHADERC_LIB_DIR");
    if std::env::var_os("CARGO_FEATURE_FROM_SOURCE").is_some() {
        return;
    }
    let Some(dir) = folders().into_iter().find(|dir| ARCHIVES.iter().all(|a| dir.join(format!("lib{a}.a")).is_file())) else {
        return;
    };
    for archive in ARCHIVES {
        println!("cargo:rerun-if-changed={}", dir.join(format!("lib{archive}.a")).display());
    }
    println!("cargo:rustc-link-search=native={}", dir.display());
    for archive in ARCHIVES {
        println!("cargo:rustc-link-lib=static={archive}");
    }
}

/// Where shaderc-sys looks for a system shaderc on Linux: SHADERC_LIB_DIR, else the
/// distribution's library folder for the target (Debian's multiarch name, then /usr/lib).
fn folders() -> Vec<PathBuf> {
    if let Some(dir) = std::env::var_os("SHADERC_LIB_DIR") {
        return vec![PathBuf::from(dir)];
    }
    if std::env::var("CARGO_CFG_TARGET_OS").as_deref() != Ok("linux") {
        return Vec::new();
    }
    let arch = std::env::var("CARGO_CFG_TARGET_ARCH").unwrap_or_default();
    let arch = if arch == "x86" { "i386".to_string() } else { arch };
    let multiarch = format!("/usr/lib/{arch}-linux-gnu");
    [multiarch.as_str(), "/usr/lib", "/usr/lib64"].iter().map(|d| Path::new(d).to_path_buf()).collect()
}
