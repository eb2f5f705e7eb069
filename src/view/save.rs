//! What the student found, kept: the scene as the window shows it, written as a scene file that
//! `vkshade render` renders to the same image. The file it was read from is the starting point
//! (its comments, materials and objects stay); the camera, the lights, the switches, the
//! edited materials and the window's size are written over it. A PNG of the frame is written
//! beside a scene file of the same name.

use std::path::{Component, Path, PathBuf};

use glam::DVec3;
use toml_edit::{value, Array, ArrayOfTables, DocumentMut, Item, Table};

use super::controls::Switches;
use crate::error::{Error, Result};
use crate::scene::{Cone, LightKind, MeshSource, Projection, Scene, TERMS};

/// What the scene file is made from.
pub(crate) struct Edited<'a> {
    /// The text the scene was read from (a glTF file's made-up text).
    pub(crate) text: &'a str,
    /// The folder its relative paths start from.
    pub(crate) folder: &'a Path,
    /// The scene as read.
    pub(crate) original: &'a Scene,
    /// The scene with the panel's edits and the camera as it is now (switches not applied).
    pub(crate) edited: &'a Scene,
    pub(crate) switches: &'a Switches,
    /// The frame's size.
    pub(crate) size: (u32, u32),
}

fn vector(x: DVec3) -> Item {
    value(Array::from_iter([x.x, x.y, x.z]))
}

fn bad(message: String) -> Error {
    Error::InvalidArgument { message }
}

/// The scene file's text for the scene as shown, written to be read from `to_folder`.
pub(crate) fn scene_text(e: &Edited<'_>, to_folder: &Path) -> Result<String> {
    let mut doc: DocumentMut = e.text.parse().map_err(|err| bad(format!("the scene's text does not parse again: {err}")))?;
    let scene = e.edited;

    let output = table(&mut doc, "output");
    output["width"] = value(i64::from(e.size.0));
    output["height"] = value(i64::from(e.size.1));
    output["samples"] = value(i64::from(e.switches.samples.unwrap_or(scene.output.samples)));
    if let Some(term) = e.switches.term {
        output["term"] = value(TERMS.iter().find(|t| t.1 == term).map_or("full", |t| t.0));
    }
    // The lights written are those the scene has now: a file's `light` chose among them already.
    output.remove("light");
    if let Some(k) = e.switches.light {
        output["light"] = value(k as i64 + 1);
    }

    let mut camera = Table::new();
    let c = &scene.camera;
    camera["eye"] = vector(c.eye);
    camera["target"] = vector(c.target);
    camera["up"] = vector(c.up);
    match c.projection {
        Projection::Orthographic { ymag } => {
            camera["projection"] = value("orthographic");
            camera["ymag"] = value(ymag);
        }
        Projection::Perspective => camera["fov_y"] = value(c.fov_y),
    }
    camera["near"] = value(c.near);
    if let Some(far) = c.far {
        camera["far"] = value(far);
    }
    camera.decor_mut().set_prefix("\n");
    doc["camera"] = Item::Table(camera);

    let shading = table(&mut doc, "shading");
    shading["model"] = value(e.switches.model.unwrap_or(scene.shading.model).name());
    // An interpolation the scene leaves open stays open (an error budget's to choose).
    if e.switches.interpolation.is_some() || scene.shading.interpolation_given != crate::scene::Given::Open || shading.contains_key("interpolation") {
        shading["interpolation"] = value(e.switches.interpolation.unwrap_or(scene.shading.interpolation).name());
    }
    shading["global_ambient"] = vector(scene.shading.global_ambient);
    let literal = e.switches.literal.unwrap_or(scene.shading.literal);
    if literal || shading.contains_key("literal") {
        shading["literal"] = value(literal);
    }

    let mut lights = ArrayOfTables::new();
    for light in &scene.lights {
        let mut t = light_table(light);
        t.decor_mut().set_prefix("\n");
        lights.push(t);
    }
    doc.remove("lights");
    if !lights.is_empty() {
        doc["lights"] = Item::ArrayOfTables(lights);
    }

    objects(&mut doc, e, to_folder)?;
    Ok(doc.to_string())
}

/// The `[output]`-like table `name`: the file's (an inline one made a table), or a new one.
fn table<'d>(doc: &'d mut DocumentMut, name: &str) -> &'d mut Table {
    let item = doc.as_table_mut().entry(name).or_insert(Item::None);
    *item = match std::mem::take(item) {
        Item::Table(t) => Item::Table(t),
        Item::Value(toml_edit::Value::InlineTable(t)) => Item::Table(t.into_table()),
        _ => {
            let mut t = Table::new();
            t.decor_mut().set_prefix("\n");
            Item::Table(t)
        }
    };
    item.as_table_mut().expect("made a table above")
}

/// The `[[objects]]` entries, an inline array of inline tables made an array of tables.
fn entries<'d>(doc: &'d mut DocumentMut, name: &str) -> Option<&'d mut ArrayOfTables> {
    let item = doc.get_mut(name)?;
    if let Some(array) = item.as_array() {
        let mut tables = ArrayOfTables::new();
        for value in array.iter() {
            tables.push(value.as_inline_table()?.clone().into_table());
        }
        *item = Item::ArrayOfTables(tables);
    }
    item.as_array_of_tables_mut()
}

fn light_table(light: &crate::scene::Light) -> Table {
    let mut t = Table::new();
    let attenuated = |t: &mut Table| t["attenuation"] = vector(light.attenuation);
    match light.kind {
        LightKind::Point { position } => {
            t["type"] = value("point");
            t["position"] = vector(position);
            attenuated(&mut t);
        }
        LightKind::Directional { direction } => {
            t["type"] = value("directional");
            t["direction"] = vector(direction);
        }
        LightKind::Spot { position, direction, cone } => {
            t["type"] = value("spot");
            t["position"] = vector(position);
            t["direction"] = vector(direction);
            attenuated(&mut t);
            match cone {
                Cone::InnerOuter { inner, outer } => {
                    t["inner_angle"] = value(inner);
                    t["outer_angle"] = value(outer);
                }
                Cone::Exponent { cutoff, exponent } => {
                    t["cutoff"] = value(cutoff);
                    t["exponent"] = value(exponent);
                }
            }
        }
    }
    t["ambient"] = vector(light.ambient);
    t["diffuse"] = vector(light.diffuse);
    t["specular"] = vector(light.specular);
    t
}

/// Each `[[objects]]` entry: its mesh path as read from `to_folder`, the segments the switch
/// chose (and no interpolation of its own where the switch chose one), and its material where the panel changed it (as a new `[materials]` entry).
fn objects(doc: &mut DocumentMut, e: &Edited<'_>, to_folder: &Path) -> Result<()> {
    let mut new_materials = Vec::new();
    if let Some(entries) = entries(doc, "objects") {
        for (index, entry) in entries.iter_mut().enumerate() {
            let made: Vec<usize> = (0..e.edited.objects.len()).filter(|&o| e.edited.objects[o].entry == Some(index)).collect();
            let Some(&first) = made.first() else { continue };
            let object = &e.edited.objects[first];
            let builtin = !matches!(object.mesh, MeshSource::Model(_));
            if let Some(mesh) = entry.get("mesh").and_then(|m| m.as_str()).map(str::to_string) {
                if !builtin && Path::new(&mesh).is_relative() {
                    entry["mesh"] = value(relative_to(&e.folder.join(&mesh), to_folder).display().to_string());
                }
            }
            // The interpolation switch is every object's, as it draws them.
            if e.switches.interpolation.is_some() {
                entry.remove("interpolation");
            }
            if builtin {
                if let Some(segments) = e.switches.segments {
                    entry["segments"] = value(i64::from(segments.max(object.mesh.min_segments())));
                }
            }
            let changed = made.iter().any(|&o| e.original.objects.get(o).map(|x| &x.material) != Some(&e.edited.objects[o].material));
            if changed {
                if !builtin {
                    return Err(bad(format!("object {}: a glTF entry's materials are its file's; give the entry a `material` to edit it here", index + 1)));
                }
                let name = format!("view_object_{}", index + 1);
                entry["material"] = value(name.as_str());
                new_materials.push((name, object.material.clone()));
            }
        }
    }
    if !new_materials.is_empty() {
        let materials = table(doc, "materials");
        materials.set_implicit(true);
        for (name, m) in new_materials {
            let mut t = Table::new();
            t["ambient"] = vector(m.ambient);
            t["diffuse"] = vector(m.diffuse);
            t["specular"] = vector(m.specular);
            t["shininess"] = value(m.shininess);
            if let Some(b) = m.blinn_shininess {
                t["blinn_shininess"] = value(b);
            }
            t["emission"] = vector(m.emission);
            if let Some(s) = m.surface {
                t["surface"] = vector(s);
            }
            t.decor_mut().set_prefix("\n");
            materials[name.as_str()] = Item::Table(t);
        }
    }
    Ok(())
}

/// `path` as seen from `folder`: relative where both are below one root, else absolute.
pub(crate) fn relative_to(path: &Path, folder: &Path) -> PathBuf {
    let (Ok(path), Ok(folder)) = (std::path::absolute(path), std::path::absolute(folder)) else { return path.to_path_buf() };
    fn clean(p: &Path) -> Vec<Component<'_>> {
        let mut out: Vec<Component<'_>> = Vec::new();
        for c in p.components() {
            match c {
                Component::CurDir => {}
                Component::ParentDir if matches!(out.last(), Some(Component::Normal(_))) => {
                    out.pop();
                }
                c => out.push(c),
            }
        }
        out
    }
    let (p, f) = (clean(&path), clean(&folder));
    let common = p.iter().zip(&f).take_while(|(a, b)| a == b).count();
    if common == 0 {
        return path;
    }
    let mut out = PathBuf::new();
    for _ in common..f.len() {
        out.push("..");
    }
    for c in &p[common..] {
        out.push(c.as_os_str());
    }
    out
}

/// The first `STEM-view-N` (N from 1) in `folder` with neither a `.toml` nor a `.png` there
/// (the bare name in the current folder).
pub(crate) fn free_name(folder: &Path, stem: &str) -> Result<PathBuf> {
    for n in 1..100_000 {
        let name = format!("{stem}-view-{n}");
        let base = if folder == Path::new(".") { PathBuf::from(name) } else { folder.join(name) };
        if !base.with_extension("toml").exists() && !base.with_extension("png").exists() {
            return Ok(base);
        }
    }
    Err(bad(format!("{}: no free name {stem}-view-N.toml left", folder.display())))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn relative_paths_climb_out_of_the_folder_and_back_in() {
        assert_eq!(relative_to(Path::new("/a/b/m.glb"), Path::new("/a/c")), PathBuf::from("../b/m.glb"));
        assert_eq!(relative_to(Path::new("/a/b/../m.glb"), Path::new("/a")), PathBuf::from("m.glb"));
    }

    #[test]
    fn inline_tables_are_written_into_too() {
        let text = "format = 1\noutput = { width = 64, height = 48, background = [0.5, 0.0, 0.0] }\n\
                    camera = { eye = [0.0, 0.0, 4.0], target = [0.0, 0.0, 0.0] }\nlights = [{ type = \"directional\", direction = [0.0, -1.0, 0.0] }]\n\
                    objects = [{ mesh = \"sphere\", material = \"gold\" }]\n";
        let original = crate::scene::from_str(text, "inline.toml").unwrap();
        let mut edited = original.clone();
        edited.objects[0].material.shininess = 3.0;
        edited.lights[0].diffuse = DVec3::splat(0.5);
        let switches = Switches::default();
        let e = Edited { text, folder: Path::new("."), original: &original, edited: &edited, switches: &switches, size: (64, 48) };
        let saved = crate::scene::from_str(&scene_text(&e, Path::new(".")).unwrap(), "saved.toml").unwrap();
        assert_eq!(saved.output.background, original.output.background);
        assert_eq!(saved.objects[0].material.shininess, 3.0);
        assert_eq!(saved.lights, edited.lights);
    }

    #[test]
    fn the_saved_text_reads_back_as_the_scene_shown() {
        let text = crate::scene::DEFAULT_SCENE;
        let original = crate::scene::from_str(text, "default.toml").unwrap();
        let mut edited = original.clone();
        edited.camera.eye = DVec3::new(0.1, 2.0 / 3.0, 1e-7 + 3.0);
        edited.lights[0].diffuse = DVec3::new(0.25, 0.5, 0.125);
        edited.objects[0].material.shininess = 77.0;
        let switches = Switches { model: Some(crate::scene::Model::Toon), segments: Some(32), ..Default::default() };
        let e = Edited { text, folder: Path::new("."), original: &original, edited: &edited, switches: &switches, size: (320, 200) };
        let saved = crate::scene::from_str(&scene_text(&e, Path::new(".")).unwrap(), "saved.toml").unwrap();
        let mut wanted = switches.apply(&edited).unwrap();
        wanted.output.width = 320;
        wanted.output.height = 200;
        assert_eq!(saved.camera, wanted.camera);
        assert_eq!(saved.lights, wanted.lights);
        assert_eq!(saved.shading, wanted.shading);
        assert_eq!(saved.objects[0].material, wanted.objects[0].material);
        assert_eq!(saved.objects[0].segments, 32);
        assert_eq!((saved.output.width, saved.output.height), (320, 200));
    }
}
