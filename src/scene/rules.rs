//! The rules every scene keeps, on plain values: the file loader applies them where it reads a
//! value (and says its line and column), [`super::Scene::validate`] to a scene built or changed
//! in code (and says the field). Each returns the message of the rule broken.

use glam::DVec3;

use super::{Camera, Cone, LightKind, Material, MeshSource, Model, Object, Projection, Scene};
use crate::mesh::Mesh;
use crate::model::texture::Texture;

pub(crate) type Rule = Result<(), String>;

/// The largest colour component: the product of two (a light's colour and a material's) stays
/// below f32's largest value, so the shader never computes inf * 0.
pub(crate) const COLOUR_MAX: f64 = 1e18;

/// Numbers go to the GPU as f32: 0, or a normal f32 (no overflow to inf, no flush to 0).
const F32_RANGE: &str = "1.2e-38 to 3.4e38";

fn fits_f32(x: f64) -> bool {
    x == 0.0 || (f32::MIN_POSITIVE as f64..=f32::MAX as f64).contains(&x.abs())
}

fn rule(ok: bool, message: impl FnOnce() -> String) -> Rule {
    if ok { Ok(()) } else { Err(message()) }
}

pub(crate) fn finite(x: f64, what: &str) -> Rule {
    rule(x.is_finite(), || format!("{what} must be a finite number, got {x}"))?;
    rule(fits_f32(x), || format!("{what} must be 0 or of magnitude {F32_RANGE} (the GPU computes in f32), got {x:e}"))
}

pub(crate) fn non_negative(x: f64, what: &str) -> Rule {
    finite(x, what)?;
    rule(x >= 0.0, || format!("{what} must be >= 0, got {x}"))
}

pub(crate) fn within(x: f64, lo: f64, hi: f64, what: &str) -> Rule {
    finite(x, what)?;
    rule((lo..=hi).contains(&x), || format!("{what} must be in [{lo}, {hi}], got {x}"))
}

pub(crate) fn integer(x: i64, lo: i64, hi: i64, what: &str) -> Rule {
    rule((lo..=hi).contains(&x), || format!("{what} must be in {lo}..={hi}, got {x}"))
}

pub(crate) fn vector(v: DVec3, what: &str) -> Rule {
    let v = v.to_array();
    rule(v.iter().all(|c| c.is_finite()), || format!("{what} must be three finite numbers, got {v:?}"))?;
    rule(v.iter().all(|&c| fits_f32(c)), || format!("{what} components must be 0 or of magnitude {F32_RANGE} (the GPU computes in f32), got {v:?}"))
}

pub(crate) fn nonzero_vector(v: DVec3, what: &str) -> Rule {
    vector(v, what)?;
    rule(v.length_squared() > 0.0, || format!("{what} must not be the zero vector"))
}

/// A colour: components >= 0 and <= `max`.
pub(crate) fn color(v: DVec3, max: f64, what: &str) -> Rule {
    vector(v, what)?;
    rule(v.to_array().iter().all(|c| (0.0..=max).contains(c)), || {
        if max < COLOUR_MAX {
            format!("{what} components must be in [0, {max}], got {:?}", v.to_array())
        } else if v.min_element() < 0.0 {
            format!("{what} components must be >= 0, got {:?}", v.to_array())
        } else {
            format!("{what} components must be at most 1e18 (a light's colour times a material's must stay finite in f32), got {:?}", v.to_array())
        }
    })
}

pub(crate) use super::{ERROR_BUDGET_RANGE as ERROR_BUDGET, LIGHT_CULL_THRESHOLD_RANGE as LIGHT_CULL_THRESHOLD, SILHOUETTE_BUDGET_RANGE as SILHOUETTE_BUDGET};

pub(crate) fn samples(n: i64) -> Rule {
    rule([1, 2, 4, 8].contains(&n), || format!("samples must be 1, 2, 4 or 8, got {n}"))
}

pub(crate) fn attenuation(v: DVec3) -> Rule {
    vector(v, "attenuation")?;
    rule(v.min_element() >= 0.0, || format!("attenuation a, b, c must each be >= 0, got {:?}", v.to_array()))?;
    rule(v.max_element() > 0.0, || "attenuation a, b, c must not all be zero (1/(a + b d + c d^2))".into())
}

pub(crate) fn inner_outer(inner: f64, outer: f64) -> Rule {
    within(outer, 0.0, 90.0, "outer_angle")?;
    within(inner, 0.0, 90.0, "inner_angle")?;
    rule(inner <= outer, || format!("inner_angle ({inner}) must not exceed outer_angle ({outer})"))
}

pub(crate) fn cutoff(cutoff: f64) -> Rule {
    finite(cutoff, "cutoff")?;
    rule((0.0..=90.0).contains(&cutoff) || cutoff == 180.0, || format!("cutoff must be in [0, 90] degrees, or 180 for a point light; got {cutoff}"))
}

pub(crate) fn scale(v: DVec3) -> Rule {
    vector(v, "scale")?;
    rule(v.to_array().iter().all(|c| *c != 0.0), || "scale components must be non-zero (a zero scale has no normal matrix)".into())
}

/// The eye and the target: apart enough, in f64, for the view direction to be one.
pub(crate) fn view(eye: DVec3, target: DVec3) -> Rule {
    rule(eye != target, || "target must differ from eye".into())?;
    let (distance, far_out) = ((target - eye).length(), eye.abs().max_element().max(target.abs().max_element()));
    rule(distance >= 1e-9 * far_out, || {
        format!("target is {distance:e} from eye, too close for points {far_out:e} from the origin: the view direction would be rounding noise (keep them at least 1e-9 of that apart)")
    })
}

/// The up vector (`given`: the file named one) against the view direction.
pub(crate) fn up(up: DVec3, view: DVec3, given: bool) -> Rule {
    if given {
        nonzero_vector(up, "up")?;
    }
    let parallel = up.normalize().cross(view.normalize()).length() < 1e-9;
    match given {
        true => rule(!parallel, || "up must not be parallel to the view direction (target - eye)".into()),
        false => rule(!parallel, || "the view direction is parallel to the default up (+Y); give [camera] up".into()),
    }
}

pub(crate) fn fov_y(x: f64, height: u32) -> Rule {
    finite(x, "fov_y")?;
    rule(x > 0.0 && x < 180.0, || format!("fov_y must be in (0, 180) degrees, got {x}"))?;
    let narrowest = Camera::narrowest_fov_y(height);
    rule(x >= narrowest, || {
        format!("fov_y = {x:e} degrees over {height} pixels is finer than f32 resolves (the triangles would crack or vanish): at least {narrowest:e}")
    })
}

pub(crate) fn near(x: f64) -> Rule {
    finite(x, "near")?;
    rule(x > 0.0, || format!("near must be > 0, got {x}"))
}

pub(crate) fn far(x: f64, near: f64) -> Rule {
    finite(x, "far")?;
    rule(x > near, || format!("far must be greater than near ({near}), got {x}"))
}

pub(crate) fn ymag(y: f64) -> Rule {
    finite(y, "ymag")?;
    rule(y > 0.0, || format!("ymag must be > 0, got {y}"))
}

/// A broken rule's message, with the field it is about.
fn at(field: &str) -> impl FnOnce(String) -> (String, String) + '_ {
    move |message| (field.to_string(), message)
}

/// Every rule, over a whole scene: the first broken one, with the field it is about
/// (`lights[1].attenuation`).
pub(crate) fn scene(scene: &Scene, contents: Contents) -> Result<(), (String, String)> {
    let o = &scene.output;
    integer(o.width as i64, 1, 16384, "width").map_err(at("output.width"))?;
    integer(o.height as i64, 1, 16384, "height").map_err(at("output.height"))?;
    samples(o.samples as i64).map_err(at("output.samples"))?;
    if let Some(budget) = o.error_budget {
        within(budget, ERROR_BUDGET.0, ERROR_BUDGET.1, "error_budget").map_err(at("output.error_budget"))?;
    }
    within(o.silhouette_budget, SILHOUETTE_BUDGET.0, SILHOUETTE_BUDGET.1, "silhouette_budget").map_err(at("output.silhouette_budget"))?;
    color(o.background, 1.0, "background").map_err(at("output.background"))?;
    camera(&scene.camera, o.height).map_err(|(field, m)| (format!("camera.{field}"), m))?;
    let s = &scene.shading;
    color(s.global_ambient, COLOUR_MAX, "global_ambient").map_err(at("shading.global_ambient"))?;
    within(s.light_cull_threshold, LIGHT_CULL_THRESHOLD.0, LIGHT_CULL_THRESHOLD.1, "light_cull_threshold").map_err(at("shading.light_cull_threshold"))?;
    integer(s.toon.bands as i64, 1, 256, "toon bands").map_err(at("shading.toon.bands"))?;
    within(s.toon.edge_thickness, 0.0, 1.0, "edge_thickness").map_err(at("shading.toon.edge_thickness"))?;
    within(s.toon.specular_cutoff, 0.0, 1.0, "specular_cutoff").map_err(at("shading.toon.specular_cutoff"))?;
    color(s.gooch.cool, 1.0, "cool").map_err(at("shading.gooch.cool"))?;
    color(s.gooch.warm, 1.0, "warm").map_err(at("shading.gooch.warm"))?;
    within(s.gooch.alpha, 0.0, 1.0, "alpha").map_err(at("shading.gooch.alpha"))?;
    within(s.gooch.beta, 0.0, 1.0, "beta").map_err(at("shading.gooch.beta"))?;
    let max = super::MAX_LIGHTS;
    if scene.lights.len() > max {
        return Err(("lights".into(), format!("at most {max} lights (MAX_LIGHTS); the scene has {}", scene.lights.len())));
    }
    for (i, light) in scene.lights.iter().enumerate() {
        let field = |name: &str| format!("lights[{i}].{name}");
        let (position, direction, cone) = match light.kind {
            LightKind::Point { position } => (Some(position), None, None),
            LightKind::Directional { direction } => (None, Some(direction), None),
            LightKind::Spot { position, direction, cone } => (Some(position), Some(direction), Some(cone)),
        };
        position.map_or(Ok(()), |p| vector(p, "position")).map_err(|m| (field("position"), m))?;
        direction.map_or(Ok(()), |d| nonzero_vector(d, "direction")).map_err(|m| (field("direction"), m))?;
        match cone {
            Some(Cone::InnerOuter { inner, outer }) => inner_outer(inner, outer).map_err(|m| (field("cone"), m))?,
            Some(Cone::Exponent { cutoff: c, exponent }) => {
                cutoff(c).map_err(|m| (field("cutoff"), m))?;
                non_negative(exponent, "exponent").map_err(|m| (field("exponent"), m))?;
            }
            None => {}
        }
        for (value, name) in [(light.ambient, "ambient"), (light.diffuse, "diffuse"), (light.specular, "specular")] {
            color(value, COLOUR_MAX, name).map_err(|m| (field(name), m))?;
        }
        attenuation(light.attenuation).map_err(|m| (field("attenuation"), m))?;
    }
    for (i, object) in scene.objects.iter().enumerate() {
        self::object(object, contents).map_err(|(name, m)| (format!("objects[{i}].{name}"), m))?;
    }
    term(scene).map_err(at("output.term"))
}

/// `[output] term` fits the scene: a factor is of one light, and only the models that sum the
/// lecture's equation have its terms.
pub(crate) fn term(scene: &Scene) -> Rule {
    let term = scene.output.term;
    if term == super::Term::Full {
        return Ok(());
    }
    let name = term.name();
    if term.is_factor() && scene.lights.len() > 1 {
        return Err(format!(
            "term \"{name}\" is a factor of one light and the scene has {} lights: pick one with `light = K` in [output] (--light K), K from 1",
            scene.lights.len()
        ));
    }
    if let Some((i, model)) = scene.objects.iter().map(|o| o.model(&scene.shading)).enumerate().find(|(_, m)| matches!(m, Model::Gooch | Model::Unlit)) {
        return Err(format!(
            "term \"{name}\": object {i} is shaded {}, which is not a sum of the equation's terms (they are phong's, blinn-phong's and toon's)",
            model.name()
        ));
    }
    Ok(())
}

/// Whether `c` is a camera a scene of `height` pixels may have.
pub(crate) fn camera_ok(c: &Camera, height: u32) -> bool {
    camera(c, height).is_ok()
}

fn camera(c: &Camera, height: u32) -> Result<(), (String, String)> {
    vector(c.eye, "eye").map_err(at("eye"))?;
    vector(c.target, "target").map_err(at("target"))?;
    view(c.eye, c.target).map_err(at("target"))?;
    up(c.up, c.target - c.eye, true).map_err(at("up"))?;
    match c.projection {
        Projection::Perspective => fov_y(c.fov_y, height).map_err(at("fov_y"))?,
        Projection::Orthographic { ymag: y } => {
            ymag(y).map_err(at("ymag"))?;
            if c.far.is_none() {
                return Err(("far".into(), "an orthographic camera needs `far` (its depth range cannot be infinite)".into()));
            }
        }
    }
    near(c.near).map_err(at("near"))?;
    c.far.map_or(Ok(()), |f| far(f, c.near)).map_err(at("far"))
}

fn object(o: &Object, contents: Contents) -> Result<(), (String, String)> {
    match &o.mesh {
        MeshSource::Model(data) => {
            if contents == Contents::Checked {
                mesh(&data.mesh).map_err(at("mesh"))?;
            }
            rule(data.centre.is_finite() && data.radius.is_finite() && data.radius >= 0.0, || {
                format!("the mesh's bounding sphere must be finite, got centre {:?} and radius {}", data.centre.to_array(), data.radius)
            })
            .map_err(at("mesh"))?;
        }
        builtin => {
            let what = format!("segments of a {}", builtin.name());
            integer(o.segments as i64, builtin.min_segments() as i64, super::MAX_SEGMENTS as i64, &what).map_err(at("segments"))?;
        }
    }
    if let (Some(t), Contents::Checked) = (&o.texture, contents) {
        texture(t).map_err(at("texture"))?;
    }
    rule(o.placement.is_finite(), || "placement must be a finite matrix".into()).map_err(at("placement"))?;
    material(&o.material).map_err(|(name, m)| (format!("material.{name}"), m))?;
    vector(o.translation, "translation").map_err(at("translation"))?;
    vector(o.rotation, "rotation").map_err(at("rotation"))?;
    scale(o.scale).map_err(at("scale"))
}

/// Whether a scene's meshes and textures are checked through, or taken as they were when
/// checked before (`Drawable::update` draws the meshes and textures it prepared, not the
/// scene's).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Contents {
    Checked,
    AsPrepared,
}

/// A mesh as the GPU draws it and the references cast rays against it: whole triangles, each
/// index a vertex, one normal (and colour and texture coordinate, where there are any) per
/// vertex, every number finite.
pub(crate) fn mesh(m: &Mesh) -> Rule {
    let n = m.positions.len();
    rule(n <= u32::MAX as usize, || format!("{n} vertices: at most {} are indexed by u32", u32::MAX))?;
    rule(m.indices.len() % 3 == 0, || format!("{} indices: three per triangle", m.indices.len()))?;
    rule(m.normals.len() == n, || format!("{} normals for {n} vertices: one per vertex", m.normals.len()))?;
    rule(m.colours.is_empty() || m.colours.len() == n, || format!("{} colours for {n} vertices: one per vertex, or none", m.colours.len()))?;
    rule(m.uvs.is_empty() || m.uvs.len() == n, || format!("{} texture coordinates for {n} vertices: one per vertex, or none", m.uvs.len()))?;
    if let Some(k) = m.indices.iter().position(|&i| i as usize >= n) {
        return Err(format!("index {} at position {k} is beyond the {n} vertices", m.indices[k]));
    }
    let finite = |values: &[f32]| values.iter().all(|v| v.is_finite());
    rule(finite(m.positions.as_flattened()), || "a position is not finite".into())?;
    rule(finite(m.normals.as_flattened()), || "a normal is not finite".into())?;
    rule(finite(m.colours.as_flattened()), || "a colour is not finite".into())?;
    rule(finite(m.uvs.as_flattened()), || "a texture coordinate is not finite".into())
}

/// A texture's mip chain: level 0 at least 1 x 1 and at most 16384 on a side, each level half
/// the one before (rounded down, at least 1), and 4 bytes a texel.
pub(crate) fn texture(t: &Texture) -> Rule {
    let Some(base) = t.levels.first() else { return Err("a texture needs at least one level".into()) };
    let side = 1..=16384;
    rule(side.contains(&base.width) && side.contains(&base.height), || {
        format!("a {}x{} texture: each side is 1 to 16384 texels", base.width, base.height)
    })?;
    for (i, level) in t.levels.iter().enumerate() {
        let want = ((base.width >> i).max(1), (base.height >> i).max(1));
        rule((level.width, level.height) == want, || format!("level {i} is {}x{}, not {}x{}", level.width, level.height, want.0, want.1))?;
        let bytes = 4 * level.width as usize * level.height as usize;
        rule(level.rgba.len() == bytes, || format!("level {i} holds {} bytes, not the {bytes} of its texels", level.rgba.len()))?;
        if want == (1, 1) && i + 1 < t.levels.len() {
            return Err(format!("{} levels: the chain ends at 1x1, level {i}", t.levels.len()));
        }
    }
    Ok(())
}

fn material(m: &Material) -> Result<(), (String, String)> {
    for (value, name) in [(m.ambient, "ambient"), (m.diffuse, "diffuse"), (m.specular, "specular"), (m.emission, "emission")] {
        color(value, COLOUR_MAX, name).map_err(at(name))?;
    }
    if let Some(surface) = m.surface {
        color(surface, COLOUR_MAX, "surface").map_err(at("surface"))?;
    }
    non_negative(m.shininess, "shininess").map_err(at("shininess"))?;
    m.blinn_shininess.map_or(Ok(()), |b| non_negative(b, "blinn_shininess")).map_err(at("blinn_shininess"))
}
