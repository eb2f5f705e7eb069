//! `[[objects]]`: a mesh (built in, or a glTF primitive), its material and its transform.

use std::sync::Arc;

use glam::{DMat3, DMat4, DVec3};

use super::{Mesh, MeshData, Model, Shading};

/// A material: the lecture's `Ka, Kd, Ks, alpha, Ke` (the classic table's entries, or a
/// `[materials]` one).
#[derive(Clone, Debug, PartialEq)]
#[non_exhaustive]
pub struct Material {
    /// `Ka`.
    pub ambient: DVec3,
    /// `Kd`.
    pub diffuse: DVec3,
    /// `Ks`.
    pub specular: DVec3,
    /// Phong's alpha.
    pub shininess: f64,
    /// Blinn-Phong's beta; None = 4 alpha (see [`Material::blinn_phong_exponent`]).
    pub blinn_shininess: Option<f64>,
    /// `Ke`, the emission.
    pub emission: DVec3,
    /// Gooch surface colour; None = the diffuse colour.
    pub surface: Option<DVec3>,
}

impl Material {
    /// `Ka`, `Kd`, `Ks` and Phong's alpha; no emission, Blinn-Phong's beta 4 alpha, the
    /// surface colour the diffuse one.
    pub fn new(ambient: DVec3, diffuse: DVec3, specular: DVec3, shininess: f64) -> Material {
        Material { ambient, diffuse, specular, shininess, blinn_shininess: None, emission: DVec3::ZERO, surface: None }
    }

    /// Blinn-Phong's exponent beta: the material's own, or 4 alpha. The angle between n and h
    /// is about half the angle between r and v, and cos(x/2)^(4 alpha) ~ cos(x)^alpha for small
    /// x, so 4 alpha gives a highlight of the same size (the lecture: 2 to 4 times alpha).
    pub fn blinn_phong_exponent(&self) -> f64 {
        self.blinn_shininess.unwrap_or(4.0 * self.shininess)
    }

    /// The surface colour of Gooch and unlit shading: the material's own, or its diffuse colour.
    pub fn surface_colour(&self) -> DVec3 {
        self.surface.unwrap_or(self.diffuse)
    }
}

/// An object's mesh: a built-in one (made at `segments`) or a glTF primitive.
#[derive(Clone, Debug, PartialEq)]
#[non_exhaustive]
pub enum MeshSource {
    /// The sphere of radius 1 about the origin.
    Sphere,
    /// The cube [-1, 1]^3.
    Cube,
    /// The square [-1, 1]^2 in the XZ plane, facing +Y.
    Plane,
    /// The torus about the Y axis: ring radius 1, tube radius 0.25.
    Torus,
    /// A primitive of a glTF file.
    Model(Arc<MeshData>),
}

impl MeshSource {
    /// The scene file's name of the mesh.
    pub fn name(&self) -> &'static str {
        match self {
            MeshSource::Sphere => "sphere",
            MeshSource::Cube => "cube",
            MeshSource::Plane => "plane",
            MeshSource::Torus => "torus",
            MeshSource::Model(_) => "glTF",
        }
    }

    /// Whether its back faces are never to be drawn (`Mesh::closed`), known without building it.
    pub fn closed(&self) -> bool {
        match self {
            MeshSource::Sphere | MeshSource::Cube | MeshSource::Torus => true,
            MeshSource::Plane => false,
            MeshSource::Model(data) => data.mesh.closed,
        }
    }

    /// Vertices and triangles of this mesh at `segments` (at most: a sphere's poles lose some),
    /// known without building it.
    pub fn size(&self, segments: u32) -> (u64, u64) {
        let grid = |columns: u32, rows: u32| {
            let (c, r) = (columns.max(1) as u64, rows.max(1) as u64);
            ((c + 1) * (r + 1), 2 * c * r)
        };
        match self {
            MeshSource::Sphere => grid(segments, (segments / 2).max(2)),
            MeshSource::Torus => grid(segments, (segments / 2).max(3)),
            MeshSource::Plane => grid(segments, segments),
            MeshSource::Cube => (24, 12),
            MeshSource::Model(data) => (data.mesh.positions.len() as u64, data.mesh.triangle_count() as u64),
        }
    }

    /// The fewest `segments` the mesh can be built with (the cube ignores them).
    pub fn min_segments(&self) -> u32 {
        match self {
            MeshSource::Sphere => 4,
            MeshSource::Cube | MeshSource::Plane | MeshSource::Model(_) => 1,
            MeshSource::Torus => 6,
        }
    }
}

/// The most `segments` a built-in mesh may have.
pub const MAX_SEGMENTS: u32 = 4096;

/// An `[[objects]]` entry (or one primitive of a glTF entry).
#[derive(Clone, Debug, PartialEq)]
#[non_exhaustive]
pub struct Object {
    /// Its mesh.
    pub mesh: MeshSource,
    /// The built-in mesh's resolution.
    pub segments: u32,
    /// Where `segments` comes from: an error budget may choose them where they are open.
    pub segments_given: super::Given,
    /// Its own interpolation, in place of `[shading] interpolation` (`interpolation` of its
    /// `[[objects]]` entry; what an error budget chooses). None: the scene's.
    pub interpolation: Option<super::Interpolation>,
    /// The table or `[materials]` name it was given by.
    pub material_name: String,
    /// Its material.
    pub material: Material,
    /// World translation.
    pub translation: DVec3,
    /// Degrees about X, then Y, then Z.
    pub rotation: DVec3,
    /// Scale along x, y and z, each non-zero.
    pub scale: DVec3,
    /// Where the mesh's file puts it (a glTF node's world matrix; the identity for built-in
    /// meshes), applied before the object's own transform.
    pub placement: DMat4,
    /// Lit on both sides whatever `[shading] two_sided` says (a glTF `doubleSided` material).
    pub two_sided: bool,
    /// Drawn unlit whatever the scene's model (a glTF material with `KHR_materials_unlit`).
    pub unlit: bool,
    /// A base colour texture (a glTF material's): it multiplies Ka, Kd and the surface colour.
    pub texture: Option<Arc<crate::model::texture::Texture>>,
    /// The scene file's `[[objects]]` entry it came from, counted from 0 (a glTF entry makes one
    /// object per primitive); None for an object made in code.
    pub entry: Option<usize>,
}


impl Object {
    /// `mesh` in `material`, at the origin, unrotated and unscaled, at 64 segments.
    pub fn new(mesh: MeshSource, material: Material) -> Object {
        Object {
            mesh,
            segments: 64,
            segments_given: super::Given::Open,
            interpolation: None,
            material_name: String::new(),
            material,
            translation: DVec3::ZERO,
            rotation: DVec3::ZERO,
            scale: DVec3::ONE,
            placement: DMat4::IDENTITY,
            two_sided: false,
            unlit: false,
            texture: None,
            entry: None,
        }
    }

    /// Its interpolation: its own, else the scene's.
    pub fn interpolation(&self, shading: &Shading) -> super::Interpolation {
        self.interpolation.unwrap_or(shading.interpolation)
    }

    /// M = T Rz Ry Rx S P: the file's placement, then scale, rotate about X, Y, Z, translate.
    pub fn model_matrix(&self) -> DMat4 {
        let r = self.rotation;
        DMat4::from_translation(self.translation)
            * DMat4::from_rotation_z(r.z.to_radians())
            * DMat4::from_rotation_y(r.y.to_radians())
            * DMat4::from_rotation_x(r.x.to_radians())
            * DMat4::from_scale(self.scale)
            * self.placement
    }

    /// Whether its back faces are lit with the turned normal: the scene's choice, or its own.
    pub fn lit_two_sided(&self, shading: &Shading) -> bool {
        shading.two_sided || self.two_sided
    }

    /// The model it is shaded with: the scene's, or unlit where its material says so.
    pub fn model(&self, shading: &Shading) -> Model {
        if self.unlit {
            Model::Unlit
        } else {
            shading.model
        }
    }

    /// The lecture's normal matrix, `transpose(inverse(M))` of the upper 3x3.
    pub fn normal_matrix(&self) -> DMat3 {
        DMat3::from_mat4(self.model_matrix()).inverse().transpose()
    }

    /// The mesh in object space.
    pub fn mesh(&self) -> Arc<Mesh> {
        match &self.mesh {
            MeshSource::Sphere => Arc::new(Mesh::sphere(self.segments)),
            MeshSource::Cube => Arc::new(Mesh::cube()),
            MeshSource::Plane => Arc::new(Mesh::plane(self.segments)),
            MeshSource::Torus => Arc::new(Mesh::torus(self.segments)),
            MeshSource::Model(data) => Arc::clone(&data.mesh),
        }
    }
}
