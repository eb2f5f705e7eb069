//! The `[[objects]]` of a scene file and its `[materials]`: a built-in mesh is one object; a
//! glTF mesh (`mesh = "model.glb"`) is one object per primitive its nodes draw, each placed
//! where the file puts it, under the object's own transform.

use std::collections::BTreeMap;
use std::path::Path;
use std::rc::Rc;
use std::sync::Arc;

use glam::{DMat4, DVec3};

use super::{materials, rules, Context, RawMaterial, RawObject, Vec3, COLOUR_MAX, S};
use crate::error::{Error, Result};
use crate::model::{self, LoadOptions};
use crate::scene::{Given, Interpolation, Material, MeshSource, Object, INTERPOLATIONS, MAX_SEGMENTS};

impl Context<'_> {
    /// An entry's own `interpolation`, where it names one.
    fn own_interpolation(&self, raw: &RawObject) -> Result<Option<Interpolation>> {
        match raw.interpolation {
            Some(_) => Ok(Some(self.choice(&raw.interpolation, Interpolation::Phong, INTERPOLATIONS, "interpolation")?)),
            None => Ok(None),
        }
    }

    pub(super) fn material(&self, raw: &RawMaterial, name: &str) -> Result<Material> {
        let color = |v: &S<Vec3>, what: &str| self.color(&Some(v.clone()), DVec3::ZERO, COLOUR_MAX, &format!("material {name}: {what}"));
        let shininess = self.non_negative(&raw.shininess, "shininess")?;
        Ok(Material {
            ambient: color(&raw.ambient, "ambient")?,
            diffuse: color(&raw.diffuse, "diffuse")?,
            specular: color(&raw.specular, "specular")?,
            shininess,
            blinn_shininess: raw.blinn_shininess.as_ref().map(|b| self.non_negative(b, "blinn_shininess")).transpose()?,
            emission: self.color(&raw.emission, DVec3::ZERO, COLOUR_MAX, "emission")?,
            surface: raw.surface.as_ref().map(|s| color(s, "surface")).transpose()?,
        })
    }

    /// The objects one `[[objects]]` entry makes; what loading a model left out goes to `notes`.
    pub(super) fn objects(&self, spanned: &S<RawObject>, materials: &BTreeMap<&str, Material>, notes: &mut Vec<String>) -> Result<Vec<Object>> {
        let raw = spanned.get_ref();
        let name = raw.mesh.get_ref().as_str();
        let mesh = match name {
            "sphere" => MeshSource::Sphere,
            "cube" => MeshSource::Cube,
            "plane" => MeshSource::Plane,
            "torus" => MeshSource::Torus,
            path if path.ends_with(".gltf") || path.ends_with(".glb") => return self.model_objects(raw, materials, notes),
            other => {
                let (given, hint) = (super::words::echo(other), super::words::did_you_mean(other, ["sphere", "cube", "plane", "torus"]));
                return Err(self.error(raw.mesh.span(), format!("unknown mesh {given}{hint}; expected sphere, cube, plane, torus or a .gltf/.glb path")));
            }
        };
        for (given, key) in [(raw.node.as_ref().map(|n| n.span()), "node"), (raw.scene.as_ref().map(|n| n.span()), "scene")] {
            if let Some(span) = given {
                return Err(self.error(span, format!("`{key}` chooses part of a glTF file; a {name} has none")));
            }
        }
        let (min, max) = (mesh.min_segments() as i64, MAX_SEGMENTS as i64);
        let segments = self.integer(&raw.segments, 64, min, max, &format!("segments of a {name}"))? as u32;
        let Some(material_name) = &raw.material else {
            return Err(self.error(raw.mesh.span(), "this object needs a `material` (a classic table name or a [materials] key)"));
        };
        let material = self.named_material(material_name, materials)?;
        let (translation, rotation, scale) = self.transform(raw)?;
        let interpolation = self.own_interpolation(raw)?;
        Ok(vec![Object {
            mesh,
            segments,
            segments_given: if raw.segments.is_some() { Given::Scene } else { Given::Open },
            interpolation,
            material_name: material_name.get_ref().clone(),
            material,
            translation,
            rotation,
            scale,
            placement: DMat4::IDENTITY,
            two_sided: false,
            unlit: false,
            texture: None,
            entry: None,
        }])
    }

    /// One object per primitive that the file's nodes draw (the file's materials unless the
    /// entry names one).
    fn model_objects(&self, raw: &RawObject, materials: &BTreeMap<&str, Material>, notes: &mut Vec<String>) -> Result<Vec<Object>> {
        if let Some(segments) = &raw.segments {
            return Err(self.error(segments.span(), "`segments` applies to the built-in meshes; a glTF mesh is drawn as its file has it"));
        }
        let interpolation = self.own_interpolation(raw)?;
        let scene = match &raw.scene {
            Some(n) => Some(self.integer(&Some(n.clone()), 0, 0, i64::from(u32::MAX), "scene")? as usize),
            None => None,
        };
        // A material named in the scene replaces the file's: their textures are not read.
        let textures = raw.material.is_none();
        let options = LoadOptions { node: raw.node.as_ref().map(|n| n.get_ref().clone()), scene, textures, ..self.models.clone() };
        let file = Path::new(self.path).parent().unwrap_or(Path::new("")).join(raw.mesh.get_ref());
        let key = (file.clone(), options.node.clone(), scene);
        let cached = self.loaded.borrow().get(&key).cloned();
        let model = match cached {
            Some(model) => model,
            None => {
                // The model's own errors, said at the scene's line.
                let model = Rc::new(model::load(&file, &options).map_err(|e| match e {
                    Error::Io { error: source, .. } => self.error(raw.mesh.span(), format!("cannot read {}: {source}", file.display())),
                    other => self.error(raw.mesh.span(), other.to_string()),
                })?);
                self.loaded.borrow_mut().insert(key, Rc::clone(&model));
                model
            }
        };
        let chosen = raw.material.as_ref().map(|m| Ok::<_, Error>((m.get_ref().clone(), self.named_material(m, materials)?))).transpose()?;
        let (translation, rotation, scale) = self.transform(raw)?;
        notes.extend(model.notes.iter().map(|n| format!("{}: {n}", raw.mesh.get_ref())).filter(|n| !notes.contains(n)).collect::<Vec<_>>());
        Ok(model
            .instances
            .iter()
            .map(|instance| {
                let (material_name, material) =
                    chosen.clone().unwrap_or_else(|| (instance.material_name.clone(), materials::from_pbr(&instance.material)));
                Object {
                    mesh: MeshSource::Model(Arc::clone(&instance.mesh)),
                    segments: 1,
                    segments_given: Given::Scene,
                    interpolation,
                    material_name,
                    material,
                    translation,
                    rotation,
                    scale,
                    placement: instance.transform,
                    two_sided: instance.double_sided,
                    unlit: instance.unlit && chosen.is_none(),
                    texture: instance.texture.clone(),
                    entry: None,
                }
            })
            .collect())
    }

    fn named_material(&self, name: &S<String>, materials: &BTreeMap<&str, Material>) -> Result<Material> {
        materials.get(name.get_ref().as_str()).cloned().or_else(|| materials::classic(name.get_ref())).ok_or_else(|| {
            let mut known: Vec<String> = materials.keys().map(|k| k.to_string()).collect();
            known.extend(materials::names().map(String::from));
            let (given, hint) = (super::words::echo(name.get_ref()), super::words::did_you_mean(name.get_ref(), known.iter().map(String::as_str)));
            self.error(name.span(), format!("unknown material {given}{hint}; known: {}", known.join(", ")))
        })
    }

    /// The entry's translation, rotation (degrees) and scale.
    fn transform(&self, raw: &RawObject) -> Result<(DVec3, DVec3, DVec3)> {
        let vector = |v: &Option<S<Vec3>>, default: DVec3, what: &str| v.as_ref().map_or(Ok(default), |v| self.vector(v, what));
        let scale = raw.scale.as_ref().map_or(DVec3::ONE, |s| DVec3::from_array(s.get_ref().0));
        if let Some(s) = &raw.scale {
            self.at(s, rules::scale(scale))?;
        }
        Ok((vector(&raw.translation, DVec3::ZERO, "translation")?, vector(&raw.rotation, DVec3::ZERO, "rotation")?, scale))
    }
}
