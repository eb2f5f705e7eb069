//! The CPU references, in f64 with the twin of the lighting (`crate::lighting`).
//!
//! [`Reference`] (this file) casts one ray per pixel centre through the same triangles the GPU
//! draws, and evaluates the lighting where the scene's interpolation says: Phong at the hit,
//! from the normal interpolated as the rasteriser interpolates it; Gouraud at the triangle's
//! vertices, the colours then interpolated barycentrically; flat once per triangle, at its
//! first vertex with its face normal. It checks that the GPU computes what it should; it cannot
//! see tessellation error. [`exact::Exact`] intersects the built-in shapes themselves and
//! lights the exact surface: the image every shading choice approximates.

use std::sync::Arc;

use glam::{DMat3, DVec2, DVec3};

use crate::lighting::{self, Material, SceneUniforms, Shader};
use crate::render::Frame;
use crate::scene::{ColorEncoding, Interpolation, PixelFormat, Scene};

pub mod exact;
mod rays;
mod shapes;
mod texture;

pub use exact::{standard_sample_positions, Exact, ExactImage};
use rays::Rays;

struct WorldMesh {
    /// Object space, as the vertex buffer holds them (flat shading's face normals use these).
    object_positions: Vec<DVec3>,
    positions: Vec<DVec3>,
    /// The vertex stage's `uNormalMatrix * aNormal`: world space, not yet normalised.
    normals: Vec<DVec3>,
    /// Vertex colours (they multiply Ka, Kd and the surface colour); empty for none.
    colours: Vec<DVec3>,
    /// A base colour texture and its coordinates, where the GPU draws one (Phong
    /// interpolation).
    texture: Option<(Arc<crate::model::texture::Texture>, Vec<DVec2>)>,
    indices: Vec<u32>,
    cull_back_faces: bool,
    /// det M < 0: the indices were rewound, which turns the face normals' cross product around.
    mirrored: bool,
    normal_matrix: DMat3,
    material: Material,
    /// The scene's uniforms with this object's model (an unlit glTF material's own), and
    /// whether its back faces are lit with the turned normal.
    uniforms: SceneUniforms,
    two_sided: bool,
    centre: DVec3,
    radius: f64,
}

/// Where a pixel's ray meets the nearest surface.
#[derive(Clone, Copy, Debug)]
pub struct Hit {
    /// The object's index in the scene.
    pub object: usize,
    /// The triangle's index in the object's mesh.
    pub triangle: usize,
    /// View depth (distance along -Z of the camera).
    pub depth: f64,
    /// World position of the hit.
    pub position: DVec3,
    /// Interpolated vertex normal, not normalised (as the fragment stage receives it).
    pub normal: DVec3,
    /// Weights of the triangle's three vertices at the hit.
    pub barycentric: [f64; 3],
    /// Whether the ray meets the triangle's front (counter-clockwise) side.
    pub front_facing: bool,
    /// The image point whose ray made the hit (a texture's level of detail needs it).
    pub image_point: (f64, f64),
}

/// The f64 twin of the GPU renderer: the same triangles, rasterised by ray casting at the pixel
/// centres (or sample positions), lit by `lighting`, the twin of `glsl/lighting.glsl`.
pub struct Reference {
    objects: Vec<WorldMesh>,
    interpolation: Interpolation,
    background: DVec3,
    color: ColorEncoding,
    rays: Rays,
}

impl Reference {
    /// The scene's meshes in world space, ready to be cast against.
    pub fn new(scene: &Scene) -> Reference {
        let uniforms = SceneUniforms::from_scene(scene);
        let objects = scene
            .objects
            .iter()
            .map(|object| {
                let mesh = object.mesh();
                let model = object.model_matrix();
                let normal_matrix = object.normal_matrix();
                let object_positions: Vec<DVec3> = mesh.positions.iter().map(|p| DVec3::from_array(p.map(f64::from))).collect();
                let positions: Vec<DVec3> = object_positions.iter().map(|&p| model.transform_point3(p)).collect();
                let normals = mesh.normals.iter().map(|n| normal_matrix * DVec3::from_array(n.map(f64::from))).collect();
                let mut indices = mesh.indices.clone();
                let mirrored = model.determinant() < 0.0;
                if mirrored {
                    indices.chunks_exact_mut(3).for_each(|t| t.swap(1, 2));
                }
                let centre = positions.iter().sum::<DVec3>() / positions.len().max(1) as f64;
                let radius = positions.iter().map(|p| p.distance(centre)).fold(0.0, f64::max);
                WorldMesh {
                    object_positions,
                    positions,
                    normals,
                    colours: mesh.colours.iter().map(|c| DVec3::from_array(c.map(f64::from))).collect(),
                    texture: object
                        .texture
                        .clone()
                        .filter(|_| !mesh.uvs.is_empty() && scene.shading.interpolation == Interpolation::Phong)
                        .map(|t| (t, mesh.uvs.iter().map(|uv| DVec2::new(uv[0] as f64, uv[1] as f64)).collect())),
                    indices,
                    cull_back_faces: mesh.closed && !object.lit_two_sided(&scene.shading),
                    mirrored,
                    normal_matrix,
                    material: Material::from_scene(&object.material),
                    uniforms: SceneUniforms { MODEL: object.model(&scene.shading), ..uniforms.clone() },
                    two_sided: object.lit_two_sided(&scene.shading),
                    centre,
                    radius,
                }
            })
            .collect();
        Reference {
            objects,
            interpolation: scene.shading.interpolation,
            background: scene.output.background,
            color: scene.output.color,
            rays: Rays::new(scene),
        }
    }

    /// The whole image of `scene` (the one this reference was made from), one ray through each
    /// pixel centre, rows shared among `threads` threads: RGBA8 as the GPU stores it (encoded
    /// where the scene asks), or for a float scene linear RGBA32F; alpha 1 where a surface is
    /// hit, else 0. MSAA edges are the GPU's own: this is the 1-sample image.
    pub fn image(&self, scene: &Scene, threads: usize) -> Frame {
        let (w, h) = (scene.output.width, scene.output.height);
        let float = scene.output.format == PixelFormat::Rgba32F;
        let rows: Vec<Vec<f32>> = {
            let next = std::sync::atomic::AtomicU32::new(0);
            let mut rows = vec![Vec::new(); h as usize];
            std::thread::scope(|scope| {
                let workers: Vec<_> = (0..threads.max(1))
                    .map(|_| {
                        scope.spawn(|| {
                            let mut done = Vec::new();
                            loop {
                                let y = next.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
                                if y >= h {
                                    return done;
                                }
                                let row: Vec<f32> = (0..w)
                                    .flat_map(|x| {
                                        let (linear, alpha) = match self.hit(x as f64 + 0.5, y as f64 + 0.5) {
                                            Some(hit) => (self.shade(&hit), 1.0),
                                            None => (self.background, 0.0),
                                        };
                                        let c = if float { linear } else { encode(linear, self.color) };
                                        [c.x as f32, c.y as f32, c.z as f32, alpha]
                                    })
                                    .collect();
                                done.push((y, row));
                            }
                        })
                    })
                    .collect();
                for worker in workers {
                    for (y, row) in worker.join().expect("a reference worker panicked") {
                        rows[y as usize] = row;
                    }
                }
            });
            rows
        };
        let values: Vec<f32> = rows.into_iter().flatten().collect();
        if float {
            let mut frame = Frame::from_rgba32f(w, h, values);
            frame.color = self.color;
            frame
        } else {
            Frame::from_rgba8(w, h, values.iter().map(|&v| crate::render::unorm8(v)).collect())
        }
    }

    /// The nearest surface through the image point (x, y), in pixels.
    pub fn hit(&self, x: f64, y: f64) -> Option<Hit> {
        let dir = self.rays.dir(x, y);
        let origin = self.rays.origin(x, y);
        let unit = dir.normalize();
        let mut best: Option<Hit> = None;
        for (index, object) in self.objects.iter().enumerate() {
            // Skip objects whose bounding sphere the ray misses.
            let to_centre = object.centre - origin;
            let along = to_centre.dot(unit);
            if to_centre.length_squared() - along * along > object.radius * object.radius * 1.0001 + 1e-12 {
                continue;
            }
            for (triangle, t) in object.indices.chunks_exact(3).enumerate() {
                let [a, b, c] = [t[0], t[1], t[2]].map(|i| i as usize);
                let corners = [object.positions[a], object.positions[b], object.positions[c]];
                let front_facing = (corners[1] - corners[0]).cross(corners[2] - corners[0]).dot(dir) < 0.0;
                if object.cull_back_faces && !front_facing {
                    continue;
                }
                let Some((depth, u, v)) = rays::triangle_plane(origin, dir, corners).filter(|&(_, u, v)| rays::inside(u, v)) else {
                    continue;
                };
                if depth < self.rays.near || depth > self.rays.far || best.is_some_and(|h| h.depth <= depth) {
                    continue;
                }
                let w = 1.0 - u - v;
                best = Some(Hit {
                    object: index,
                    triangle,
                    depth,
                    position: origin + dir * depth,
                    normal: object.normals[a] * w + object.normals[b] * u + object.normals[c] * v,
                    barycentric: [w, u, v],
                    front_facing,
                    image_point: (x, y),
                });
            }
        }
        best
    }

    /// The f64 colour of a hit, as the scene's shading stages compute it.
    pub fn shade(&self, hit: &Hit) -> DVec3 {
        let object = &self.objects[hit.object];
        let back = object.two_sided && !hit.front_facing;
        let corners = &object.indices[3 * hit.triangle..3 * hit.triangle + 3];
        // What the stages compute at a point: the model, with the vertex colour there, with the
        // normal turned for back faces.
        let lit = |p: DVec3, n: DVec3, colour: Option<DVec3>| {
            let material = colour.map(|c| object.material.with_vertex_colour(c));
            let shader = Shader { u: &object.uniforms, uMaterial: material.as_ref().unwrap_or(&object.material) };
            let n = if back { -n } else { n };
            shader.illuminate(p, n, lighting::safe_normalize(self.rays.eye - p))
        };
        let colour = |i: usize| object.colours.get(i).copied();
        match self.interpolation {
            Interpolation::Phong => {
                let mut surface: Option<DVec3> = (!object.colours.is_empty())
                    .then(|| corners.iter().zip(hit.barycentric).map(|(&i, w)| w * object.colours[i as usize]).sum());
                if let Some((texture, uvs)) = &object.texture {
                    let uv = corners.iter().zip(hit.barycentric).map(|(&i, w)| w * uvs[i as usize]).sum();
                    let triangle = texture::Triangle {
                        corners: [0, 1, 2].map(|k| object.positions[corners[k] as usize]),
                        uvs: [0, 1, 2].map(|k| uvs[corners[k] as usize]),
                    };
                    let (x, y) = hit.image_point;
                    let sampled = texture::sample(texture, &triangle, uv, &self.rays, x, y);
                    surface = Some(surface.unwrap_or(DVec3::ONE) * sampled);
                }
                lit(hit.position, lighting::safe_normalize(hit.normal), surface)
            }
            Interpolation::Gouraud => corners
                .iter()
                .zip(hit.barycentric)
                .map(|(&i, weight)| {
                    let i = i as usize;
                    weight * lit(object.positions[i], lighting::safe_normalize(object.normals[i]), colour(i))
                })
                .sum(),
            Interpolation::Flat => {
                let [a, b, c] = [0, 1, 2].map(|k| object.object_positions[corners[k] as usize]);
                let mut face = (b - a).cross(c - a);
                if object.mirrored {
                    face = -face;
                }
                let n = lighting::safe_normalize(object.normal_matrix * face);
                lit(object.positions[corners[0] as usize], n, colour(corners[0] as usize))
            }
        }
    }

    /// The colour at the centre of pixel (px, py) as the image stores it (in [0, 1], encoded
    /// to sRGB where the scene asks for it): the shaded hit, or the background.
    pub fn pixel(&self, px: u32, py: u32) -> DVec3 {
        let linear = match self.hit(px as f64 + 0.5, py as f64 + 0.5) {
            Some(hit) => self.shade(&hit),
            None => self.background,
        };
        encode(linear, self.color).clamp(DVec3::ZERO, DVec3::ONE)
    }

    /// True where the pixel is well inside one smooth surface: the rays through its centre and
    /// through the centres of its 8 neighbours all hit the same object, with normals within
    /// about 25 degrees of each other. Silhouettes (where rasterisers may disagree by a pixel)
    /// and creases such as a cube's edges (which MSAA blends) are not interior.
    pub fn is_interior(&self, px: u32, py: u32) -> bool {
        let Some(centre) = self.hit(px as f64 + 0.5, py as f64 + 0.5) else { return false };
        let n = lighting::safe_normalize(centre.normal);
        (-1..=1).all(|dy| {
            (-1..=1).all(|dx| {
                self.hit(px as f64 + 0.5 + dx as f64, py as f64 + 0.5 + dy as f64).is_some_and(|h| {
                    h.object == centre.object && lighting::safe_normalize(h.normal).dot(n) > 0.9
                })
            })
        })
    }

    /// True where the image is continuous at the pixel: the colour a quarter pixel away in
    /// each direction differs from the centre's by at most `tolerance` (in [0, 1] units). Toon
    /// bands, flat shading's polygon edges and hard spot edges are not continuous; a GPU and
    /// any reference may put such an edge on either side of a pixel centre.
    pub fn is_continuous(&self, px: u32, py: u32, tolerance: f64) -> bool {
        let at = |dx: f64, dy: f64| {
            self.hit(px as f64 + 0.5 + dx, py as f64 + 0.5 + dy).map(|h| (h.object, self.shade(&h)))
        };
        let Some((object, centre)) = at(0.0, 0.0) else { return false };
        [(0.25, 0.0), (-0.25, 0.0), (0.0, 0.25), (0.0, -0.25)].iter().all(|&(dx, dy)| {
            at(dx, dy).is_some_and(|(o, c)| o == object && (c - centre).abs().max_element() <= tolerance)
        })
    }

    /// 8-bit UNORM of a colour, rounded to nearest as the GPU stores it.
    pub fn to_unorm(c: DVec3) -> [u8; 3] {
        c.to_array().map(|x| (x.clamp(0.0, 1.0) * 255.0).round() as u8)
    }
}

/// A linear colour as an image with `color` encoding stores it.
pub fn encode(linear: DVec3, color: ColorEncoding) -> DVec3 {
    match color {
        ColorEncoding::Linear => linear,
        ColorEncoding::Srgb => DVec3::from_array(linear.to_array().map(srgb_encode)),
    }
}

/// The sRGB transfer function (IEC 61966-2-1), as an `_SRGB` attachment applies it on store.
pub fn srgb_encode(linear: f64) -> f64 {
    let c = linear.clamp(0.0, 1.0);
    if c <= 0.0031308 { 12.92 * c } else { 1.055 * c.powf(1.0 / 2.4) - 0.055 }
}

/// Its inverse, as sampling an `_SRGB` texture applies it to each texel.
pub fn srgb_decode(encoded: f64) -> f64 {
    let c = encoded.clamp(0.0, 1.0);
    if c <= 0.04045 { c / 12.92 } else { ((c + 0.055) / 1.055).powf(2.4) }
}
