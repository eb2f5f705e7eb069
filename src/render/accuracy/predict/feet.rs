//! The foot of a point or spot light near the surface: where the light is nearest, the surface
//! is lit in a cap about it (l.n > 0) that can be narrower than the base grid's spacing (a light
//! a thousandth of the radius above a sphere lights a cap a twentieth of it across), and a grid
//! that steps over the cap misses the light's whole effect. Where the cap spans few samples of
//! the base grid, a patch of samples covers it.

use super::super::surface::Point;
use super::Sampled;
use crate::lighting::LightType;

/// A cap spanning fewer base-grid samples than this each way, from the foot, gets a patch.
const FEW: f64 = 4.0;
/// How far the search for the cap's edge reaches from the foot, in (u, v).
const REACH: f64 = 0.25;

impl Sampled {
    /// About each foot of a point or spot light whose lit cap the base grid barely samples:
    /// the foot and how far the cap reaches each way in (u, v).
    pub(super) fn feet(&self, base: &[((f64, f64), Point)]) -> Vec<(f64, f64, f64, f64)> {
        let s = &self.surface;
        let mut feet = Vec::new();
        // The world's length of a step of the base grid, about: lights nearer the surface than
        // ten of them are looked at (the search starts from samples scored above -0.01).
        let Some(&((u0, v0), _)) = base.first() else { return feet };
        let step = (s.point(u0 + self.spacing.0, v0).p - s.point(u0, v0).p).length().max((s.point(u0, v0 + self.spacing.1).p - s.point(u0, v0).p).length());
        for (i, light) in s.lights().iter().enumerate() {
            if light.kind == LightType::Directional || step == 0.0 {
                continue;
            }
            let pos = light.pos;
            let nearness = move |at: &Point, _: glam::DVec3| -((pos - at.p).length() / (100.0 * step)).powi(2);
            for (u, v) in self.tops(base, &nearness, -0.01) {
                let lit = |u: f64, v: f64| (0.0..=1.0).contains(&u) && (0.0..=1.0).contains(&v) && s.lit(i, &s.point(u, v));
                if !lit(u, v) {
                    continue;
                }
                // The cap's edge along each way, by doubling then bisection.
                let reach = |du: f64, dv: f64| {
                    let (mut inside, mut t) = (0.0, 1.0 / 1024.0);
                    while t < REACH && lit(u + du * t, v + dv * t) {
                        inside = t;
                        t *= 2.0;
                    }
                    let mut outside = t.min(REACH);
                    for _ in 0..20 {
                        let mid = 0.5 * (inside + outside);
                        if lit(u + du * mid, v + dv * mid) { inside = mid } else { outside = mid }
                    }
                    outside
                };
                let su = reach(1.0, 0.0).max(reach(-1.0, 0.0));
                let sv = reach(0.0, 1.0).max(reach(0.0, -1.0));
                if su < FEW * self.spacing.0 || sv < FEW * self.spacing.1 {
                    feet.push((u, v, su, sv));
                }
            }
        }
        feet
    }
}
