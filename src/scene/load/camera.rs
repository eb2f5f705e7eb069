//! The `[camera]` table: where the eye is and looks, and its projection (perspective, by a
//! vertical field of view, or orthographic, by the half-height it sees).

use glam::DVec3;

use super::{Context, RawCamera};
use crate::error::Result;
use crate::scene::{Camera, Projection};

impl Context<'_> {
    pub(super) fn camera(&self, raw: RawCamera) -> Result<Camera> {
        let eye = self.vector(&raw.eye, "eye")?;
        let target = self.vector(&raw.target, "target")?;
        self.check(&raw.target, eye != target, || "target must differ from eye".into())?;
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
            other => Err(self.error(kind.span(), format!("unknown projection \"{other}\"; expected perspective or orthographic"))),
        }
    }
}
