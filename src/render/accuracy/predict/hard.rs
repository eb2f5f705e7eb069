//! The discontinuities in a surface's lighting that no tessellation removes: a spotlight's hard
//! cone edge, toon's bands, and Phong's specular factor stepping where r.v = 0 at a shininess
//! below [`SPECULAR_STEP`]. Each is said, and Phong interpolation places it per fragment.

use glam::DVec3;

use super::super::surface::Surface;
use crate::lighting::{self, SpotMode};
use crate::scene::Model;

/// The discontinuities in a surface's lighting that no tessellation removes: said, the
/// spotlights' cones (position, axis, cutoff), and which lights they are.
pub(super) fn hard_edges(s: &Surface) -> (Vec<String>, Vec<(DVec3, DVec3, f64)>, Vec<usize>) {
    let (mut hard, mut edges, mut lights) = (Vec::new(), Vec::new(), Vec::new());
    for (i, light) in s.lights().iter().enumerate() {
        if light.kind != lighting::LightType::Spot {
            continue;
        }
        let edge = match light.spotMode {
            // cos^e at the cutoff: what the light drops by there.
            SpotMode::Exponent => light.cutoff < std::f64::consts::PI && light.cosCutoff.max(0.0).powf(light.exponent) * 255.0 > 0.01,
            SpotMode::InnerOuter => light.outerAngle <= light.innerAngle && light.outerAngle < std::f64::consts::PI,
        };
        if edge {
            hard.push(format!("light {}'s cone has a hard edge", i + 1));
            let cutoff = if light.spotMode == SpotMode::Exponent { light.cutoff } else { light.outerAngle };
            edges.push((light.pos, -light.dir, cutoff));
            lights.push(i);
        }
    }
    if s.model() == Model::Toon {
        hard.push("toon's bands are hard edges".into());
    }
    (hard, edges, lights)
}

/// Phong's specular factor max(r.v, 0)^alpha rises from 0 at r.v = 0 to half its height within
/// r.v < 0.5^(1 / alpha): below this exponent, within a thousandth of r.v, a step.
const SPECULAR_STEP: f64 = 0.1;

/// The lights whose specular term steps where r.v = 0 (Phong at a shininess above 0 and below
/// [`SPECULAR_STEP`], with a specular term): said, as a hard edge.
pub(super) fn specular_steps(s: &Surface) -> (Vec<String>, Vec<usize>) {
    let alpha = s.material().shininess;
    if s.model() != Model::Phong || !(alpha > 0.0 && alpha < SPECULAR_STEP) {
        return (Vec::new(), Vec::new());
    }
    let lights: Vec<usize> = (0..s.lights().len()).filter(|&i| (s.lights()[i].Ls * s.material().Ks).max_element() > 0.0).collect();
    let said = lights.iter().map(|i| format!("light {}'s specular steps where r.v = 0 (shininess {alpha} below {SPECULAR_STEP}), a hard edge", i + 1)).collect();
    (said, lights)
}
