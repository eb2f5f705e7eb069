//! The predicted error of one object at one interpolation and tessellation: the classic bounds
//! of interpolating a smooth function over a cell, evaluated on the true surface with the f64
//! twin (docs/accuracy.md, "Choosing by error budget", states each rule).
//!
//! The surface is sampled on a grid about as fine as the pixels it covers, plus a fine patch
//! about each sharp peak (a highlight, an exponent spot's axis), which a grid of pixel spacing
//! could step over. At each sample `t`, for a grid of N segments with cells (du, dv):
//!
//! - **Gouraud** (colours interpolated linearly): the second difference of the colour along
//!   each edge of the cell, `|C(t - d/2) - 2 C(t) + C(t + d/2)| / 2`, which is the bound
//!   `C'' h^2 / 8` with C'' taken at the scale of the edge (so a feature narrower than the cell
//!   is not averaged away), and the same for the triangle's centroid.
//! - **Phong** (position and normal interpolated): the colour drawn at the chord's midpoint with
//!   the normalised mean of the two normals, against the true colour where the eye's ray
//!   through that point meets the surface.
//! - **Flat** (one colour per cell, at its first corner with the face normal): the largest
//!   difference from that colour over the cell's corners, edge midpoints and centre.
//! - Gouraud and flat add the **shift** of the point hit: a ray meets the flat triangle up to
//!   the sagitta `s = (h / 2) tan(t / 4)` (about `k h^2 / 8`: an edge of length h whose end
//!   normals differ by the angle t, k the curvature along it) from the true surface, at a point
//!   `s tan a` along it (a the angle of view to the normal), which changes the colour by its
//!   gradient times that.
//!
//! Each also adds 0.08 steps for f32 arithmetic. The outline lies within the sagitta of the
//! polygon's edges, projected to pixels, at the samples that face the eye at a grazing angle.

use std::sync::{Arc, Mutex};

use glam::DVec3;

use super::par;
use super::surface::{Piece, Point, Surface};
use crate::lighting;
use crate::scene::Interpolation;

mod evaluated;
mod feet;
mod hard;
mod peaks;
mod terminators;

use hard::{hard_edges, specular_steps};

/// A sample of the surface, with what every tessellation's bound reuses.
pub(super) struct Sample {
    pub(super) u: f64,
    pub(super) v: f64,
    /// The exact colour there, steps.
    pub(super) colour: DVec3,
    /// The colour's rate of change per world unit along the surface towards the outline (the
    /// way a ray's hit moves from the true surface to the flat triangle), steps.
    pub(super) gradient: f64,
    /// tan of the angle between the normal and the direction to the eye.
    pub(super) tan_view: f64,
    /// Pixels per world unit there.
    pub(super) scale: f64,
    /// Whether the pixel there is inside the object's outline by 2 pixels or more (the
    /// interior the budget holds), else at the outline.
    pub(super) interior: bool,
    /// The surface there (point and normal) and its tangents along u and v, per unit of each.
    at: Point,
    tangents: (DVec3, DVec3),
    /// Whether it lies about a peak whose pixels' centres are sampled too, and is not one:
    /// Phong interpolation's error is theirs there (see [`Sampled::add_peaks`]).
    off_pixel: bool,
    /// The pixels its share of the base grid covers, about (0 off the base grid).
    pub(super) pixels: f64,
}

/// A surface and its samples.
pub(super) struct Sampled {
    pub surface: Surface,
    pub samples: Vec<Sample>,
    /// The pixels the object covers, about.
    pub pixels: f64,
    /// The hard edges across which no bound holds (said, and placed per fragment), but for the
    /// cuts at l.n = 0 ([`Sampled::cut_jumps`]).
    pub hard: Vec<String>,
    /// The lights whose specular is cut at l.n = 0 where the eye sees it ([`Sampled::cuts`]),
    /// each with the most it jumps there, steps.
    pub cut_jumps: Vec<(usize, f64)>,
    /// The spotlights with a hard edge: (position, axis, cutoff angle).
    edges: Vec<(DVec3, DVec3, f64)>,
    /// The lights whose specular term is cut at l.n = 0 by more than
    /// [`lighting::edges::CUT_STEPS`] where the eye sees their terminator. Mixed rate may still
    /// take them: the bounds of each part keep them per fragment about their terminator.
    cuts: Vec<usize>,
    /// The lights whose specular term steps where r.v = 0 ([`hard::specular_steps`]).
    steps: Vec<usize>,
    /// The spotlights' indices among the scene's lights.
    pub hard_lights: Vec<usize>,
    /// The base grid's spacing in (u, v).
    pub(super) spacing: (f64, f64),
    /// The errors at the interior samples of the interpolations and segments evaluated whole
    /// so far ([`Sampled::errors_at`]).
    evaluated: Mutex<Vec<((Interpolation, u32), Arc<Vec<f64>>)>>,
    /// Below this error, steps, a sample evaluated at other segments is not evaluated again
    /// ([`Sampled::errors_at`]): half the budget.
    pub(super) skip_below: f64,
}

/// What f32 arithmetic alone leaves, steps: the float frame against the exact image where
/// tessellation no longer matters measured at most 0.075 (docs/accuracy.md).
pub(super) const F32_FLOOR: f64 = 0.08;
/// The parameter step of the finite differences for gradients and curvature.
const EPS: f64 = 1e-5;
/// Phong interpolation's estimate is the error at the samples, no bound: what lies between
/// them, and the first-order hit, are allowed for by this factor (without it the measured
/// error reached 0.98 of the estimate over the study's scenes and the smooth stiff cases).
const BETWEEN_SAMPLES: f64 = 1.1;
/// The most samples of the base grid of one piece.
const MOST_SAMPLES: f64 = 10_000.0;

impl Sampled {
    /// The samples of `surface`, taking `share` of the most one piece takes (a piece seen from
    /// several views takes less in each).
    pub(super) fn new(surface: Surface, share: f64) -> Sampled {
        // The base grid: about one sample per pixel the piece spans, within bounds.
        let probe = 24;
        let mut span_u: f64 = 0.0;
        let mut span_v: f64 = 0.0;
        for i in 0..probe {
            for j in 0..probe {
                let (u, v) = ((i as f64 + 0.5) / probe as f64, (j as f64 + 0.5) / probe as f64);
                let (a, du, dv) = (surface.point(u, v).p, surface.point(u + EPS, v).p, surface.point(u, v + EPS).p);
                if let Some((_, _, scale)) = surface.project(a) {
                    span_u = span_u.max((du - a).length() / EPS * scale);
                    span_v = span_v.max((dv - a).length() / EPS * scale);
                }
            }
        }
        let (mut nu, mut nv) = (span_u.clamp(16.0, 2048.0), span_v.clamp(16.0, 2048.0));
        let thin = (nu * nv / (MOST_SAMPLES * share)).sqrt().max(1.0);
        (nu, nv) = ((nu / thin).max(16.0), (nv / thin).max(16.0));
        let (nu, nv) = (nu.ceil() as usize, nv.ceil() as usize);
        let (mut hard, edges, hard_lights) = hard_edges(&surface);
        let (stepping, steps) = specular_steps(&surface);
        hard.extend(stepping);
        let spacing = (1.0 / nu as f64, 1.0 / nv as f64);
        let mut sampled = Sampled { surface, samples: Vec::new(), pixels: 0.0, hard, cut_jumps: Vec::new(), edges, cuts: Vec::new(), steps, hard_lights, spacing, evaluated: Mutex::new(Vec::new()), skip_below: 0.0 };
        sampled.find_cuts(nu, nv);
        let area = 1.0 / (nu * nv) as f64;
        let grid: Vec<(f64, f64)> = (0..nu).flat_map(|i| (0..nv).map(move |j| ((i as f64 + 0.5) / nu as f64, (j as f64 + 0.5) / nv as f64))).collect();
        let on_grid = par::map(&grid, |&(u, v)| {
            let mut sample = sampled.sample(u, v)?;
            sample.pixels = sample.pixels_of(&sampled.surface, area);
            Some(sample)
        });
        for sample in on_grid.into_iter().flatten() {
            sampled.pixels += sample.pixels;
            sampled.samples.push(sample);
        }
        sampled.add_peaks();
        sampled
    }

    /// The sample at (u, v), where the eye sees it in the image.
    fn sample(&self, u: f64, v: f64) -> Option<Sample> {
        let s = &self.surface;
        let at = s.point(u, v);
        let (x, y, scale) = s.project(at.p)?;
        if !at.seen || !s.in_image(x, y, 0.0) {
            return None;
        }
        let colour = s.steps(at.p, at.n);
        let (pu, pv) = (s.point(u + EPS, v), s.point(u, v + EPS));
        let to_eye = s.to_eye(at.p);
        let cos = at.n.dot(to_eye).abs().max(1e-9);
        // A pixel 2 pixels inside the outline of a surface of radius r (pixels) sees it at
        // cos a ~ sqrt(2 * 2 / r), r the radius along the way to the outline: the direction
        // to the eye on the tangent plane.
        let tangents = ((pu.p - at.p) / EPS, (pv.p - at.p) / EPS);
        let (towards, gradient) = self.along(u, v, &at, colour, to_eye - at.n * at.n.dot(to_eye), tangents);
        // Where the surface curves towards the eye that way (a torus's saddle, seen on the
        // inner side of its ring), it does not fold over into an outline there.
        let interior = towards <= 0.0 || cos >= 0.9 * (4.0 * towards / scale).sqrt();
        let tan_view = (1.0 - cos * cos).max(0.0).sqrt() / cos;
        Some(Sample { u, v, colour, gradient, tan_view, scale, interior, at, tangents, off_pixel: false, pixels: 0.0 })
    }

    /// The surface's normal curvature at (u, v) along the world direction `t` (on the tangent
    /// plane), from the grid's tangents: positive where it curves away from its normal that
    /// way (convex), negative where it curves towards it; and the colour's rate of change that
    /// way (steps per world unit; `colour` is the colour at (u, v)).
    fn along(&self, u: f64, v: f64, at: &Point, colour: DVec3, t: DVec3, tangents: (DVec3, DVec3)) -> (f64, f64) {
        let Some((a, b)) = in_parameters(tangents, t) else { return (0.0, 0.0) };
        let scale = EPS / (a.abs().max(b.abs()).max(1e-300));
        let moved = self.surface.point(u + a * scale, v + b * scale);
        let step = (moved.p - at.p).length();
        if step == 0.0 {
            return (0.0, 0.0);
        }
        let change = (self.surface.steps(moved.p, moved.n) - colour).abs().max_element();
        // The normal turns towards the way moved on a convex surface.
        let turned = moved.n - at.n;
        let sign = if turned.dot(moved.p - at.p) < 0.0 { -1.0 } else { 1.0 };
        (sign * turned.length() / step, change / step)
    }

    /// The samples inside the outline by 2 pixels or more (those the budget holds), in order.
    pub(super) fn interior_samples(&self) -> impl Iterator<Item = &Sample> {
        self.samples.iter().filter(|s| s.interior)
    }

    /// The grid's cell at N segments, in (u, v).
    pub(super) fn cell(&self, segments: u32) -> (f64, f64) {
        let name = match self.surface.piece {
            Piece::Sphere => "sphere",
            Piece::Torus => "torus",
            Piece::Plane => "plane",
            Piece::CubeFace(..) => return (1.0, 1.0),
        };
        let (cu, cv) = crate::scene::builtin::grid_cells(name, segments);
        (1.0 / cu as f64, 1.0 / cv as f64)
    }

    /// Which side of each hard cone edge and each hard cut the point lies on, one bit each.
    fn sides(&self, at: &Point) -> u64 {
        let cones = self.edges.iter().enumerate().fold(0, |bits, (i, &(pos, axis, cutoff))| {
            let l = lighting::safe_normalize(pos - at.p);
            let inside = l.cross(axis).length().atan2(l.dot(axis)) <= cutoff;
            bits | ((inside as u64) << i)
        });
        let cuts = self.cuts.iter().enumerate().fold(cones, |bits, (k, &light)| bits | ((self.surface.lit(light, at) as u64) << (self.edges.len() + k)));
        let first = self.edges.len() + self.cuts.len();
        self.steps.iter().enumerate().fold(cuts, |bits, (k, &light)| bits | ((self.surface.reflects_to_eye(light, at) as u64) << (first + k)))
    }

    /// The predicted error at one sample; 0 where the cell crosses a hard edge (no
    /// tessellation removes it, and Phong interpolation places it per fragment).
    pub(super) fn at(&self, sample: &Sample, interpolation: Interpolation, du: f64, dv: f64) -> f64 {
        let s = &self.surface;
        let (u, v) = (sample.u, sample.v);
        if sample.off_pixel && interpolation == Interpolation::Phong {
            return 0.0;
        }
        if !self.edges.is_empty() || !self.cuts.is_empty() || !self.steps.is_empty() {
            let side = self.sides(&sample.at);
            let corners = [(-du, -dv), (du, -dv), (-du, dv), (du, dv)];
            if corners.iter().any(|(a, b)| self.sides(&s.point(u + a, v + b)) != side) {
                return 0.0;
            }
        }
        // A plane's and a cube face's triangles are the surface, their normal its normal:
        // Phong interpolation is exact there.
        if interpolation == Interpolation::Phong && matches!(s.piece, Piece::Plane | Piece::CubeFace(..)) {
            return F32_FLOOR;
        }
        let point = |u: f64, v: f64| s.point(u, v);
        let colour = |at: &Point| s.steps(at.p, at.n);
        let edges = self.edges(du, dv);
        // A ray meets the flat triangle behind the surface: what that moves the colour by.
        let shift = || sample.gradient * self.sagitta(u, v, du, dv) * sample.tan_view;
        let error = match interpolation {
            Interpolation::Gouraud => {
                let mut e: f64 = 0.0;
                for (eu, ev) in edges {
                    let (a, b) = (colour(&point(u - eu / 2.0, v - ev / 2.0)), colour(&point(u + eu / 2.0, v + ev / 2.0)));
                    e = e.max(((a + b) * 0.5 - sample.colour).abs().max_element());
                }
                // The centroid of the triangle (u, v) is the centre of.
                let mean = centroid_corners(du, dv).iter().map(|(a, b)| colour(&point(u + a, v + b))).fold(DVec3::ZERO, |s, c| s + c) / 3.0;
                e.max((mean - sample.colour).abs().max_element()) + shift()
            }
            Interpolation::Phong => {
                // The ray's hit is where the triangle is: no shift to add.
                let mut e: f64 = 0.0;
                for (eu, ev) in edges {
                    e = e.max(self.seen_through(sample, |u, v| {
                        let (a, b) = (point(u - eu / 2.0, v - ev / 2.0), point(u + eu / 2.0, v + ev / 2.0));
                        ((a.p + b.p) * 0.5, lighting::safe_normalize(a.n + b.n))
                    }));
                }
                let e = e.max(self.seen_through(sample, |u, v| {
                    let at: Vec<Point> = centroid_corners(du, dv).iter().map(|(a, b)| point(u + a, v + b)).collect();
                    ((at[0].p + at[1].p + at[2].p) / 3.0, lighting::safe_normalize(at[0].n + at[1].n + at[2].n))
                }));
                e * BETWEEN_SAMPLES
            }
            Interpolation::Flat => {
                // The cell (u, v) lies in, its first corner and face normal as flat.geom has them.
                let (u0, v0) = ((u / du).floor() * du, (v / dv).floor() * dv);
                let first = if matches!(s.piece, Piece::CubeFace(..)) { (u0, v0) } else { (u0 + du, v0) };
                let (a, b, c) = (point(first.0, first.1), point(u0, v0), point(u0 + du, v0 + dv));
                let face = (b.p - a.p).cross(c.p - a.p);
                let face = if face.dot(a.n) < 0.0 { -face } else { face };
                let flat = s.steps(a.p, lighting::safe_normalize(face));
                let mut e: f64 = (flat - sample.colour).abs().max_element();
                for (fu, fv) in [(0.0, 0.0), (1.0, 0.0), (0.0, 1.0), (1.0, 1.0), (0.5, 0.5), (0.5, 0.0), (0.0, 0.5), (1.0, 0.5), (0.5, 1.0)] {
                    e = e.max((flat - colour(&point(u0 + fu * du, v0 + fv * dv))).abs().max_element());
                }
                e + shift()
            }
        };
        error + F32_FLOOR
    }

    /// Phong interpolation's error at the pixel whose ray meets the surface at `sample`, where
    /// it meets the triangle at the point `chord` gives (with its interpolated normal) for a
    /// triangle about (u, v): the midpoint of an edge, the centroid. The triangle lies the
    /// depth `s` behind the surface there, so the ray meets it `s / cos a` further on, which is
    /// the chord's point of a triangle `s tan a` along the surface (to first order): the
    /// colour drawn there, against the sample's.
    fn seen_through(&self, sample: &Sample, chord: impl Fn(f64, f64) -> (DVec3, DVec3)) -> f64 {
        let s = &self.surface;
        let at = &sample.at;
        let (mut u, mut v) = (sample.u, sample.v);
        let ray = -s.to_eye(at.p);
        let cos = ray.dot(at.n);
        if cos.abs() > 1e-9 {
            // The chord's point lies `off` from the sample: along the normal (the depth) and,
            // to second order, along the surface too.
            let off = chord(u, v).0 - at.p;
            let along = off - at.n * off.dot(at.n);
            if let Some((a, b)) = in_parameters(sample.tangents, (ray - at.n * cos) * (off.dot(at.n) / cos) - along) {
                (u, v) = (u + a, v + b);
            }
        }
        let (p, n) = chord(u, v);
        (s.steps(p, n) - sample.colour).abs().max_element()
    }

    /// The cell's edges in (u, v): along u, along v, and its diagonal (the grid meshes split
    /// each cell from (u + du, v) to (u, v + dv); a cube's face from corner to corner).
    pub(super) fn edges(&self, du: f64, dv: f64) -> [(f64, f64); 3] {
        let diagonal = if matches!(self.surface.piece, Piece::CubeFace(..)) { (du, dv) } else { (-du, dv) };
        [(du, 0.0), (0.0, dv), diagonal]
    }

    /// The predicted distance of the outline from the true one, pixels, at `segments`.
    pub(super) fn outline(&self, segments: u32) -> f64 {
        if matches!(self.surface.piece, Piece::Plane | Piece::CubeFace(..)) {
            return 0.0; // their outlines are straight: the polygon is exact
        }
        let (du, dv) = self.cell(segments);
        self.samples.iter().filter(|s| !s.interior || s.tan_view > 2.0).map(|s| self.sagitta(s.u, s.v, du, dv) * s.scale).fold(0.0, f64::max)
    }

    /// The largest sagitta of the cell's edges from (u, v) (along u, along v, and its
    /// diagonal), world units: an arc of chord L turning by the angle t between its end
    /// normals lies (L / 2) tan(t / 4) from the chord.
    fn sagitta(&self, u: f64, v: f64, du: f64, dv: f64) -> f64 {
        let at = self.surface.point(u, v);
        self.edges(du, dv)
            .into_iter()
            .map(|(eu, ev)| {
                let end = self.surface.point(u + eu, v + ev);
                let turn = at.n.angle_between(end.n);
                (end.p - at.p).length() / 2.0 * (turn / 4.0).tan()
            })
            .fold(0.0, f64::max)
    }
}

/// The (u, v) step nearest the world step `t` on the tangent plane spanned by `tangents` (per
/// unit of u and of v): the normal equations. None where the tangents are degenerate or `t` is
/// zero.
fn in_parameters((tu, tv): (DVec3, DVec3), t: DVec3) -> Option<(f64, f64)> {
    let (uu, uv, vv, ut, vt) = (tu.dot(tu), tu.dot(tv), tv.dot(tv), tu.dot(t), tv.dot(t));
    let det = uu * vv - uv * uv;
    if det <= 0.0 || t.length_squared() == 0.0 {
        return None;
    }
    Some(((vv * ut - uv * vt) / det, (uu * vt - uv * ut) / det))
}

/// The corners, about a point, of the cell's triangle whose centroid it is.
pub(super) fn centroid_corners(du: f64, dv: f64) -> [(f64, f64); 3] {
    [(-du / 3.0, -dv / 3.0), (2.0 * du / 3.0, -dv / 3.0), (-du / 3.0, 2.0 * dv / 3.0)]
}

impl Sample {
    /// About how many pixels a share `area` of the grid's (u, v) about the sample covers.
    fn pixels_of(&self, s: &Surface, area: f64) -> f64 {
        let cos = self.at.n.dot(s.to_eye(self.at.p)).abs();
        self.tangents.0.cross(self.tangents.1).length() * area * self.scale * self.scale * cos
    }
}
