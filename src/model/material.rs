//! A glTF material (PBR metallic-roughness) as the lecture's classic one.
//!
//! The mapping (docs/models.md):
//! - `Kd = base * (1 - metallic)`: metals have no diffuse light;
//! - `Ks = 0.04 * (1 - metallic) + base * metallic`: the Fresnel reflectance at normal incidence
//!   (F0), 4 % for dielectrics and the base colour for metals;
//! - Blinn-Phong's exponent `2 / alpha^2 - 2` with `alpha = roughness^2` (the exponent whose
//!   lobe matches a Beckmann distribution of that roughness), at least 1 and at most 1e6, and
//!   Phong's a quarter of it (r.v falls about four times as fast as n.h);
//! - `Ka = Kd`, lit by the scene's ambient light;
//! - `Ke = emissiveFactor * KHR_materials_emissive_strength`;
//! - the surface colour of unlit shading (`KHR_materials_unlit`) is the base colour.

use glam::DVec3;

use crate::scene::Material;

/// The classic material of glTF `material` (the file's default material where None).
pub fn classic(material: &gltf::Material) -> Material {
    let pbr = material.pbr_metallic_roughness();
    let [r, g, b, _] = pbr.base_color_factor();
    from_pbr(
        DVec3::new(r as f64, g as f64, b as f64),
        pbr.metallic_factor() as f64,
        pbr.roughness_factor() as f64,
        DVec3::from_array(material.emissive_factor().map(f64::from)) * material.emissive_strength().unwrap_or(1.0) as f64,
    )
}

/// The mapping above, from the PBR parameters.
pub fn from_pbr(base: DVec3, metallic: f64, roughness: f64, emission: DVec3) -> Material {
    let (metallic, roughness) = (metallic.clamp(0.0, 1.0), roughness.clamp(0.0, 1.0));
    let diffuse = base * (1.0 - metallic);
    let specular = DVec3::splat(0.04 * (1.0 - metallic)) + base * metallic;
    let alpha = roughness * roughness;
    let blinn = (2.0 / (alpha * alpha).max(2e-6) - 2.0).clamp(1.0, 1e6);
    Material {
        ambient: diffuse,
        diffuse,
        specular,
        shininess: blinn / 4.0,
        blinn_shininess: Some(blinn),
        emission,
        surface: Some(base),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn dielectrics_are_diffuse_and_metals_are_specular() {
        let red = DVec3::new(0.8, 0.1, 0.1);
        let plastic = from_pbr(red, 0.0, 0.5, DVec3::ZERO);
        assert_eq!(plastic.diffuse, red);
        assert_eq!(plastic.specular, DVec3::splat(0.04));
        // roughness 0.5: alpha 0.25, 2 / 0.0625 - 2 = 30.
        assert!((plastic.blinn_shininess.unwrap() - 30.0).abs() < 1e-12);
        assert!((plastic.shininess - 7.5).abs() < 1e-12);
        let gold = from_pbr(DVec3::new(1.0, 0.78, 0.34), 1.0, 0.0, DVec3::ZERO);
        assert_eq!(gold.diffuse, DVec3::ZERO);
        assert_eq!(gold.specular, DVec3::new(1.0, 0.78, 0.34));
        assert!((gold.blinn_shininess.unwrap() - 1e6).abs() <= 2.0);
        // Fully rough: the broadest lobe, not a factor of 1 everywhere (exponent 0).
        assert_eq!(from_pbr(red, 0.0, 1.0, DVec3::ZERO).blinn_shininess, Some(1.0));
    }
}
