//! The TOML scene loader (format 1, see SCENE_FORMAT.md): every invalid value is an error with
//! the file, line and column of the value and what is allowed there; unknown keys are errors.

use std::collections::BTreeMap;
use std::ops::Range;
use std::path::Path;

use glam::DVec3;

use super::*;
use crate::error::{Error, Result};
use crate::model::LoadOptions;

mod camera;
mod objects;
mod raw;
pub(crate) mod words;

use raw::*;

/// Loads and validates a scene file.
pub fn from_path(path: &Path) -> Result<Scene> {
    from_path_with(path, &LoadOptions::default())
}

/// Parses and validates scene text; `path` names it in error messages (and its folder is where
/// relative mesh paths start).
pub fn from_str(text: &str, path: &str) -> Result<Scene> {
    from_str_with(text, path, &LoadOptions::default())
}

/// [`from_path`], reading the glTF meshes it names with `models` (their URI rules and memory
/// budget; `node` and `scene` come from each object).
pub fn from_path_with(path: &Path, models: &LoadOptions) -> Result<Scene> {
    let text = read_text(path)?;
    let mut scene = from_str_with(&text, &path.display().to_string(), models)?;
    scene.inputs.insert(0, path.to_path_buf());
    Ok(scene)
}

/// A scene file's text: at most [`MAX_SCENE_BYTES`], UTF-8 (else the line and column where it
/// stops being text).
pub(crate) fn read_text(path: &Path) -> Result<String> {
    let io = |error| Error::Io { path: path.to_path_buf(), error };
    // Read through a limit, not by the size the file claims: a device (/dev/zero) or a pipe
    // claims none.
    let mut bytes = Vec::new();
    std::io::Read::read_to_end(&mut std::io::Read::take(std::fs::File::open(path).map_err(io)?, MAX_SCENE_BYTES + 1), &mut bytes).map_err(io)?;
    if bytes.len() as u64 > MAX_SCENE_BYTES {
        let size = std::fs::metadata(path).map(|m| m.len()).ok().filter(|&s| s > MAX_SCENE_BYTES);
        let size = size.map_or("more than that".to_string(), |s| format!("{s} bytes"));
        return Err(Error::Scene { path: path.display().to_string(), line: 1, col: 1, message: format!(
            "a scene file is at most {MAX_SCENE_BYTES} bytes (16 MiB; put large geometry in a glTF file), this one is {size}"
        ) });
    }
    String::from_utf8(bytes).map_err(|e| {
        let valid = &e.as_bytes()[..e.utf8_error().valid_up_to()];
        let text = std::str::from_utf8(valid).expect("the valid prefix");
        let line = text.matches('\n').count() + 1;
        let col = text.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1;
        Error::Scene { path: path.display().to_string(), line, col, message: "the file is not UTF-8 text here".into() }
    })
}

/// [`from_str`] with `models` as in [`from_path_with`].
pub fn from_str_with(text: &str, path: &str, models: &LoadOptions) -> Result<Scene> {
    let cx = Context { path, text, models, loaded: Default::default() };
    let raw: RawScene = toml::from_str(text).map_err(|e| cx.error(e.span().unwrap_or(0..0), words::plain(e.message())))?;
    cx.scene(raw)
}

/// Parsing takes about 50 bytes of memory per byte of file: scene files are kept small.
pub const MAX_SCENE_BYTES: u64 = 16 << 20;

use super::rules::{self, COLOUR_MAX};

struct Context<'a> {
    path: &'a str,
    text: &'a str,
    models: &'a LoadOptions,
    /// The glTF files read so far, by path, node and scene: a file named by many objects is
    /// read once and its meshes shared.
    loaded: std::cell::RefCell<std::collections::HashMap<ModelKey, std::rc::Rc<crate::model::Model>>>,
}

/// A glTF file, and the node and scene taken from it.
type ModelKey = (std::path::PathBuf, Option<String>, Option<usize>);

impl Context<'_> {
    fn error(&self, span: Range<usize>, message: impl Into<String>) -> Error {
        let before = &self.text[..span.start.min(self.text.len())];
        let line = before.matches('\n').count() + 1;
        let col = before.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1;
        Error::Scene { path: self.path.to_string(), line, col, message: message.into() }
    }

    fn check<T>(&self, value: &S<T>, ok: bool, message: impl FnOnce() -> String) -> Result<()> {
        if ok { Ok(()) } else { Err(self.error(value.span(), message())) }
    }

    /// A rule of `rules`, broken at `value`'s place in the file.
    fn at<T>(&self, value: &S<T>, rule: rules::Rule) -> Result<()> {
        rule.map_err(|message| self.error(value.span(), message))
    }

    fn non_negative(&self, value: &S<f64>, what: &str) -> Result<f64> {
        self.at(value, rules::non_negative(*value.get_ref(), what))?;
        Ok(*value.get_ref())
    }

    /// A number in `[lo, hi]`, or the default when absent.
    fn number(&self, value: &Option<S<f64>>, default: f64, lo: f64, hi: f64, what: &str) -> Result<f64> {
        let Some(value) = value else { return Ok(default) };
        self.at(value, rules::within(*value.get_ref(), lo, hi, what))?;
        Ok(*value.get_ref())
    }

    fn integer(&self, value: &Option<S<i64>>, default: i64, lo: i64, hi: i64, what: &str) -> Result<i64> {
        let Some(value) = value else { return Ok(default) };
        self.at(value, rules::integer(*value.get_ref(), lo, hi, what))?;
        Ok(*value.get_ref())
    }

    fn vector(&self, value: &S<Vec3>, what: &str) -> Result<DVec3> {
        let v = DVec3::from_array(value.get_ref().0);
        self.at(value, rules::vector(v, what))?;
        Ok(v)
    }

    fn nonzero_vector(&self, value: &S<Vec3>, what: &str) -> Result<DVec3> {
        let v = DVec3::from_array(value.get_ref().0);
        self.at(value, rules::nonzero_vector(v, what))?;
        Ok(v)
    }

    /// A colour: components >= 0 (and <= `max`), or the default when absent.
    fn color(&self, value: &Option<S<Vec3>>, default: DVec3, max: f64, what: &str) -> Result<DVec3> {
        let Some(value) = value else { return Ok(default) };
        let v = DVec3::from_array(value.get_ref().0);
        self.at(value, rules::color(v, max, what))?;
        Ok(v)
    }

    fn choice<T: Copy>(&self, value: &Option<S<String>>, default: T, options: &[(&str, T)], what: &str) -> Result<T> {
        let Some(value) = value else { return Ok(default) };
        let names: Vec<&str> = options.iter().map(|o| o.0).collect();
        options.iter().find(|o| o.0 == value.get_ref()).map(|o| o.1).ok_or_else(|| {
            let (given, hint) = (words::echo(value.get_ref()), words::did_you_mean(value.get_ref(), names.iter().copied()));
            self.error(value.span(), format!("unknown {what} {given}{hint}; expected one of: {}", names.join(", ")))
        })
    }

    fn not_for<T>(&self, value: &Option<S<T>>, field: &str, kind: &str) -> Result<()> {
        match value {
            Some(v) => Err(self.error(v.span(), format!("`{field}` does not apply to a {kind} light"))),
            None => Ok(()),
        }
    }

    fn scene(&self, raw: RawScene) -> Result<Scene> {
        self.check(&raw.format, *raw.format.get_ref() == 1, || {
            format!("unsupported format {}; this vkshade reads format = 1", raw.format.get_ref())
        })?;
        let (term_span, light) = raw.output.as_ref().map_or((None, None), |o| (o.term.as_ref().map(|t| t.span()), o.light.clone()));
        let output = self.output(raw.output)?;
        let Some(camera) = raw.camera else {
            return Err(self.error(0..0, "missing table [camera] (eye and target at least)"));
        };
        let camera = self.camera(camera, output.height)?;
        let shading = self.shading(raw.shading)?;
        let mut lights = Vec::with_capacity(raw.lights.len());
        for (i, light) in raw.lights.iter().enumerate() {
            if i == MAX_LIGHTS {
                return Err(self.error(light.span(), format!("at most {MAX_LIGHTS} lights (MAX_LIGHTS); this is light {}", i + 1)));
            }
            lights.push(self.light(light)?);
        }
        let mut materials = BTreeMap::new();
        for (name, m) in &raw.materials {
            materials.insert(name.as_str(), self.material(m, name)?);
        }
        let mut objects = Vec::new();
        let mut notes = Vec::new();
        for (entry, object) in raw.objects.iter().enumerate() {
            objects.extend(self.objects(object, &materials, &mut notes)?.into_iter().map(|o| Object { entry: Some(entry), ..o }));
        }
        let inputs = self.loaded.borrow().values().flat_map(|m| m.files.clone()).collect();
        let mut scene = Scene { output, camera, shading, lights, objects, notes, inputs };
        if let Some(light) = light {
            self.at(&light, rules::integer(*light.get_ref(), 1, MAX_LIGHTS as i64, "light"))?;
            scene.only_light(*light.get_ref() as usize - 1).map_err(|e| match e {
                Error::Invalid { message, .. } => self.error(light.span(), message),
                other => other,
            })?;
        }
        if let Some(span) = term_span {
            rules::term(&scene).map_err(|message| self.error(span, message))?;
        }
        Ok(scene)
    }

    fn output(&self, raw: Option<RawOutput>) -> Result<Output> {
        // A file without `error_budget` has the format's default budget.
        let defaults = Output { default_budget: true, ..Output::default() };
        let Some(raw) = raw else { return Ok(defaults) };
        let samples = raw.samples.as_ref().map_or(Ok::<u32, Error>(defaults.samples), |s| {
            self.at(s, rules::samples(*s.get_ref()))?;
            Ok(*s.get_ref() as u32)
        })?;
        Ok(Output {
            width: self.integer(&raw.width, defaults.width as i64, 1, 16384, "width")? as u32,
            height: self.integer(&raw.height, defaults.height as i64, 1, 16384, "height")? as u32,
            samples,
            background: self.color(&raw.background, defaults.background, 1.0, "background")?,
            color: self.choice(&raw.color, defaults.color, &[("linear", ColorEncoding::Linear), ("srgb", ColorEncoding::Srgb)], "color encoding")?,
            format: self.choice(&raw.format, defaults.format, &[("rgba8", PixelFormat::Rgba8), ("rgba32f", PixelFormat::Rgba32F)], "pixel format")?,
            term: self.choice(&raw.term, defaults.term, TERMS, "term")?,
            error_budget: match &raw.error_budget {
                None => None,
                Some(budget) => match budget.get_ref() {
                    RawBudget::Steps(steps) => {
                        self.at(budget, rules::within(*steps, rules::ERROR_BUDGET.0, rules::ERROR_BUDGET.1, "error_budget"))?;
                        Some(*steps)
                    }
                    RawBudget::Word(word) if word == "off" => None,
                    RawBudget::Word(word) => {
                        let message = format!("error_budget {}: a number of 8-bit steps, or \"off\" to draw exactly what the scene says", words::echo(word));
                        return Err(self.error(budget.span(), message));
                    }
                },
            },
            default_budget: raw.error_budget.is_none(),
            silhouette_budget: self.number(&raw.silhouette_budget, defaults.silhouette_budget, rules::SILHOUETTE_BUDGET.0, rules::SILHOUETTE_BUDGET.1, "silhouette_budget")?,
        })
    }

    fn shading(&self, raw: Option<RawShading>) -> Result<Shading> {
        let defaults = Shading::default();
        let Some(raw) = raw else { return Ok(defaults) };
        let model = self.choice(&raw.model, Model::Phong, MODELS, "shading model")?;
        let interpolation = self.choice(&raw.interpolation, Interpolation::Phong, INTERPOLATIONS, "interpolation")?;
        let interpolation_given = if raw.interpolation.is_some() { Given::Scene } else { Given::Open };
        let toon = match raw.toon {
            Some(t) => Toon {
                bands: self.integer(&t.bands, 4, 1, 256, "toon bands")? as u32,
                edge_thickness: self.number(&t.edge_thickness, 0.2, 0.0, 1.0, "edge_thickness")?,
                specular_cutoff: self.number(&t.specular_cutoff, 0.5, 0.0, 1.0, "specular_cutoff")?,
            },
            None => defaults.toon,
        };
        let gooch = match raw.gooch {
            Some(g) => Gooch {
                cool: self.color(&g.cool, defaults.gooch.cool, 1.0, "cool")?,
                warm: self.color(&g.warm, defaults.gooch.warm, 1.0, "warm")?,
                alpha: self.number(&g.alpha, 0.2, 0.0, 1.0, "alpha")?,
                beta: self.number(&g.beta, 0.6, 0.0, 1.0, "beta")?,
                mix: self.choice(&g.mix, GoochMix::Paper, &[("paper", GoochMix::Paper), ("lecture", GoochMix::Lecture)], "Gooch mix")?,
            },
            None => defaults.gooch,
        };
        Ok(Shading {
            model,
            interpolation,
            interpolation_given,
            global_ambient: self.color(&raw.global_ambient, DVec3::ZERO, COLOUR_MAX, "global_ambient")?,
            two_sided: raw.two_sided.unwrap_or(false),
            light_cull_threshold: self.number(&raw.light_cull_threshold, defaults.light_cull_threshold, rules::LIGHT_CULL_THRESHOLD.0, rules::LIGHT_CULL_THRESHOLD.1, "light_cull_threshold")?,
            literal: raw.literal.unwrap_or(false),
            toon,
            gooch,
        })
    }

    fn light(&self, spanned: &S<RawLight>) -> Result<Light> {
        let raw = spanned.get_ref();
        let kind_name = raw.kind.get_ref().as_str();
        let required = |value: &Option<S<Vec3>>, field: &str| match value {
            Some(v) => self.nonzero_vector(v, field),
            None => Err(self.error(raw.kind.span(), format!("a {kind_name} light needs `{field}`"))),
        };
        let position = |value: &Option<S<Vec3>>| match value {
            Some(v) => self.vector(v, "position"),
            None => Err(self.error(raw.kind.span(), format!("a {kind_name} light needs `position`"))),
        };
        let kind = match kind_name {
            "point" => {
                self.not_for(&raw.direction, "direction", "point")?;
                for (v, field) in [(&raw.inner_angle, "inner_angle"), (&raw.outer_angle, "outer_angle"), (&raw.cutoff, "cutoff"), (&raw.exponent, "exponent")] {
                    self.not_for(v, field, "point")?;
                }
                LightKind::Point { position: position(&raw.position)? }
            }
            "directional" => {
                self.not_for(&raw.position, "position", "directional")?;
                self.not_for(&raw.attenuation, "attenuation", "directional")?;
                for (v, field) in [(&raw.inner_angle, "inner_angle"), (&raw.outer_angle, "outer_angle"), (&raw.cutoff, "cutoff"), (&raw.exponent, "exponent")] {
                    self.not_for(v, field, "directional")?;
                }
                LightKind::Directional { direction: required(&raw.direction, "direction")? }
            }
            "spot" => LightKind::Spot {
                position: position(&raw.position)?,
                direction: required(&raw.direction, "direction")?,
                cone: self.cone(raw)?,
            },
            other => {
                let (given, hint) = (words::echo(other), words::did_you_mean(other, ["point", "directional", "spot"]));
                return Err(self.error(raw.kind.span(), format!("unknown light type {given}{hint}; expected one of: point, directional, spot")));
            }
        };
        let attenuation = match &raw.attenuation {
            Some(a) => {
                let v = DVec3::from_array(a.get_ref().0);
                self.at(a, rules::attenuation(v))?;
                v
            }
            None => DVec3::X,
        };
        Ok(Light {
            kind,
            ambient: self.color(&raw.ambient, DVec3::ZERO, COLOUR_MAX, "ambient")?,
            diffuse: self.color(&raw.diffuse, DVec3::ONE, COLOUR_MAX, "diffuse")?,
            specular: self.color(&raw.specular, DVec3::ONE, COLOUR_MAX, "specular")?,
            attenuation,
        })
    }

    fn cone(&self, raw: &RawLight) -> Result<Cone> {
        match (&raw.outer_angle, &raw.cutoff) {
            (Some(_), Some(cutoff)) => Err(self.error(
                cutoff.span(),
                "a spot light takes either outer_angle/inner_angle or cutoff/exponent, not both",
            )),
            (Some(_), None) => {
                if let Some(e) = &raw.exponent {
                    return Err(self.error(e.span(), "`exponent` goes with `cutoff`, not with outer_angle/inner_angle"));
                }
                let outer = self.number(&raw.outer_angle, 0.0, 0.0, 90.0, "outer_angle")?;
                let inner = self.number(&raw.inner_angle, 0.0, 0.0, 90.0, "inner_angle")?;
                if let Some(inner_s) = &raw.inner_angle {
                    self.at(inner_s, rules::inner_outer(inner, outer))?;
                }
                Ok(Cone::InnerOuter { inner, outer })
            }
            (None, Some(c)) => {
                if let Some(i) = &raw.inner_angle {
                    return Err(self.error(i.span(), "`inner_angle` needs `outer_angle`, and does not go with `cutoff`"));
                }
                let cutoff = *c.get_ref();
                self.at(c, rules::cutoff(cutoff))?;
                let exponent = raw.exponent.as_ref().map_or(Ok(0.0), |e| self.non_negative(e, "exponent"))?;
                Ok(Cone::Exponent { cutoff, exponent })
            }
            (None, None) => Err(self.error(
                raw.kind.span(),
                "a spot light needs `outer_angle` (with optional `inner_angle`) or `cutoff` (with optional `exponent`)",
            )),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const MINIMAL: &str = "format = 1\n[camera]\neye = [0.0, 0.0, 3.0]\ntarget = [0.0, 0.0, 0.0]\n";

    #[test]
    fn defaults_are_those_of_the_format() {
        let text = format!(
            "{MINIMAL}[[lights]]\ntype = \"point\"\nposition = [1.0, 2.0, 3.0]\n\
             [[lights]]\ntype = \"spot\"\nposition = [0.0, 1.0, 0.0]\ndirection = [0.0, -1.0, 0.0]\nouter_angle = 30.0\n\
             [[lights]]\ntype = \"spot\"\nposition = [0.0, 1.0, 0.0]\ndirection = [0.0, -1.0, 0.0]\ncutoff = 30.0\n\
             [[objects]]\nmesh = \"sphere\"\nmaterial = \"gold\"\n"
        );
        let s = from_str(&text, "t").unwrap();
        let output = Output {
            width: 800,
            height: 600,
            samples: 1,
            background: DVec3::ZERO,
            color: ColorEncoding::Linear,
            format: PixelFormat::Rgba8,
            term: Term::Full,
            error_budget: None,
            default_budget: true,
            silhouette_budget: 0.5,
        };
        assert_eq!(s.output, output);
        assert_eq!(s.output.budget(), Some(DEFAULT_ERROR_BUDGET));
        assert_eq!((s.camera.up, s.camera.fov_y, s.camera.near, s.camera.far), (DVec3::Y, 45.0, 0.1, None));
        assert_eq!(s.shading, Shading::default());
        let l = &s.lights[0];
        assert_eq!((l.ambient, l.diffuse, l.specular, l.attenuation), (DVec3::ZERO, DVec3::ONE, DVec3::ONE, DVec3::X));
        assert!(matches!(s.lights[1].kind, LightKind::Spot { cone: Cone::InnerOuter { inner, outer }, .. } if inner == 0.0 && outer == 30.0));
        assert!(matches!(s.lights[2].kind, LightKind::Spot { cone: Cone::Exponent { cutoff, exponent }, .. } if cutoff == 30.0 && exponent == 0.0));
        let o = &s.objects[0];
        assert_eq!((o.segments, o.translation, o.rotation, o.scale), (64, DVec3::ZERO, DVec3::ZERO, DVec3::ONE));
        assert_eq!(o.material, materials::classic("gold").unwrap());
    }

    #[test]
    fn a_materials_table_entry_overrides_a_classic_name() {
        let text = format!(
            "{MINIMAL}[materials.gold]\nambient = [0.0, 0.0, 0.0]\ndiffuse = [1.0, 0.0, 0.0]\nspecular = [0.0, 0.0, 0.0]\nshininess = 2.0\n\
             emission = [0.1, 0.0, 0.0]\n[[objects]]\nmesh = \"cube\"\nmaterial = \"gold\"\n"
        );
        let m = &from_str(&text, "t").unwrap().objects[0].material;
        assert_eq!((m.diffuse, m.shininess, m.emission), (DVec3::X, 2.0, DVec3::new(0.1, 0.0, 0.0)));
    }

    #[test]
    fn the_embedded_default_scene_and_the_format_example_load() {
        let s = Scene::default_scene();
        assert_eq!(s.lights.len(), 3);
        assert_eq!(s.objects[0].material_name, "brass");
    }

    #[test]
    fn errors_carry_line_and_column() {
        let err = from_str(&format!("{MINIMAL}fovy = 45"), "x.toml").unwrap_err().to_string();
        assert!(err.starts_with("x.toml:5:1: unknown field \"fovy\" (did you mean \"fov_y\"?)"), "{err}");
    }
}
