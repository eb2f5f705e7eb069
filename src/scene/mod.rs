//! The scene: plain, validated data with no Vulkan in it.
//!
//! Loaders (`load` for TOML scene files) produce a [`Scene`]; everything in it has been checked,
//! so the renderer and the f64 reference can use it without further validation.

use std::sync::Arc;

use glam::{DMat3, DMat4, DVec3};

pub use crate::model::MeshData;

mod from_model;
mod load;
pub mod materials;
pub mod mesh;
mod rules;

pub use from_model::model_scene_text;
pub use load::{from_path, from_path_with, from_str, from_str_with};
pub use mesh::Mesh;

/// The most lights one scene may have: the lecture's `MAX_LIGHTS`.
pub const MAX_LIGHTS: usize = 7;

/// The scene built into the binary: the lecture's brass sphere under a point, a directional and
/// a spot light.
pub const DEFAULT_SCENE: &str = include_str!("default.toml");

#[derive(Clone, Debug, PartialEq)]
pub struct Scene {
    pub output: Output,
    pub camera: Camera,
    pub shading: Shading,
    pub lights: Vec<Light>,
    pub objects: Vec<Object>,
    /// What loading the scene's models left out or made up, and why (the plan says it).
    pub notes: Vec<String>,
    /// The files the scene was read from: its scene file, glTF files and theirs (an output must
    /// not replace one).
    pub inputs: Vec<std::path::PathBuf>,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ColorEncoding {
    /// Linear values straight into 8-bit UNORM (classic OpenGL, no gamma).
    Linear,
    /// Encoded to sRGB on store.
    Srgb,
}

/// What the frame is rendered into and read back as.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum PixelFormat {
    /// 8 bits per channel (PNG).
    Rgba8,
    /// 32-bit float per channel, linear (OpenEXR): errors below 1/255 and NaN stay visible.
    Rgba32F,
}

#[derive(Clone, Debug, PartialEq)]
pub struct Output {
    pub width: u32,
    pub height: u32,
    /// MSAA samples: 1, 2, 4 or 8.
    pub samples: u32,
    pub background: DVec3,
    pub color: ColorEncoding,
    pub format: PixelFormat,
}

impl Default for Output {
    /// The scene format's defaults: 800 x 600, one sample, black, linear, 8 bits.
    fn default() -> Self {
        Output { width: 800, height: 600, samples: 1, background: DVec3::ZERO, color: ColorEncoding::Linear, format: PixelFormat::Rgba8 }
    }
}

/// How a camera projects: through a point (perspective) or along parallel rays.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Projection {
    Perspective,
    /// Rays parallel to the view axis, `ymag` above and below it (half the height seen).
    Orthographic { ymag: f64 },
}

#[derive(Clone, Debug, PartialEq)]
pub struct Camera {
    pub eye: DVec3,
    pub target: DVec3,
    pub up: DVec3,
    pub projection: Projection,
    /// Vertical field of view, degrees (perspective).
    pub fov_y: f64,
    pub near: f64,
    /// None: an infinite far plane.
    pub far: Option<f64>,
}

impl Camera {
    /// The narrowest vertical field of view, in degrees, that f32 rasterises cleanly over
    /// `height` pixels: 2e-7 degrees a pixel (at 5e-8, triangles crack along the clipped edges
    /// of a 2048-pixel image).
    pub fn narrowest_fov_y(height: u32) -> f64 {
        2e-7 * height.max(1) as f64
    }

    /// World to view (right-handed, looking down -Z).
    pub fn view(&self) -> DMat4 {
        DMat4::look_at_rh(self.eye, self.target, self.up)
    }

    /// View to Vulkan clip space with **reversed Z** (depth 1 at `near`, 0 at `far` or at
    /// infinity) and Y pointing down, as Vulkan's framebuffer does.
    pub fn projection(&self, aspect: f64) -> DMat4 {
        let n = self.near;
        if let Projection::Orthographic { ymag } = self.projection {
            // depth = (z + far) / (far - near): 1 at z = -near, 0 at z = -far (the loader
            // makes sure an orthographic camera has a far plane).
            let far = self.far.unwrap_or(1e30);
            let range = far - n;
            return DMat4::from_cols_array(&[
                1.0 / (ymag * aspect), 0.0, 0.0, 0.0, //
                0.0, -1.0 / ymag, 0.0, 0.0, //
                0.0, 0.0, 1.0 / range, 0.0, //
                0.0, 0.0, far / range, 1.0,
            ]);
        }
        let f = 1.0 / (self.fov_y.to_radians() * 0.5).tan();
        // depth = (A z + B) / -z: A = n / (far - n), B = far n / (far - n); far -> inf: A = 0, B = n.
        let (a, b) = match self.far {
            Some(far) => (n / (far - n), far * n / (far - n)),
            None => (0.0, n),
        };
        DMat4::from_cols_array(&[
            f / aspect, 0.0, 0.0, 0.0, //
            0.0, -f, 0.0, 0.0, //
            0.0, 0.0, a, -1.0, //
            0.0, 0.0, b, 0.0,
        ])
    }
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Model {
    Phong,
    BlinnPhong,
    Toon,
    Gooch,
    Unlit,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Interpolation {
    Flat,
    Gouraud,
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
    pub fn name(self) -> &'static str {
        MODELS.iter().find(|m| m.1 == self).expect("every model is listed").0
    }
}

impl Interpolation {
    pub fn name(self) -> &'static str {
        INTERPOLATIONS.iter().find(|m| m.1 == self).expect("every interpolation is listed").0
    }
}

#[derive(Clone, Debug, PartialEq)]
pub struct Toon {
    pub bands: u32,
    pub edge_thickness: f64,
    pub specular_cutoff: f64,
}

#[derive(Clone, Debug, PartialEq)]
pub struct Gooch {
    pub cool: DVec3,
    pub warm: DVec3,
    pub alpha: f64,
    pub beta: f64,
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

#[derive(Clone, Debug, PartialEq)]
pub struct Shading {
    pub model: Model,
    pub interpolation: Interpolation,
    pub global_ambient: DVec3,
    pub two_sided: bool,
    /// The most, in 8-bit steps (1/255), that the lights culled from an object may change any of
    /// its pixels; 0 culls only lights that add nothing to it.
    pub light_cull_threshold: f64,
    pub toon: Toon,
    pub gooch: Gooch,
}

impl Default for Shading {
    fn default() -> Self {
        Shading {
            model: Model::Phong,
            interpolation: Interpolation::Phong,
            global_ambient: DVec3::ZERO,
            two_sided: false,
            light_cull_threshold: 0.5,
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

/// How a spotlight's intensity falls off away from its axis. Angles are half-angles in degrees.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Cone {
    /// Full inside `inner`, none outside `outer`, linear in the angle between.
    InnerOuter { inner: f64, outer: f64 },
    /// `cos(phi)^exponent` inside `cutoff`, none outside; `cutoff = 180` is a point light.
    Exponent { cutoff: f64, exponent: f64 },
}

#[derive(Clone, Copy, Debug, PartialEq)]
pub enum LightKind {
    Point { position: DVec3 },
    Directional { direction: DVec3 },
    Spot { position: DVec3, direction: DVec3, cone: Cone },
}

#[derive(Clone, Debug, PartialEq)]
pub struct Light {
    pub kind: LightKind,
    pub ambient: DVec3,
    pub diffuse: DVec3,
    pub specular: DVec3,
    /// a, b, c of 1/(a + b d + c d^2); [1, 0, 0] for directional lights.
    pub attenuation: DVec3,
}

#[derive(Clone, Debug, PartialEq)]
pub struct Material {
    pub ambient: DVec3,
    pub diffuse: DVec3,
    pub specular: DVec3,
    /// Phong's alpha.
    pub shininess: f64,
    /// Blinn-Phong's beta; None = 4 alpha (see [`Material::blinn_phong_exponent`]).
    pub blinn_shininess: Option<f64>,
    pub emission: DVec3,
    /// Gooch surface colour; None = the diffuse colour.
    pub surface: Option<DVec3>,
}

impl Material {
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

#[derive(Clone, Debug, PartialEq)]
pub enum MeshSource {
    Sphere,
    Cube,
    Plane,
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

    /// The fewest `segments` the mesh can be built with (the cube ignores them).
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

#[derive(Clone, Debug, PartialEq)]
pub struct Object {
    pub mesh: MeshSource,
    pub segments: u32,
    /// The table or `[materials]` name it was given by.
    pub material_name: String,
    pub material: Material,
    pub translation: DVec3,
    /// Degrees about X, then Y, then Z.
    pub rotation: DVec3,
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
}

impl Object {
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

impl Scene {
    /// Checks a scene built or changed in code by the rules a scene file is read by (the same
    /// functions): the first broken one is `Error::Invalid`, naming the field
    /// (`lights[1].attenuation`). A renderer draws what it is given; validate a scene before.
    pub fn validate(&self) -> crate::Result<()> {
        rules::scene(self).map_err(|(field, message)| crate::Error::Invalid { field, message })
    }

    /// The embedded default scene.
    pub fn default_scene() -> Scene {
        from_str(DEFAULT_SCENE, "<default scene>").expect("the embedded default scene is valid")
    }
}
