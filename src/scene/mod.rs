//! The scene: plain, validated data with no Vulkan in it.
//!
//! Loaders (`load` for TOML scene files) produce a [`Scene`]; everything in it has been checked,
//! so the renderer and the f64 reference can use it without further validation.

use glam::DVec3;

mod camera;
mod choices;
mod from_model;
mod light;
mod object;
mod load;
pub mod materials;
pub mod builtin;
pub(crate) mod rules;
mod term;

pub use camera::{Camera, Projection};
pub use choices::Choices;
pub use from_model::model_scene_text;
pub use light::{Cone, Light, LightKind};
pub use object::{Material, MeshSource, Object, MAX_SEGMENTS};
pub use load::{from_path, from_path_with, from_str, from_str_with};
#[cfg(feature = "viewer")]
pub(crate) use load::read_text;
pub use crate::mesh::Mesh;
pub use crate::model::MeshData;
pub use crate::pixel::{ColorEncoding, PixelFormat};
pub use term::{Term, SUMMANDS, TERMS};

/// The error budget of a scene file without `error_budget`, 8-bit steps: it chooses what the
/// scene leaves open ([`Output::default_budget`]).
pub const DEFAULT_ERROR_BUDGET: f64 = 0.5;
/// `[output] error_budget`'s range, 8-bit steps, inclusive (the format's and `--error-budget`'s):
/// below 0.01 f32's own rounding (about 0.005 steps here) would decide; 255 is any error.
pub const ERROR_BUDGET_RANGE: (f64, f64) = (0.01, 255.0);
/// `[output] silhouette_budget`'s range, pixels, inclusive.
pub const SILHOUETTE_BUDGET_RANGE: (f64, f64) = (0.01, 64.0);
/// `[shading] light_cull_threshold`'s range, 8-bit steps, inclusive.
pub const LIGHT_CULL_THRESHOLD_RANGE: (f64, f64) = (0.0, 255.0);

/// Where a choice an error budget could make comes from: left open, named by the scene, or by
/// a switch (`--segments`, `--interpolation`, the window's keys: [`Choices`]). A switch always
/// wins; what the scene names wins over the format's default budget, not over a budget the
/// scene or a switch names.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Given {
    /// Left to a budget.
    Open,
    /// Named by the scene (its file, or code).
    Scene,
    /// Named by a switch.
    Switch,
}

/// The most lights one scene may have: the lecture's `MAX_LIGHTS`.
pub const MAX_LIGHTS: usize = 7;

/// The scene built into the binary: the lecture's brass sphere under a point, a directional and
/// a spot light.
pub const DEFAULT_SCENE: &str = include_str!("default.toml");

/// A scene: what the lecture's equation is evaluated over, as a scene file describes it
/// (`SCENE_FORMAT.md`). Read one with [`from_path`] / [`from_str`], or start from
/// [`Scene::new`] and change it; [`Scene::validate`] holds a scene made in code to the file's rules.
#[derive(Clone, Debug, PartialEq)]
#[non_exhaustive]
pub struct Scene {
    /// `[output]`: the image.
    pub output: Output,
    /// `[camera]`: the eye and its projection.
    pub camera: Camera,
    /// `[shading]`: the model, the interpolation and their parameters.
    pub shading: Shading,
    /// `[[lights]]`: at most `MAX_LIGHTS` (7).
    pub lights: Vec<Light>,
    /// `[[objects]]`, in drawing order (a glTF entry is one object per primitive).
    pub objects: Vec<Object>,
    /// What loading the scene's models left out or made up, and why (the plan says it).
    pub notes: Vec<String>,
    /// The files the scene was read from: its scene file, glTF files and theirs (an output must
    /// not replace one).
    pub inputs: Vec<std::path::PathBuf>,
}

/// `[output]`: the image's size, samples, background and encoding.
#[derive(Clone, Debug, PartialEq)]
#[non_exhaustive]
pub struct Output {
    /// Pixels across, 1 to 16384.
    pub width: u32,
    /// Pixels down, 1 to 16384.
    pub height: u32,
    /// MSAA samples: 1, 2, 4 or 8.
    pub samples: u32,
    /// The clear colour, each component in [0, 1]; alpha is cleared to 0 (coverage).
    pub background: DVec3,
    /// How linear values are stored in 8 bits (`color`).
    pub color: ColorEncoding,
    /// 8-bit or float pixels (`format`).
    pub format: PixelFormat,
    /// The whole equation, or one part of it (`term`).
    pub term: Term,
    /// The largest error, in 8-bit steps, that a pixel inside an object may have against the
    /// exact image (`error_budget`): each object's interpolation and segments, and the samples,
    /// are then chosen for it ([`crate::render::accuracy`]), but what a switch names
    /// ([`Given`]). None: none is named ([`Output::budget`] says which is in force).
    pub error_budget: Option<f64>,
    /// Where no budget is named, whether the format's default ([`DEFAULT_ERROR_BUDGET`]) is in
    /// force: for a scene file without `error_budget` (not for one with `error_budget = "off"`,
    /// nor a scene made in code). It chooses only what the scene leaves open (an object's
    /// segments, the interpolation), and only at one sample, for the whole equation.
    pub default_budget: bool,
    /// How far, in pixels, an outline may lie from the true one under an error budget
    /// (`silhouette_budget`, 0.5 by default).
    pub silhouette_budget: f64,
}

impl Output {
    /// The error budget in force, steps: the one named, else the format's default where it is
    /// in force ([`Output::default_budget`], at one sample and the whole equation); None: the
    /// scene is drawn as it says.
    pub fn budget(&self) -> Option<f64> {
        self.error_budget.or_else(|| self.default_in_force().then_some(DEFAULT_ERROR_BUDGET))
    }

    /// Whether the budget in force is the format's default, which chooses only what the scene
    /// leaves open.
    pub fn is_default_budget(&self) -> bool {
        self.error_budget.is_none() && self.default_in_force()
    }

    fn default_in_force(&self) -> bool {
        self.default_budget && self.samples == 1 && self.term == Term::Full
    }
}

impl Default for Output {
    /// The scene format's defaults: 800 x 600, one sample, black, linear, 8 bits; no error
    /// budget (a scene file without `error_budget` has [`DEFAULT_ERROR_BUDGET`]).
    fn default() -> Self {
        Output {
            width: 800,
            height: 600,
            samples: 1,
            background: DVec3::ZERO,
            color: ColorEncoding::Linear,
            format: PixelFormat::Rgba8,
            term: Term::Full,
            error_budget: None,
            default_budget: false,
            silhouette_budget: 0.5,
        }
    }
}

/// The reflection model, `[shading] model`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[non_exhaustive]
pub enum Model {
    /// The slides' Phong: `Ks (r.v)^alpha`.
    Phong,
    /// Blinn-Phong: `Ks (n.h)^beta`.
    BlinnPhong,
    /// Toon (cel) shading: banded diffuse, a hard specular, dark edges.
    Toon,
    /// Gooch cool-to-warm shading.
    Gooch,
    /// The surface colour, no lighting.
    Unlit,
}

/// Where the equation is evaluated, `[shading] interpolation`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[non_exhaustive]
pub enum Interpolation {
    /// Once per triangle, with its face normal.
    Flat,
    /// Per vertex, colours interpolated.
    Gouraud,
    /// Per fragment, normals interpolated.
    Phong,
}

/// The scene file's names of the models, in the lecture's order.
pub const MODELS: &[(&str, Model)] = &[
    ("phong", Model::Phong),
    ("blinn-phong", Model::BlinnPhong),
    ("toon", Model::Toon),
    ("gooch", Model::Gooch),
    ("unlit", Model::Unlit),
];

/// The scene file's names of the interpolations.
pub const INTERPOLATIONS: &[(&str, Interpolation)] =
    &[("flat", Interpolation::Flat), ("gouraud", Interpolation::Gouraud), ("phong", Interpolation::Phong)];

impl Model {
    /// The scene file's name (`blinn-phong`).
    pub fn name(self) -> &'static str {
        MODELS.iter().find(|m| m.1 == self).expect("every model is listed").0
    }
}

impl Interpolation {
    /// The scene file's name (`gouraud`).
    pub fn name(self) -> &'static str {
        INTERPOLATIONS.iter().find(|m| m.1 == self).expect("every interpolation is listed").0
    }
}

/// `[shading.toon]`.
#[derive(Clone, Debug, PartialEq)]
pub struct Toon {
    /// Diffuse bands, 1 to 256.
    pub bands: u32,
    /// The dark silhouette's width in `n.v`, [0, 1].
    pub edge_thickness: f64,
    /// Where the specular turns on, [0, 1].
    pub specular_cutoff: f64,
}

/// `[shading.gooch]`.
#[derive(Clone, Debug, PartialEq)]
pub struct Gooch {
    /// The cool colour (facing away from the light).
    pub cool: DVec3,
    /// The warm colour (facing it).
    pub warm: DVec3,
    /// How much of the surface colour the cool tone takes, [0, 1].
    pub alpha: f64,
    /// How much of the surface colour the warm tone takes, [0, 1].
    pub beta: f64,
    /// How `l.n` becomes the mix factor.
    pub mix: GoochMix,
}

/// How Gooch shading turns l.n into the cool-to-warm mix factor t.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum GoochMix {
    /// t = (1 + l.n) / 2 (Gooch, Gooch, Shirley & Cohen 1998): the tone runs over the whole
    /// surface, so the side away from the light keeps its shape.
    Paper,
    /// t = max(l.n, 0) (the lecture's code): everything facing away is flat cool.
    Lecture,
}

/// `[shading]`: the model, the interpolation and their parameters.
#[derive(Clone, Debug, PartialEq)]
#[non_exhaustive]
pub struct Shading {
    /// The reflection model.
    pub model: Model,
    /// Flat, Gouraud or Phong.
    pub interpolation: Interpolation,
    /// Where `interpolation` comes from: an error budget may choose it where it is open.
    pub interpolation_given: Given,
    /// The global ambient `I_a'` (what `Ka` multiplies besides each light's `Iaᵢ`).
    pub global_ambient: DVec3,
    /// Back faces lit with the turned normal.
    pub two_sided: bool,
    /// The most, in 8-bit steps (1/255), that the lights culled from an object may change any of
    /// its pixels; 0 culls only lights that add nothing to it.
    pub light_cull_threshold: f64,
    /// The slide's code as written, without vkshade's guards (`literal`): to see what each
    /// guard changes (`vkshade sheet robustness`). The f64 twin has no such mode.
    pub literal: bool,
    /// Toon parameters.
    pub toon: Toon,
    /// Gooch parameters.
    pub gooch: Gooch,
}

impl Default for Shading {
    fn default() -> Self {
        Shading {
            model: Model::Phong,
            interpolation: Interpolation::Phong,
            interpolation_given: Given::Open,
            global_ambient: DVec3::ZERO,
            two_sided: false,
            light_cull_threshold: 0.5,
            literal: false,
            toon: Toon { bands: 4, edge_thickness: 0.2, specular_cutoff: 0.5 },
            gooch: Gooch {
                cool: DVec3::new(0.0, 0.0, 0.4),
                warm: DVec3::new(0.4, 0.4, 0.0),
                alpha: 0.2,
                beta: 0.6,
                mix: GoochMix::Paper,
            },
        }
    }
}


impl Scene {
    /// A scene seen by `camera`, the format's defaults otherwise, with no light and no object
    /// yet: push them, then [`Scene::validate`].
    pub fn new(camera: Camera) -> Scene {
        Scene {
            output: Output::default(),
            camera,
            shading: Shading::default(),
            lights: Vec::new(),
            objects: Vec::new(),
            notes: Vec::new(),
            inputs: Vec::new(),
        }
    }

    /// Checks a scene built or changed in code by the rules a scene file is read by (the same
    /// functions): the first broken one is `Error::Invalid`, naming the field
    /// (`lights[1].attenuation`). A renderer draws what it is given; validate a scene before.
    pub fn validate(&self) -> crate::error::Result<()> {
        self.validate_with(rules::Contents::Checked)
    }

    /// [`Scene::validate`], with the meshes' and textures' contents checked or not (a prepared
    /// scene draws the meshes and textures it was prepared with).
    pub(crate) fn validate_with(&self, contents: rules::Contents) -> crate::error::Result<()> {
        rules::scene(self, contents).map_err(|(field, message)| crate::error::Error::Invalid { field, message })
    }

    /// Keeps `lights[index]` and leaves the others out, with a note saying so (`[output]
    /// light`, `vkshade render --light`, which count lights from 1 as the plan does); an index
    /// past the last light is `Error::Invalid`.
    pub fn only_light(&mut self, index: usize) -> crate::error::Result<()> {
        let count = self.lights.len();
        if index >= count {
            let has = match count {
                0 => "no lights".to_string(),
                1 => "one light, light 1".to_string(),
                n => format!("{n} lights, 1 to {n}"),
            };
            let message = format!("light {}: the scene has {has}", index + 1);
            return Err(crate::error::Error::Invalid { field: "output.light".into(), message });
        }
        if count > 1 {
            let others: Vec<String> = (0..count).filter(|&i| i != index).map(|i| (i + 1).to_string()).collect();
            let lights = if others.len() == 1 { "light" } else { "lights" };
            self.notes.push(format!("only light {} is drawn ([output] light): {lights} {} left out", index + 1, others.join(", ")));
        }
        self.lights = vec![self.lights.swap_remove(index)];
        Ok(())
    }

    /// The embedded default scene.
    pub fn default_scene() -> Scene {
        from_str(DEFAULT_SCENE, "<default scene>").expect("the embedded default scene is valid")
    }
}
