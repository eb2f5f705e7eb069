//! The orbit camera: a left drag turns the eye about the target, the wheel moves it nearer or
//! farther, a right or middle drag moves eye and target together across the view. The scene's
//! own camera is the starting point, kept exactly until the first move (and again after `R`).

use glam::{DQuat, DVec3};

use crate::scene::{Camera, Projection};

/// Radians the eye turns per pixel dragged.
const TURN_PER_PIXEL: f64 = 0.008;
/// The factor the distance changes by per wheel line.
const DOLLY_PER_LINE: f64 = 0.9;
/// The eye never comes nearer than this to the up axis through the target (radians).
const POLE: f64 = 0.02;

/// Moves `camera` (its eye and target; its up axis and projection stay).
pub(crate) fn orbit(camera: &mut Camera, dx: f64, dy: f64) {
    let up = camera.up.normalize_or(DVec3::Y);
    let offset = camera.eye - camera.target;
    let turned = DQuat::from_axis_angle(up, -dx * TURN_PER_PIXEL) * offset;
    let right = turned.cross(up).normalize_or_zero();
    let angle = turned.angle_between(up);
    // A drag down lifts the eye (the object turns as if grabbed); never over a pole.
    let tilt = (dy * TURN_PER_PIXEL).clamp(angle - (std::f64::consts::PI - POLE), angle - POLE);
    let offset = if right == DVec3::ZERO { turned } else { DQuat::from_axis_angle(right, tilt) * turned };
    camera.eye = camera.target + offset;
}

/// Moves the eye toward the target (`lines` > 0) or away; an orthographic camera's view
/// narrows or widens instead.
pub(crate) fn dolly(camera: &mut Camera, lines: f64) {
    let factor = DOLLY_PER_LINE.powf(lines).clamp(1e-3, 1e3);
    match &mut camera.projection {
        Projection::Orthographic { ymag } => *ymag = (*ymag * factor).max(1e-9),
        Projection::Perspective => {
            let offset = camera.eye - camera.target;
            let length = offset.length();
            // Not through the target, and not past what near allows.
            let wanted = (length * factor).max(camera.near * 1.5).max(length * 1e-6);
            camera.eye = camera.target + offset * (wanted / length);
        }
    }
}

/// Moves eye and target across the view by (`dx`, `dy`) pixels of a view `height` pixels tall,
/// so that the point at the target follows the mouse.
pub(crate) fn pan(camera: &mut Camera, dx: f64, dy: f64, height: u32) {
    let forward = (camera.target - camera.eye).normalize_or_zero();
    let right = forward.cross(camera.up).normalize_or_zero();
    let up = right.cross(forward);
    let view_height = match camera.projection {
        Projection::Orthographic { ymag } => 2.0 * ymag,
        Projection::Perspective => 2.0 * (camera.target - camera.eye).length() * (camera.fov_y.to_radians() / 2.0).tan(),
    };
    let per_pixel = view_height / f64::from(height.max(1));
    let shift = (-dx * right + dy * up) * per_pixel;
    camera.eye += shift;
    camera.target += shift;
}

/// The `[camera]` lines of a scene file for `camera`, each number as short as it reads back the same.
pub(crate) fn lines(camera: &Camera) -> String {
    let v = |x: DVec3| format!("[{:?}, {:?}, {:?}]", x.x, x.y, x.z);
    let mut text = format!("[camera]\neye = {}\ntarget = {}\nup = {}\n", v(camera.eye), v(camera.target), v(camera.up));
    match camera.projection {
        Projection::Orthographic { ymag } => text += &format!("projection = \"orthographic\"\nymag = {ymag:?}\n"),
        Projection::Perspective => text += &format!("fov_y = {:?}\n", camera.fov_y),
    }
    text += &format!("near = {:?}\n", camera.near);
    if let Some(far) = camera.far {
        text += &format!("far = {far:?}\n");
    }
    text
}

#[cfg(test)]
mod tests {
    use super::*;

    fn camera() -> Camera {
        Camera::look_at(DVec3::new(0.0, 0.5, 3.0), DVec3::ZERO)
    }

    #[test]
    fn a_drag_across_turns_about_the_up_axis_and_keeps_the_distance() {
        let mut c = camera();
        let before = (c.eye - c.target).length();
        orbit(&mut c, 100.0, 0.0);
        assert!(((c.eye - c.target).length() - before).abs() < 1e-12);
        assert!((c.eye.y - 0.5).abs() < 1e-12, "height kept: {}", c.eye.y);
        assert!(c.eye.x < -0.5, "a drag to the right moves the eye to the left: {}", c.eye.x);
    }

    #[test]
    fn a_drag_up_never_passes_the_pole() {
        let mut c = camera();
        orbit(&mut c, 0.0, 1e5);
        let angle = (c.eye - c.target).angle_between(DVec3::Y);
        assert!((angle - POLE).abs() < 1e-9, "{angle}");
    }

    #[test]
    fn the_wheel_moves_the_eye_along_its_line_of_sight() {
        let mut c = camera();
        let before = (c.eye - c.target).length();
        dolly(&mut c, 1.0);
        assert!(((c.eye - c.target).length() - before * DOLLY_PER_LINE).abs() < 1e-12);
        dolly(&mut c, -1e9);
        assert!((c.eye - c.target).length().is_finite());
    }

    #[test]
    fn a_pan_moves_eye_and_target_together() {
        let mut c = camera();
        let offset = c.eye - c.target;
        pan(&mut c, 10.0, 0.0, 600);
        assert!(((c.eye - c.target) - offset).length() < 1e-12);
        assert!(c.target.x < 0.0);
    }
}
