//! The camera's rays, shared by both references: one through any point of the image.

use glam::{DMat4, DVec3};

use crate::scene::{Projection, Scene};

pub(crate) struct Rays {
    /// The eye: where every ray starts (perspective), and the viewer the lighting sees from.
    pub eye: DVec3,
    camera_to_world: DMat4,
    tan_half_fov: f64,
    /// Orthographic: the half-height seen (rays start on the eye's plane, all along the axis).
    ymag: Option<f64>,
    aspect: f64,
    /// The view depths the GPU keeps: from the near plane to the far one (or infinity).
    pub near: f64,
    pub far: f64,
    width: f64,
    height: f64,
}

impl Rays {
    pub fn new(scene: &Scene) -> Rays {
        let camera = &scene.camera;
        Rays {
            eye: camera.eye,
            camera_to_world: camera.view().inverse(),
            tan_half_fov: (camera.fov_y.to_radians() * 0.5).tan(),
            ymag: match camera.projection {
                Projection::Perspective => None,
                Projection::Orthographic { ymag } => Some(ymag),
            },
            aspect: scene.output.width as f64 / scene.output.height as f64,
            near: camera.near,
            far: camera.far.unwrap_or(f64::INFINITY),
            width: scene.output.width as f64,
            height: scene.output.height as f64,
        }
    }

    /// The world-space direction through the image point (x, y) in pixels (y down), scaled so
    /// that its component along the view axis is 1: the ray parameter is the view depth.
    pub fn dir(&self, x: f64, y: f64) -> DVec3 {
        let (ndc_x, ndc_y) = self.ndc(x, y);
        let view = match self.ymag {
            Some(_) => DVec3::NEG_Z,
            None => DVec3::new(ndc_x * self.tan_half_fov * self.aspect, -ndc_y * self.tan_half_fov, -1.0),
        };
        self.camera_to_world.transform_vector3(view)
    }

    /// Where the ray through the image point (x, y) starts: the eye, or (orthographic) the
    /// point of the eye's plane below it.
    pub fn origin(&self, x: f64, y: f64) -> DVec3 {
        let (ndc_x, ndc_y) = self.ndc(x, y);
        match self.ymag {
            Some(ymag) => self.camera_to_world.transform_point3(DVec3::new(ndc_x * ymag * self.aspect, -ndc_y * ymag, 0.0)),
            None => self.eye,
        }
    }

    fn ndc(&self, x: f64, y: f64) -> (f64, f64) {
        (2.0 * x / self.width - 1.0, 2.0 * y / self.height - 1.0)
    }
}

/// Where the ray `origin + t dir` meets the plane of the triangle (a, b, c) (Moller-Trumbore, in
/// f64): `(t, u, v)`, the point being `a (1 - u - v) + b u + c v` (inside the triangle where u,
/// v >= 0 and u + v <= 1); None where the ray runs along the plane.
pub(crate) fn triangle_plane(origin: DVec3, dir: DVec3, [a, b, c]: [DVec3; 3]) -> Option<(f64, f64, f64)> {
    let (e1, e2) = (b - a, c - a);
    let p = dir.cross(e2);
    let det = e1.dot(p);
    if det.abs() < 1e-300 {
        return None;
    }
    let s = origin - a;
    let q = s.cross(e1);
    Some((e2.dot(q) / det, s.dot(p) / det, dir.dot(q) / det))
}

/// Whether the barycentric (u, v) of [`triangle_plane`] lies in the triangle.
pub(crate) fn inside(u: f64, v: f64) -> bool {
    u >= 0.0 && v >= 0.0 && u + v <= 1.0
}
