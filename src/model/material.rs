//! A glTF material (PBR metallic-roughness) as the file gives it: the factors the scene maps to
//! the lecture's classic material (`scene::materials::from_pbr`, docs/models.md).

use glam::DVec3;

/// A glTF material's factors.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Pbr {
    /// `baseColorFactor`'s RGB.
    pub base: DVec3,
    /// `metallicFactor`.
    pub metallic: f64,
    /// `roughnessFactor`.
    pub roughness: f64,
    /// `emissiveFactor` times `KHR_materials_emissive_strength`.
    pub emission: DVec3,
}

/// The factors of glTF `material` (the file's default material where it has none).
pub fn of(material: &gltf::Material) -> Pbr {
    let pbr = material.pbr_metallic_roughness();
    let [r, g, b, _] = pbr.base_color_factor();
    Pbr {
        base: DVec3::new(r as f64, g as f64, b as f64),
        metallic: pbr.metallic_factor() as f64,
        roughness: pbr.roughness_factor() as f64,
        emission: DVec3::from_array(material.emissive_factor().map(f64::from)) * material.emissive_strength().unwrap_or(1.0) as f64,
    }
}
