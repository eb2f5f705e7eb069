//! Mixed rate: which of an object's lights a Phong-interpolated pipeline evaluates in part or
//! whole at the vertices, interpolating the result (glsl/lighting.glsl, `KIND_VERTEX_DIFFUSE`
//! and `KIND_VERTEX_LIGHT`), within the error budget.
//!
//! Light i adds `A (D + S)`, A = att spot, D = Id, S = Is. At a rate other than per fragment a
//! part is interpolated linearly between the vertices, and its error is the Gouraud bound of
//! that part alone: the second difference along each cell edge and at the triangle's centroid
//! (predict.rs). `VertexDiffuse` interpolates A and A D (the specular S stays per fragment, times
//! the interpolated A): `|lin(A D) - A D| + |lin(A) - A| S`. `Vertex` interpolates `A (D + S)`.
//! Each light's error is added, at each sample, to the Phong interpolation's own; the sum is
//! what the budget holds.

use glam::DVec3;

use super::par;
use super::predict::{centroid_corners, Sample, Sampled};
use super::surface::Point;
use crate::scene::Interpolation;

/// The farthest, in pixels, the base grid's next samples may lie from a sample about which a
/// light's specular term, or the light, is left out, where they lie outside the image.
const SPARSE_PIXELS: f64 = 8.0;

/// Where one light's part of the equation is evaluated.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[non_exhaustive]
pub enum Rate {
    /// All of it per fragment.
    Fragment,
    /// Its attenuation, spot falloff and diffuse term at the vertices, interpolated; its
    /// specular per fragment.
    VertexDiffuse,
    /// All of it at the vertices, interpolated.
    Vertex,
    /// All but its specular term, per fragment: left out of a region of the object where the
    /// highlight adds within the budget (mixed rate by region).
    NoSpecular,
    /// None of it: left out of a region of the object where all it adds is within the budget
    /// (mixed rate by region).
    LeftOut,
}

impl Rate {
    /// How `vkshade plan` names it.
    pub fn name(self) -> &'static str {
        match self {
            Rate::Fragment => "per fragment",
            Rate::VertexDiffuse => "diffuse per vertex",
            Rate::Vertex => "per vertex",
            Rate::NoSpecular => "without its specular",
            Rate::LeftOut => "left out",
        }
    }
}

/// Per interior sample at one tessellation, steps as stored: the Phong interpolation's
/// predicted error, and for each light what each rate adds to it.
pub(super) struct Errors {
    pub(super) phong: Vec<f64>,
    /// `[light][sample]`.
    pub(super) diffuse: Vec<Vec<f64>>,
    pub(super) whole: Vec<Vec<f64>>,
    /// What leaving the light's specular term out takes away.
    pub(super) specular: Vec<Vec<f64>>,
    /// What leaving the light out takes away: all it adds there.
    pub(super) off: Vec<Vec<f64>>,
}

/// What mixed rate reads of the samples that no tessellation changes, made once for every
/// segment count tried.
pub(super) struct Fixed {
    /// Per interior sample (in order), its linear colour and each light's parts there.
    linear: Vec<DVec3>,
    centre: Vec<Vec<(f64, DVec3, DVec3)>>,
    /// Per interior sample, whether the pixels about it are sampled ([`Sampled::dense`]).
    pub(super) dense: Vec<bool>,
    /// `[light][interior sample]`: what leaving the light's specular term, or the light, out
    /// takes away there, steps (infinite where the pixels about it are not sampled).
    specular: Vec<Vec<f64>>,
    off: Vec<Vec<f64>>,
    /// Per sample (every one, in order): the most each light can add about it, steps.
    pub(super) adds: Vec<Vec<f64>>,
}

impl Sampled {
    /// What mixed rate reads of the samples that no tessellation changes, for `lights` lights.
    pub(super) fn fixed(&self, lights: usize) -> Fixed {
        let s = &self.surface;
        let each = par::map(&self.samples, |sample| {
            let at = s.point(sample.u, sample.v);
            let near = self.near(sample);
            let linear = s.linear(at.p, at.n);
            let reach: Vec<(DVec3, DVec3)> = (0..lights).map(|i| s.light_reach(i, &at, &near)).collect();
            let adds: Vec<f64> = reach.iter().map(|r| stored(s.encoding(), linear, r.1)).collect();
            let interior = sample.interior.then(|| {
                let mut centre: Vec<(f64, DVec3, DVec3)> = (0..lights).map(|i| s.light_parts(i, at.p, at.n)).collect();
                // The eyes between the views predicted: the specular term as large as it reaches.
                if s.between() > 0.0 {
                    for (part, r) in centre.iter_mut().zip(&reach) {
                        if part.0 > 0.0 {
                            part.2 = part.2.max(r.0 / part.0);
                        }
                    }
                }
                // Where the base grid's next sample lies far off in the image, the pixels
                // between are not sampled (a plane seen from just above it): what leaving a
                // part out takes away there is not known.
                let dense = self.dense(&at, &near);
                let specular: Vec<f64> = reach.iter().map(|r| if dense { stored(s.encoding(), linear, r.0) } else { f64::INFINITY }).collect();
                let off: Vec<f64> = adds.iter().map(|&a| if dense { a } else { f64::INFINITY }).collect();
                (centre, dense, specular, off)
            });
            (linear, adds, interior)
        });
        let mut fixed = Fixed { linear: Vec::new(), centre: Vec::new(), dense: Vec::new(), specular: vec![Vec::new(); lights], off: vec![Vec::new(); lights], adds: Vec::new() };
        for (linear, adds, interior) in each {
            if let Some((centre, dense, specular, off)) = interior {
                fixed.linear.push(linear);
                fixed.centre.push(centre);
                fixed.dense.push(dense);
                for i in 0..lights {
                    fixed.specular[i].push(specular[i]);
                    fixed.off[i].push(off[i]);
                }
            }
            fixed.adds.push(adds);
        }
        fixed
    }

    /// The errors of mixed rate at `segments`, from what `fixed` holds of the samples.
    pub(super) fn mixed_errors(&self, segments: u32, fixed: &Fixed) -> Errors {
        let lights = fixed.specular.len();
        let cell = self.cell(segments);
        let interior: Vec<(usize, &Sample)> = self.interior_samples().enumerate().collect();
        let all: Vec<usize> = (0..lights).collect();
        let each = par::map(&interior, |&(k, sample)| self.at_vertices(sample, cell, &all, &fixed.centre[k], fixed.linear[k]));
        let phong = self.errors_at(Interpolation::Phong, segments).to_vec();
        let mut errors = Errors { phong, diffuse: vec![Vec::with_capacity(each.len()); lights], whole: vec![Vec::with_capacity(each.len()); lights], specular: fixed.specular.clone(), off: fixed.off.clone() };
        for (diffuse, whole) in each {
            for i in 0..lights {
                errors.diffuse[i].push(diffuse[i]);
                errors.whole[i].push(whole[i]);
            }
        }
        errors
    }

    /// What each of the `lights` adds to one interior sample's error at the vertices, steps as
    /// stored (its diffuse part, and the whole light), for cells of `(du, dv)`: `centre` holds
    /// each one's parts at the sample, `linear` its linear colour.
    fn at_vertices(&self, sample: &Sample, (du, dv): (f64, f64), lights: &[usize], centre: &[(f64, DVec3, DVec3)], linear: DVec3) -> (Vec<f64>, Vec<f64>) {
        let s = &self.surface;
        let parts = |u: f64, v: f64| {
            let at = s.point(u, v);
            lights.iter().map(|&i| s.light_parts(i, at.p, at.n)).collect::<Vec<_>>()
        };
        let (u, v) = (sample.u, sample.v);
        // The linear interpolations that meet at (u, v): the edges' midpoints and the
        // triangle's centroid.
        let mut spans: Vec<Vec<Vec<(f64, DVec3, DVec3)>>> =
            self.edges(du, dv).iter().map(|(eu, ev)| vec![parts(u - eu / 2.0, v - ev / 2.0), parts(u + eu / 2.0, v + ev / 2.0)]).collect();
        spans.push(centroid_corners(du, dv).iter().map(|(a, b)| parts(u + a, v + b)).collect());
        let (mut diffuse, mut whole) = (Vec::with_capacity(lights.len()), Vec::with_capacity(lights.len()));
        for (i, &(a, d, sp)) in centre.iter().enumerate() {
            let (mut e_diffuse, mut e_whole) = (DVec3::ZERO, DVec3::ZERO);
            for span in &spans {
                let k = span.len() as f64;
                let mean = |f: &dyn Fn(&(f64, DVec3, DVec3)) -> DVec3| span.iter().map(|p| f(&p[i])).fold(DVec3::ZERO, |x, y| x + y) / k;
                let lin_d = mean(&|p| p.1);
                let lin_a = mean(&|p| DVec3::splat(p.0)).x;
                let lin_w = mean(&|p| p.1 + p.0 * p.2);
                e_diffuse = e_diffuse.max((lin_d - d).abs() + (lin_a - a).abs() * sp);
                e_whole = e_whole.max((lin_w - (d + a * sp)).abs());
            }
            diffuse.push(stored(s.encoding(), linear, e_diffuse));
            whole.push(stored(s.encoding(), linear, e_whole));
        }
        (diffuse, whole)
    }
}

impl Sampled {
    /// The base grid's next samples about `sample`, along u and v either way.
    fn near(&self, sample: &Sample) -> Vec<Point> {
        let (du, dv) = self.spacing;
        [(du, 0.0), (-du, 0.0), (0.0, dv), (0.0, -dv)].iter().map(|(a, b)| self.surface.point(sample.u + a, sample.v + b)).collect()
    }

    /// Whether the pixels between the point `at` and the base grid's next samples about it
    /// (`near`) are sampled: each of those lies in the image (the pixels between lie between
    /// samples) or within [`SPARSE_PIXELS`] of it.
    fn dense(&self, at: &Point, near: &[Point]) -> bool {
        let s = &self.surface;
        let Some((x, y, _)) = s.project(at.p) else { return false };
        near.iter().all(|q| s.project(q.p).is_some_and(|(nx, ny, _)| s.in_image(nx, ny, 0.0) || (nx - x).hypot(ny - y) <= SPARSE_PIXELS))
    }
}

/// An error `e` about the linear colour `c`, in steps as the image stores it: the encoding is
/// monotonic, so the farthest of c - e and c + e.
fn stored(encoding: crate::pixel::ColorEncoding, c: DVec3, e: DVec3) -> f64 {
    let at = encoding.encode(c);
    let up = (encoding.encode(c + e) - at).abs();
    let down = (at - encoding.encode((c - e).max(DVec3::ZERO))).abs();
    up.max(down).max_element() * 255.0
}

/// The rates of `lights` lights, each `allowed(light, rate)`, that save the most
/// (`saving(light, rate)`, any unit) while the sum of the errors stays within `budget` at every
/// sample: moved one at a time, the largest saving that fits first. Returns the rates and the
/// predicted largest error.
pub(super) fn allocate(errors: &Errors, lights: usize, allowed: impl Fn(usize, Rate) -> bool, budget: f64, saving: impl Fn(usize, Rate) -> f64) -> (Vec<Rate>, f64) {
    let mut rates = vec![Rate::Fragment; lights];
    let mut total = errors.phong.clone();
    let worst = |total: &[f64]| total.iter().copied().fold(0.0, f64::max);
    loop {
        // The moves that save something, the largest saving first (in light and rate order
        // where they save alike): the first that fits is the one to make.
        let mut moves: Vec<(usize, Rate, f64)> = Vec::new();
        for i in 0..lights {
            for rate in [Rate::VertexDiffuse, Rate::Vertex, Rate::NoSpecular, Rate::LeftOut].into_iter().filter(|&r| allowed(i, r)) {
                let gain = saving(i, rate) - saving(i, rates[i]);
                if gain > 0.0 {
                    moves.push((i, rate, gain));
                }
            }
        }
        moves.sort_by(|a, b| b.2.total_cmp(&a.2));
        let fits = |&(i, rate, _): &(usize, Rate, f64)| (0..total.len()).all(|s| total[s] - added(errors, i, rates[i], s) + added(errors, i, rate, s) <= budget);
        let Some(&(i, rate, _)) = moves.iter().find(|m| fits(m)) else { break };
        for (s, t) in total.iter_mut().enumerate() {
            *t += added(errors, i, rate, s) - added(errors, i, rates[i], s);
        }
        rates[i] = rate;
    }
    (rates, worst(&total))
}

impl Errors {
    /// The largest error at these samples with `rates`.
    pub(super) fn worst(&self, rates: &[Rate]) -> f64 {
        (0..self.phong.len()).map(|s| self.phong[s] + rates.iter().enumerate().map(|(i, &r)| added(self, i, r, s)).sum::<f64>()).fold(0.0, f64::max)
    }

    /// These errors, made at `from` segments, as they would be at `to`: what is interpolated
    /// (Phong interpolation's own error above f32's, and each light's at the vertices) falls
    /// as the square of the cells' size; what leaving a part out takes away does not change.
    /// An estimate for the search of the segments, not a prediction: a choice is predicted at
    /// its own segments.
    pub(super) fn scaled(&self, from: u32, to: u32) -> Errors {
        let k = (from as f64 / to as f64).powi(2);
        let floor = super::predict::F32_FLOOR;
        let scale = |v: &Vec<Vec<f64>>| v.iter().map(|e| e.iter().map(|x| x * k).collect()).collect();
        Errors {
            phong: self.phong.iter().map(|&e| floor + (e - floor).max(0.0) * k).collect(),
            diffuse: scale(&self.diffuse),
            whole: scale(&self.whole),
            specular: self.specular.clone(),
            off: self.off.clone(),
        }
    }
}

/// What light `i` at `rate` adds to sample `s`'s error.
fn added(errors: &Errors, i: usize, rate: Rate, s: usize) -> f64 {
    match rate {
        Rate::Fragment => 0.0,
        Rate::VertexDiffuse => errors.diffuse[i][s],
        Rate::Vertex => errors.whole[i][s],
        Rate::NoSpecular => errors.specular[i][s],
        Rate::LeftOut => errors.off[i][s],
    }
}

impl Errors {
    /// One object's errors from its pieces' (a cube's faces).
    pub(super) fn join(all: Vec<Errors>) -> Errors {
        let mut all = all.into_iter();
        let mut joined = all.next().expect("an object with a prediction has a piece");
        for e in all {
            joined.phong.extend(e.phong);
            for (a, b) in joined.diffuse.iter_mut().zip(e.diffuse) {
                a.extend(b);
            }
            for (a, b) in joined.whole.iter_mut().zip(e.whole) {
                a.extend(b);
            }
            for (a, b) in joined.specular.iter_mut().zip(e.specular) {
                a.extend(b);
            }
            for (a, b) in joined.off.iter_mut().zip(e.off) {
                a.extend(b);
            }
        }
        joined
    }
}

/// The cheapest mixed rate for the whole of an object drawn with Phong interpolation at
/// `segments`, with the `errors` of its samples there: each light's rate, the predicted error
/// and `cost(segments, rates)`; None where no light leaves per fragment within the budget.
/// Only `eligible` lights move, and wholly to the vertices only where `vertex` says.
pub(super) fn whole(errors: &Errors, segments: u32, eligible: &[bool], vertex: bool, budget: f64, cost: &dyn Fn(u32, &[Rate]) -> f64) -> Option<(Vec<Rate>, f64, f64)> {
    let lights = eligible.len();
    let everything = cost(segments, &vec![Rate::Fragment; lights]);
    let saving = |i: usize, rate: Rate| {
        let mut one = vec![Rate::Fragment; lights];
        one[i] = rate;
        everything - cost(segments, &one)
    };
    let (rates, error) = allocate(errors, lights, |i, rate| eligible[i] && (rate == Rate::VertexDiffuse || vertex && rate == Rate::Vertex), budget, saving);
    let mixed = error <= budget && rates.iter().any(|&r| r != Rate::Fragment);
    mixed.then(|| {
        let c = cost(segments, &rates);
        (rates, error, c)
    })
}
