//! glTF 2.0 models (the `gltf` crate parses and validates the JSON and GLB container; this
//! module reads only what the chosen scene draws, checks every size first, and turns it into
//! vkshade's meshes, materials, cameras and lights).
//!
//! Errors name the file and the JSON pointer of the part at fault (`model.gltf: /accessors/3:
//! count 4000 runs past bufferView 1 (byteLength 2048)`).

use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::sync::Arc;

use glam::{DMat4, DVec3};

use crate::error::{Error, Result};
use crate::mesh::Mesh;

mod geometry;
pub mod material;
mod nodes;
mod reading;
mod source;
pub mod texture;

pub use geometry::PrimitiveStats;
pub use nodes::{LightKind, ModelCamera, ModelLight};
use nodes::Walk;
use reading::Reading;

/// How to load a model.
#[derive(Clone, Debug)]
pub struct LoadOptions {
    /// Read external URIs outside the model's folder (absolute paths, `..`).
    pub allow_outside_uris: bool,
    /// The most bytes the file, its buffers and its decoded meshes may take together.
    pub memory_budget: u64,
    /// Only the nodes of this name (and their children), else the whole scene.
    pub node: Option<String>,
    /// The file's scene to take, else its default scene (or scene 0).
    pub scene: Option<usize>,
    /// Read the materials' base colour textures (and the coordinates they need); false where
    /// the scene replaces the file's materials.
    pub textures: bool,
}

impl Default for LoadOptions {
    fn default() -> Self {
        LoadOptions { allow_outside_uris: false, memory_budget: 4 << 30, node: None, scene: None, textures: true }
    }
}

/// One primitive of the file as a mesh in its own coordinates, shared by the nodes that draw it.
#[derive(Debug, PartialEq)]
pub struct MeshData {
    /// The triangles, in the primitive's coordinates.
    pub mesh: Arc<Mesh>,
    /// "Duck.gltf mesh 0 (\"LOD3spShape\") primitive 0"
    pub label: String,
    /// A sphere around the mesh, in its coordinates.
    pub centre: DVec3,
    /// The sphere's radius.
    pub radius: f64,
    /// What loading it dropped or repaired.
    pub stats: PrimitiveStats,
}

/// A primitive drawn by a node: the mesh, where the node puts it, and its material.
#[derive(Clone, Debug)]
pub struct Instance {
    /// The primitive.
    pub mesh: Arc<MeshData>,
    /// The node's world matrix (the scene's root to the node).
    pub transform: DMat4,
    /// Its glTF material's factors (the scene maps them to the lecture's terms).
    pub material: material::Pbr,
    /// The material's name in the file (or its index).
    pub material_name: String,
    /// glTF `doubleSided`: lit on both sides.
    pub double_sided: bool,
    /// `KHR_materials_unlit`: drawn unlit.
    pub unlit: bool,
    /// The material's base colour texture (it multiplies Ka, Kd and the surface colour).
    pub texture: Option<Arc<texture::Texture>>,
}

/// What a glTF file gives a scene.
#[derive(Debug)]
pub struct Model {
    /// The glTF file.
    pub path: PathBuf,
    /// The files read: the glTF file and those beside it that its buffers and images name.
    pub files: Vec<PathBuf>,
    /// The primitives the chosen scene's nodes draw.
    pub instances: Vec<Instance>,
    /// Its cameras, where its nodes put them.
    pub cameras: Vec<ModelCamera>,
    /// Its `KHR_lights_punctual` lights.
    pub lights: Vec<ModelLight>,
    /// Said in the plan: what was skipped and why.
    pub notes: Vec<String>,
}

impl Model {
    /// The box around every drawn vertex, in world coordinates (min, max).
    pub fn bounds(&self) -> (DVec3, DVec3) {
        let mut low = DVec3::splat(f64::INFINITY);
        let mut high = DVec3::splat(f64::NEG_INFINITY);
        for instance in &self.instances {
            for p in &instance.mesh.mesh.positions {
                let w = instance.transform.transform_point3(DVec3::from_array(p.map(f64::from)));
                (low, high) = (low.min(w), high.max(w));
            }
        }
        (low, high)
    }
}

/// Makes errors about one file.
pub(crate) struct Failure {
    path: String,
}

impl Failure {
    pub(crate) fn at(&self, pointer: &str, message: impl Into<String>) -> Error {
        Error::Model { path: self.path.clone(), pointer: pointer.to_string(), message: message.into() }
    }
}

/// `accessors[3].count` (the gltf crate's path) as a JSON pointer, `/accessors/3/count`.
fn json_pointer(path: &str) -> String {
    let path = path.split(" = ").next().unwrap_or(path);
    let mut out = String::new();
    for part in path.split('.') {
        for piece in part.split('[') {
            let piece = piece.trim_end_matches(']').trim_matches('"');
            if !piece.is_empty() {
                out.push('/');
                out.push_str(piece);
            }
        }
    }
    out
}


/// gltf-json's validation reads each primitive's POSITION accessor without checking its index
/// (and panics on one out of range): that index is checked here first.
fn positions_in_range(root: &gltf::json::Root) -> std::result::Result<(), gltf::Error> {
    use gltf::json::validation::Checked;
    for (m, mesh) in root.meshes.iter().enumerate() {
        for (p, primitive) in mesh.primitives.iter().enumerate() {
            if let Some(index) = primitive.attributes.get(&Checked::Valid(gltf::json::mesh::Semantic::Positions)) {
                if index.value() >= root.accessors.len() {
                    let path = gltf::json::Path(format!("meshes[{m}].primitives[{p}].attributes[\"POSITION\"]"));
                    return Err(gltf::Error::Validation(vec![(path, gltf::json::validation::Error::IndexOutOfBounds)]));
                }
            }
        }
    }
    Ok(())
}

/// Loads the part of a glTF file that `options` chooses.
pub fn load(path: &Path, options: &LoadOptions) -> Result<Model> {
    let fail = Failure { path: path.display().to_string() };
    let mut budget = options.memory_budget;
    let bytes = source::read_bounded(path, budget, &fail)?;
    budget -= bytes.len() as u64;
    let gltf::Gltf { document, blob } = parse(&bytes, &fail)?;
    drop(bytes);
    let folder = path.parent().unwrap_or(Path::new(".")).to_path_buf();
    let scene = chosen_scene(&document, options, &fail)?;
    let Walk { drawn, mut cameras, mut lights } = nodes::walk(&scene, options, &fail)?;
    let primitives: Vec<(gltf::Node, DMat4, gltf::Primitive)> = drawn
        .iter()
        .filter_map(|(node, world)| node.mesh().map(|mesh| (node, world, mesh)))
        .flat_map(|(node, world, mesh)| mesh.primitives().map(move |p| (node.clone(), *world, p)))
        .collect();
    let buffers = read_buffers(&document, &primitives, blob, &folder, options, &mut budget, &fail)?;

    let file = path.file_name().map_or_else(|| fail.path.clone(), |f| f.to_string_lossy().into_owned());
    let mut reading = Reading { file, buffers, folder, options, budget, fail, notes: Vec::new(), meshes: HashMap::new(), textures: HashMap::new() };
    let mut instances = Vec::new();
    for (node, world, primitive) in primitives {
        instances.extend(reading.instance(&node, world, &primitive)?);
    }
    if instances.is_empty() {
        return Err(reading.fail.at(&format!("/scenes/{}", scene.index()), "nothing to draw: no triangles in the chosen nodes"));
    }
    let mut notes = reading.notes;
    let (all_meshes, all_images) = (document.meshes().map(|m| m.primitives().len()).sum::<usize>(), document.images().len());
    let (drawn_meshes, drawn_images) = (reading.meshes.len(), reading.textures.len());
    if drawn_meshes < all_meshes || drawn_images < all_images {
        notes.push(format!(
            "{} of the file's {all_meshes} primitives and {} of its {all_images} images are not drawn here: not read",
            all_meshes - drawn_meshes,
            all_images.saturating_sub(drawn_images)
        ));
    }
    if document.skins().len() > 0 {
        notes.push("skins: drawn in the static pose (no skinning)".into());
    }
    if document.animations().len() > 0 {
        notes.push("animations: drawn in the static pose (not played)".into());
    }
    cameras.sort_by_key(|c| c.index);
    lights.sort_by_key(|l| l.node);
    let mut files = vec![path.to_path_buf()];
    files.extend(source::local_files(&document, &reading.folder, options.allow_outside_uris));
    Ok(Model { path: path.to_path_buf(), files, instances, cameras, lights, notes })
}

/// The file parsed and validated by the `gltf` crate, its errors said with their JSON pointer.
fn parse(bytes: &[u8], fail: &Failure) -> Result<gltf::Gltf> {
    let document = gltf::Gltf::from_slice_without_validation(bytes).and_then(|gltf| {
        positions_in_range(gltf.document.as_json())?;
        let document = gltf::Document::from_json(gltf.document.into_json())?;
        Ok(gltf::Gltf { document, blob: gltf.blob })
    });
    document.map_err(|e| match e {
        gltf::Error::Validation(errors) => {
            let (at, error) = &errors[0];
            let what = match (error, at.0.split_once(" = ")) {
                (gltf::json::validation::Error::Unsupported, Some((_, name))) => format!(
                    "unsupported required extension {name} (vkshade reads {})",
                    gltf::json::extensions::ENABLED_EXTENSIONS.join(", ")
                ),
                (other, _) => format!("{other}"),
            };
            let more = if errors.len() > 1 { format!(" (and {} more)", errors.len() - 1) } else { String::new() };
            fail.at(&json_pointer(&at.0), format!("{what}{more}"))
        }
        gltf::Error::Deserialize(e) => fail.at("", format!("not valid glTF JSON: {e}")),
        gltf::Error::Binary(e) => fail.at("", format!("not a valid GLB container: {e:?}")),
        other => fail.at("", other.to_string()),
    })
}

/// The file's scene that `options` names, else its default scene (or scene 0).
fn chosen_scene<'a>(document: &'a gltf::Document, options: &LoadOptions, fail: &Failure) -> Result<gltf::Scene<'a>> {
    match options.scene {
        Some(n) => document.scenes().nth(n).ok_or_else(|| fail.at("/scenes", format!("no scene {n} (the file has {})", document.scenes().len()))),
        None => document.default_scene().or_else(|| document.scenes().next()).ok_or_else(|| fail.at("/scenes", "the file has no scene to draw")),
    }
}

/// The buffers the drawn primitives use (the others are left empty), each checked to hold its
/// byteLength, within what is left of the budget.
fn read_buffers(
    document: &gltf::Document,
    primitives: &[(gltf::Node, DMat4, gltf::Primitive)],
    mut blob: Option<Vec<u8>>,
    folder: &Path,
    options: &LoadOptions,
    budget: &mut u64,
    fail: &Failure,
) -> Result<Vec<Vec<u8>>> {
    let mut needed = vec![false; document.buffers().len()];
    for (_, _, primitive) in primitives {
        let accessors = primitive.attributes().map(|(_, a)| a).chain(primitive.indices());
        for accessor in accessors {
            let views = accessor.view().into_iter().chain(accessor.sparse().into_iter().flat_map(|s| [s.indices().view(), s.values().view()]));
            for view in views {
                needed[view.buffer().index()] = true;
            }
        }
        let image = primitive.material().pbr_metallic_roughness().base_color_texture().map(|info| info.texture().source().source());
        if let (true, Some(gltf::image::Source::View { view, .. })) = (options.textures, image) {
            needed[view.buffer().index()] = true;
        }
    }
    let mut buffers = Vec::with_capacity(needed.len());
    for (buffer, needed) in document.buffers().zip(needed) {
        let pointer = format!("/buffers/{}", buffer.index());
        let data = match (needed, buffer.source()) {
            (false, _) => Vec::new(),
            (true, gltf::buffer::Source::Bin) => {
                // Only buffer 0 may be the binary chunk: it is taken, not copied.
                blob.take().ok_or_else(|| fail.at(&pointer, "it is the GLB binary chunk, and the file has none"))?
            }
            (true, gltf::buffer::Source::Uri(uri)) => source::resolve(uri, folder, options.allow_outside_uris, *budget, &pointer, fail)?,
        };
        if needed && (data.len() as u64) < buffer.length() as u64 {
            return Err(fail.at(&pointer, format!("holds {} bytes, fewer than its byteLength {}", data.len(), buffer.length())));
        }
        *budget = budget.saturating_sub(data.len() as u64);
        buffers.push(data);
    }
    Ok(buffers)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn paths_become_json_pointers() {
        assert_eq!(json_pointer("accessors[3].count"), "/accessors/3/count");
        assert_eq!(json_pointer("extensionsRequired[0] = \"KHR_draco_mesh_compression\""), "/extensionsRequired/0");
        assert_eq!(json_pointer("meshes[0].primitives[1].attributes[\"POSITION\"]"), "/meshes/0/primitives/1/attributes/POSITION");
    }
}
