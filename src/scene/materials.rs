//! The classic OpenGL material table, by name.
//!
//! Sources: the metals and gems are the table of McReynolds & Blythe, *Programming with OpenGL:
//! Advanced Rendering* (SIGGRAPH '96/'97 course notes, "Lighting: parameters for common
//! materials"), the table the lecture reproduces (brass, bronze, polished bronze, chrome,
//! copper). The plastics and rubbers are from the Red Book's `teapots.c` (OpenGL Programming
//! Guide), whose shininess is given as a fraction of 128 and is written here multiplied out.
//! The alpha column of the originals is left out: vkshade draws opaque surfaces.

use glam::DVec3;

use super::Material;
use crate::model::material::Pbr;

/// (name, ambient, diffuse, specular, shininess)
type Row = (&'static str, [f64; 3], [f64; 3], [f64; 3], f64);

#[rustfmt::skip]
const TABLE: &[Row] = &[
    ("brass",           [0.329412, 0.223529, 0.027451], [0.780392, 0.568627, 0.113725], [0.992157, 0.941176, 0.807843], 27.8974),
    ("bronze",          [0.2125, 0.1275, 0.054],        [0.714, 0.4284, 0.18144],       [0.393548, 0.271906, 0.166721], 25.6),
    ("polished_bronze", [0.25, 0.148, 0.06475],         [0.4, 0.2368, 0.1036],          [0.774597, 0.458561, 0.200621], 76.8),
    ("chrome",          [0.25, 0.25, 0.25],             [0.4, 0.4, 0.4],                [0.774597, 0.774597, 0.774597], 76.8),
    ("copper",          [0.19125, 0.0735, 0.0225],      [0.7038, 0.27048, 0.0828],      [0.256777, 0.137622, 0.086014], 12.8),
    ("polished_copper", [0.2295, 0.08825, 0.0275],      [0.5508, 0.2118, 0.066],        [0.580594, 0.223257, 0.0695701], 51.2),
    ("gold",            [0.24725, 0.1995, 0.0745],      [0.75164, 0.60648, 0.22648],    [0.628281, 0.555802, 0.366065], 51.2),
    ("polished_gold",   [0.24725, 0.2245, 0.0645],      [0.34615, 0.3143, 0.0903],      [0.797357, 0.723991, 0.208006], 83.2),
    ("pewter",          [0.105882, 0.058824, 0.113725], [0.427451, 0.470588, 0.541176], [0.333333, 0.333333, 0.521569], 9.84615),
    ("silver",          [0.19225, 0.19225, 0.19225],    [0.50754, 0.50754, 0.50754],    [0.508273, 0.508273, 0.508273], 51.2),
    ("polished_silver", [0.23125, 0.23125, 0.23125],    [0.2775, 0.2775, 0.2775],       [0.773911, 0.773911, 0.773911], 89.6),
    ("emerald",         [0.0215, 0.1745, 0.0215],       [0.07568, 0.61424, 0.07568],    [0.633, 0.727811, 0.633],       76.8),
    ("jade",            [0.135, 0.2225, 0.1575],        [0.54, 0.89, 0.63],             [0.316228, 0.316228, 0.316228], 12.8),
    ("obsidian",        [0.05375, 0.05, 0.06625],       [0.18275, 0.17, 0.22525],       [0.332741, 0.328634, 0.346435], 38.4),
    ("pearl",           [0.25, 0.20725, 0.20725],       [1.0, 0.829, 0.829],            [0.296648, 0.296648, 0.296648], 11.264),
    ("ruby",            [0.1745, 0.01175, 0.01175],     [0.61424, 0.04136, 0.04136],    [0.727811, 0.626959, 0.626959], 76.8),
    ("turquoise",       [0.1, 0.18725, 0.1745],         [0.396, 0.74151, 0.69102],      [0.297254, 0.30829, 0.306678],  12.8),
    ("black_plastic",   [0.0, 0.0, 0.0],                [0.01, 0.01, 0.01],             [0.5, 0.5, 0.5],                32.0),
    ("cyan_plastic",    [0.0, 0.1, 0.06],               [0.0, 0.50980392, 0.50980392],  [0.50196078, 0.50196078, 0.50196078], 32.0),
    ("green_plastic",   [0.0, 0.0, 0.0],                [0.1, 0.35, 0.1],               [0.45, 0.55, 0.45],             32.0),
    ("red_plastic",     [0.0, 0.0, 0.0],                [0.5, 0.0, 0.0],                [0.7, 0.6, 0.6],                32.0),
    ("white_plastic",   [0.0, 0.0, 0.0],                [0.55, 0.55, 0.55],             [0.7, 0.7, 0.7],                32.0),
    ("yellow_plastic",  [0.0, 0.0, 0.0],                [0.5, 0.5, 0.0],                [0.6, 0.6, 0.5],                32.0),
    ("black_rubber",    [0.02, 0.02, 0.02],             [0.01, 0.01, 0.01],             [0.4, 0.4, 0.4],                10.0),
    ("cyan_rubber",     [0.0, 0.05, 0.05],              [0.4, 0.5, 0.5],                [0.04, 0.7, 0.7],               10.0),
    ("green_rubber",    [0.0, 0.05, 0.0],               [0.4, 0.5, 0.4],                [0.04, 0.7, 0.04],              10.0),
    ("red_rubber",      [0.05, 0.0, 0.0],               [0.5, 0.4, 0.4],                [0.7, 0.04, 0.04],              10.0),
    ("white_rubber",    [0.05, 0.05, 0.05],             [0.5, 0.5, 0.5],                [0.7, 0.7, 0.7],                10.0),
    ("yellow_rubber",   [0.05, 0.05, 0.0],              [0.5, 0.5, 0.4],                [0.7, 0.7, 0.04],               10.0),
];

/// The classic material of this name (`brass`, `polished_bronze`, `red_plastic`, ...).
pub fn classic(name: &str) -> Option<Material> {
    TABLE.iter().find(|row| row.0 == name).map(|&(_, ka, kd, ks, shininess)| Material {
        ambient: DVec3::from_array(ka),
        diffuse: DVec3::from_array(kd),
        specular: DVec3::from_array(ks),
        shininess,
        blinn_shininess: None,
        emission: DVec3::ZERO,
        surface: None,
    })
}

/// Every name in the table, in table order.
pub fn names() -> impl Iterator<Item = &'static str> {
    TABLE.iter().map(|row| row.0)
}

/// A glTF material (PBR metallic-roughness) as the lecture's classic one (docs/models.md):
/// - `Kd = base * (1 - metallic)`: metals have no diffuse light;
/// - `Ks = 0.04 * (1 - metallic) + base * metallic`: the Fresnel reflectance at normal incidence
///   (F0), 4 % for dielectrics and the base colour for metals;
/// - Blinn-Phong's exponent `2 / alpha^2 - 2` with `alpha = roughness^2` (the exponent whose
///   lobe matches a Beckmann distribution of that roughness), at least 1 and at most 1e6, and
///   Phong's a quarter of it (r.v falls about four times as fast as n.h);
/// - `Ka = Kd`, lit by the scene's ambient light;
/// - `Ke = emissiveFactor * KHR_materials_emissive_strength`;
/// - the surface colour of unlit shading (`KHR_materials_unlit`) is the base colour.
pub fn from_pbr(pbr: &Pbr) -> Material {
    let Pbr { base, metallic, roughness, emission } = *pbr;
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
    fn the_lecture_table_matches() {
        // The rows the lecture prints (Lighting and Shading, "Same lighting conditions").
        let brass = classic("brass").unwrap();
        assert_eq!(brass.ambient, DVec3::new(0.329412, 0.223529, 0.027451));
        assert_eq!(brass.shininess, 27.8974);
        assert_eq!(classic("copper").unwrap().specular, DVec3::new(0.256777, 0.137622, 0.086014));
        assert_eq!(classic("chrome").unwrap().diffuse, DVec3::splat(0.4));
        assert_eq!(classic("polished_bronze").unwrap().shininess, 76.8);
        assert!(classic("unobtainium").is_none());
    }

    #[test]
    fn names_are_unique_and_values_in_range() {
        let all: Vec<_> = names().collect();
        let mut sorted = all.clone();
        sorted.sort();
        sorted.dedup();
        assert_eq!(all.len(), sorted.len());
        for row in TABLE {
            for c in row.1.iter().chain(&row.2).chain(&row.3) {
                assert!((0.0..=1.0).contains(c), "{}", row.0);
            }
        }
    }

    fn pbr(base: DVec3, metallic: f64, roughness: f64) -> Pbr {
        Pbr { base, metallic, roughness, emission: DVec3::ZERO }
    }

    #[test]
    fn dielectrics_are_diffuse_and_metals_are_specular() {
        let red = DVec3::new(0.8, 0.1, 0.1);
        let plastic = from_pbr(&pbr(red, 0.0, 0.5));
        assert_eq!(plastic.diffuse, red);
        assert_eq!(plastic.specular, DVec3::splat(0.04));
        // roughness 0.5: alpha 0.25, 2 / 0.0625 - 2 = 30.
        assert!((plastic.blinn_shininess.unwrap() - 30.0).abs() < 1e-12);
        assert!((plastic.shininess - 7.5).abs() < 1e-12);
        let gold = from_pbr(&pbr(DVec3::new(1.0, 0.78, 0.34), 1.0, 0.0));
        assert_eq!(gold.diffuse, DVec3::ZERO);
        assert_eq!(gold.specular, DVec3::new(1.0, 0.78, 0.34));
        assert!((gold.blinn_shininess.unwrap() - 1e6).abs() <= 2.0);
        // Fully rough: the broadest lobe, not a factor of 1 everywhere (exponent 0).
        assert_eq!(from_pbr(&pbr(red, 0.0, 1.0)).blinn_shininess, Some(1.0));
    }
}
