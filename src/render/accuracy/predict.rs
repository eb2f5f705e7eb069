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

use glam::{DVec2, DVec3};

use super::surface::{Piece, Point, Surface};
use crate::lighting::{self, SpotMode};
use crate::scene::{Interpolation, Model};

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
}

/// A surface and its samples.
pub(super) struct Sampled {
    pub surface: Surface,
    pub samples: Vec<Sample>,
    /// The pixels the object covers, about.
    pub pixels: f64,
    /// The hard edges across which no bound holds (said, and placed per fragment).
    pub hard: Vec<String>,
    /// The spotlights with a hard edge: (position, axis, cutoff angle).
    edges: Vec<(DVec3, DVec3, f64)>,
    /// Their indices among the scene's lights.
    pub hard_lights: Vec<usize>,
}

/// What f32 arithmetic alone leaves, steps: the float frame against the exact image where
/// tessellation no longer matters measured at most 0.075 (docs/accuracy.md).
const F32_FLOOR: f64 = 0.08;
/// The parameter step of the finite differences for gradients and curvature.
const EPS: f64 = 1e-5;
/// Phong interpolation's estimate is the error at the samples, no bound: what lies between
/// them, and the first-order hit, are allowed for by this factor (without it the measured
/// error reached 0.98 of the estimate over the study's scenes and the smooth stiff cases).
const BETWEEN_SAMPLES: f64 = 1.1;
/// The most peaks of one light's highlight (or spot) sampled on one piece.
const MOST_PEAKS: usize = 4;
/// The widest patch about a peak whose pixels' centres are sampled, pixels (radius).
const PIXEL_PATCH: f64 = 16.0;
/// The most samples of the base grid of one piece.
const MOST_SAMPLES: f64 = 40_000.0;

impl Sampled {
    pub(super) fn new(surface: Surface) -> Sampled {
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
        let thin = (nu * nv / MOST_SAMPLES).sqrt().max(1.0);
        (nu, nv) = ((nu / thin).max(16.0), (nv / thin).max(16.0));
        let (nu, nv) = (nu.ceil() as usize, nv.ceil() as usize);
        let (hard, edges, hard_lights) = hard_edges(&surface);
        let mut sampled = Sampled { surface, samples: Vec::new(), pixels: 0.0, hard, edges, hard_lights };
        let area = 1.0 / (nu * nv) as f64;
        for i in 0..nu {
            for j in 0..nv {
                let (u, v) = ((i as f64 + 0.5) / nu as f64, (j as f64 + 0.5) / nv as f64);
                if let Some(sample) = sampled.sample(u, v) {
                    sampled.pixels += sample_pixels(&sampled.surface, u, v, area);
                    sampled.samples.push(sample);
                }
            }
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
        let interior = towards == 0.0 || cos >= 0.9 * (4.0 * towards / scale).sqrt();
        let tan_view = (1.0 - cos * cos).max(0.0).sqrt() / cos;
        Some(Sample { u, v, colour, gradient, tan_view, scale, interior, at, tangents, off_pixel: false })
    }

    /// The surface's normal curvature at (u, v) along the world direction `t` (on the tangent
    /// plane), from the grid's tangents, and the colour's rate of change that way (steps per
    /// world unit; `colour` is the colour at (u, v)).
    fn along(&self, u: f64, v: f64, at: &Point, colour: DVec3, t: DVec3, tangents: (DVec3, DVec3)) -> (f64, f64) {
        let Some((a, b)) = in_parameters(tangents, t) else { return (0.0, 0.0) };
        let scale = EPS / (a.abs().max(b.abs()).max(1e-300));
        let moved = self.surface.point(u + a * scale, v + b * scale);
        let step = (moved.p - at.p).length();
        if step == 0.0 {
            return (0.0, 0.0);
        }
        let change = (self.surface.steps(moved.p, moved.n) - colour).abs().max_element();
        ((moved.n - at.n).length() / step, change / step)
    }

    /// A patch of samples about each sharp peak of a light: the highlight's centre (its
    /// reflection or half vector on the normal), the axis of an exponent spot. A grid as fine
    /// as the pixels could step over one narrower than a pixel.
    ///
    /// Where the patch spans few pixels, the centres of those pixels are sampled too, and
    /// Phong interpolation's error there is taken at them alone: the budget holds the pixels'
    /// centres, and a flank narrower than a pixel that none of them sees moves none of them.
    /// What is evaluated at the vertices (Gouraud, flat, mixed rate) keeps every sample: a
    /// vertex can lie on the peak.
    fn add_peaks(&mut self) {
        let base: Vec<(f64, f64)> = self.samples.iter().map(|s| (s.u, s.v)).collect();
        let (mut at_pixels, mut regions) = (Vec::new(), Vec::new());
        for light in self.surface.lights().to_vec() {
            for (closeness, exponent) in self.peaks(&light) {
                for (u, v) in self.tops(&base, closeness.as_ref()) {
                    let (su, sv) = self.widths(u, v, closeness.as_ref(), exponent);
                    let patch = self.patch(u, v, su, sv);
                    self.samples.extend(patch);
                    if let Some((samples, region)) = self.at_pixels(u, v, su, sv) {
                        at_pixels.extend(samples);
                        regions.push(region);
                    }
                }
            }
        }
        let s = &self.surface;
        let inside = |p: DVec3| s.project(p).is_some_and(|(x, y, _)| regions.iter().any(|&(c, r): &(DVec2, f64)| (DVec2::new(x, y) - c).length() <= r));
        for sample in &mut self.samples {
            sample.off_pixel = inside(sample.at.p);
        }
        self.samples.extend(at_pixels);
    }

    /// The sharp peaks of `light` on this surface: how close a point is to each (largest at
    /// the peak), and the exponent that makes it sharp.
    fn peaks(&self, light: &lighting::Light) -> Vec<(Box<dyn Fn(&Point, DVec3) -> f64>, f64)> {
        let (model, material) = (self.surface.model(), self.surface.material());
        let mut peaks: Vec<(Box<dyn Fn(&Point, DVec3) -> f64>, f64)> = Vec::new();
        let l_of = {
            let light = *light;
            move |p: DVec3| if light.kind == lighting::LightType::Directional { -light.dir } else { lighting::safe_normalize(light.pos - p) }
        };
        let exponent = if model == Model::BlinnPhong { material.blinnShininess } else { material.shininess };
        if (light.Ls * material.Ks).max_element() > 0.0 && exponent > 8.0 && matches!(model, Model::Phong | Model::BlinnPhong) {
            let blinn = model == Model::BlinnPhong;
            let highlight = move |at: &Point, v: DVec3| {
                let l = l_of(at.p);
                if blinn { closeness(l + v, at.n) } else { closeness(lighting::reflect(-l, at.n), v) }
            };
            peaks.push((Box::new(highlight), exponent));
        }
        if light.kind == lighting::LightType::Spot && light.spotMode == SpotMode::Exponent && light.exponent > 8.0 {
            let axis = -light.dir;
            peaks.push((Box::new(move |at: &Point, _| closeness(l_of(at.p), axis)), light.exponent));
        }
        peaks
    }

    /// The peaks of `closeness` (a torus can have several of one light): a pattern search from
    /// each of the `base` grid's best samples that lie apart, the distinct ones, at most
    /// [`MOST_PEAKS`].
    fn tops(&self, base: &[(f64, f64)], closeness: &dyn Fn(&Point, DVec3) -> f64) -> Vec<(f64, f64)> {
        let value = |(u, v): (f64, f64)| {
            let at = self.surface.point(u, v);
            if at.seen { closeness(&at, self.surface.to_eye(at.p)) } else { -2.0 }
        };
        let mut best: Vec<((f64, f64), f64)> = base.iter().map(|&t| (t, value(t))).filter(|&(_, c)| c > -0.01).collect();
        best.sort_by(|a, b| b.1.total_cmp(&a.1));
        let apart = |a: (f64, f64), b: (f64, f64)| (a.0 - b.0).abs().max((a.1 - b.1).abs()) > 0.05;
        let (mut starts, mut tops): (Vec<(f64, f64)>, Vec<(f64, f64)>) = (Vec::new(), Vec::new());
        for (t, _) in best {
            if tops.len() == MOST_PEAKS || starts.len() == 4 * MOST_PEAKS {
                break;
            }
            if !starts.iter().all(|&s| apart(s, t)) {
                continue;
            }
            starts.push(t);
            let (mut u, mut v) = t;
            let mut step = 0.02;
            while step > 1e-16 {
                let next = [(u + step, v), (u - step, v), (u, v + step), (u, v - step)]
                    .into_iter()
                    .filter(|(a, b)| (0.0..=1.0).contains(a) && (0.0..=1.0).contains(b))
                    .max_by(|a, b| value(*a).total_cmp(&value(*b)));
                match next {
                    Some(n) if value(n) > value((u, v)) => (u, v) = n,
                    _ => step *= 0.5,
                }
            }
            if tops.iter().all(|&(a, b): &(f64, f64)| (a - u).abs().max((b - v).abs()) > 1e-4) {
                tops.push((u, v));
            }
        }
        tops
    }

    /// 4 widths each way of the peak of `closeness` at (u, v): cos^e falls to 1/e where
    /// e (1 - cos) = 1.
    fn widths(&self, u: f64, v: f64, closeness: &dyn Fn(&Point, DVec3) -> f64, exponent: f64) -> (f64, f64) {
        let value = |u: f64, v: f64| {
            let at = self.surface.point(u, v);
            if at.seen { closeness(&at, self.surface.to_eye(at.p)) } else { -2.0 }
        };
        let width = |du: f64, dv: f64| {
            let curve = (2.0 * value(u, v) - value(u + du, v + dv) - value(u - du, v - dv)) / (du * du + dv * dv);
            if curve > 0.0 { (2.0 / (exponent * curve)).sqrt() } else { 0.05 }
        };
        (4.0 * width(1e-4, 0.0).min(0.05), 4.0 * width(0.0, 1e-4).min(0.05))
    }

    /// 49 x 49 samples about the peak at (u, v), spanning (su, sv) each way.
    fn patch(&self, u: f64, v: f64, su: f64, sv: f64) -> Vec<Sample> {
        const PATCH: i32 = 24;
        let offsets = (-PATCH..=PATCH).flat_map(|i| (-PATCH..=PATCH).map(move |j| (i as f64 / PATCH as f64, j as f64 / PATCH as f64)));
        offsets
            .map(|(i, j)| (u + su * i, v + sv * j))
            .filter(|(su, sv)| (0.0..=1.0).contains(su) && (0.0..=1.0).contains(sv))
            .filter_map(|(su, sv)| self.sample(su, sv))
            .collect()
    }

    /// The samples at the centres of the pixels about the peak at (u, v) that spans (su, sv)
    /// each way, with that region (centre and radius, pixels); None where it spans more than
    /// [`PIXEL_PATCH`] pixels (its patch is then coarser than the pixels, and the base grid is
    /// about as fine as they are), and where the point a pixel's centre sees there is not
    /// found on the surface facing the eye (at an outline, say).
    fn at_pixels(&self, u: f64, v: f64, su: f64, sv: f64) -> Option<(Vec<Sample>, (DVec2, f64))> {
        let s = &self.surface;
        let pixel = |u: f64, v: f64| s.project(s.point(u, v).p).map(|(x, y, _)| DVec2::new(x, y));
        let jacobian = |u: f64, v: f64| -> Option<(DVec2, DVec2, DVec2)> {
            let c = pixel(u, v)?;
            Some((c, (pixel(u + EPS, v)? - c) / EPS, (pixel(u, v + EPS)? - c) / EPS))
        };
        let (centre, ju, jv) = jacobian(u, v)?;
        let radius = (ju * su).length().max((jv * sv).length()) + 1.5;
        if radius > PIXEL_PATCH {
            return None;
        }
        let mut samples = Vec::new();
        let (x0, y0) = ((centre.x - radius).floor() as i64, (centre.y - radius).floor() as i64);
        let reach = (2.0 * radius).ceil() as i64 + 1;
        for (i, j) in (0..=reach).flat_map(|i| (0..=reach).map(move |j| (i, j))) {
            let target = DVec2::new((x0 + i) as f64 + 0.5, (y0 + j) as f64 + 0.5);
            if (target - centre).length() > radius {
                continue;
            }
            // Newton's method from the peak: the (u, v) the pixel's centre sees.
            let (mut pu, mut pv) = (u, v);
            for _ in 0..12 {
                let Some((at, a, b)) = jacobian(pu, pv) else { break };
                let r = target - at;
                let det = a.x * b.y - a.y * b.x;
                if r.length() < 1e-4 || det == 0.0 {
                    break;
                }
                (pu, pv) = (pu + (r.x * b.y - r.y * b.x) / det, pv + (a.x * r.y - a.y * r.x) / det);
            }
            // The sphere's u and the torus's u and v go round.
            let (wrap_u, wrap_v) = match s.piece {
                Piece::Sphere => (true, false),
                Piece::Torus => (true, true),
                Piece::Plane | Piece::CubeFace(..) => (false, false),
            };
            let (pu, pv) = (if wrap_u { pu.rem_euclid(1.0) } else { pu }, if wrap_v { pv.rem_euclid(1.0) } else { pv });
            let found = pixel(pu, pv).is_some_and(|p| (p - target).length() < 1e-3) && (0.0..=1.0).contains(&pu) && (0.0..=1.0).contains(&pv);
            // A pixel whose point was not found (or is not seen) leaves the region to the
            // samples in (u, v).
            samples.push(self.sample(pu, pv).filter(|_| found)?);
        }
        Some((samples, (centre, radius)))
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

    /// The largest predicted error of an interior pixel, steps, at `interpolation` and
    /// `segments`; it stops counting past `enough`.
    pub(super) fn interior(&self, interpolation: Interpolation, segments: u32, enough: f64) -> f64 {
        let (du, dv) = self.cell(segments);
        let mut worst: f64 = 0.0;
        for sample in self.samples.iter().filter(|s| s.interior) {
            worst = worst.max(self.at(sample, interpolation, du, dv));
            if worst > enough {
                break;
            }
        }
        worst
    }

    /// Which side of each hard cone edge `p` lies on, one bit per edge.
    fn sides(&self, p: DVec3) -> u64 {
        self.edges.iter().enumerate().fold(0, |bits, (i, &(pos, axis, cutoff))| {
            let l = lighting::safe_normalize(pos - p);
            let inside = l.cross(axis).length().atan2(l.dot(axis)) <= cutoff;
            bits | ((inside as u64) << i)
        })
    }

    /// The predicted error at one sample; 0 where the cell crosses a hard edge (no
    /// tessellation removes it, and Phong interpolation places it per fragment).
    pub(super) fn at(&self, sample: &Sample, interpolation: Interpolation, du: f64, dv: f64) -> f64 {
        let s = &self.surface;
        let (u, v) = (sample.u, sample.v);
        if sample.off_pixel && interpolation == Interpolation::Phong {
            return 0.0;
        }
        if !self.edges.is_empty() {
            let side = self.sides(s.point(u, v).p);
            let corners = [(-du, -dv), (du, -dv), (-du, dv), (du, dv)];
            if corners.iter().any(|(a, b)| self.sides(s.point(u + a, v + b).p) != side) {
                return 0.0;
            }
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

/// How near `a` and `b` point the same way: -sin^2 of the angle between them, from the cross
/// product, which keeps its precision at the peak (a cosine there is 1 to within 1e-16, and so
/// cannot find a peak as narrow as a shininess of 1e30 makes); below -1 facing away.
fn closeness(a: DVec3, b: DVec3) -> f64 {
    let (aa, bb) = (a.length_squared(), b.length_squared());
    if aa == 0.0 || bb == 0.0 {
        return -2.0;
    }
    let sin2 = a.cross(b).length_squared() / (aa * bb);
    if a.dot(b) >= 0.0 { -sin2 } else { -2.0 + sin2 }
}

/// About how many pixels the sample's share of the grid covers.
fn sample_pixels(s: &Surface, u: f64, v: f64, area: f64) -> f64 {
    let at = s.point(u, v);
    let (pu, pv) = (s.point(u + EPS, v).p - at.p, s.point(u, v + EPS).p - at.p);
    let Some((_, _, scale)) = s.project(at.p) else { return 0.0 };
    let cos = at.n.dot(s.to_eye(at.p)).abs();
    pu.cross(pv).length() / (EPS * EPS) * area * scale * scale * cos
}

/// The discontinuities in a surface's lighting that no tessellation removes: said, the
/// spotlights' cones (position, axis, cutoff), and which lights they are.
fn hard_edges(s: &Surface) -> (Vec<String>, Vec<(DVec3, DVec3, f64)>, Vec<usize>) {
    let (mut hard, mut edges, mut lights) = (Vec::new(), Vec::new(), Vec::new());
    for (i, light) in s.lights().iter().enumerate() {
        if light.kind != lighting::LightType::Spot {
            continue;
        }
        let edge = match light.spotMode {
            // cos^e at the cutoff: what the light drops by there.
            SpotMode::Exponent => light.cutoff < std::f64::consts::PI && light.cosCutoff.max(0.0).powf(light.exponent) * 255.0 > 0.01,
            SpotMode::InnerOuter => light.outerAngle <= light.innerAngle && light.outerAngle < std::f64::consts::PI,
        };
        if edge {
            hard.push(format!("light {}'s cone has a hard edge", i + 1));
            let cutoff = if light.spotMode == SpotMode::Exponent { light.cutoff } else { light.outerAngle };
            edges.push((light.pos, -light.dir, cutoff));
            lights.push(i);
        }
    }
    if s.model() == Model::Toon {
        hard.push("toon's bands are hard edges".into());
    }
    (hard, edges, lights)
}


