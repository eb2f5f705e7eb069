//! An object's true surface as its mesh's grid parametrises it, lit by the f64 twin and seen by
//! the scene's camera: what the error budget's predictions evaluate.

use glam::{DMat3, DMat4, DVec3};

use crate::lighting::{self, Material, SceneUniforms, Shader};
use crate::pixel::ColorEncoding;
use crate::scene::{builtin, Camera, MeshSource, Model, Object, Projection, Scene};

/// One smooth piece of a built-in shape: the whole sphere, torus or plane, or a cube's face.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) enum Piece {
    Sphere,
    Torus,
    Plane,
    /// A cube's face: its axis (0 to 2) and side (+1 or -1).
    CubeFace(usize, f64),
}

impl Piece {
    /// The pieces of a built-in mesh; none for a glTF mesh (it has no closed form).
    pub(super) fn of(mesh: &MeshSource) -> Vec<Piece> {
        match mesh {
            MeshSource::Sphere => vec![Piece::Sphere],
            MeshSource::Torus => vec![Piece::Torus],
            MeshSource::Plane => vec![Piece::Plane],
            MeshSource::Cube => (0..3).flat_map(|axis| [Piece::CubeFace(axis, 1.0), Piece::CubeFace(axis, -1.0)]).collect(),
            MeshSource::Model(_) => Vec::new(),
        }
    }

    /// Object-space point and unit normal at grid coordinates (u, v) in [0, 1].
    fn at(self, u: f64, v: f64) -> (DVec3, DVec3) {
        match self {
            Piece::Sphere => builtin::sphere_at(u, v),
            Piece::Torus => builtin::torus_at(u, v),
            Piece::Plane => builtin::plane_at(u, v),
            Piece::CubeFace(axis, sign) => {
                let mut n = DVec3::ZERO;
                n[axis] = sign;
                let helper = if axis == 1 { DVec3::Z } else { DVec3::Y };
                let (t1, t2) = (helper.cross(n), n.cross(helper.cross(n)));
                (n + t1 * (2.0 * u - 1.0) + t2 * (2.0 * v - 1.0), n)
            }
        }
    }
}

/// A point of the surface, in world space, as the exact reference lights it.
#[derive(Clone, Copy, Debug)]
pub(super) struct Point {
    pub p: DVec3,
    /// The unit normal, turned towards the eye where the object is lit on both sides.
    pub n: DVec3,
    /// Whether the eye sees its front (or, lit on both sides, either side).
    pub seen: bool,
}

/// An object's surface under the scene's lights and camera.
pub(super) struct Surface {
    pub piece: Piece,
    model: DMat4,
    normal_matrix: DMat3,
    uniforms: SceneUniforms,
    material: Material,
    two_sided: bool,
    eye: DVec3,
    color: ColorEncoding,
    view_projection: DMat4,
    view: DMat4,
    width: f64,
    height: f64,
    /// Pixels per world unit at view depth 1 (perspective) or everywhere (orthographic).
    focal: f64,
    perspective: bool,
    /// The largest angle, seen from the target, from this camera's eye to the eyes it stands
    /// for (a sequence's between two predicted; an orbit's about one): what a light's specular
    /// term reaches is taken that much wider ([`Surface::light_reach`]).
    between: f64,
}

impl Surface {
    /// The piece of `object` in `scene`, seen by `camera`, which stands for the eyes up to
    /// `between` radians from it (seen from the target).
    pub(super) fn new(scene: &Scene, camera: &Camera, object: &Object, piece: Piece, between: f64) -> Surface {
        let uniforms = SceneUniforms { MODEL: object.model(&scene.shading), ..SceneUniforms::from_scene(scene) };
        let (width, height) = (scene.output.width as f64, scene.output.height as f64);
        let view = camera.view();
        let (focal, perspective) = match camera.projection {
            Projection::Perspective => (height / (2.0 * (camera.fov_y.to_radians() * 0.5).tan()), true),
            Projection::Orthographic { ymag } => (height / (2.0 * ymag), false),
        };
        Surface {
            piece,
            model: object.model_matrix(),
            normal_matrix: object.normal_matrix(),
            uniforms,
            material: Material::from_scene(&object.material),
            two_sided: object.lit_two_sided(&scene.shading),
            eye: camera.eye,
            color: scene.output.color,
            view_projection: camera.projection(width / height) * view,
            view,
            width,
            height,
            focal,
            perspective,
            between,
        }
    }

    /// The largest angle, radians, to the eyes this view stands for (0: itself alone).
    pub(super) fn between(&self) -> f64 {
        self.between
    }

    /// The reflection model the object is lit with.
    pub(super) fn model(&self) -> Model {
        self.uniforms.MODEL
    }

    /// The scene's lights, as the twin has them.
    pub(super) fn lights(&self) -> &[lighting::Light] {
        &self.uniforms.uLight
    }

    /// The object's material, as the twin has it.
    pub(super) fn material(&self) -> &Material {
        &self.material
    }

    /// The surface's point at (u, v).
    pub(super) fn point(&self, u: f64, v: f64) -> Point {
        let (p, n) = self.piece.at(u, v);
        let p = self.model.transform_point3(p);
        let n = (self.normal_matrix * n).normalize();
        let front = n.dot(self.eye - p) > 0.0;
        Point { p, n: if self.two_sided && !front { -n } else { n }, seen: front || self.two_sided || !self.closed() }
    }

    fn closed(&self) -> bool {
        !matches!(self.piece, Piece::Plane)
    }

    /// The unit vector from `p` to the eye.
    pub(super) fn to_eye(&self, p: DVec3) -> DVec3 {
        lighting::safe_normalize(self.eye - p)
    }

    /// The colour at `p` with unit normal `n`, as stored (encoded where the scene is sRGB),
    /// in 8-bit steps.
    pub(super) fn steps(&self, p: DVec3, n: DVec3) -> DVec3 {
        let shader = Shader { u: &self.uniforms, uMaterial: &self.material };
        self.color.encode(shader.illuminate(p, n, self.to_eye(p))) * 255.0
    }

    /// The colour at `p` with unit normal `n`, linear, 0 to 1.
    pub(super) fn linear(&self, p: DVec3, n: DVec3) -> DVec3 {
        let shader = Shader { u: &self.uniforms, uMaterial: &self.material };
        shader.illuminate(p, n, self.to_eye(p))
    }

    /// How the image stores colours.
    pub(super) fn encoding(&self) -> ColorEncoding {
        self.color
    }

    /// Light `i`'s parts at `p` with unit normal `n`, linear, as mixed rate splits them: att
    /// spot, att spot Id, and Is (its specular term, gated on l.n > 0), so that the light adds
    /// att spot (Id + Is).
    pub(super) fn light_parts(&self, i: usize, p: DVec3, n: DVec3) -> (f64, DVec3, DVec3) {
        let shader = Shader { u: &self.uniforms, uMaterial: &self.material };
        let (l, att, spot) = shader.light_factors(i, p);
        let (_, id, is) = shader.phong_terms(i, l, n, self.to_eye(p));
        (att * spot, att * spot * id, is)
    }

    /// Which side of each light's cut at l.n = 0 the point lies on (bit i for light i).
    pub(super) fn cut_sides(&self, at: &Point) -> u8 {
        Shader { u: &self.uniforms, uMaterial: &self.material }.lit_sides(at.p, at.n)
    }

    /// Whether light `i`'s reflection at the point goes towards the eye (r.v > 0).
    pub(super) fn reflects_to_eye(&self, i: usize, at: &Point) -> bool {
        let l = Shader { u: &self.uniforms, uMaterial: &self.material }.light_direction(i, at.p);
        lighting::reflect(-l, at.n).dot(self.to_eye(at.p)) > 0.0
    }

    /// Whether the point lies on light `i`'s lit side (l.n > 0).
    pub(super) fn lit(&self, i: usize, at: &Point) -> bool {
        Shader { u: &self.uniforms, uMaterial: &self.material }.lit_side(i, at.p, at.n)
    }

    /// What light `i`'s specular would add at the point were it not cut at l.n = 0, steps
    /// (linear, its largest channel): the jump where the point lies on the terminator.
    pub(super) fn cut_steps(&self, i: usize, at: &Point) -> f64 {
        let shader = Shader { u: &self.uniforms, uMaterial: &self.material };
        shader.specular_cut(i, at.p, at.n, self.to_eye(at.p)).max_element() * 255.0
    }

    /// Light `i`'s n.l and the angle its specular factor is a power of (between r and v, or
    /// Blinn-Phong's n and h) at `p` with unit normal `n`.
    fn light_angles(&self, i: usize, p: DVec3, n: DVec3) -> (f64, f64) {
        let l = Shader { u: &self.uniforms, uMaterial: &self.material }.light_direction(i, p);
        let v = self.to_eye(p);
        let angle = if self.model() == Model::BlinnPhong { n.angle_between(lighting::safe_normalize(l + v)) } else { (2.0 * l.dot(n) * n - l).angle_between(v) };
        (l.dot(n), angle)
    }

    /// The most light `i` can add, linear, anywhere between `at` and the points `near` (its
    /// neighbours on the sampling grid): its specular term and the whole of it, each with n.l
    /// and the specular's angle moved towards the light by as much as they change from `at` to
    /// any of `near` (att spot as at `at`). Leaving the specular or the light out takes away at
    /// most these, where the samples alone could step over a highlight between them.
    pub(super) fn light_reach(&self, i: usize, at: &Point, near: &[Point]) -> (DVec3, DVec3) {
        let shader = Shader { u: &self.uniforms, uMaterial: &self.material };
        let (_, att, spot) = shader.light_factors(i, at.p);
        let (nl, angle) = self.light_angles(i, at.p, at.n);
        // The eye turning by `between` turns v, and so the angle r or h makes with it, by as
        // much at most.
        let (mut dnl, mut dangle): (f64, f64) = (0.0, 0.0);
        for q in near {
            let (a, b) = self.light_angles(i, q.p, q.n);
            dnl = dnl.max((a - nl).abs());
            dangle = dangle.max((b - angle).abs());
        }
        let light = &self.uniforms.uLight[i];
        let m = &self.material;
        let exponent = if self.model() == Model::BlinnPhong { m.blinnShininess } else { m.shininess };
        let lit = nl + dnl > 0.0;
        let factor = if exponent == 0.0 { 1.0 } else { (angle - dangle - self.between).max(0.0).cos().max(0.0).powf(exponent) };
        let specular = if lit { att * spot * light.Ls * m.Ks * factor } else { DVec3::ZERO };
        let diffuse = att * spot * light.Ld * m.Kd * (nl + dnl).max(0.0);
        (specular, diffuse + specular)
    }

    /// The point's place in the image, pixels (x right, y down), and how many pixels a world
    /// unit across the view covers there; None behind the eye.
    pub(super) fn project(&self, p: DVec3) -> Option<(f64, f64, f64)> {
        let clip = self.view_projection * p.extend(1.0);
        let depth = -self.view.transform_point3(p).z;
        if clip.w <= 0.0 && self.perspective || depth <= 0.0 {
            return None;
        }
        let (x, y) = (clip.x / clip.w, clip.y / clip.w);
        let scale = if self.perspective { self.focal / depth } else { self.focal };
        Some(((x + 1.0) * 0.5 * self.width, (y + 1.0) * 0.5 * self.height, scale))
    }

    /// The image's width and height, pixels.
    pub(super) fn size(&self) -> (f64, f64) {
        (self.width, self.height)
    }

    /// Whether a pixel position lies in the image, at least `margin` pixels inside it.
    pub(super) fn in_image(&self, x: f64, y: f64, margin: f64) -> bool {
        x >= margin && y >= margin && x <= self.width - margin && y <= self.height - margin
    }
}
