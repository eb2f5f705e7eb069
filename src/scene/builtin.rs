//! The built-in meshes: sphere, cube, plane, torus, tessellated in object space.
//!
//! Triangles wind counter-clockwise seen from the side their normals point to (glTF's and
//! OpenGL's front face).

use std::f64::consts::{PI, TAU};

use glam::DVec3;

use crate::mesh::Mesh;

/// The torus's ring radius (about the Y axis) and tube radius, as [`Mesh::torus`] builds it.
pub const TORUS_RING: f64 = 1.0;
/// See [`TORUS_RING`].
pub const TORUS_TUBE: f64 = 0.25;

/// The sphere's point and outward normal at grid coordinates (u, v) in [0, 1]: u around Y, v
/// from the north pole. The meshes are these functions sampled on a grid; the error budget's
/// predictions evaluate them between the grid's points.
pub fn sphere_at(u: f64, v: f64) -> (DVec3, DVec3) {
    let (theta, phi) = (v * PI, u * TAU);
    let n = DVec3::new(theta.sin() * phi.cos(), theta.cos(), theta.sin() * phi.sin());
    (n, n)
}

/// The torus's point and normal at (u, v): u around the ring, v around the tube.
pub fn torus_at(u: f64, v: f64) -> (DVec3, DVec3) {
    let (a, b) = (u * TAU, v * TAU);
    let n = DVec3::new(b.cos() * a.cos(), b.sin(), b.cos() * a.sin());
    let centre = DVec3::new(a.cos(), 0.0, a.sin()) * TORUS_RING;
    (centre + n * TORUS_TUBE, n)
}

/// The plane's point and normal at (u, v): x and z from -1 to 1.
pub fn plane_at(u: f64, v: f64) -> (DVec3, DVec3) {
    (DVec3::new(2.0 * u - 1.0, 0.0, 2.0 * v - 1.0), DVec3::Y)
}

/// How many grid cells a built-in mesh of `segments` has along u and along v.
pub fn grid_cells(shape: &str, segments: u32) -> (u32, u32) {
    match shape {
        "sphere" => (segments, (segments / 2).max(2)),
        "torus" => (segments, (segments / 2).max(3)),
        _ => (segments, segments),
    }
}

/// The built-in shapes, in the order the scene format names them.
impl Mesh {
    /// Radius 1 about the origin: `segments` slices around Y, `segments / 2` stacks from the
    /// north pole (+Y) to the south pole, with the exact sphere normals.
    pub fn sphere(segments: u32) -> Mesh {
        let stacks = (segments / 2).max(2);
        Mesh::grid(segments, stacks, true, sphere_at)
    }

    /// About the Y axis: ring radius 1, tube radius 0.25, `segments` around the ring and
    /// `segments / 2` around the tube.
    pub fn torus(segments: u32) -> Mesh {
        Mesh::grid(segments, (segments / 2).max(3), true, torus_at)
    }

    /// The square [-1, 1]^2 in the XZ plane, normal +Y, as `segments` x `segments` quads.
    pub fn plane(segments: u32) -> Mesh {
        let mut mesh = Mesh::grid(segments, segments, false, plane_at);
        mesh.closed = false;
        mesh
    }

    /// The cube [-1, 1]^3 with 24 vertices: each face its own four, with the face's normal.
    pub fn cube() -> Mesh {
        let mut mesh = Mesh { closed: true, ..Mesh::default() };
        for axis in 0..3 {
            for sign in [1.0, -1.0] {
                let mut n = DVec3::ZERO;
                n[axis] = sign;
                // Tangents with t1 x t2 = n, so the corners below run counter-clockwise about n.
                let helper = if axis == 1 { DVec3::Z } else { DVec3::Y };
                let t1 = helper.cross(n);
                let t2 = n.cross(t1);
                let base = mesh.positions.len() as u32;
                for (a, b) in [(-1.0, -1.0), (1.0, -1.0), (1.0, 1.0), (-1.0, 1.0)] {
                    mesh.push_vertex(n + t1 * a + t2 * b, n);
                }
                mesh.push_oriented_triangle([base, base + 1, base + 2]);
                mesh.push_oriented_triangle([base, base + 2, base + 3]);
            }
        }
        mesh
    }

    /// A (columns + 1) x (rows + 1) vertex grid over u, v in [0, 1], with two triangles per cell,
    /// each wound so that its geometric normal agrees with its vertex normals. Cells that collapse
    /// to a point on one side (a sphere's poles) give one triangle, not a degenerate pair. Both
    /// triangles of a cell start at the same corner: the cells of the sphere, the torus and the
    /// plane are planar (isosceles trapezoids), each one polygon, so flat shading (evaluated at a
    /// triangle's first vertex) gives a cell one colour, as the cube's faces get, and never the
    /// colour of a far corner to a sliver beside its neighbour (a sphere scaled [1e-4, 1, 1e4]).
    fn grid(columns: u32, rows: u32, closed: bool, f: impl Fn(f64, f64) -> (DVec3, DVec3)) -> Mesh {
        let columns = columns.max(1);
        let rows = rows.max(1);
        let mut mesh = Mesh { closed, ..Mesh::default() };
        for row in 0..=rows {
            for column in 0..=columns {
                let (p, n) = f(column as f64 / columns as f64, row as f64 / rows as f64);
                mesh.push_vertex(p, n);
            }
        }
        let at = |column: u32, row: u32| row * (columns + 1) + column;
        for row in 0..rows {
            for column in 0..columns {
                let (a, b) = (at(column, row), at(column + 1, row));
                let (c, d) = (at(column, row + 1), at(column + 1, row + 1));
                mesh.push_oriented_triangle([b, a, c]);
                mesh.push_oriented_triangle([b, c, d]);
            }
        }
        mesh
    }

    fn push_vertex(&mut self, p: DVec3, n: DVec3) {
        self.positions.push(p.as_vec3().to_array());
        self.normals.push(n.normalize().as_vec3().to_array());
    }

    fn push_oriented_triangle(&mut self, [a, b, c]: [u32; 3]) {
        let p = |i: u32| DVec3::from_array(self.positions[i as usize].map(f64::from));
        let n = |i: u32| DVec3::from_array(self.normals[i as usize].map(f64::from));
        let face = (p(b) - p(a)).cross(p(c) - p(a));
        if face.length_squared() < 1e-20 {
            return; // degenerate (a pole)
        }
        if face.dot(n(a) + n(b) + n(c)) >= 0.0 {
            self.indices.extend([a, b, c]);
        } else {
            self.indices.extend([a, c, b]);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn check_outward(mesh: &Mesh, centre_of: impl Fn(DVec3) -> DVec3) {
        for t in mesh.indices.chunks(3) {
            let p: Vec<DVec3> = t.iter().map(|&i| DVec3::from_array(mesh.positions[i as usize].map(f64::from))).collect();
            let face = (p[1] - p[0]).cross(p[2] - p[0]);
            let centroid = (p[0] + p[1] + p[2]) / 3.0;
            assert!(face.length() > 0.0, "degenerate triangle {t:?}");
            assert!(face.dot(centroid - centre_of(centroid)) > 0.0, "triangle {t:?} winds inward");
        }
    }

    #[test]
    fn a_mesh_source_knows_whether_its_mesh_is_closed() {
        use crate::scene::MeshSource;
        for (source, mesh) in [
            (MeshSource::Sphere, Mesh::sphere(8)),
            (MeshSource::Cube, Mesh::cube()),
            (MeshSource::Plane, Mesh::plane(2)),
            (MeshSource::Torus, Mesh::torus(8)),
        ] {
            assert_eq!(source.closed(), mesh.closed, "{}", source.name());
        }
    }

    #[test]
    fn sphere_counts_and_winding() {
        let m = Mesh::sphere(16);
        assert_eq!(m.positions.len(), 17 * 9);
        // 8 stacks x 16 slices x 2, less one triangle per slice at each pole.
        assert_eq!(m.triangle_count(), 16 * 8 * 2 - 2 * 16);
        check_outward(&m, |_| DVec3::ZERO);
        for (p, n) in m.positions.iter().zip(&m.normals) {
            assert!((DVec3::from_array(p.map(f64::from)).length() - 1.0).abs() < 1e-6);
            assert!((DVec3::from_array(n.map(f64::from)) - DVec3::from_array(p.map(f64::from))).length() < 1e-6);
        }
    }

    #[test]
    fn cube_has_24_vertices_and_outward_faces() {
        let m = Mesh::cube();
        assert_eq!(m.positions.len(), 24);
        assert_eq!(m.triangle_count(), 12);
        check_outward(&m, |_| DVec3::ZERO);
        for p in &m.positions {
            assert!(p.iter().all(|c| c.abs() == 1.0), "{p:?}");
        }
    }

    #[test]
    fn plane_faces_up() {
        let m = Mesh::plane(3);
        assert_eq!(m.positions.len(), 16);
        assert_eq!(m.triangle_count(), 18);
        check_outward(&m, |c| c - DVec3::Y);
    }

    #[test]
    fn torus_winds_outward_from_the_tube() {
        let m = Mesh::torus(24);
        check_outward(&m, |c| DVec3::new(c.x, 0.0, c.z).normalize());
    }
}
