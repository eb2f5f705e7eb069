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

use crate::error::Result;
use crate::lighting::{self, Material, SceneUniforms, Shader};
use crate::frame::Frame;
use crate::pixel::{unorm8, ColorEncoding, PixelFormat};
use crate::scene::{Interpolation, Object, Scene};

mod bvh;
pub mod exact;
mod rays;
mod shapes;
mod texture;

pub use exact::{Exact, ExactImage};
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
    /// det M < 0: the indices were rewound, which turns the face normals' cross product around.
    mirrored: bool,
    surface: Surface,
    /// Which triangles a ray may meet.
    bvh: bvh::Bvh,
}

/// How one object is lit, as its shading stages light it (both references share it): its
/// material, the scene's uniforms with the object's model (an unlit glTF material's own), its
/// normal matrix, and its faces: back faces culled where the mesh is closed and not lit on both
/// sides, lit with the turned normal where it is.
struct Surface {
    material: Material,
    uniforms: SceneUniforms,
    normal_matrix: DMat3,
    two_sided: bool,
    cull_back_faces: bool,
}

impl Surface {
    fn of(object: &Object, scene: &Scene, uniforms: &SceneUniforms) -> Surface {
        let two_sided = object.lit_two_sided(&scene.shading);
        Surface {
            material: Material::from_scene(&object.material),
            uniforms: SceneUniforms { MODEL: object.model(&scene.shading), ..uniforms.clone() },
            normal_matrix: object.normal_matrix(),
            two_sided,
            cull_back_faces: object.mesh.closed() && !two_sided,
        }
    }

    /// Which side of each light's cut at l.n = 0 `p` lies on, and which cuts there are hard
    /// edges ([`crate::lighting::Shader::cut_sides`]), as [`Surface::lit`] lights it.
    fn cut_sides(&self, p: DVec3, n: DVec3, front_facing: bool, eye: DVec3) -> (u8, u8) {
        let shader = Shader { u: &self.uniforms, uMaterial: &self.material };
        let n = if self.two_sided && !front_facing { -n } else { n };
        shader.cut_sides(p, n, lighting::safe_normalize(eye - p))
    }

    /// The colour at `p` with unit normal `n` (turned where a back face is lit), seen from
    /// `eye`, with the vertex colour there if the mesh has one.
    fn lit(&self, p: DVec3, n: DVec3, colour: Option<DVec3>, front_facing: bool, eye: DVec3) -> DVec3 {
        let material = colour.map(|c| self.material.with_vertex_colour(c));
        let shader = Shader { u: &self.uniforms, uMaterial: material.as_ref().unwrap_or(&self.material) };
        let n = if self.two_sided && !front_facing { -n } else { n };
        shader.illuminate(p, n, lighting::safe_normalize(eye - p))
    }
}

/// `f` of every pixel of a `width` x `height` image, row by row from the top, the rows shared
/// among `threads` threads (each pixel computed on its own, so the result does not depend on
/// them).
fn pixels_in_parallel<T: Send>(width: u32, height: u32, threads: usize, f: impl Fn(u32, u32) -> T + Sync) -> Vec<T> {
    let next = std::sync::atomic::AtomicU32::new(0);
    let mut rows: Vec<Vec<T>> = (0..height).map(|_| Vec::new()).collect();
    std::thread::scope(|scope| {
        let workers: Vec<_> = (0..threads.max(1))
            .map(|_| {
                scope.spawn(|| {
                    let mut done = Vec::new();
                    loop {
                        let y = next.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
                        if y >= height {
                            return done;
                        }
                        done.push((y, (0..width).map(|x| f(x, y)).collect::<Vec<T>>()));
                    }
                })
            })
            .collect();
        for worker in workers {
            // A worker's panic is a bug in the twin: passed on as it is.
            for (y, row) in worker.join().unwrap_or_else(|panic| std::panic::resume_unwind(panic)) {
                rows[y as usize] = row;
            }
        }
    });
    rows.into_iter().flatten().collect()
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
    width: u32,
    height: u32,
    format: PixelFormat,
}

impl Reference {
    /// The scene's meshes in world space, ready to be cast against. The scene is validated first
    /// ([`Scene::validate`]): its meshes are indexed as they say.
    pub fn new(scene: &Scene) -> Result<Reference> {
        scene.validate()?;
        let uniforms = SceneUniforms::from_scene(scene);
        let objects = scene
            .objects
            .iter()
            .map(|object| {
                let mesh = object.mesh();
                let model = object.model_matrix();
                let surface = Surface::of(object, scene, &uniforms);
                let object_positions: Vec<DVec3> = mesh.positions.iter().map(|p| DVec3::from_array(p.map(f64::from))).collect();
                let positions: Vec<DVec3> = object_positions.iter().map(|&p| model.transform_point3(p)).collect();
                let normals = mesh.normals.iter().map(|n| surface.normal_matrix * DVec3::from_array(n.map(f64::from))).collect();
                let mut indices = mesh.indices.clone();
                let mirrored = model.determinant() < 0.0;
                if mirrored {
                    indices.chunks_exact_mut(3).for_each(|t| t.swap(1, 2));
                }
                let bvh = bvh::Bvh::new(&positions, &indices);
                WorldMesh {
                    object_positions,
                    positions,
                    normals,
                    colours: mesh.colours.iter().map(|c| DVec3::from_array(c.map(f64::from))).collect(),
                    texture: object
                        .texture
                        .clone()
                        .filter(|_| !mesh.uvs.is_empty())
                        .map(|t| (t, mesh.uvs.iter().map(|uv| DVec2::new(uv[0] as f64, uv[1] as f64)).collect())),
                    indices,
                    mirrored,
                    surface,
                    bvh,
                }
            })
            .collect();
        Ok(Reference {
            objects,
            interpolation: scene.shading.interpolation,
            background: scene.output.background,
            color: scene.output.color,
            rays: Rays::new(scene),
            width: scene.output.width,
            height: scene.output.height,
            format: scene.output.format,
        })
    }

    /// Shades the same triangles with `interpolation` from now on, instead of the scene's (a
    /// texture is drawn with Phong interpolation only, as on the GPU).
    pub fn set_interpolation(&mut self, interpolation: Interpolation) {
        self.interpolation = interpolation;
    }

    /// The whole image of the scene, one ray through each
    /// pixel centre, rows shared among `threads` threads: RGBA8 as the GPU stores it (encoded
    /// where the scene asks), or for a float scene linear RGBA32F; alpha 1 where a surface is
    /// hit, else 0. MSAA edges are the GPU's own: this is the 1-sample image.
    pub fn image(&self, threads: usize) -> Frame {
        let (w, h, float) = (self.width, self.height, self.format == PixelFormat::Rgba32F);
        let values: Vec<f32> = pixels_in_parallel(w, h, threads, |x, y| {
            let (linear, alpha) = match self.hit(x as f64 + 0.5, y as f64 + 0.5).and_then(|hit| self.shade(&hit)) {
                Some(colour) => (colour, 1.0),
                None => (self.background, 0.0),
            };
            let c = if float { linear } else { self.color.encode(linear) };
            [c.x as f32, c.y as f32, c.z as f32, alpha]
        })
        .into_iter()
        .flatten()
        .collect();
        let frame = if float {
            Frame::from_rgba32f(w, h, values).map(|f| f.with_color(self.color))
        } else {
            Frame::from_rgba8(w, h, values.iter().map(|&v| unorm8(v)).collect())
        };
        frame.expect("one value per channel of every pixel")
    }

    /// The nearest surface through the image point (x, y), in pixels.
    pub fn hit(&self, x: f64, y: f64) -> Option<Hit> {
        let (origin, dir) = (self.rays.origin(x, y), self.rays.dir(x, y));
        // The nearest hit; of hits at one depth, the first object's first triangle (what a walk
        // through every triangle in order finds), whatever order the hierarchy offers them in.
        let best = std::cell::Cell::new(None::<Hit>);
        for (index, object) in self.objects.iter().enumerate() {
            let nearest = || best.get().map_or(f64::INFINITY, |h| h.depth);
            object.bvh.walk(origin, dir, nearest, |triangle| {
                let Some(hit) = self.triangle_hit(index, triangle, origin, dir, (x, y)) else { return };
                if best.get().is_none_or(|b| hit.depth < b.depth || hit.depth == b.depth && (index, triangle) < (b.object, b.triangle)) {
                    best.set(Some(hit));
                }
            });
        }
        best.get()
    }

    /// Where the ray meets triangle `triangle` of object `index` between the near and far
    /// planes, facing a way that is drawn.
    fn triangle_hit(&self, index: usize, triangle: usize, origin: DVec3, dir: DVec3, image_point: (f64, f64)) -> Option<Hit> {
        let object = &self.objects[index];
        let [a, b, c] = [0, 1, 2].map(|k| object.indices[3 * triangle + k] as usize);
        let corners = [object.positions[a], object.positions[b], object.positions[c]];
        let front_facing = (corners[1] - corners[0]).cross(corners[2] - corners[0]).dot(dir) < 0.0;
        if object.surface.cull_back_faces && !front_facing {
            return None;
        }
        let (depth, u, v) = rays::triangle_plane(origin, dir, corners).filter(|&(_, u, v)| rays::inside(u, v))?;
        if depth < self.rays.near || depth > self.rays.far {
            return None;
        }
        let w = 1.0 - u - v;
        Some(Hit {
            object: index,
            triangle,
            depth,
            position: origin + dir * depth,
            normal: object.normals[a] * w + object.normals[b] * u + object.normals[c] * v,
            barycentric: [w, u, v],
            front_facing,
            image_point,
        })
    }

    /// The f64 colour of a hit, as the scene's shading stages compute it; None for a hit on
    /// an object or triangle this reference does not have.
    pub fn shade(&self, hit: &Hit) -> Option<DVec3> {
        let object = self.objects.get(hit.object)?;
        let corners = object.indices.get(3 * hit.triangle..3 * hit.triangle + 3)?;
        // What the stages compute at a point: the model, with the vertex colour there, with the
        // normal turned for back faces.
        let lit = |p: DVec3, n: DVec3, colour: Option<DVec3>| object.surface.lit(p, n, colour, hit.front_facing, self.rays.eye);
        let colour = |i: usize| object.colours.get(i).copied();
        Some(match self.interpolation {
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
                let n = lighting::safe_normalize(object.surface.normal_matrix * face);
                lit(object.positions[corners[0] as usize], n, colour(corners[0] as usize))
            }
        })
    }

    /// The colour at the centre of pixel (px, py) as the image stores it (in [0, 1], encoded
    /// to sRGB where the scene asks for it): the shaded hit, or the background.
    pub fn pixel(&self, px: u32, py: u32) -> DVec3 {
        let linear = self.hit(px as f64 + 0.5, py as f64 + 0.5).and_then(|hit| self.shade(&hit)).unwrap_or(self.background);
        self.color.encode(linear).clamp(DVec3::ZERO, DVec3::ONE)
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
            self.hit(px as f64 + 0.5 + dx, py as f64 + 0.5 + dy).and_then(|h| Some((h.object, self.shade(&h)?)))
        };
        let Some((object, centre)) = at(0.0, 0.0) else { return false };
        [(0.25, 0.0), (-0.25, 0.0), (0.0, 0.25), (0.0, -0.25)].iter().all(|&(dx, dy)| {
            at(dx, dy).is_some_and(|(o, c)| o == object && (c - centre).abs().max_element() <= tolerance)
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    impl Reference {
        /// [`Reference::hit`] by trying every triangle of every object in order.
        fn hit_trying_all(&self, x: f64, y: f64) -> Option<Hit> {
            let (origin, dir) = (self.rays.origin(x, y), self.rays.dir(x, y));
            let mut best: Option<Hit> = None;
            for (index, object) in self.objects.iter().enumerate() {
                for triangle in 0..object.indices.len() / 3 {
                    match self.triangle_hit(index, triangle, origin, dir, (x, y)) {
                        Some(hit) if best.is_none_or(|b| hit.depth < b.depth) => best = Some(hit),
                        _ => {}
                    }
                }
            }
            best
        }
    }

    #[test]
    fn the_hierarchy_finds_the_hit_trying_every_triangle_finds() {
        // Objects that overlap, touch and hide each other, a mirror, two-sided faces, shared
        // edges hit exactly (rays through vertices of the grid), and rays that miss.
        let scene = crate::scene::from_str(
            "format = 1\n[output]\nwidth = 64\nheight = 48\n[camera]\neye = [0.3, 1.5, 4.0]\ntarget = [0.0, 0.0, 0.0]\n\
             [shading]\ntwo_sided = true\n[[lights]]\ntype = \"point\"\nposition = [1.0, 2.0, 3.0]\n\
             [[objects]]\nmesh = \"sphere\"\nsegments = 24\nmaterial = \"gold\"\n\
             [[objects]]\nmesh = \"torus\"\nsegments = 32\nmaterial = \"jade\"\nscale = [-1.2, 1.0, 1.2]\n\
             [[objects]]\nmesh = \"plane\"\nsegments = 8\nmaterial = \"chrome\"\ntranslation = [0.0, -0.5, 0.0]\nscale = [3.0, 1.0, 3.0]\n\
             [[objects]]\nmesh = \"cube\"\nmaterial = \"ruby\"\ntranslation = [0.5, 0.2, 0.5]\nscale = [0.3, 0.3, 0.3]\n",
            "<test>",
        )
        .unwrap();
        let reference = Reference::new(&scene).unwrap();
        let mut hits = 0;
        for j in 0..4 * 48 {
            for i in 0..4 * 64 {
                let (x, y) = (i as f64 / 4.0, j as f64 / 4.0);
                let (fast, all) = (reference.hit(x, y), reference.hit_trying_all(x, y));
                let key = |h: Option<Hit>| h.map(|h| (h.object, h.triangle, h.depth.to_bits()));
                assert_eq!(key(fast), key(all), "({x}, {y})");
                hits += fast.is_some() as usize;
            }
        }
        assert!(hits > 20_000, "{hits} hits");
    }
}
