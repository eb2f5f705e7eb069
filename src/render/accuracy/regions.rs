//! Mixed rate by region: a built-in shape's grid of cells cut into blocks, each with rates of
//! its own, down to a light left out where all it adds there is within the budget (the side of
//! a sphere a light does not reach, away from its highlight). Each block's rates are chosen as
//! an object's are (mixed.rs), from the samples on it and within one cell of it; blocks with
//! the same rates are one group, drawn with one pipeline in one draw (the mesh's triangles are
//! ordered by group). The budget is held at every sample, so what holds for the object holds.

use super::mixed::{allocate, Errors, Rate};
use super::predict::Sampled;
use super::surface::Piece;
use crate::mesh::Mesh;

/// Blocks along u (the shape's longer way round); as many cells along v make a block.
const BLOCKS_ALONG: u32 = 16;
/// The most groups: each is one pipeline (about 0.1 s to create on lavapipe) and one draw.
const MOST_GROUPS: usize = 8;
/// The fewest samples of the base grid that hold a block to its own rates.
const FEWEST_SAMPLES: usize = 16;
/// What each group's draw adds to a frame, milliseconds.
const GROUP_MS: f64 = 0.02;

/// Where an object's lights are evaluated, region by region.
#[derive(Clone, Debug, PartialEq)]
#[non_exhaustive]
pub struct Regions {
    /// The mesh's cells along u and v.
    pub cells: (u32, u32),
    /// A block's cells along u and v (the last along each way may have fewer).
    pub block: (u32, u32),
    /// The blocks along u and v.
    pub blocks: (u32, u32),
    /// Each block's group, u fastest.
    pub group: Vec<usize>,
    /// Each group's rates, one per light of the scene.
    pub rates: Vec<Vec<Rate>>,
    /// Each group's share of the object's pixels.
    pub share: Vec<f64>,
}

impl Regions {
    /// The group of the cell at `column` and `row`.
    fn group_of_cell(&self, column: u32, row: u32) -> usize {
        let (x, y) = ((column / self.block.0).min(self.blocks.0 - 1), (row / self.block.1).min(self.blocks.1 - 1));
        self.group[(y * self.blocks.0 + x) as usize]
    }

    /// The group of triangle `t` of the grid mesh these regions are of: its cell is its
    /// corners' least column and row.
    fn group_of_triangle(&self, mesh: &Mesh, t: usize) -> usize {
        let stride = self.cells.0 + 1;
        let corners = &mesh.indices[3 * t..3 * t + 3];
        let column = corners.iter().map(|i| i % stride).min().unwrap_or(0);
        let row = corners.iter().map(|i| i / stride).min().unwrap_or(0);
        self.group_of_cell(column.min(self.cells.0 - 1), row.min(self.cells.1 - 1))
    }

    /// Whether `mesh` is the grid these regions are of.
    fn fits(&self, mesh: &Mesh) -> bool {
        mesh.positions.len() == (self.cells.0 as usize + 1) * (self.cells.1 as usize + 1) && mesh.indices.len() % 3 == 0
    }

    /// `mesh` with its triangles ordered by group (each group's one range); None where it is
    /// not the grid these regions are of.
    pub(crate) fn ordered(&self, mesh: &Mesh) -> Option<Mesh> {
        if !self.fits(mesh) {
            return None;
        }
        let mut triangles: Vec<usize> = (0..mesh.triangle_count()).collect();
        triangles.sort_by_key(|&t| self.group_of_triangle(mesh, t));
        let indices = triangles.iter().flat_map(|&t| mesh.indices[3 * t..3 * t + 3].iter().copied()).collect();
        Some(Mesh { indices, ..mesh.clone() })
    }

    /// The ranges of an ordered mesh's indices, one per group that has triangles: (group, first
    /// index, indices). Empty where `mesh` is not the grid these regions are of.
    pub(crate) fn ranges(&self, mesh: &Mesh) -> Vec<(usize, u32, u32)> {
        let mut ranges: Vec<(usize, u32, u32)> = Vec::new();
        if !self.fits(mesh) {
            return ranges;
        }
        for t in 0..mesh.triangle_count() {
            let group = self.group_of_triangle(mesh, t);
            match ranges.last_mut() {
                Some(last) if last.0 == group => last.2 += 3,
                _ => ranges.push((group, 3 * t as u32, 3)),
            }
        }
        ranges
    }
}

/// One block's part of the prediction.
struct Block {
    /// The interior samples on it or within a cell of it, as indices of the errors.
    members: Vec<usize>,
    /// How many of them are of the base grid (not only about a peak) with its next samples
    /// near (`Sampled::dense_about`): with fewer than [`FEWEST_SAMPLES`] the grid is too
    /// coarse for the view there, and the block is not held by its samples.
    on_grid: usize,
    /// Per light, the most it adds to a sample at the outline on it or within a cell of it,
    /// steps: a light is not left out of a rim it lights.
    rim: Vec<f64>,
    pixels: f64,
    triangles: f64,
}

/// The cheapest regions for a sphere, torus or plane at one of `counts`: the segments, the
/// regions, the predicted error and the cost; None for other pieces, or where no count meets
/// the budget with some light off per fragment. `cost(triangles, pixels, rates)` is mixed
/// rate's cost model.
pub(super) fn cheapest(piece: &Sampled, counts: &[u32], eligible: &[bool], budget: f64, triangles: impl Fn(u32) -> f64 + Sync, cost: impl Fn(f64, f64, &[Rate]) -> f64 + Sync) -> Option<(u32, Regions, f64, f64)> {
    let wraps = match piece.surface.piece {
        Piece::Sphere => (true, false),
        Piece::Torus => (true, true),
        Piece::Plane => (false, false),
        Piece::CubeFace(..) => return None,
    };
    let at = |n: u32| regions_at(piece, n, wraps, eligible, budget, triangles(n), &cost);
    let each: Vec<Option<(u32, Regions, f64, f64)>> = std::thread::scope(|scope| {
        let at = &at;
        let threads: Vec<_> = counts.iter().map(|&n| scope.spawn(move || at(n))).collect();
        threads.into_iter().map(|t| t.join().ok().flatten()).collect()
    });
    each.into_iter().flatten().min_by(|a, b| a.3.total_cmp(&b.3))
}

/// The regions at `segments` (`triangles` of them), as [`cheapest`] says.
fn regions_at(piece: &Sampled, segments: u32, wraps: (bool, bool), eligible: &[bool], budget: f64, triangles: f64, cost: &(impl Fn(f64, f64, &[Rate]) -> f64 + Sync)) -> Option<(u32, Regions, f64, f64)> {
    let lights = eligible.len();
    let (du, dv) = piece.cell(segments);
    let cells = ((1.0 / du).round() as u32, (1.0 / dv).round() as u32);
    let side = cells.0.div_ceil(BLOCKS_ALONG).max(1);
    let block = (side, side.min(cells.1));
    let blocks = (cells.0.div_ceil(block.0), cells.1.div_ceil(block.1));
    let count = (blocks.0 * blocks.1) as usize;
    let cell_triangles = triangles / (cells.0 * cells.1) as f64;
    let mut each: Vec<Block> = (0..count)
        .map(|b| {
            let (x, y) = (b as u32 % blocks.0, b as u32 / blocks.0);
            let area = (block.0.min(cells.0 - x * block.0) * block.1.min(cells.1 - y * block.1)) as f64;
            Block { members: Vec::new(), on_grid: 0, rim: vec![0.0; lights], pixels: 0.0, triangles: area * cell_triangles }
        })
        .collect();
    // The blocks along one way that the cells from `a` to `b` (in cells) touch.
    let span = |a: f64, b: f64, size: u32, n: u32, wrap: bool| -> Vec<u32> {
        let (first, last) = ((a / size as f64).floor() as i64, (b / size as f64).floor() as i64);
        let n = n as i64;
        let mut out: Vec<u32> = (first..=last).filter_map(|k| if wrap { Some(k.rem_euclid(n) as u32) } else { (0..n).contains(&k).then_some(k as u32) }).collect();
        out.dedup();
        out
    };
    let own = |u: f64, v: f64| {
        let (x, y) = (((u * cells.0 as f64) as u32 / block.0).min(blocks.0 - 1), ((v * cells.1 as f64) as u32 / block.1).min(blocks.1 - 1));
        (y * blocks.0 + x) as usize
    };
    let mut k = 0;
    for sample in &piece.samples {
        let b = own(sample.u.rem_euclid(1.0), sample.v.rem_euclid(1.0));
        each[b].pixels += sample.pixels;
        let (x, y) = (sample.u * cells.0 as f64, sample.v * cells.1 as f64);
        let near: Vec<usize> = span(y - 1.0, y + 1.0, block.1, blocks.1, wraps.1)
            .into_iter()
            .flat_map(|by| span(x - 1.0, x + 1.0, block.0, blocks.0, wraps.0).into_iter().map(move |bx| (by * blocks.0 + bx) as usize))
            .collect();
        if sample.interior {
            let on_grid = (sample.pixels > 0.0 && piece.dense_about(sample)) as usize;
            for &b in &near {
                each[b].members.push(k);
                each[b].on_grid += on_grid;
            }
            k += 1;
        } else {
            let adds = piece.light_steps(sample);
            for &b in &near {
                for (rim, add) in each[b].rim.iter_mut().zip(&adds) {
                    *rim = rim.max(*add);
                }
            }
        }
    }
    let errors = piece.mixed_errors(segments, lights);
    let fragment = vec![Rate::Fragment; lights];
    let block_cost = |b: &Block, rates: &[Rate]| cost(b.triangles, b.pixels, rates);
    // Each block's own rates, where it has samples the budget holds.
    let mut rates: Vec<Option<Vec<Rate>>> = each
        .iter()
        .map(|b| {
            if b.on_grid < FEWEST_SAMPLES {
                return None;
            }
            let errors = errors.subset(&b.members);
            let everything = block_cost(b, &fragment);
            let saving = |i: usize, rate: Rate| everything - block_cost(b, &with(&fragment, i, rate));
            let allowed = |i: usize, rate: Rate| eligible[i] && (rate != Rate::LeftOut || b.rim[i] <= budget);
            Some(allocate(&errors, lights, allowed, budget, saving).0)
        })
        .collect();
    if rates.iter().all(|r| r.as_ref().is_none_or(|r| r == &fragment)) {
        return None;
    }
    // The groups: the distinct rates, merged while there are too many.
    let mut groups: Vec<Vec<Rate>> = Vec::new();
    for r in rates.iter().flatten() {
        if !groups.contains(r) {
            groups.push(r.clone());
        }
    }
    merge(&mut groups, &mut rates, &each, &errors, budget, &block_cost)?;
    // The blocks with no sample the interior budget holds: where a triangle of one may face
    // the eye inside the image and no sample lies at its outline, it is seen between the
    // samples (a grid too coarse for the view), and every light is per fragment there; the
    // others (unseen, or seen only at the outline) take the group that draws them cheapest of
    // those that leave out no light their outline shows.
    let mut group = vec![0; count];
    for (k, b) in each.iter().enumerate() {
        if let Some(r) = &rates[k] {
            group[k] = groups.iter().position(|g| g == r).unwrap_or(0);
            continue;
        }
        let unsampled = b.rim.iter().all(|&r| r == 0.0) && shown(piece, cells, block, (k as u32 % blocks.0, k as u32 / blocks.0));
        let keeps = |g: &Vec<Rate>| !unsampled && g.iter().zip(&b.rim).all(|(&r, &rim)| r != Rate::LeftOut || rim <= budget) || g == &fragment;
        let cheapest = (0..groups.len()).filter(|&g| keeps(&groups[g])).min_by(|&x, &y| block_cost(b, &groups[x]).total_cmp(&block_cost(b, &groups[y])));
        group[k] = cheapest.unwrap_or_else(|| {
            groups.push(fragment.clone());
            groups.len() - 1
        });
    }
    let error = each.iter().enumerate().filter(|(_, b)| !b.members.is_empty()).map(|(k, b)| errors.subset(&b.members).worst(&groups[group[k]])).fold(0.0, f64::max);
    if error > budget {
        return None;
    }
    let total_pixels: f64 = each.iter().map(|b| b.pixels).sum::<f64>().max(1e-9);
    let share = (0..groups.len()).map(|g| (0..count).filter(|&k| group[k] == g).map(|k| each[k].pixels).sum::<f64>() / total_pixels).collect();
    let total = cost(0.0, 0.0, &fragment) + each.iter().enumerate().map(|(k, b)| block_cost(b, &groups[group[k]]) - cost(0.0, 0.0, &fragment)).sum::<f64>() + GROUP_MS * groups.len() as f64;
    Some((segments, Regions { cells, block, blocks, group, rates: groups, share }, error, total))
}

/// Merges `groups` while there are more than [`MOST_GROUPS`]: the two whose merging costs least
/// (a light where they differ per fragment, which adds no error), then each light where they
/// differ at the cheaper of their two rates where that still fits both. `rates` are the
/// blocks' (`each`), moved with their groups; None where there is no pair to merge.
fn merge(groups: &mut Vec<Vec<Rate>>, rates: &mut [Option<Vec<Rate>>], each: &[Block], errors: &Errors, budget: f64, block_cost: &dyn Fn(&Block, &[Rate]) -> f64) -> Option<()> {
    let (count, lights) = (each.len(), errors.diffuse.len());
    let fragment = vec![Rate::Fragment; lights];
    while groups.len() > MOST_GROUPS {
        let of = |g: &[Rate]| -> Vec<usize> { (0..count).filter(|&b| rates[b].as_deref() == Some(g)).collect() };
        let mut best: Option<(f64, usize, usize, Vec<Rate>)> = None;
        for a in 0..groups.len() {
            for b in a + 1..groups.len() {
                let merged: Vec<Rate> = groups[a].iter().zip(&groups[b]).map(|(x, y)| if x == y { *x } else { Rate::Fragment }).collect();
                let added: f64 = of(&groups[a]).into_iter().chain(of(&groups[b])).map(|k| block_cost(&each[k], &merged) - block_cost(&each[k], rates[k].as_deref().unwrap_or(&fragment))).sum();
                if best.as_ref().is_none_or(|best| added < best.0) {
                    best = Some((added, a, b, merged));
                }
            }
        }
        let (_, a, b, mut merged) = best?;
        let (ga, gb) = (groups[a].clone(), groups[b].clone());
        // Where the two differ, the cheaper of their rates where it still fits both.
        let blocks_of: Vec<usize> = (0..count).filter(|&k| rates[k].as_ref().is_some_and(|r| *r == ga || *r == gb)).collect();
        let held: Vec<Errors> = blocks_of.iter().map(|&k| errors.subset(&each[k].members)).collect();
        for i in 0..lights {
            if ga[i] == gb[i] {
                continue;
            }
            let mut tries = [ga[i], gb[i]];
            let cost_with = |r: Rate| blocks_of.iter().map(|&k| block_cost(&each[k], &with(&merged, i, r))).sum::<f64>();
            tries.sort_by(|x, y| cost_with(*x).total_cmp(&cost_with(*y)));
            if let Some(r) = tries.into_iter().find(|&r| blocks_of.iter().all(|&k| r != Rate::LeftOut || each[k].rim[i] <= budget) && held.iter().all(|e| e.worst(&with(&merged, i, r)) <= budget)) {
                merged[i] = r;
            }
        }
        for r in rates.iter_mut().flatten() {
            if *r == ga || *r == gb {
                *r = merged.clone();
            }
        }
        groups.retain(|g| *g != ga && *g != gb);
        if !groups.contains(&merged) {
            groups.push(merged);
        }
    }
    Some(())
}

/// Whether a triangle of block `(x, y)` (of `block` cells, of `cells`) may face the eye
/// inside the image: one that faces it and does not lie wholly past one edge of the image.
fn shown(piece: &Sampled, cells: (u32, u32), block: (u32, u32), (x, y): (u32, u32)) -> bool {
    let s = &piece.surface;
    let at = |c: u32, r: u32| s.point(c as f64 / cells.0 as f64, r as f64 / cells.1 as f64);
    let (w, h) = s.size();
    let columns = x * block.0..((x + 1) * block.0).min(cells.0);
    columns.into_iter().any(|c| {
        (y * block.1..((y + 1) * block.1).min(cells.1)).any(|r| {
            let (a, b, cc, d) = (at(c, r), at(c + 1, r), at(c, r + 1), at(c + 1, r + 1));
            [[b, a, cc], [b, cc, d]].iter().any(|t| {
                let face = (t[1].p - t[0].p).cross(t[2].p - t[0].p);
                let outward = if face.dot(t[0].n + t[1].n + t[2].n) < 0.0 { -face } else { face };
                let faces = outward.dot(s.to_eye(t[0].p)) > 0.0;
                let projected: Option<Vec<(f64, f64)>> = t.iter().map(|q| s.project(q.p).map(|(px, py, _)| (px, py))).collect();
                let inside = projected.is_none_or(|q| {
                    !(q.iter().all(|p| p.0 < 0.0) || q.iter().all(|p| p.0 > w) || q.iter().all(|p| p.1 < 0.0) || q.iter().all(|p| p.1 > h))
                });
                faces && inside
            })
        })
    })
}

/// `rates` with light `i` at `rate`.
fn with(rates: &[Rate], i: usize, rate: Rate) -> Vec<Rate> {
    let mut out = rates.to_vec();
    out[i] = rate;
    out
}

impl Errors {
    /// These errors at the samples `members` alone.
    fn subset(&self, members: &[usize]) -> Errors {
        let pick = |v: &Vec<f64>| members.iter().map(|&k| v[k]).collect::<Vec<f64>>();
        Errors {
            phong: pick(&self.phong),
            diffuse: self.diffuse.iter().map(pick).collect(),
            whole: self.whole.iter().map(pick).collect(),
            specular: self.specular.iter().map(pick).collect(),
            off: self.off.iter().map(pick).collect(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The sphere's triangles ordered by region: each exactly once, each range's triangles all
    /// of its group, by where their centroids lie on the sphere (not by their indices).
    #[test]
    fn a_sphere_is_ordered_into_one_range_per_group() {
        let mesh = Mesh::sphere(16);
        let rates = vec![vec![Rate::Fragment], vec![Rate::Vertex], vec![Rate::LeftOut]];
        let group: Vec<usize> = (0..8).map(|b| (b % 4 + b / 4) % 3).collect();
        let regions = Regions { cells: (16, 8), block: (4, 4), blocks: (4, 2), group: group.clone(), rates, share: vec![0.0; 3] };
        let ordered = regions.ordered(&mesh).expect("the sphere's grid");
        let sorted = |m: &Mesh| {
            let mut t: Vec<[u32; 3]> = m.indices.chunks(3).map(|c| [c[0], c[1], c[2]]).collect();
            t.sort();
            t
        };
        assert_eq!(sorted(&ordered), sorted(&mesh));
        let ranges = regions.ranges(&ordered);
        assert_eq!(ranges.len(), 3, "{ranges:?}");
        let mut next = 0;
        for &(g, first, count) in &ranges {
            assert_eq!(first, next);
            next = first + count;
            for t in ordered.indices[first as usize..next as usize].chunks(3) {
                let c = t.iter().map(|&i| glam::Vec3::from_array(ordered.positions[i as usize])).fold(glam::Vec3::ZERO, |a, b| a + b) / 3.0;
                let u = (c.z.atan2(c.x) as f64).rem_euclid(std::f64::consts::TAU) / std::f64::consts::TAU;
                let v = (c.y.clamp(-1.0, 1.0) as f64).acos() / std::f64::consts::PI;
                let (x, y) = ((u * 16.0) as usize / 4, (v * 8.0) as usize / 4);
                assert_eq!(group[y * 4 + x], g, "triangle {t:?} at u {u:.3}, v {v:.3}");
            }
        }
        assert_eq!(next as usize, ordered.indices.len());
        // Another grid's mesh is not these regions'.
        assert!(regions.ordered(&Mesh::sphere(32)).is_none());
        assert!(regions.ranges(&Mesh::sphere(32)).is_empty());
    }
}
