//! The samples about each sharp peak of a light (a highlight's centre, an exponent spot's
//! axis), which a grid as fine as the pixels could step over: a fine patch in the surface's
//! parameters and, where it spans few pixels, the pixels' centres.

use glam::{DVec2, DVec3};

use super::{Sample, Sampled, EPS};
use super::super::par;
use crate::lighting::{self, SpotMode};
use super::super::surface::{Piece, Point};
use crate::scene::Model;

/// A peak is looked for from the base grid's local maxima of closeness above this: within 45
/// degrees of it (-sin^2).
const PEAK_ABOVE: f64 = -0.5;
/// The most steps of the pattern search for a peak: halving from 0.02 to 1e-16 takes 48, and
/// each distance is walked a few times at most.
const MOST_MOVES: usize = 400;
/// The most peaks of one light's highlight (or spot) sampled on one piece.
const MOST_PEAKS: usize = 4;
/// The widest patch about a peak whose pixels' centres are sampled, pixels (radius).
const PIXEL_PATCH: f64 = 16.0;

impl Sampled {
    /// A patch of samples about each sharp peak of a light: the highlight's centre (its
    /// reflection or half vector on the normal), the axis of an exponent spot. A grid as fine
    /// as the pixels could step over one narrower than a pixel.
    ///
    /// Where the patch spans few pixels, the centres of those pixels are sampled too, and
    /// Phong interpolation's error there is taken at them alone: the budget holds the pixels'
    /// centres, and a flank narrower than a pixel that none of them sees moves none of them.
    /// What is evaluated at the vertices (Gouraud, flat, mixed rate) keeps every sample: a
    /// vertex can lie on the peak.
    pub(super) fn add_peaks(&mut self) {
        let base: Vec<((f64, f64), Point)> = self.samples.iter().map(|s| ((s.u, s.v), s.at)).collect();
        let (mut at_pixels, mut regions) = (Vec::new(), Vec::new());
        for light in self.surface.lights().to_vec() {
            for (closeness, exponent) in self.peaks(&light) {
                for (u, v) in self.tops(&base, closeness.as_ref(), PEAK_ABOVE) {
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
        for (u, v, su, sv) in self.feet(&base) {
            let patch = self.grid_about(u, v, su, sv);
            self.samples.extend(patch);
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
    /// each of the `base` grid's local maxima above `above`, the highest first, the distinct
    /// tops it finds, at most [`MOST_PEAKS`].
    pub(super) fn tops(&self, base: &[((f64, f64), Point)], closeness: &dyn Fn(&Point, DVec3) -> f64, above: f64) -> Vec<(f64, f64)> {
        let value = |(u, v): (f64, f64)| self.closeness_at(closeness, u, v);
        // The base grid's local maxima (a peak narrower than the grid's spacing still has
        // one beside it: closeness measures an angle, which turns at the surface's scale),
        // the highest first; a cell the grid has no sample in is below every sample.
        let (nu, nv) = ((1.0 / self.spacing.0).round() as i64, (1.0 / self.spacing.1).round() as i64);
        let cell = |(u, v): (f64, f64)| ((u * nu as f64 - 0.5).round() as i64, (v * nv as f64 - 0.5).round() as i64);
        let values: Vec<f64> = base.iter().map(|(_, at)| closeness(at, self.surface.to_eye(at.p))).collect();
        let mut grid = vec![f64::NEG_INFINITY; (nu * nv).max(0) as usize];
        let index = |(i, j): (i64, i64)| ((0..nu).contains(&i) && (0..nv).contains(&j)).then(|| (i * nv + j) as usize);
        for ((t, _), &c) in base.iter().zip(&values) {
            if let Some(k) = index(cell(*t)) {
                grid[k] = c;
            }
        }
        let mut best: Vec<((f64, f64), f64)> = base
            .iter()
            .zip(&values)
            .filter(|&((t, _), &c)| {
                let (i, j) = cell(*t);
                c > above && [(1, 0), (-1, 0), (0, 1), (0, -1)].iter().all(|(di, dj)| index((i + di, j + dj)).is_none_or(|k| grid[k] <= c))
            })
            .map(|(&(t, _), &c)| (t, c))
            .collect();
        best.sort_by(|a, b| b.1.total_cmp(&a.1));
        let mut tops: Vec<(f64, f64)> = Vec::new();
        for (t, _) in best.into_iter().take(4 * MOST_PEAKS) {
            if tops.len() == MOST_PEAKS {
                break;
            }
            let (mut u, mut v) = t;
            let mut step = 0.02;
            // Bounded: where the closeness is flat to its last bits, it could rise by rounding
            // step after step.
            let mut moves = 0;
            while step > 1e-16 && moves < MOST_MOVES {
                moves += 1;
                let here = value((u, v));
                let next = [(u + step, v), (u - step, v), (u, v + step), (u, v - step)]
                    .into_iter()
                    .filter(|(a, b)| (0.0..=1.0).contains(a) && (0.0..=1.0).contains(b))
                    .map(|n| (n, value(n)))
                    .max_by(|a, b| a.1.total_cmp(&b.1));
                match next {
                    Some((n, c)) if c > here => (u, v) = n,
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
        let value = |u: f64, v: f64| self.closeness_at(closeness, u, v);
        let width = |du: f64, dv: f64| {
            let curve = (2.0 * value(u, v) - value(u + du, v + dv) - value(u - du, v - dv)) / (du * du + dv * dv);
            if curve > 0.0 { (2.0 / (exponent * curve)).sqrt() } else { 0.05 }
        };
        (4.0 * width(1e-4, 0.0).min(0.05), 4.0 * width(0.0, 1e-4).min(0.05))
    }

    /// `closeness` at (u, v), where the eye sees the surface; else -2 (below anything seen).
    fn closeness_at(&self, closeness: &dyn Fn(&Point, DVec3) -> f64, u: f64, v: f64) -> f64 {
        let at = self.surface.point(u, v);
        if at.seen { closeness(&at, self.surface.to_eye(at.p)) } else { -2.0 }
    }

    /// Samples about the peak at (u, v) of 4 widths (su, sv) each way, over the 2.5 widths each
    /// way where the peak's flanks have their slope (past them it falls below 1 / 500 of its
    /// height, and below 1 / 80 of its steepest slope: the base grid's).
    fn patch(&self, u: f64, v: f64, su: f64, sv: f64) -> Vec<Sample> {
        const SPAN: f64 = 2.5 / 4.0;
        self.grid_about(u, v, su * SPAN, sv * SPAN)
    }

    /// Samples about (u, v) reaching (ru, rv) each way: 31 along each way where that is finer
    /// than the base grid; where it is not, the base grid already samples it as finely, and 5
    /// at the base grid's spacing centre it on (u, v).
    pub(super) fn grid_about(&self, u: f64, v: f64, ru: f64, rv: f64) -> Vec<Sample> {
        const PATCH: i32 = 15;
        const CENTRED: i32 = 2;
        let way = |reach: f64, base: f64| if reach / (PATCH as f64) < base { (PATCH, reach / PATCH as f64) } else { (CENTRED, base) };
        let ((cu, step_u), (cv, step_v)) = (way(ru, self.spacing.0), way(rv, self.spacing.1));
        let at: Vec<(f64, f64)> = (-cu..=cu)
            .flat_map(|i| (-cv..=cv).map(move |j| (u + step_u * i as f64, v + step_v * j as f64)))
            .filter(|(su, sv)| (0.0..=1.0).contains(su) && (0.0..=1.0).contains(sv))
            .collect();
        par::map(&at, |&(u, v)| self.sample(u, v)).into_iter().flatten().collect()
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
        // The sphere's u and the torus's u and v go round.
        let (wrap_u, wrap_v) = match s.piece {
            Piece::Sphere => (true, false),
            Piece::Torus => (true, true),
            Piece::Plane | Piece::CubeFace(..) => (false, false),
        };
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
            let (pu, pv) = (if wrap_u { pu.rem_euclid(1.0) } else { pu }, if wrap_v { pv.rem_euclid(1.0) } else { pv });
            let found = pixel(pu, pv).is_some_and(|p| (p - target).length() < 1e-3) && (0.0..=1.0).contains(&pu) && (0.0..=1.0).contains(&pv);
            // A pixel whose point was not found (or is not seen) leaves the region to the
            // samples in (u, v).
            samples.push(self.sample(pu, pv).filter(|_| found)?);
        }
        Some((samples, (centre, radius)))
    }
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
