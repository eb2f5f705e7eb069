//! How far a frame's outline lies from the true one, in pixels: what an error budget's
//! `silhouette_budget` holds.
//!
//! At one sample per pixel a pixel is covered where its centre is. Where the frame covers a
//! pixel and the exact image does not (or the other way about), the drawn outline passes
//! between the pixel's centre and the true one, so the distance from that centre to the true
//! outline is a distance the outline moved. The largest over those pixels is measured: the
//! true outline is found from each centre along 16 directions (the nearest point where the
//! exact coverage changes, by steps of 1/16 pixel and then bisection), and the shortest is
//! taken, which is at most 2% longer than the true distance.

use crate::frame::Frame;
use crate::reference::Exact;

/// How far from each pixel centre the true outline is looked for, pixels.
const REACH: f64 = 8.0;
/// How much longer than the true distance the search along 16 directions can find it: 1 /
/// cos(11.25 degrees), with a little room.
const DIRECTIONS_LONGER: f64 = 1.0196;

/// The largest distance, pixels, from the centre of a pixel the frame and the exact image
/// cover differently to the true outline (0 where they agree everywhere; [`REACH`] at most).
/// The frame has one sample per pixel; its alpha says what it covers.
///
/// The nearest pixel centre the exact image covers otherwise bounds each distance from above
/// (the outline crosses the way to it): the pixels are searched from the largest bound down,
/// and one whose bound cannot pass the largest distance found is not searched.
pub fn outline_px(frame: &Frame, exact: &Exact) -> f64 {
    let (w, h) = (frame.width as usize, frame.height as usize);
    let centre = |i: usize| ((i % w) as f64 + 0.5, (i / w) as f64 + 0.5);
    let covered: Vec<bool> = (0..w * h).map(|i| {
        let (x, y) = centre(i);
        exact.hit(x, y).is_some()
    }).collect();
    let reach = REACH as isize;
    let bound = |i: usize| {
        let (px, py) = ((i % w) as isize, (i / w) as isize);
        let mut nearest = REACH;
        for dy in -reach..=reach {
            for dx in -reach..=reach {
                let (x, y) = (px + dx, py + dy);
                if x >= 0 && y >= 0 && (x as usize) < w && (y as usize) < h && covered[y as usize * w + x as usize] != covered[i] {
                    nearest = nearest.min(((dx * dx + dy * dy) as f64).sqrt());
                }
            }
        }
        (nearest * DIRECTIONS_LONGER).min(REACH)
    };
    let mut differing: Vec<(f64, usize)> = frame.values().enumerate().filter(|&(i, got)| (got[3] > 0.0) != covered[i]).map(|(i, _)| (bound(i), i)).collect();
    differing.sort_by(|a, b| b.0.total_cmp(&a.0));
    let mut worst: f64 = 0.0;
    for (most, i) in differing {
        if most <= worst {
            break;
        }
        let (x, y) = centre(i);
        worst = worst.max(distance(exact, x, y, covered[i]));
    }
    worst
}

/// The distance from (x, y), whose exact coverage is `covered`, to the nearest point where it
/// changes.
fn distance(exact: &Exact, x: f64, y: f64, covered: bool) -> f64 {
    let flips = |r: f64, (dx, dy): (f64, f64)| exact.hit(x + r * dx, y + r * dy).is_some() != covered;
    let mut nearest = REACH;
    for k in 0..16 {
        let angle = k as f64 * std::f64::consts::TAU / 16.0;
        let dir = (angle.cos(), angle.sin());
        let mut r = 0.0;
        while r < nearest && !flips(r + 1.0 / 16.0, dir) {
            r += 1.0 / 16.0;
        }
        if r >= nearest {
            continue;
        }
        let (mut lo, mut hi) = (r, r + 1.0 / 16.0);
        for _ in 0..20 {
            let mid = 0.5 * (lo + hi);
            if flips(mid, dir) { hi = mid } else { lo = mid }
        }
        nearest = nearest.min(hi);
    }
    nearest
}
