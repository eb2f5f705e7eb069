//! The drawn primitives read into instances: each primitive's mesh and each texture read once,
//! however many nodes draw them, within what is left of the memory budget.

use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::sync::Arc;

use glam::{DMat4, DVec3};

use super::geometry::{self, PrimitiveStats};
use super::{material, source, texture, Failure, Instance, LoadOptions, MeshData};
use crate::error::Result;
use crate::mesh::Mesh;

/// Reading the drawn primitives: what is left of the budget, and each primitive's mesh and
/// each texture read once, however many nodes draw them.
pub(super) struct Reading<'a> {
    pub(super) file: String,
    pub(super) buffers: Vec<Vec<u8>>,
    pub(super) folder: PathBuf,
    pub(super) options: &'a LoadOptions,
    pub(super) budget: u64,
    pub(super) fail: Failure,
    pub(super) notes: Vec<String>,
    /// By (mesh, primitive): its mesh, None where it draws no triangles.
    pub(super) meshes: HashMap<(usize, usize), Option<Arc<MeshData>>>,
    /// By texture index.
    pub(super) textures: HashMap<usize, Arc<texture::Texture>>,
}

impl Reading<'_> {
    /// The instance of `primitive` that `node` draws at `world`, None where it draws no
    /// triangles.
    pub(super) fn instance(&mut self, node: &gltf::Node, world: DMat4, primitive: &gltf::Primitive) -> Result<Option<Instance>> {
        let mesh = node.mesh().expect("the node draws a mesh");
        let key = (mesh.index(), primitive.index());
        let data = match self.meshes.get(&key) {
            Some(data) => data.clone(),
            None => {
                let data = self.mesh(&mesh, primitive)?;
                self.meshes.insert(key, data.clone());
                data
            }
        };
        let Some(data) = data.filter(|d| !d.mesh.indices.is_empty()) else { return Ok(None) };
        let gltf_material = primitive.material();
        let texture = match (self.options.textures, gltf_material.pbr_metallic_roughness().base_color_texture()) {
            (true, Some(info)) => Some(self.texture(&info)?),
            _ => None,
        };
        let material_name = gltf_material.name().map_or_else(
            || gltf_material.index().map_or("the glTF default material".to_string(), |i| format!("material {i}")),
            str::to_string,
        );
        Ok(Some(Instance {
            mesh: data,
            transform: world,
            material: material::of(&gltf_material),
            material_name,
            double_sided: gltf_material.double_sided(),
            unlit: gltf_material.unlit(),
            texture,
        }))
    }

    /// `primitive` of `mesh` read, its accessors checked and its decoded size within the
    /// budget; None (with a note) for points and lines.
    fn mesh(&mut self, mesh: &gltf::Mesh, primitive: &gltf::Primitive) -> Result<Option<Arc<MeshData>>> {
        let key = (mesh.index(), primitive.index());
        let pointer = format!("/meshes/{}/primitives/{}", key.0, key.1);
        let mut bytes = 0;
        for accessor in primitive.attributes().map(|(_, a)| a).chain(primitive.indices()) {
            bytes += geometry::check_accessor(&accessor, &self.buffers, &self.fail)?;
        }
        // Decoded, a vertex takes 24 bytes and an index 4, with room for the strips' growth.
        let vertices = primitive.get(&gltf::Semantic::Positions).map_or(0, |a| a.count() as u64);
        let decoded = vertices * 24 + primitive.indices().map_or(vertices, |a| a.count() as u64) * 12 + bytes;
        if decoded > self.budget {
            let budget = self.budget;
            return Err(self.fail.at(&pointer, format!("needs about {decoded} bytes decoded, over what is left of the memory budget ({budget} bytes)")));
        }
        self.budget -= decoded;
        let uv_set = self.options.textures.then(|| primitive.material().pbr_metallic_roughness().base_color_texture()).flatten().map(|t| t.tex_coord());
        let (mut mesh_data, stats) = match geometry::read_primitive(primitive, &self.buffers, uv_set, &pointer, &self.fail)? {
            geometry::Primitive::Triangles(mesh_data, stats) => (mesh_data, stats),
            geometry::Primitive::Skipped(mode) => {
                self.notes.push(format!("{pointer}: a {mode} primitive, skipped (only triangles are lit)"));
                return Ok(None);
            }
        };
        // glTF draws the back faces of single-sided materials not at all.
        mesh_data.closed = !primitive.material().double_sided();
        let file = &self.file;
        let label = match mesh.name() {
            Some(name) => format!("{file} mesh {} (\"{name}\") primitive {}", key.0, key.1),
            None => format!("{file} mesh {} primitive {}", key.0, key.1),
        };
        if stats.degenerate > 0 {
            self.notes.push(format!("{label}: {} degenerate triangle(s) dropped", stats.degenerate));
        }
        if stats.normals_made {
            self.notes.push(format!("{label}: no normals in the file; made by averaging the faces' normals, area-weighted"));
        }
        if stats.normals_replaced > 0 {
            self.notes.push(format!("{label}: {} zero or non-finite normal(s) replaced by averaged ones", stats.normals_replaced));
        }
        Ok(Some(Arc::new(bounded(mesh_data, label, stats))))
    }

    /// The base colour texture `info` names, read once.
    fn texture(&mut self, info: &gltf::texture::Info) -> Result<Arc<texture::Texture>> {
        let index = info.texture().index();
        if let Some(texture) = self.textures.get(&index) {
            return Ok(Arc::clone(texture));
        }
        let texture = Arc::new(read_texture(info, &self.buffers, &self.folder, self.options, &mut self.budget, &self.fail)?);
        self.textures.insert(index, Arc::clone(&texture));
        Ok(texture)
    }
}

/// A material's base colour texture: its image's bytes (from a buffer view or a URI), decoded
/// within the budget, with the texture's sampler.
fn read_texture(
    info: &gltf::texture::Info,
    buffers: &[Vec<u8>],
    folder: &Path,
    options: &LoadOptions,
    budget: &mut u64,
    fail: &Failure,
) -> Result<texture::Texture> {
    let gltf_texture = info.texture();
    let image = gltf_texture.source();
    let pointer = format!("/images/{}", image.index());
    let owned;
    let bytes: &[u8] = match image.source() {
        gltf::image::Source::View { view, .. } => {
            let data = &buffers[view.buffer().index()];
            let end = view.offset() + view.length();
            data.get(view.offset()..end).ok_or_else(|| {
                fail.at(&format!("/bufferViews/{}", view.index()), format!("bytes {}..{end} run past buffer {} ({} bytes)", view.offset(), view.buffer().index(), data.len()))
            })?
        }
        gltf::image::Source::Uri { uri, .. } => {
            owned = source::resolve(uri, folder, options.allow_outside_uris, *budget, &pointer, fail)?;
            &owned
        }
    };
    let levels = texture::decode(bytes, *budget, &pointer, fail)?;
    let size: u64 = levels.iter().map(|l| l.rgba.len() as u64).sum();
    *budget = budget.saturating_sub(size);
    let label = format!("/textures/{} (image {}, {}x{})", gltf_texture.index(), image.index(), levels[0].width, levels[0].height);
    Ok(texture::Texture { levels, sampler: texture::Sampler::of(&gltf_texture.sampler()), tex_coord: info.tex_coord(), label })
}

/// The mesh with a sphere around it (about its box's centre).
fn bounded(mesh: Mesh, label: String, stats: PrimitiveStats) -> MeshData {
    let points = || mesh.positions.iter().map(|p| DVec3::from_array(p.map(f64::from)));
    let (low, high) = points().fold((DVec3::splat(f64::INFINITY), DVec3::splat(f64::NEG_INFINITY)), |(l, h), p| (l.min(p), h.max(p)));
    let centre = (low + high) / 2.0;
    let radius = points().map(|p| p.distance(centre)).fold(0.0, f64::max);
    MeshData { mesh: Arc::new(mesh), label, centre, radius, stats }
}

