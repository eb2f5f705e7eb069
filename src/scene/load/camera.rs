//! The `[camera]` table: where the eye is and looks, and its projection (perspective, by a
//! vertical field of view, or orthographic, by the half-height it sees).

use glam::DVec3;

use super::{rules, Context, RawCamera};
use crate::error::Result;
use crate::scene::{Camera, Projection};

impl Context<'_> {
    /// `height`: the image's, in pixels (how narrow a field of view f32 can still resolve).
    pub(super) fn camera(&self, raw: RawCamera, height: u32) -> Result<Camera> {
        let eye = self.vector(&raw.eye, "eye")?;
        let target = self.vector(&raw.target, "target")?;
        // The view direction is target - eye in f64: it needs enough of its bits to be a direction.
        self.at(&raw.target, rules::view(eye, target))?;
        let up = match &raw.up {
            Some(up) => {
                let v = DVec3::from_array(up.get_ref().0);
                self.at(up, rules::up(v, target - eye, true))?;
                v
            }
            None => {
                self.at(&raw.target, rules::up(DVec3::Y, target - eye, false))?;
                DVec3::Y
            }
        };
        let fov_y = match &raw.fov_y {
            Some(f) => {
                self.at(f, rules::fov_y(*f.get_ref(), height))?;
                *f.get_ref()
            }
            None => 45.0,
        };
        let near = match &raw.near {
            Some(n) => {
                self.at(n, rules::near(*n.get_ref()))?;
                *n.get_ref()
            }
            None => 0.1,
        };
        let far = match &raw.far {
            Some(f) => {
                self.at(f, rules::far(*f.get_ref(), near))?;
                Some(*f.get_ref())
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
                let y = *ymag.get_ref();
                self.at(ymag, rules::ymag(y))?;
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
