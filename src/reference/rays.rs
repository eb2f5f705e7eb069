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
