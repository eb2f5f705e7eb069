//! Mixed rate by region: a built-in shape's grid of cells cut into blocks, each with rates of
//! its own, down to a light left out where all it adds there is within the budget (the side of
//! a sphere a light does not reach, away from its highlight). Each block's rates are chosen as
//! an object's are (mixed.rs), from the samples on it and within one cell of it; blocks with
//! the same rates are one group, drawn with one pipeline in one draw (the mesh's triangles are
//! ordered by group). The budget is held at every sample, so what holds for the object holds.

use super::mixed::{allocate, Errors, Fixed, Rate};
use super::par;
use super::predict::Sampled;
use super::surface::Piece;
use shown::{shown, Vertices};

mod shown;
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
        if !self.fits(mesh) || self.rates.is_empty() {
            return None;
        }
        // Each group's triangles in the mesh's order, the groups in theirs.
        let mut by_group: Vec<Vec<usize>> = vec![Vec::new(); self.rates.len()];
        for t in 0..mesh.triangle_count() {
            by_group[self.group_of_triangle(mesh, t).min(self.rates.len().saturating_sub(1))].push(t);
        }
        let indices = by_group.iter().flatten().flat_map(|&t| mesh.indices[3 * t..3 * t + 3].iter().copied()).collect();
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

/// The cheapest regions for a sphere, torus or plane at `segments` (`triangles` of them), from
/// its samples in each view (`parts`: each view's, with what no tessellation changes there),
/// with their `errors` there (the views' in order): the regions, the predicted error and a
/// frame's cost; None for other pieces, or where no light leaves per fragment within the
/// budget. Only `eligible` lights move, and wholly to the vertices only where `whole` says.
/// `cost(triangles, pixels, rates)` is mixed rate's cost model; each group's pipeline costs
/// `pipeline_ms` a frame.
#[allow(clippy::too_many_arguments)]
pub(super) fn at(
    parts: &[(&Sampled, &Fixed)],
    errors: &Errors,
    segments: u32,
    eligible: &[bool],
    whole: bool,
    budget: f64,
    triangles: f64,
    cost: &(dyn Fn(f64, f64, &[Rate]) -> f64 + Sync),
    pipeline_ms: f64,
) -> Option<(Regions, f64, f64)> {
    let &(piece, _) = parts.first()?;
    let wraps = match piece.surface.piece {
        Piece::Sphere => (true, false),
        Piece::Torus => (true, true),
        Piece::Plane => (false, false),
        Piece::CubeFace(..) => return None,
    };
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
    // Each view's samples, a frame's pixels their mean over the views.
    let views = parts.len() as f64;
    let mut k = 0;
    for (index, sample, fixed) in parts.iter().flat_map(|(piece, fixed)| piece.samples.iter().enumerate().map(move |(i, s)| (i, s, *fixed))) {
        let b = own(sample.u.rem_euclid(1.0), sample.v.rem_euclid(1.0));
        each[b].pixels += sample.pixels / views;
        let (x, y) = (sample.u * cells.0 as f64, sample.v * cells.1 as f64);
        let near: Vec<usize> = span(y - 1.0, y + 1.0, block.1, blocks.1, wraps.1)
            .into_iter()
            .flat_map(|by| span(x - 1.0, x + 1.0, block.0, blocks.0, wraps.0).into_iter().map(move |bx| (by * blocks.0 + bx) as usize))
            .collect();
        if sample.interior {
            let on_grid = (sample.pixels > 0.0 && fixed.dense[k - first_of(parts, fixed)]) as usize;
            for &b in &near {
                each[b].members.push(k);
                each[b].on_grid += on_grid;
            }
            k += 1;
        } else {
            for &b in &near {
                for (rim, add) in each[b].rim.iter_mut().zip(&fixed.adds[index]) {
                    *rim = rim.max(*add);
                }
            }
        }
    }
    let fragment = vec![Rate::Fragment; lights];
    let block_cost = |b: &Block, rates: &[Rate]| cost(b.triangles, b.pixels, rates);
    // Each block's own rates, where it has samples the budget holds.
    let mut rates: Vec<Option<Vec<Rate>>> = par::map(&each, |b| {
            if b.on_grid < FEWEST_SAMPLES {
                return None;
            }
            let errors = errors.subset(&b.members);
            let everything = block_cost(b, &fragment);
            let saving = |i: usize, rate: Rate| everything - block_cost(b, &with(&fragment, i, rate));
            let allowed = |i: usize, rate: Rate| eligible[i] && (rate != Rate::LeftOut || b.rim[i] <= budget) && (whole || rate != Rate::Vertex);
            Some(allocate(&errors, lights, allowed, budget, saving).0)
        });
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
    merge(&mut groups, &mut rates, &each, errors, budget, &block_cost, pipeline_ms)?;
    // The blocks with no sample the interior budget holds: where a triangle of one may face
    // the eye inside the image and no sample lies at its outline, it is seen between the
    // samples (a grid too coarse for the view), and every light is per fragment there; the
    // others (unseen, or seen only at the outline) take the group that draws them cheapest of
    // those that leave out no light their outline shows.
    let mut group = vec![0; count];
    let vertices: Vec<std::cell::OnceCell<Vertices>> = parts.iter().map(|_| std::cell::OnceCell::new()).collect();
    for (k, b) in each.iter().enumerate() {
        if let Some(r) = &rates[k] {
            group[k] = groups.iter().position(|g| g == r).unwrap_or(0);
            continue;
        }
        let at = (k as u32 % blocks.0, k as u32 / blocks.0);
        let unsampled = b.rim.iter().all(|&r| r == 0.0) && parts.iter().zip(&vertices).any(|(&(piece, _), v)| shown(piece, v.get_or_init(|| Vertices::new(piece, cells)), cells, block, at));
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
    Some((Regions { cells, block, blocks, group, rates: groups, share }, error, total))
}

/// The index in the views' interior samples, all in order, of the first of `fixed`'s view.
fn first_of(parts: &[(&Sampled, &Fixed)], fixed: &Fixed) -> usize {
    parts.iter().take_while(|(_, f)| !std::ptr::eq(*f, fixed)).map(|(_, f)| f.dense.len()).sum()
}

/// Merges `groups` while there are more than [`MOST_GROUPS`], and while merging two adds less
/// to a frame than the pipeline it saves (`pipeline_ms`): the two whose merging costs least (a
/// light where they differ per fragment, which adds no error), then each light where they
/// differ at the cheaper of their two rates where that still fits both. `rates` are the
/// blocks' (`each`), moved with their groups; None where there is no pair to merge.
fn merge(groups: &mut Vec<Vec<Rate>>, rates: &mut [Option<Vec<Rate>>], each: &[Block], errors: &Errors, budget: f64, block_cost: &dyn Fn(&Block, &[Rate]) -> f64, pipeline_ms: f64) -> Option<()> {
    let (count, lights) = (each.len(), errors.diffuse.len());
    let fragment = vec![Rate::Fragment; lights];
    while groups.len() > 1 {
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
        let (added, a, b, mut merged) = best?;
        if groups.len() <= MOST_GROUPS && added >= pipeline_ms {
            break;
        }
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
