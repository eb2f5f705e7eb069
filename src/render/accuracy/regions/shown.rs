//! Whether a block of a shape's cells may show a triangle facing the eye inside the image,
//! from the mesh's vertices on the true surface: a block no sample lies on is drawn with every
//! light per fragment where it may (the grid of samples too coarse for the view there).

use super::super::par;
use super::super::predict::Sampled;
use super::super::surface::Point;

/// The mesh's vertices on the true surface (its grid's corners), with their places in the
/// image: what [`shown`] reads, made once for all the blocks it asks about.
pub(super) struct Vertices {
    rows: u32,
    at: Vec<(Point, Option<(f64, f64)>)>,
}

impl Vertices {
    pub(super) fn new(piece: &Sampled, cells: (u32, u32)) -> Vertices {
        let s = &piece.surface;
        let columns = par::map_range(cells.0 as usize + 1, |c| {
            (0..=cells.1)
                .map(|r| {
                    let at = s.point(c as f64 / cells.0 as f64, r as f64 / cells.1 as f64);
                    (at, s.project(at.p).map(|(x, y, _)| (x, y)))
                })
                .collect::<Vec<_>>()
        });
        Vertices { rows: cells.1 + 1, at: columns.into_iter().flatten().collect() }
    }

    fn get(&self, c: u32, r: u32) -> &(Point, Option<(f64, f64)>) {
        &self.at[(c * self.rows + r) as usize]
    }
}

/// Whether a triangle of block `(x, y)` (of `block` cells, of `cells`) may face the eye
/// inside the image: one that faces it and does not lie wholly past one edge of the image.
pub(super) fn shown(piece: &Sampled, vertices: &Vertices, cells: (u32, u32), block: (u32, u32), (x, y): (u32, u32)) -> bool {
    let s = &piece.surface;
    let (w, h) = s.size();
    let columns = x * block.0..((x + 1) * block.0).min(cells.0);
    columns.into_iter().any(|c| {
        (y * block.1..((y + 1) * block.1).min(cells.1)).any(|r| {
            let (a, b, cc, d) = (vertices.get(c, r), vertices.get(c + 1, r), vertices.get(c, r + 1), vertices.get(c + 1, r + 1));
            [[b, a, cc], [b, cc, d]].iter().any(|t| {
                let face = (t[1].0.p - t[0].0.p).cross(t[2].0.p - t[0].0.p);
                let outward = if face.dot(t[0].0.n + t[1].0.n + t[2].0.n) < 0.0 { -face } else { face };
                let faces = outward.dot(s.to_eye(t[0].0.p)) > 0.0;
                // A corner behind the eye: it may reach into the image.
                let inside = || match (t[0].1, t[1].1, t[2].1) {
                    (Some(a), Some(b), Some(c)) => {
                        let q = [a, b, c];
                        !(q.iter().all(|p| p.0 < 0.0) || q.iter().all(|p| p.0 > w) || q.iter().all(|p| p.1 < 0.0) || q.iter().all(|p| p.1 > h))
                    }
                    _ => true,
                };
                faces && inside()
            })
        })
    })
}
