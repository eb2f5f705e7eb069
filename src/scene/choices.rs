//! The lecture's switches over a scene's own fields: what `vkshade render`'s `--samples`,
//! `--model`, `--interpolation`, `--term`, `--light`, `--literal` and `--segments` choose, and
//! what the window's keys change. One place decides how each applies.

use super::{Interpolation, Model, Scene, Term};
use crate::error::{Error, Result};

/// Each switch; None leaves the scene's own field as it is.
#[derive(Clone, Debug, Default, PartialEq)]
#[non_exhaustive]
pub struct Choices {
    /// `[output] samples`.
    pub samples: Option<u32>,
    /// `[shading] model`.
    pub model: Option<Model>,
    /// `[shading] interpolation`, and every object's (an object's own `interpolation` gives
    /// way to it).
    pub interpolation: Option<Interpolation>,
    /// `[output] term`.
    pub term: Option<Term>,
    /// Only this light, counted from 0 (`--light K` is K - 1): [`Scene::only_light`].
    pub light: Option<usize>,
    /// `[shading] literal`.
    pub literal: Option<bool>,
    /// Every object's `segments`.
    pub segments: Option<u32>,
}

impl Choices {
    /// `scene` with the choices applied, in the order above. A light past the last is
    /// `Error::Invalid` (`output.light`), as are segments below what a mesh needs
    /// (`objects[i].segments`, "a sphere needs at least 4"); then the scene is as it was.
    pub fn apply(&self, scene: &Scene) -> Result<Scene> {
        let mut shown = scene.clone();
        if let Some(s) = self.samples {
            shown.output.samples = s;
        }
        if let Some(m) = self.model {
            shown.shading.model = m;
        }
        if let Some(i) = self.interpolation {
            shown.shading.interpolation = i;
            shown.shading.interpolation_given = super::Given::Switch;
            for object in &mut shown.objects {
                object.interpolation = None;
            }
        }
        if let Some(t) = self.term {
            shown.output.term = t;
        }
        if let Some(k) = self.light {
            shown.only_light(k)?;
        }
        if let Some(l) = self.literal {
            shown.shading.literal = l;
        }
        if let Some(segments) = self.segments {
            for (i, object) in shown.objects.iter_mut().enumerate() {
                let min = object.mesh.min_segments();
                if segments < min {
                    let message = format!("a {} needs at least {min}", object.mesh.name());
                    return Err(Error::Invalid { field: format!("objects[{i}].segments"), message });
                }
                object.segments = segments;
                object.segments_given = super::Given::Switch;
            }
        }
        Ok(shown)
    }
}
