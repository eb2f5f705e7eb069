//! Each light's terminator, where l.n = 0 on the surface: the specular term is cut there, a
//! hard edge where it is not 0 there ([`crate::lighting::edges`]).

use super::super::par;
use super::Sampled;
use crate::lighting;

/// Bisections of a terminator crossing between two points: the last bit of a grid's step.
const BISECTIONS: usize = 30;

impl Sampled {
    /// The lights whose specular is cut at l.n = 0 by more than [`lighting::edges::CUT_STEPS`]
    /// somewhere the eye sees on a grid of `nu` x `nv` points: each terminator crossing
    /// between two neighbours, found by bisection, and the jump there.
    pub(super) fn find_cuts(&mut self, nu: usize, nv: usize) {
        let s = &self.surface;
        let at = |i: usize, j: usize| ((i as f64 + 0.5) / nu as f64, (j as f64 + 0.5) / nv as f64);
        let seen = |u: f64, v: f64| {
            let p = s.point(u, v);
            (p.seen && s.project(p.p).is_some_and(|(x, y, _)| s.in_image(x, y, 0.0))).then(|| s.cut_sides(&p))
        };
        let grid: Vec<Vec<Option<u8>>> = par::map_range(nu, |i| (0..nv).map(|j| seen(at(i, j).0, at(i, j).1)).collect());
        let mut jumps = vec![0.0f64; s.lights().len()];
        for i in 0..nu {
            for j in 0..nv {
                for (k, l) in [(i + 1, j), (i, j + 1)] {
                    let (Some(a), Some(Some(b))) = (grid[i][j], grid.get(k).and_then(|c| c.get(l))) else { continue };
                    for (light, jump) in jumps.iter_mut().enumerate().filter(|(light, _)| (a ^ b) >> light & 1 == 1) {
                        let lit = self.lit_end(light, at(i, j), at(k, l));
                        *jump = jump.max(s.cut_steps(light, &s.point(lit.0, lit.1)));
                    }
                }
            }
        }
        for (light, jump) in jumps.into_iter().enumerate().filter(|&(_, jump)| jump > lighting::edges::CUT_STEPS) {
            self.cut_jumps.push((light, jump));
            self.cuts.push(light);
        }
    }

    /// The terminator of `light` between `a` and `b`, (u, v) on either side of it: the point on
    /// its lit side a bisection's last step from it.
    fn lit_end(&self, light: usize, a: (f64, f64), b: (f64, f64)) -> (f64, f64) {
        let s = &self.surface;
        let lit_at = |p: (f64, f64)| s.lit(light, &s.point(p.0, p.1));
        let (mut lit, mut dark) = if lit_at(a) { (a, b) } else { (b, a) };
        for _ in 0..BISECTIONS {
            let mid = ((lit.0 + dark.0) * 0.5, (lit.1 + dark.1) * 0.5);
            if lit_at(mid) {
                lit = mid
            } else {
                dark = mid
            }
        }
        lit
    }
}
