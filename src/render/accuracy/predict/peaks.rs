//! The samples about each sharp peak of a light (a highlight's centre, an exponent spot's
//! axis), which a grid as fine as the pixels could step over: a fine patch in the surface's
//! parameters and, where it spans few pixels, the pixels' centres.

use glam::{DVec2, DVec3};

use super::{Sample, Sampled, EPS};
use crate::lighting::{self, SpotMode};
use super::super::surface::{Piece, Point};
use crate::scene::Model;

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
        let value = |(u, v): (f64, f64)| self.closeness_at(closeness, u, v);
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
