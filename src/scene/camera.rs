//! `[camera]`: where the eye is and looks, and how it projects.

use glam::{DMat4, DVec3};

/// How a camera projects: through a point (perspective) or along parallel rays.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Projection {
    /// Through the eye point, by the vertical field of view `fov_y`.
    Perspective,
    /// Rays parallel to the view axis, `ymag` above and below it (half the height seen).
    Orthographic {
        /// Half the height seen, in world units.
        ymag: f64,
    },
}

/// `[camera]`: a look-at camera.
#[derive(Clone, Debug, PartialEq)]
#[non_exhaustive]
pub struct Camera {
    /// Where the eye is, world units.
    pub eye: DVec3,
    /// The point it looks at.
    pub target: DVec3,
    /// Which way is up (not parallel to `target - eye`).
    pub up: DVec3,
    /// Perspective or orthographic.
    pub projection: Projection,
    /// Vertical field of view, degrees (perspective).
    pub fov_y: f64,
    /// The near plane's distance, > 0.
    pub near: f64,
    /// None: an infinite far plane.
    pub far: Option<f64>,
}

impl Camera {
    /// A perspective camera at `eye` looking at `target`, up +Y, the format's defaults
    /// otherwise (45 degrees, near 0.1, an infinite far plane).
    pub fn look_at(eye: DVec3, target: DVec3) -> Camera {
        Camera { eye, target, up: DVec3::Y, projection: Projection::Perspective, fov_y: 45.0, near: 0.1, far: None }
    }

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
