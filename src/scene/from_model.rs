//! A scene made from a glTF file alone (`vkshade render model.glb`), written as scene-file text
//! so that what is rendered is exactly what `--print-scene` prints (docs/models.md):
//!
//! - the camera: the file's first camera, or the one `camera` names (its index or name),
//!   perspective or orthographic; with none, the framing rule: looking at the centre of the
//!   model's bounding box along -(0.6, 0.5, 1), from where its bounding sphere fills 90 % of a
//!   40-degree vertical field of view;
//! - the lights: the file's `KHR_lights_punctual` lights (at most 7), point and spot with
//!   `Ld = Ls = colour * intensity / 4 pi` (candela to the lecture's intensity, so 4 pi cd lights
//!   a surface facing it 1 unit away with its colour) and inverse-square attenuation (0, 0, 1),
//!   directional with `colour * intensity` (lux), spot cones in degrees with the inner/outer
//!   approach; `range` is not a window here (noted); with no lights, the default rig: a key light
//!   from the camera's upper left and a dim fill from its right, and global ambient 0.1;
//! - the object: the file's default scene (or scene 0), with the file's materials.

use std::f64::consts::PI;
use std::fmt::Write as _;
use std::path::Path;

use glam::{DMat4, DVec3};

use crate::error::{Error, Result};
use super::MAX_LIGHTS;
use crate::model::{self, LightKind as Kind, LoadOptions, Model, ModelCamera};

/// The scene text for the glTF file at `path` (read with `options`), with the camera `camera`
/// names (an index or a name) or the file's first.
pub fn model_scene_text(path: &Path, camera: Option<&str>, options: &LoadOptions) -> Result<String> {
    let model = model::load(path, options)?;
    let fail = |message: String| Error::Model { path: path.display().to_string(), pointer: String::new(), message };
    let chosen = match camera {
        Some(wanted) => {
            let found = model.cameras.iter().find(|c| c.index.to_string() == wanted || c.name.as_deref() == Some(wanted));
            Some(found.ok_or_else(|| fail(format!("no camera \"{wanted}\" (the scene has {})", cameras_list(&model))))?)
        }
        None => model.cameras.first(),
    };
    if model.lights.len() > MAX_LIGHTS {
        return Err(fail(format!("{} lights; vkshade lights at most {MAX_LIGHTS}", model.lights.len())));
    }
    let file = path.file_name().map_or_else(|| path.display().to_string(), |f| f.to_string_lossy().into_owned());
    let mut text = format!("# A scene made from {file} (vkshade render {file} --print-scene).\nformat = 1\n\n");
    let (eye, target, up, fov, near, far, said) = match chosen {
        Some(c) => from_camera(c, &model),
        None => framing(&model),
    };
    writeln!(text, "[camera]  # {said}").unwrap();
    writeln!(text, "eye = {}\ntarget = {}\nup = {}", v(eye), v(target), v(up)).unwrap();
    match chosen.and_then(|c| c.ymag) {
        Some(ymag) => writeln!(text, "projection = \"orthographic\"\nymag = {}\nnear = {}", n(ymag), n(near)).unwrap(),
        None => writeln!(text, "fov_y = {}\nnear = {}", n(fov), n(near)).unwrap(),
    }
    if let Some(far) = far {
        writeln!(text, "far = {}", n(far)).unwrap();
    }
    let forward = (target - eye).normalize();
    let right = forward.cross(up).normalize();
    if model.lights.is_empty() {
        text += "\n[shading]\nglobal_ambient = [0.1, 0.1, 0.1]\n";
        text += "\n[[lights]]  # the default rig: the key light, from the camera's upper left\ntype = \"directional\"\n";
        writeln!(text, "direction = {}\ndiffuse = [0.8, 0.8, 0.8]\nspecular = [0.6, 0.6, 0.6]", v(forward + right * 0.4 - up * 0.6)).unwrap();
        text += "\n[[lights]]  # and the fill, from its right\ntype = \"directional\"\n";
        writeln!(text, "direction = {}\ndiffuse = [0.3, 0.3, 0.3]\nspecular = [0.0, 0.0, 0.0]", v(forward - right * 0.6 + up * 0.2)).unwrap();
    }
    for light in &model.lights {
        let position = light.transform.transform_point3(DVec3::ZERO);
        let direction = light.transform.transform_vector3(DVec3::NEG_Z).normalize();
        let name = light.name.as_deref().unwrap_or("unnamed");
        let per_steradian = if matches!(light.kind, Kind::Directional) { 1.0 } else { 1.0 / (4.0 * PI) };
        let colour = light.color * light.intensity * per_steradian;
        let range = light.range.map_or(String::new(), |r| format!("; its range {} is not a window here", n(r)));
        writeln!(text, "\n[[lights]]  # KHR_lights_punctual {}{range}", super::load::words::echo(name)).unwrap();
        match light.kind {
            Kind::Directional => writeln!(text, "type = \"directional\"\ndirection = {}", v(direction)),
            Kind::Point => writeln!(text, "type = \"point\"\nposition = {}\nattenuation = [0.0, 0.0, 1.0]", v(position)),
            Kind::Spot { inner, outer } => writeln!(
                text,
                "type = \"spot\"\nposition = {}\ndirection = {}\nattenuation = [0.0, 0.0, 1.0]\ninner_angle = {}\nouter_angle = {}",
                v(position),
                v(direction),
                n(inner.to_degrees()),
                n(outer.to_degrees())
            ),
        }
        .unwrap();
        writeln!(text, "diffuse = {}\nspecular = {}", v(colour), v(colour)).unwrap();
    }
    writeln!(text, "\n[[objects]]\nmesh = \"{}\"", file.replace('\\', "\\\\").replace('"', "\\\"")).unwrap();
    Ok(text)
}

type View = (DVec3, DVec3, DVec3, f64, f64, Option<f64>, String);

/// Where the file's camera is and looks.
fn from_camera(camera: &ModelCamera, model: &Model) -> View {
    let m: DMat4 = camera.transform;
    let eye = m.transform_point3(DVec3::ZERO);
    let forward = m.transform_vector3(DVec3::NEG_Z).normalize();
    let up = m.transform_vector3(DVec3::Y).normalize();
    let (low, high) = model.bounds();
    let distance = ((low + high) / 2.0 - eye).dot(forward).max(camera.znear);
    let name = camera.name.as_deref().map_or(String::new(), |n| format!(" \"{n}\""));
    let fov = camera.yfov.unwrap_or_default().to_degrees();
    (eye, eye + forward * distance, up, fov, camera.znear, camera.zfar, format!("the file's camera {}{name}", camera.index))
}

/// The framing rule (see the module's documentation).
fn framing(model: &Model) -> View {
    let (low, high) = model.bounds();
    let (centre, radius) = ((low + high) / 2.0, ((high - low).length() / 2.0).max(1e-6));
    let fov: f64 = 40.0;
    let distance = radius / (0.9 * (fov.to_radians() / 2.0)).sin();
    let eye = centre + DVec3::new(0.6, 0.5, 1.0).normalize() * distance;
    let near = (distance - 1.5 * radius).max(distance * 1e-3);
    (eye, centre, DVec3::Y, fov, near, Some(distance + 1.5 * radius), "framing the model's bounding box".to_string())
}

fn cameras_list(model: &Model) -> String {
    if model.cameras.is_empty() {
        return "no cameras".into();
    }
    let names: Vec<String> =
        model.cameras.iter().map(|c| c.name.as_deref().map_or(c.index.to_string(), |n| format!("{} \"{n}\"", c.index))).collect();
    format!("cameras {}", names.join(", "))
}

/// A number as the scene file writes it: 7 significant digits, always with a decimal point.
fn n(x: f64) -> String {
    let rounded: f64 = format!("{x:.6e}").parse().unwrap_or(x);
    let s = format!("{rounded:?}");
    if s.contains(['.', 'e', 'i', 'N']) {
        s
    } else {
        format!("{s}.0")
    }
}

fn v(x: DVec3) -> String {
    format!("[{}, {}, {}]", n(x.x), n(x.y), n(x.z))
}
