//! The `[camera]` table: where the eye is and looks, and its projection (perspective, by a
//! vertical field of view, or orthographic, by the half-height it sees).

use glam::DVec3;

use super::{Context, RawCamera};
use crate::error::Result;
use crate::scene::{Camera, Projection};

impl Context<'_> {
    /// `height`: the image's, in pixels (how narrow a field of view f32 can still resolve).
    pub(super) fn camera(&self, raw: RawCamera, height: u32) -> Result<Camera> {
        let eye = self.vector(&raw.eye, "eye")?;
        let target = self.vector(&raw.target, "target")?;
        self.check(&raw.target, eye != target, || "target must differ from eye".into())?;
        // The view direction is target - eye in f64: it needs enough of its bits to be a direction.
        let (distance, far_out) = ((target - eye).length(), eye.abs().max_element().max(target.abs().max_element()));
        self.check(&raw.target, distance >= 1e-9 * far_out, || {
            format!("target is {distance:e} from eye, too close for points {far_out:e} from the origin: the view direction would be rounding noise (keep them at least 1e-9 of that apart)")
        })?;
        let up = match &raw.up {
            Some(up) => {
                let v = self.nonzero_vector(up, "up")?;
                let parallel = v.normalize().cross((target - eye).normalize()).length() < 1e-9;
                self.check(up, !parallel, || "up must not be parallel to the view direction (target - eye)".into())?;
                v
            }
            None => {
                let parallel = DVec3::Y.cross((target - eye).normalize()).length() < 1e-9;
                self.check(&raw.target, !parallel, || {
                    "the view direction is parallel to the default up (+Y); give [camera] up".into()
                })?;
                DVec3::Y
            }
        };
        let fov_y = match &raw.fov_y {
            Some(f) => {
                let x = self.finite(f, "fov_y")?;
                self.check(f, x > 0.0 && x < 180.0, || format!("fov_y must be in (0, 180) degrees, got {x}"))?;
                let narrowest = Camera::narrowest_fov_y(height);
                self.check(f, x >= narrowest, || {
                    format!("fov_y = {x:e} degrees over {height} pixels is finer than f32 resolves (the triangles would crack or vanish): at least {narrowest:e}")
                })?;
                x
            }
            None => 45.0,
        };
        let near = match &raw.near {
            Some(n) => {
                let x = self.finite(n, "near")?;
                self.check(n, x > 0.0, || format!("near must be > 0, got {x}"))?;
                x
            }
            None => 0.1,
        };
        let far = match &raw.far {
            Some(f) => {
                let x = self.finite(f, "far")?;
                self.check(f, x > near, || format!("far must be greater than near ({near}), got {x}"))?;
                Some(x)
            }
            None => None,
        };
        let projection = self.projection(&raw, far)?;
        Ok(Camera { eye, target, up, projection, fov_y, near, far })
    }

    fn projection(&self, raw: &RawCamera, far: Option<f64>) -> Result<Projection> {
        let Some(kind) = &raw.projection else {
            if let Some(ymag) = &raw.ymag {
                return Err(self.error(ymag.span(), "`ymag` applies to an orthographic camera (projection = \"orthographic\")"));
            }
            return Ok(Projection::Perspective);
        };
        match kind.get_ref().as_str() {
            "perspective" => {
                if let Some(ymag) = &raw.ymag {
                    return Err(self.error(ymag.span(), "`ymag` applies to an orthographic camera, not a perspective one"));
                }
                Ok(Projection::Perspective)
            }
            "orthographic" => {
                if let Some(fov) = &raw.fov_y {
                    return Err(self.error(fov.span(), "`fov_y` does not apply to an orthographic camera (`ymag` sets what it sees)"));
                }
                let Some(ymag) = &raw.ymag else {
                    return Err(self.error(kind.span(), "an orthographic camera needs `ymag`, half the height it sees"));
                };
                let y = self.finite(ymag, "ymag")?;
                self.check(ymag, y > 0.0, || format!("ymag must be > 0, got {y}"))?;
                if far.is_none() {
                    return Err(self.error(kind.span(), "an orthographic camera needs `far` (its depth range cannot be infinite)"));
                }
                Ok(Projection::Orthographic { ymag: y })
            }
            other => {
                let hint = super::words::did_you_mean(other, ["perspective", "orthographic"]);
                Err(self.error(kind.span(), format!("unknown projection {}{hint}; expected perspective or orthographic", super::words::echo(other))))
            }
        }
    }
}
