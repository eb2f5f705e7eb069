//! The views an error budget's choice is made for, and how many frames it is drawn for: one
//! still frame, a sequence's cameras, or every eye of an orbit about the camera's target (the
//! window's drag). A choice holds for those views only; a camera outside them is another
//! choice (`Drawable::update` refuses it, and whoever draws chooses again).

use glam::{DQuat, DVec3};

use crate::scene::{Camera, Scene};

/// At most this many of a sequence's cameras are predicted; the eyes between two of them are
/// held by the margins of what lies between ([`predicted`]).
pub(crate) const MOST_VIEWS: usize = 16;
/// The eyes of an orbit predicted.
const ORBIT_VIEWS: usize = 8;
/// A sequence's consecutive cameras predicted at most this far apart (radians, the turn of the
/// eye about the target), where they are fewer than [`MOST_VIEWS`].
const WIDEST_GAP: f64 = 20.0 * std::f64::consts::PI / 180.0;

/// The views a choice is made for.
#[derive(Clone, Debug, PartialEq)]
#[non_exhaustive]
pub enum Views {
    /// The scene's own camera.
    Camera,
    /// A sequence's cameras, in order (a turntable, a batch of views of one scene).
    Cameras(Vec<Camera>),
    /// Every eye at the camera's distance from its target, with its target, up axis and
    /// projection: what an orbit drag in the window reaches.
    Orbit,
}

impl Views {
    /// The views in words: `its camera`, `120 cameras`, `the orbit about its target`.
    pub fn said(&self) -> String {
        match self {
            Views::Camera => "its camera".into(),
            Views::Cameras(cameras) => format!("{} cameras", cameras.len()),
            Views::Orbit => "the orbit about its target".into(),
        }
    }
}

/// Whether every camera of `views` is one `scene` may have.
pub(crate) fn valid(scene: &Scene, views: &Views) -> bool {
    match views {
        Views::Cameras(cameras) => cameras.iter().all(|c| crate::scene::rules::camera_ok(c, scene.output.height)),
        Views::Camera | Views::Orbit => true,
    }
}

/// The cameras of `views` a choice predicts, for `scene`: all of a sequence of at most
/// [`MOST_VIEWS`]; of a longer one its first, its last, and between them as evenly as its eye
/// turns, at most 20 degrees apart where that takes fewer than [`MOST_VIEWS`]; of an orbit,
/// eight eyes about the target (four about the up axis at the camera's height, two higher, two
/// lower). Each with the largest angle, seen from the target, to the eyes it stands for between
/// it and the next (0 where there are none).
pub(crate) fn predicted(scene: &Scene, views: &Views) -> Vec<(Camera, f64)> {
    match views {
        Views::Camera => vec![(scene.camera.clone(), 0.0)],
        Views::Cameras(cameras) if cameras.is_empty() => vec![(scene.camera.clone(), 0.0)],
        Views::Cameras(cameras) => {
            let picked = pick(cameras);
            let mut out = Vec::with_capacity(picked.len());
            for (k, &i) in picked.iter().enumerate() {
                // The eyes skipped on either side: half the way to the next predicted one.
                let reach = |range: std::ops::Range<usize>| range.map(|j| turn(&cameras[i], &cameras[j])).fold(0.0, f64::max);
                let before = if k == 0 { 0.0 } else { reach((picked[k - 1] + picked[k]).div_ceil(2)..i) };
                let after = if k + 1 == picked.len() { 0.0 } else { reach(i + 1..(picked[k] + picked[k + 1]) / 2 + 1) };
                out.push((cameras[i].clone(), before.max(after)));
            }
            out
        }
        Views::Orbit => {
            let camera = &scene.camera;
            let up = camera.up.normalize_or(DVec3::Y);
            let offset = camera.eye - camera.target;
            let right = offset.cross(up).normalize_or(up.any_orthonormal_vector());
            let eye = |yaw: f64, pitch: f64| camera.target + DQuat::from_axis_angle(up, yaw) * (DQuat::from_axis_angle(right, pitch) * offset);
            let quarter = std::f64::consts::FRAC_PI_2;
            let mut eyes: Vec<DVec3> = (0..4).map(|k| eye(k as f64 * quarter, 0.0)).collect();
            eyes.extend([eye(0.0, 0.5 * quarter), eye(2.0 * quarter, 0.5 * quarter), eye(quarter, -0.5 * quarter), eye(3.0 * quarter, -0.5 * quarter)]);
            // Every eye of the orbit is within 45 degrees, about, of one of these.
            debug_assert_eq!(eyes.len(), ORBIT_VIEWS);
            eyes.into_iter().map(|eye| (Camera { eye, ..camera.clone() }, 0.5 * quarter)).collect()
        }
    }
}

/// The indices of the cameras predicted: every one of a short sequence, else the first, the
/// last, and as evenly as they go between, closer where the eye turns faster.
fn pick(cameras: &[Camera]) -> Vec<usize> {
    let n = cameras.len();
    if n <= MOST_VIEWS {
        return (0..n).collect();
    }
    // The eye's turn along the sequence, accumulated.
    let mut along = vec![0.0];
    for k in 1..n {
        along.push(along[k - 1] + turn(&cameras[k - 1], &cameras[k]));
    }
    let total = along[n - 1];
    let wanted = ((total / WIDEST_GAP).ceil() as usize + 1).clamp(2, MOST_VIEWS);
    let mut picked: Vec<usize> = (0..wanted)
        .map(|k| {
            let target = total * k as f64 / (wanted - 1) as f64;
            along.iter().position(|&a| a >= target - 1e-12).unwrap_or(n - 1)
        })
        .collect();
    if total == 0.0 {
        picked = (0..wanted).map(|k| k * (n - 1) / (wanted - 1)).collect();
    }
    picked.dedup();
    picked
}

/// The angle between two cameras' eyes seen from the first's target, plus how far the target
/// moved seen from the eye (radians).
fn turn(a: &Camera, b: &Camera) -> f64 {
    let (da, db) = (a.eye - a.target, b.eye - a.target);
    let angle = if da.length_squared() > 0.0 && db.length_squared() > 0.0 { da.angle_between(db) } else { 0.0 };
    let moved = (b.target - a.target).length() / da.length().max(1e-300);
    angle + moved.min(std::f64::consts::PI)
}

/// Whether `camera` is one of the views `views` holds for, made from `chosen` (the scene's
/// camera when the choice was made).
pub(crate) fn holds(views: &Views, chosen: &Camera, camera: &Camera) -> bool {
    match views {
        Views::Camera => camera == chosen,
        Views::Cameras(cameras) => cameras.iter().any(|c| c == camera),
        Views::Orbit => {
            let same = |a: DVec3, b: DVec3| (a - b).length() <= 1e-9 * (1.0 + a.length().max(b.length()));
            let distance = |c: &Camera| (c.eye - c.target).length();
            same(camera.target, chosen.target)
                && same(camera.up.normalize_or_zero(), chosen.up.normalize_or_zero())
                && (distance(camera) - distance(chosen)).abs() <= 1e-6 * distance(chosen)
                && camera.projection == chosen.projection
                && camera.fov_y == chosen.fov_y
                && (camera.near, camera.far) == (chosen.near, chosen.far)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn camera() -> Camera {
        Camera::look_at(DVec3::new(0.0, 0.5, 3.2), DVec3::ZERO)
    }

    fn turned(camera: &Camera, degrees: f64) -> Camera {
        Camera { eye: camera.target + DQuat::from_axis_angle(DVec3::Y, degrees.to_radians()) * (camera.eye - camera.target), ..camera.clone() }
    }

    fn turntable(frames: u32, degrees: f64) -> Vec<Camera> {
        (0..frames).map(|k| turned(&camera(), degrees * k as f64 / frames as f64)).collect()
    }

    /// A short sequence is predicted at every camera; a long one at most at MOST_VIEWS, the
    /// first and the last among them, each standing for the eyes about it.
    #[test]
    fn a_sequence_is_predicted_at_its_cameras() {
        let scene = Scene::new(camera());
        let short = turntable(4, 40.0);
        let predicted = super::predicted(&scene, &Views::Cameras(short.clone()));
        assert_eq!(predicted.len(), 4);
        assert!(predicted.iter().all(|(_, between)| *between == 0.0));
        let long = turntable(120, 360.0);
        let predicted = super::predicted(&scene, &Views::Cameras(long.clone()));
        assert_eq!(predicted.len(), MOST_VIEWS);
        assert_eq!(predicted[0].0, long[0]);
        assert_eq!(predicted[MOST_VIEWS - 1].0, long[119]);
        // 357 degrees in 15 gaps: each eye within about 12 degrees of one predicted.
        let gap = 357f64.to_radians() / 15.0;
        for (_, between) in &predicted {
            assert!(*between > 0.3 * gap && *between < 0.6 * gap, "{between}");
        }
        for c in &long {
            assert!(holds(&Views::Cameras(long.clone()), &long[0], c));
        }
        assert!(!holds(&Views::Cameras(long.clone()), &long[0], &turned(&long[0], 1.0)));
    }

    /// An orbit holds every eye at the camera's distance from its target, and no other.
    #[test]
    fn an_orbit_holds_its_eyes() {
        let camera = camera();
        let turned = turned(&camera, 77.0);
        assert!(holds(&Views::Orbit, &camera, &turned));
        let nearer = Camera { eye: camera.target + (camera.eye - camera.target) * 0.9, ..camera.clone() };
        assert!(!holds(&Views::Orbit, &camera, &nearer));
        assert!(!holds(&Views::Camera, &camera, &turned));
        assert_eq!(predicted(&Scene::new(camera.clone()), &Views::Orbit).len(), ORBIT_VIEWS);
        assert_eq!(predicted(&Scene::new(camera), &Views::Camera).len(), 1);
    }
}
