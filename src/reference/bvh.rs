//! A bounding volume hierarchy over one mesh's triangles in world space, so that a ray is tested
//! against the few triangles near it rather than against all of them.
//!
//! It only chooses which triangles a ray is tested against: the test itself, and which hit
//! wins, are the caller's. The boxes are padded a little beyond their triangles, so that every
//! triangle the exact test would accept lies in a box the ray enters (rounding included), and a
//! box is passed over only where the ray enters it beyond the nearest hit found so far: the
//! caller gets every triangle that could be the nearest, whatever order the walk takes.

use glam::DVec3;

/// Triangles per leaf, at most.
const LEAF: usize = 4;

struct Node {
    min: DVec3,
    max: DVec3,
    /// A leaf: `order[start..start + count]` (count > 0); else (count 0) its children are nodes
    /// `start` and `start + 1`.
    start: u32,
    count: u32,
}

/// The hierarchy of one mesh's triangles.
pub(crate) struct Bvh {
    nodes: Vec<Node>,
    /// The triangles' indices, each leaf's together.
    order: Vec<u32>,
}

impl Bvh {
    /// Over the triangles `indices` makes of `positions` (three indices each, all in range).
    pub(crate) fn new(positions: &[DVec3], indices: &[u32]) -> Bvh {
        let corners = |t: u32| [0, 1, 2].map(|k| positions[indices[3 * t as usize + k] as usize]);
        let triangles = (indices.len() / 3) as u32;
        let centroids: Vec<DVec3> = (0..triangles).map(|t| corners(t).iter().sum::<DVec3>() / 3.0).collect();
        let mut bvh = Bvh { nodes: Vec::new(), order: (0..triangles).collect() };
        if triangles == 0 {
            return bvh;
        }
        bvh.nodes.push(Node { min: DVec3::ZERO, max: DVec3::ZERO, start: 0, count: triangles });
        // Split each node at the median of its centroids along its widest axis, until leaves.
        let mut pending = vec![0usize];
        while let Some(n) = pending.pop() {
            let (start, count) = (bvh.nodes[n].start as usize, bvh.nodes[n].count as usize);
            let triangles = &mut bvh.order[start..start + count];
            let (mut min, mut max) = (DVec3::splat(f64::INFINITY), DVec3::splat(f64::NEG_INFINITY));
            for &t in triangles.iter() {
                for p in corners(t) {
                    (min, max) = (min.min(p), max.max(p));
                }
            }
            // Wider than rounding in the ray's and the triangle test's arithmetic can reach.
            let pad = DVec3::splat(1e-9 * (min.abs().max(max.abs()).max_element() + (max - min).max_element()) + f64::MIN_POSITIVE);
            (bvh.nodes[n].min, bvh.nodes[n].max) = (min - pad, max + pad);
            if count <= LEAF {
                continue;
            }
            let (lo, hi) = triangles.iter().fold((DVec3::splat(f64::INFINITY), DVec3::splat(f64::NEG_INFINITY)), |(lo, hi), &t| {
                (lo.min(centroids[t as usize]), hi.max(centroids[t as usize]))
            });
            let extent = hi - lo;
            let axis = if extent.x >= extent.y && extent.x >= extent.z { 0 } else if extent.y >= extent.z { 1 } else { 2 };
            let half = count / 2;
            triangles.select_nth_unstable_by(half, |&a, &b| centroids[a as usize][axis].total_cmp(&centroids[b as usize][axis]));
            let first = bvh.nodes.len();
            bvh.nodes.push(Node { min: DVec3::ZERO, max: DVec3::ZERO, start: start as u32, count: half as u32 });
            bvh.nodes.push(Node { min: DVec3::ZERO, max: DVec3::ZERO, start: (start + half) as u32, count: (count - half) as u32 });
            (bvh.nodes[n].start, bvh.nodes[n].count) = (first as u32, 0);
            pending.extend([first, first + 1]);
        }
        bvh
    }

    /// Calls `test` with every triangle whose box the ray `origin + t dir` enters at a `t` no
    /// greater than `nearest` returns (the depth of the nearest hit accepted so far, or
    /// infinity).
    pub(crate) fn walk(&self, origin: DVec3, dir: DVec3, nearest: impl Fn() -> f64, mut test: impl FnMut(usize)) {
        if self.nodes.is_empty() {
            return;
        }
        let mut stack = vec![0usize];
        while let Some(n) = stack.pop() {
            let node = &self.nodes[n];
            match entry(origin, dir, node.min, node.max) {
                Some(t) if t <= nearest() => {}
                _ => continue,
            }
            if node.count > 0 {
                for &t in &self.order[node.start as usize..(node.start + node.count) as usize] {
                    test(t as usize);
                }
            } else {
                stack.extend([node.start as usize, node.start as usize + 1]);
            }
        }
    }
}

/// Where the line `origin + t dir` enters the box (the smallest `t` inside it; negative where
/// the origin is inside or the box lies behind), None where it misses the box.
fn entry(origin: DVec3, dir: DVec3, min: DVec3, max: DVec3) -> Option<f64> {
    let (mut near, mut far) = (f64::NEG_INFINITY, f64::INFINITY);
    for axis in 0..3 {
        let (o, d) = (origin[axis], dir[axis]);
        if d == 0.0 {
            if o < min[axis] || o > max[axis] {
                return None;
            }
            continue;
        }
        let (a, b) = ((min[axis] - o) / d, (max[axis] - o) / d);
        near = near.max(a.min(b));
        far = far.min(a.max(b));
    }
    (near <= far && far >= 0.0).then_some(near)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_triangle_a_ray_meets_is_offered() {
        // A 20 x 20 grid of quads in the plane z = 0: rays straight down meet one or two of them.
        let n = 20;
        let positions: Vec<DVec3> = (0..=n).flat_map(|j| (0..=n).map(move |i| DVec3::new(i as f64, j as f64, 0.0))).collect();
        let at = |i: u32, j: u32| j * (n + 1) + i;
        let indices: Vec<u32> = (0..n).flat_map(|j| (0..n).flat_map(move |i| [at(i, j), at(i + 1, j), at(i, j + 1), at(i + 1, j), at(i + 1, j + 1), at(i, j + 1)])).collect();
        let bvh = Bvh::new(&positions, &indices);
        for (x, y) in [(0.5, 0.5), (3.25, 7.75), (10.0, 10.0), (19.9, 0.1)] {
            let mut offered = Vec::new();
            bvh.walk(DVec3::new(x, y, 5.0), DVec3::NEG_Z, || f64::INFINITY, |t| offered.push(t));
            let (i, j) = (x.floor().min(19.0) as usize, y.floor().min(19.0) as usize);
            let quad = 2 * (j * n as usize + i);
            assert!(offered.contains(&quad) || offered.contains(&(quad + 1)), "({x}, {y}): {offered:?}");
            assert!(offered.len() < 40, "({x}, {y}): {} of 800 triangles offered", offered.len());
        }
        let mut none = Vec::new();
        bvh.walk(DVec3::new(-5.0, -5.0, 5.0), DVec3::NEG_Z, || f64::INFINITY, |t| none.push(t));
        assert!(none.is_empty());
    }
}
