//! Light culling per object, decided on the CPU in f64: the largest diffuse and specular light
//! a light can add anywhere on an object, from the object's bounding sphere. A light whose
//! bound is small is left out of that object's pipeline; the bounds of all the lights left out
//! of one object add up to at most the threshold, so no pixel changes by more than that (before
//! rounding; the final clamp to [0, 1] can only shrink a difference). Ambient light is never
//! culled: it is folded into one constant per object.

use glam::DVec3;

use crate::lighting::{self, Light, LightType, Material};
use crate::scene::builtin::{TORUS_RING, TORUS_TUBE};
use crate::scene::{MeshSource, Object, Scene};

/// Where an object can be: a sphere around it, and for a plane its one normal.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Bounds {
    /// The sphere's centre, world space.
    pub centre: DVec3,
    /// The sphere's radius.
    pub radius: f64,
    /// A plane's unit normal and a point on it (world space).
    pub plane: Option<(DVec3, DVec3)>,
}

impl Bounds {
    /// The object's bounds, from its mesh's known radius and its transform.
    pub fn of(object: &Object) -> Bounds {
        // The built-in meshes' radii about their origin: sphere 1, cube sqrt(3), plane sqrt(2),
        // torus its ring and tube. Rotation keeps lengths; the largest scale bounds the rest.
        let model = object.model_matrix();
        let (radius, centre) = match &object.mesh {
            MeshSource::Sphere => (1.0, DVec3::ZERO),
            MeshSource::Cube => (3f64.sqrt(), DVec3::ZERO),
            MeshSource::Plane => (2f64.sqrt(), DVec3::ZERO),
            MeshSource::Torus => (TORUS_RING + TORUS_TUBE, DVec3::ZERO),
            MeshSource::Model(data) => (data.radius, data.centre),
        };
        // A matrix stretches no length by more than its Frobenius norm (for the built-in
        // meshes, rotation and scale alone: the largest scale).
        let stretch = match object.mesh {
            MeshSource::Model(_) => glam::DMat3::from_mat4(model).to_cols_array().iter().map(|x| x * x).sum::<f64>().sqrt(),
            _ => object.scale.abs().max_element(),
        };
        let radius = radius * stretch;
        let centre = model.transform_point3(centre);
        let plane = (object.mesh == MeshSource::Plane).then(|| ((object.normal_matrix() * DVec3::Y).normalize(), centre));
        Bounds { centre, radius, plane }
    }
}

/// The spot's falloff at `angle` from its axis (the twin's rule; it falls with the angle).
fn falloff(light: &Light, angle: f64) -> f64 {
    lighting::cone_falloff(light, angle, || if light.exponent == 0.0 { 1.0 } else { angle.cos().max(0.0).powf(light.exponent) })
}

/// Why a light adds little or nothing to an object.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Reason {
    /// Its diffuse and specular light (times the material's) are zero; its ambient is folded.
    NoDirectLight,
    /// It lies behind a plane (l.n <= 0 everywhere on it).
    Behind,
    /// The spot's cone misses the object's bounds.
    OutsideCone,
    /// Attenuation and falloff leave it small there.
    Weak,
}

/// The largest diffuse plus specular light `light` can add at any point within `bounds`, per
/// channel (attenuation at the nearest distance, the spot's falloff at the smallest angle, both
/// factors at 1; zero where the light faces away from all of a plane), and what makes it small.
pub fn largest_contribution(light: &Light, material: &Material, bounds: &Bounds, two_sided: bool) -> (DVec3, Reason) {
    let most = light.Ld * material.Kd + light.Ls * material.Ks;
    if most.max_element() == 0.0 {
        return (DVec3::ZERO, Reason::NoDirectLight);
    }
    if let (Some((normal, on_plane)), false) = (bounds.plane, two_sided) {
        let towards = match light.kind {
            LightType::Directional => -light.dir,
            _ => light.pos - on_plane,
        };
        if towards.dot(normal) <= 0.0 {
            return (DVec3::ZERO, Reason::Behind); // no diffuse, and specular is gated on l.n > 0
        }
    }
    if light.kind == LightType::Directional {
        return (most, Reason::Weak);
    }
    let to_centre = bounds.centre - light.pos;
    let distance = to_centre.length();
    let nearest = (distance - bounds.radius).max(0.0);
    let k = light.att;
    let attenuation = 1.0 / (k.x + k.y * nearest + k.z * nearest * nearest).max(lighting::FLT_MIN);
    let spot = if light.kind == LightType::Spot && distance > bounds.radius {
        let angle = to_centre.cross(light.dir).length().atan2(to_centre.dot(light.dir));
        falloff(light, (angle - (bounds.radius / distance).asin()).max(0.0))
    } else {
        1.0
    };
    (most * attenuation * spot, if spot == 0.0 { Reason::OutsideCone } else { Reason::Weak })
}

/// A light culled from an object: its largest possible contribution there, in 8-bit steps, and
/// why it is small.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Culled {
    /// The light's index in the scene.
    pub light: usize,
    /// The most it could change a pixel of the object, in 8-bit steps.
    pub bound: f64,
    /// Why that is small enough.
    pub reason: Reason,
}

/// Per object of `scene`, the lights culled from it within `[shading] light_cull_threshold`.
pub fn culled_lights(scene: &Scene) -> Vec<Vec<Culled>> {
    let lights: Vec<Light> = scene.lights.iter().map(Light::from_scene).collect();
    scene
        .objects
        .iter()
        .map(|object| {
            let material = Material::from_scene(&object.material);
            let bounds = Bounds::of(object);
            let found: Vec<(f64, Reason)> = lights
                .iter()
                .map(|l| {
                    let (most, reason) = largest_contribution(l, &material, &bounds, object.lit_two_sided(&scene.shading));
                    (255.0 * most.max_element(), reason)
                })
                .collect();
            let steps: Vec<f64> = found.iter().map(|f| f.0).collect();
            choose(&steps, scene.shading.light_cull_threshold)
                .into_iter()
                .map(|i| Culled { light: i, bound: found[i].0, reason: found[i].1 })
                .collect()
        })
        .collect()
}

/// Which of `bounds` (each a light's largest contribution, in 8-bit steps) to leave out: the
/// smallest first, for as long as their sum stays within `threshold`.
pub fn choose(bounds: &[f64], threshold: f64) -> Vec<usize> {
    let mut order: Vec<usize> = (0..bounds.len()).collect();
    order.sort_by(|&a, &b| bounds[a].total_cmp(&bounds[b]));
    let mut sum = 0.0;
    let mut out = Vec::new();
    for i in order {
        sum += bounds[i];
        if sum > threshold {
            break;
        }
        out.push(i);
    }
    out.sort();
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_smallest_bounds_go_first_within_the_threshold() {
        assert_eq!(choose(&[0.3, 0.0, 5.0, 0.15], 0.5), vec![0, 1, 3]);
        assert_eq!(choose(&[0.3, 0.0, 5.0, 0.25], 0.5), vec![1, 3]);
        assert_eq!(choose(&[0.0, 2.0], 0.0), vec![0]);
    }
}
