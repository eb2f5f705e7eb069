//! The exact reference: rays against the shapes the built-in meshes tessellate (sphere, and with
//! the object's transform any ellipsoid; plane; cube; torus, by its quartic), lit by the f64
//! twin with the exact normal at the exact point. It is the image every shading choice
//! approximates: flat, Gouraud and Phong interpolation and every tessellation are measured
//! against it.
//!
//! With MSAA the GPU covers each pixel at a few sample positions and shades once per pixel; the
//! exact image of that pixel is the mean of the exact colours at the same positions
//! ([`standard_sample_positions`]), so silhouettes are measured against what MSAA can reach.

use std::num::NonZeroUsize;

use glam::{DMat3, DMat4, DVec3};

use super::shapes::{self, ShapeHit};
use super::Rays;
use crate::lighting::{self, Material, SceneUniforms, Shader};
use crate::scene::{ColorEncoding, MeshSource, Scene};

/// Vulkan's standard sample positions (in a pixel, y down), which a device uses when its
/// `standardSampleLocations` limit is true.
pub fn standard_sample_positions(samples: u32) -> Option<&'static [(f64, f64)]> {
    const ONE: [(f64, f64); 1] = [(0.5, 0.5)];
    const TWO: [(f64, f64); 2] = [(0.75, 0.75), (0.25, 0.25)];
    const FOUR: [(f64, f64); 4] = [(0.375, 0.125), (0.875, 0.375), (0.125, 0.625), (0.625, 0.875)];
    const EIGHT: [(f64, f64); 8] = [
        (0.5625, 0.3125),
        (0.4375, 0.6875),
        (0.8125, 0.5625),
        (0.3125, 0.1875),
        (0.1875, 0.8125),
        (0.0625, 0.4375),
        (0.6875, 0.9375),
        (0.9375, 0.0625),
    ];
    match samples {
        1 => Some(&ONE),
        2 => Some(&TWO),
        4 => Some(&FOUR),
        8 => Some(&EIGHT),
        _ => None,
    }
}

struct Shape {
    source: MeshSource,
    world_to_object: DMat4,
    normal_matrix: DMat3,
    cull_back_faces: bool,
    material: Material,
    /// The scene's uniforms with this object's model, and its two-sidedness.
    uniforms: SceneUniforms,
    two_sided: bool,
}

/// Where a ray meets the nearest visible surface.
#[derive(Clone, Copy, Debug)]
pub struct ExactHit {
    /// The object's index in the scene.
    pub object: usize,
    /// The smooth piece of the object's surface (a cube's face; 0 for the other shapes).
    pub patch: u8,
    /// View depth.
    pub depth: f64,
    /// World position of the hit.
    pub position: DVec3,
    /// Unit outward normal.
    pub normal: DVec3,
    /// Whether the ray meets the surface from outside.
    pub front_facing: bool,
    /// A glTF mesh's vertex colour at the hit.
    pub colour: Option<DVec3>,
}

/// The f64 twin on the exact shapes (sphere, ellipsoid, plane, cube slabs, torus quartic), ray
/// traced at the device's sample positions: the image a triangle mesh approximates.
pub struct Exact {
    shapes: Vec<Shape>,
    background: DVec3,
    color: ColorEncoding,
    rays: Rays,
    width: u32,
    height: u32,
}

impl Exact {
    /// The exact shapes of `scene`'s objects (a glTF mesh stays its triangles).
    pub fn new(scene: &Scene) -> Exact {
        let uniforms = SceneUniforms::from_scene(scene);
        let shapes = scene
            .objects
            .iter()
            .map(|object| Shape {
                source: object.mesh.clone(),
                world_to_object: object.model_matrix().inverse(),
                normal_matrix: object.normal_matrix(),
                // As the GPU: closed meshes are back-face culled unless lit two-sided.
                cull_back_faces: object.mesh.closed() && !object.lit_two_sided(&scene.shading),
                material: Material::from_scene(&object.material),
                uniforms: SceneUniforms { MODEL: object.model(&scene.shading), ..uniforms.clone() },
                two_sided: object.lit_two_sided(&scene.shading),
            })
            .collect();
        Exact {
            shapes,
            background: scene.output.background,
            color: scene.output.color,
            rays: Rays::new(scene),
            width: scene.output.width,
            height: scene.output.height,
        }
    }

    /// The nearest visible surface through the image point (x, y), in pixels.
    pub fn hit(&self, x: f64, y: f64) -> Option<ExactHit> {
        let (origin, dir) = (self.rays.origin(x, y), self.rays.dir(x, y));
        let mut best: Option<ExactHit> = None;
        let mut hits: Vec<ShapeHit> = Vec::with_capacity(4);
        for (object, shape) in self.shapes.iter().enumerate() {
            let o = shape.world_to_object.transform_point3(origin);
            let d = shape.world_to_object.transform_vector3(dir);
            shapes::intersect(&shape.source, o, d, &mut hits);
            for hit in &hits {
                let depth = hit.t;
                if depth < self.rays.near || depth > self.rays.far || best.is_some_and(|b| b.depth <= depth) {
                    continue;
                }
                let normal = (shape.normal_matrix * hit.normal).normalize();
                let front_facing = (shape.normal_matrix * hit.front.unwrap_or(hit.normal)).dot(dir) < 0.0;
                if shape.cull_back_faces && !front_facing {
                    continue;
                }
                let position = origin + dir * depth;
                best = Some(ExactHit { object, patch: hit.patch, depth, position, normal, front_facing, colour: hit.colour });
            }
        }
        best
    }

    /// The scene's model at the hit, linear and clamped to [0, 1] (back faces of a two-sided
    /// scene with the normal turned, as the GPU does).
    pub fn shade(&self, hit: &ExactHit) -> DVec3 {
        let shape = &self.shapes[hit.object];
        let coloured = hit.colour.map(|c| shape.material.with_vertex_colour(c));
        let shader = Shader { u: &shape.uniforms, uMaterial: coloured.as_ref().unwrap_or(&shape.material) };
        let n = if shape.two_sided && !hit.front_facing { -hit.normal } else { hit.normal };
        shader.illuminate(hit.position, n, lighting::safe_normalize(self.rays.eye - hit.position))
    }

    /// The exact image with the given sample positions per pixel, on all cores. Deterministic:
    /// each pixel is computed on its own.
    pub fn image(&self, samples: &[(f64, f64)]) -> ExactImage {
        let (width, height) = (self.width as usize, self.height as usize);
        let mut pixels = vec![ExactPixel::default(); width * height];
        let threads = std::thread::available_parallelism().map_or(1, NonZeroUsize::get);
        let rows_per_chunk = height.div_ceil(threads).max(1);
        std::thread::scope(|scope| {
            for (chunk, rows) in pixels.chunks_mut(rows_per_chunk * width).enumerate() {
                scope.spawn(move || {
                    for (i, pixel) in rows.iter_mut().enumerate() {
                        let (x, y) = ((i % width) as f64, (chunk * rows_per_chunk + i / width) as f64);
                        *pixel = self.pixel(x, y, samples);
                    }
                });
            }
        });
        ExactImage { width: self.width, height: self.height, color: self.color, pixels }
    }

    fn pixel(&self, x: f64, y: f64, samples: &[(f64, f64)]) -> ExactPixel {
        let (mut sum, mut covered) = (DVec3::ZERO, 0);
        for &(dx, dy) in samples {
            match self.hit(x + dx, y + dy) {
                Some(hit) => {
                    sum += self.shade(&hit);
                    covered += 1;
                }
                None => sum += self.background,
            }
        }
        let n = samples.len().max(1) as f64;
        let surface = self.hit(x + 0.5, y + 0.5).map(|h| (h.object as u32, h.patch));
        ExactPixel { linear: sum / n, coverage: covered as f64 / n, surface }
    }
}

/// One pixel of the exact image.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ExactPixel {
    /// The mean of the linear colours at the sample positions (surface or background).
    pub linear: DVec3,
    /// The share of the sample positions that hit a surface.
    pub coverage: f64,
    /// The object and patch at the pixel centre.
    pub surface: Option<(u32, u8)>,
}

/// The exact image of a scene.
pub struct ExactImage {
    /// Pixels across.
    pub width: u32,
    /// Pixels down.
    pub height: u32,
    /// How the scene's 8-bit images are encoded.
    pub color: ColorEncoding,
    /// Row 0 at the top.
    pub pixels: Vec<ExactPixel>,
}

impl ExactImage {
    /// The pixel at column `x`, row `y` (row 0 at the top).
    pub fn at(&self, x: u32, y: u32) -> &ExactPixel {
        &self.pixels[y as usize * self.width as usize + x as usize]
    }

    /// The colour at (x, y) as an 8-bit image of the scene stores it, in [0, 1] (sRGB-encoded
    /// where the scene asks for it).
    pub fn encoded(&self, x: u32, y: u32) -> DVec3 {
        super::encode(self.at(x, y).linear, self.color)
    }

    /// True where the (2 radius + 1)^2 pixel centres around (x, y) all lie on one smooth piece
    /// of one object (a cube's face counts as a piece): away from silhouettes and creases, where
    /// only shading is measured.
    pub fn is_interior(&self, x: u32, y: u32, radius: u32) -> bool {
        let Some(centre) = self.at(x, y).surface else { return false };
        let r = radius as i64;
        (-r..=r).all(|dy| {
            (-r..=r).all(|dx| {
                let (nx, ny) = (x as i64 + dx, y as i64 + dy);
                nx >= 0
                    && ny >= 0
                    && nx < self.width as i64
                    && ny < self.height as i64
                    && self.at(nx as u32, ny as u32).surface == Some(centre)
            })
        })
    }
}
