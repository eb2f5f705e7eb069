//! The exact reference: rays against the shapes the built-in meshes tessellate (sphere, and with
//! the object's transform any ellipsoid; plane; cube; torus, by its quartic), lit by the f64
//! twin with the exact normal at the exact point. It is the image every shading choice
//! approximates: flat, Gouraud and Phong interpolation and every tessellation are measured
//! against it.
//!
//! With MSAA the GPU covers each pixel at a few sample positions and shades once per pixel; the
//! exact image of that pixel is the mean of the exact colours at the same positions
//! ([`crate::pixel::standard_sample_positions`]), so silhouettes are measured against what MSAA can reach.

use std::num::NonZeroUsize;

use glam::{DMat4, DVec3};

use super::shapes::{self, ShapeHit};
use super::{Rays, Surface};
use crate::error::Result;
use crate::lighting::SceneUniforms;
use crate::pixel::ColorEncoding;
use crate::scene::{MeshSource, Scene};

struct Shape {
    source: MeshSource,
    world_to_object: DMat4,
    surface: Surface,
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
    /// The exact shapes of `scene`'s objects (a glTF mesh stays its triangles). The scene is
    /// validated first ([`Scene::validate`]).
    pub fn new(scene: &Scene) -> Result<Exact> {
        scene.validate()?;
        let uniforms = SceneUniforms::from_scene(scene);
        let shapes = scene
            .objects
            .iter()
            .map(|object| Shape {
                source: object.mesh.clone(),
                world_to_object: object.model_matrix().inverse(),
                surface: Surface::of(object, scene, &uniforms),
            })
            .collect();
        Ok(Exact {
            shapes,
            background: scene.output.background,
            color: scene.output.color,
            rays: Rays::new(scene),
            width: scene.output.width,
            height: scene.output.height,
        })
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
                let normal = (shape.surface.normal_matrix * hit.normal).normalize();
                let front_facing = (shape.surface.normal_matrix * hit.front.unwrap_or(hit.normal)).dot(dir) < 0.0;
                if shape.surface.cull_back_faces && !front_facing {
                    continue;
                }
                let position = origin + dir * depth;
                best = Some(ExactHit { object, patch: hit.patch, depth, position, normal, front_facing, colour: hit.colour });
            }
        }
        best
    }

    /// The scene's model at the hit, linear and clamped to [0, 1] (back faces of a two-sided
    /// scene with the normal turned, as the GPU does); None for a hit on an object this
    /// reference does not have.
    pub fn shade(&self, hit: &ExactHit) -> Option<DVec3> {
        let shape = self.shapes.get(hit.object)?;
        Some(shape.surface.lit(hit.position, hit.normal, hit.colour, hit.front_facing, self.rays.eye))
    }

    /// The exact image with the given sample positions per pixel, on all cores. Deterministic:
    /// each pixel is computed on its own.
    pub fn image(&self, samples: &[(f64, f64)]) -> ExactImage {
        self.image_shaded(samples, false)
    }

    /// The exact image as MSAA draws it at the given sample positions: each sample shows the
    /// surface it hits (the coverage is [`Exact::image`]'s), shaded once per pixel where the
    /// pixel's centre sees that surface (the same object and smooth piece), and at the sample
    /// where it does not. MSAA smooths an outline, not the shading: what varies across a pixel
    /// inside an object (a highlight narrower than a pixel, a hard edge) it shows as one sample
    /// does.
    pub fn msaa_image(&self, samples: &[(f64, f64)]) -> ExactImage {
        self.image_shaded(samples, true)
    }

    fn image_shaded(&self, samples: &[(f64, f64)], once: bool) -> ExactImage {
        let threads = std::thread::available_parallelism().map_or(1, NonZeroUsize::get);
        let pixels = super::pixels_in_parallel(self.width, self.height, threads, |x, y| self.pixel(x as f64, y as f64, samples, once));
        ExactImage { width: self.width, height: self.height, color: self.color, pixels }
    }

    fn pixel(&self, x: f64, y: f64, samples: &[(f64, f64)], once: bool) -> ExactPixel {
        let centre = self.hit(x + 0.5, y + 0.5);
        let (mut sum, mut covered) = (DVec3::ZERO, 0);
        for &(dx, dy) in samples {
            let hit = self.hit(x + dx, y + dy);
            let shaded = hit.map(|hit| match centre {
                Some(c) if once && (c.object, c.patch) == (hit.object, hit.patch) => c,
                _ => hit,
            });
            match shaded.and_then(|hit| self.shade(&hit)) {
                Some(colour) => {
                    sum += colour;
                    covered += 1;
                }
                None => sum += self.background,
            }
        }
        let n = samples.len().max(1) as f64;
        let surface = centre.map(|h| (h.object as u32, h.patch));
        let cuts = centre.map_or((0, 0), |h| self.shapes[h.object].surface.cut_sides(h.position, h.normal, h.front_facing, self.rays.eye));
        let joins = centre.map_or(JOINED, |h| self.joins(&h, x + 0.5, y + 0.5));
        ExactPixel { linear: sum / n, coverage: covered as f64 / n, surface, cuts, joins }
    }

    /// Whether the surface seen at the pixel centre (x, y) goes on smoothly to the centres to
    /// its right (bit 0) and below (bit 1). Only a torus can hide part of itself behind its
    /// tube: there the next centre may see its far side, on the same piece of surface, and the
    /// hit leaps along the ray; elsewhere it goes on wherever the piece does.
    fn joins(&self, hit: &ExactHit, x: f64, y: f64) -> u8 {
        if !matches!(self.shapes[hit.object].source, MeshSource::Torus) {
            return JOINED;
        }
        [(1.0, 0.0), (0.0, 1.0)].iter().enumerate().fold(0, |bits, (bit, &(dx, dy))| {
            let (x, y) = (x + dx, y + dy);
            // Where the next ray passes at the same depth: a leap far beyond that is a jump.
            let beside = self.rays.origin(x, y) + self.rays.dir(x, y) * hit.depth;
            let joined = self.hit(x, y).is_none_or(|next| next.object != hit.object || (next.position - hit.position).length() <= LEAP * (beside - hit.position).length());
            bits | ((joined as u8) << bit)
        })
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
    /// Which side of each light's cut at l.n = 0 the pixel centre lies on (bit i for light i),
    /// and which of those cuts are hard edges there ([`crate::lighting::Shader::cut_sides`]).
    pub cuts: (u8, u8),
    /// Whether the surface seen at the centre goes on smoothly to the centre to its right (bit
    /// 0) and below (bit 1): not where a torus's tube hides its far side.
    pub joins: u8,
}

/// Both of [`ExactPixel::joins`].
const JOINED: u8 = 3;
/// How much farther than the next ray at the same depth the next hit may lie, on one smooth
/// stretch of surface: 1 / cos of the angle of view, up to within 4 degrees of grazing.
const LEAP: f64 = 16.0;

/// The exact image of a scene, made by [`Exact::image`]: one pixel for each of its width times
/// height.
pub struct ExactImage {
    pub(crate) width: u32,
    pub(crate) height: u32,
    pub(crate) color: ColorEncoding,
    /// Row 0 at the top.
    pub(crate) pixels: Vec<ExactPixel>,
}

impl ExactImage {
    /// Pixels across.
    pub fn width(&self) -> u32 {
        self.width
    }

    /// Pixels down.
    pub fn height(&self) -> u32 {
        self.height
    }

    /// How the scene's 8-bit images are encoded.
    pub fn color(&self) -> ColorEncoding {
        self.color
    }

    /// Every pixel, row 0 at the top.
    pub fn pixels(&self) -> &[ExactPixel] {
        &self.pixels
    }

    /// The pixel at column `x`, row `y` (row 0 at the top); None outside the image.
    pub fn at(&self, x: u32, y: u32) -> Option<&ExactPixel> {
        (x < self.width && y < self.height).then(|| self.pixel(x, y))
    }

    /// The pixel at (x, y), which is inside the image.
    pub(crate) fn pixel(&self, x: u32, y: u32) -> &ExactPixel {
        &self.pixels[y as usize * self.width as usize + x as usize]
    }

    /// The colour at (x, y), inside the image, in 8-bit steps as a frame stores it: linear in a
    /// `float` frame, encoded where the scene asks for sRGB in an 8-bit one.
    pub(crate) fn steps_at(&self, x: u32, y: u32, float: bool) -> DVec3 {
        let linear = self.pixel(x, y).linear;
        (if float { linear } else { self.color.encode(linear) }) * 255.0
    }

    /// The colour at (x, y) as an 8-bit image of the scene stores it, in [0, 1] (sRGB-encoded
    /// where the scene asks for it); None outside the image.
    pub fn encoded(&self, x: u32, y: u32) -> Option<DVec3> {
        self.at(x, y).map(|p| self.color.encode(p.linear))
    }

    /// True where the (2 radius + 1)^2 pixel centres around (x, y) all lie on one smooth piece
    /// of one object (a cube's face counts as a piece), joined (no part of a torus hidden
    /// behind its tube between them), and on one side of every light's hard cut at l.n = 0:
    /// away from silhouettes, creases and the model's own jumps, where only shading is
    /// measured. False outside the image.
    pub fn is_interior(&self, x: u32, y: u32, radius: u32) -> bool {
        let Some(&ExactPixel { surface: Some(centre), cuts: (sides, marks), .. }) = self.at(x, y) else { return false };
        let r = radius as i64;
        // On one piece, one side of each hard cut, and joined to the next centres within.
        let same = |p: &ExactPixel, dx: i64, dy: i64| {
            let joined = (dx == r || p.joins & 1 != 0) && (dy == r || p.joins & 2 != 0);
            p.surface == Some(centre) && (p.cuts.0 ^ sides) & (p.cuts.1 | marks) == 0 && joined
        };
        (-r..=r).all(|dy| {
            (-r..=r).all(|dx| {
                let (nx, ny) = (x as i64 + dx, y as i64 + dy);
                nx >= 0
                    && ny >= 0
                    && nx < self.width as i64
                    && ny < self.height as i64
                    && same(self.pixel(nx as u32, ny as u32), dx, dy)
            })
        })
    }
}
