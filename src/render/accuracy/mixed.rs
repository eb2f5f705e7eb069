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

impl Sampled {
    /// The errors of mixed rate at `segments`, for `lights` lights.
    pub(super) fn mixed_errors(&self, segments: u32, lights: usize) -> Errors {
        let (du, dv) = self.cell(segments);
        let s = &self.surface;
        let mut errors = Errors { phong: Vec::new(), diffuse: vec![Vec::new(); lights], whole: vec![Vec::new(); lights], specular: vec![Vec::new(); lights], off: vec![Vec::new(); lights] };
        let parts = |u: f64, v: f64| {
            let at = s.point(u, v);
            (0..lights).map(|i| s.light_parts(i, at.p, at.n)).collect::<Vec<_>>()
        };
        for sample in self.samples.iter().filter(|sample| sample.interior) {
            let (u, v) = (sample.u, sample.v);
            errors.phong.push(self.at(sample, Interpolation::Phong, du, dv));
            let at = s.point(u, v);
            let linear = s.linear(at.p, at.n);
            let centre = parts(u, v);
            let near = self.near(sample);
            let reach: Vec<(DVec3, DVec3)> = (0..lights).map(|i| s.light_reach(i, &at, &near)).collect();
            let dense = self.dense(&at, &near);
            // The linear interpolations that meet at (u, v): the edges' midpoints and the
            // triangle's centroid.
            let mut spans: Vec<Vec<Vec<(f64, DVec3, DVec3)>>> =
                self.edges(du, dv).iter().map(|(eu, ev)| vec![parts(u - eu / 2.0, v - ev / 2.0), parts(u + eu / 2.0, v + ev / 2.0)]).collect();
            spans.push(centroid_corners(du, dv).iter().map(|(a, b)| parts(u + a, v + b)).collect());
            for i in 0..lights {
                let (a, d, sp) = centre[i];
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
                errors.diffuse[i].push(stored(s.encoding(), linear, e_diffuse));
                errors.whole[i].push(stored(s.encoding(), linear, e_whole));
                // Where the base grid's next sample lies far off in the image, the pixels between
                // are not sampled (a plane seen from just above it): what leaving a part out
                // takes away there is not known.
                let (specular, whole) = reach[i];
                errors.specular[i].push(if dense { stored(s.encoding(), linear, specular) } else { f64::INFINITY });
                errors.off[i].push(if dense { stored(s.encoding(), linear, whole) } else { f64::INFINITY });
            }
        }
        errors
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

    /// Whether the pixels about `sample` are sampled ([`Sampled::dense`]).
    pub(super) fn dense_about(&self, sample: &Sample) -> bool {
        self.dense(&self.surface.point(sample.u, sample.v), &self.near(sample))
    }

    /// The most each light can add about `sample`, steps as stored.
    pub(super) fn light_steps(&self, sample: &Sample) -> Vec<f64> {
        let s = &self.surface;
        let (at, near) = (s.point(sample.u, sample.v), self.near(sample));
        let linear = s.linear(at.p, at.n);
        (0..s.lights().len()).map(|i| stored(s.encoding(), linear, s.light_reach(i, &at, &near).1)).collect()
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
        let mut best: Option<(usize, Rate, f64)> = None;
        for i in 0..lights {
            for rate in [Rate::VertexDiffuse, Rate::Vertex, Rate::NoSpecular, Rate::LeftOut].into_iter().filter(|&r| allowed(i, r)) {
                let gain = saving(i, rate) - saving(i, rates[i]);
                if gain <= 0.0 || best.is_some_and(|b| b.2 >= gain) {
                    continue;
                }
                let fits = (0..total.len()).all(|s| total[s] - added(errors, i, rates[i], s) + added(errors, i, rate, s) <= budget);
                if fits {
                    best = Some((i, rate, gain));
                }
            }
        }
        let Some((i, rate, _)) = best else { break };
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
    fn join(all: Vec<Errors>) -> Errors {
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

/// The cheapest mixed rate for an object drawn with Phong interpolation at one of `counts`
/// (from the fewest segments that meet the budget at one rate, on): its segments, each light's
/// rate, the predicted error and `cost(segments, rates)`. Only `eligible` lights move. The
/// counts are predicted side by side, one thread each.
pub(super) fn cheapest(pieces: &[Sampled], counts: &[u32], eligible: &[bool], budget: f64, cost: impl Fn(u32, &[Rate]) -> f64 + Sync) -> Option<(u32, Vec<Rate>, f64, f64)> {
    let lights = eligible.len();
    let at = |n: u32| {
        let errors = Errors::join(pieces.iter().map(|p| p.mixed_errors(n, lights)).collect());
        let everything = cost(n, &vec![Rate::Fragment; lights]);
        let saving = |i: usize, rate: Rate| {
            let mut one = vec![Rate::Fragment; lights];
            one[i] = rate;
            everything - cost(n, &one)
        };
        let (rates, error) = allocate(&errors, lights, |i, rate| eligible[i] && matches!(rate, Rate::VertexDiffuse | Rate::Vertex), budget, saving);
        let mixed = error <= budget && rates.iter().any(|&r| r != Rate::Fragment);
        mixed.then(|| (n, rates.clone(), error, cost(n, &rates)))
    };
    let each: Vec<Option<(u32, Vec<Rate>, f64, f64)>> = std::thread::scope(|scope| {
        let at = &at;
        let threads: Vec<_> = counts.iter().map(|&n| scope.spawn(move || at(n))).collect();
        threads.into_iter().map(|t| t.join().ok().flatten()).collect()
    });
    each.into_iter().flatten().min_by(|a, b| a.3.total_cmp(&b.3))
}
