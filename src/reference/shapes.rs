//! Rays against the built-in shapes themselves, in object space and in f64: the unit sphere, the
//! square [-1, 1]^2 of the XZ plane, the cube [-1, 1]^3 and the torus about Y (its ring and
//! tube radii `scene::builtin`'s), the shapes the built-in meshes tessellate.

use glam::DVec3;

use crate::mesh::Mesh;
use crate::scene::MeshSource;
use crate::scene::builtin::{TORUS_RING as RING, TORUS_TUBE as TUBE};

/// Where the ray `o + t d` meets a shape.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct ShapeHit {
    pub t: f64,
    /// Outward normal in object space (any length).
    pub normal: DVec3,
    /// Which smooth piece of the surface: the cube's face (0..6); 0 for the others.
    pub patch: u8,
    /// For a triangle, the side its winding makes the front (its geometric normal), which
    /// decides facing as on the GPU; for the smooth shapes, the normal decides.
    pub front: Option<DVec3>,
    /// A glTF mesh's vertex colour there, interpolated.
    pub colour: Option<DVec3>,
}

/// Every point where the ray `o + t d` (any t) meets the shape, in no particular order.
pub(crate) fn intersect(shape: &MeshSource, o: DVec3, d: DVec3, hits: &mut Vec<ShapeHit>) {
    hits.clear();
    match shape {
        MeshSource::Sphere => sphere(o, d, hits),
        MeshSource::Plane => plane(o, d, hits),
        MeshSource::Cube => cube(o, d, hits),
        MeshSource::Torus => torus(o, d, hits),
        MeshSource::Model(data) => triangles(&data.mesh, o, d, hits),
    }
}

/// A glTF mesh has no surface beyond its triangles: each hit with the normal interpolated
/// from its vertices, as the GPU interpolates it (Moller-Trumbore in f64); one smooth patch.
fn triangles(mesh: &Mesh, o: DVec3, d: DVec3, hits: &mut Vec<ShapeHit>) {
    let p = |i: u32| DVec3::from_array(mesh.positions[i as usize].map(f64::from));
    let n = |i: u32| DVec3::from_array(mesh.normals[i as usize].map(f64::from));
    for t in mesh.indices.chunks_exact(3) {
        let corners = [p(t[0]), p(t[1]), p(t[2])];
        let Some((depth, u, v)) = super::rays::triangle_plane(o, d, corners).filter(|&(_, u, v)| super::rays::inside(u, v)) else {
            continue;
        };
        let normal = n(t[0]) * (1.0 - u - v) + n(t[1]) * u + n(t[2]) * v;
        let c = |i: u32| DVec3::from_array(mesh.colours[i as usize].map(f64::from));
        let colour = (!mesh.colours.is_empty()).then(|| c(t[0]) * (1.0 - u - v) + c(t[1]) * u + c(t[2]) * v);
        let front = (corners[1] - corners[0]).cross(corners[2] - corners[0]);
        hits.push(ShapeHit { t: depth, normal, patch: 0, front: Some(front), colour });
    }
}

fn sphere(o: DVec3, d: DVec3, hits: &mut Vec<ShapeHit>) {
    // |o + t d|^2 = 1: a t^2 + 2 b t + c = 0, solved without cancellation.
    let (a, b, c) = (d.dot(d), o.dot(d), o.dot(o) - 1.0);
    let discriminant = b * b - a * c;
    if discriminant < 0.0 || a == 0.0 {
        return;
    }
    let q = -(b + discriminant.sqrt().copysign(b));
    for t in [q / a, if q != 0.0 { c / q } else { q / a }] {
        hits.push(ShapeHit { t, normal: o + t * d, patch: 0, front: None, colour: None });
    }
}

fn plane(o: DVec3, d: DVec3, hits: &mut Vec<ShapeHit>) {
    if d.y == 0.0 {
        return;
    }
    let t = -o.y / d.y;
    let p = o + t * d;
    if p.x.abs() <= 1.0 && p.z.abs() <= 1.0 {
        hits.push(ShapeHit { t, normal: DVec3::Y, patch: 0, front: None, colour: None });
    }
}

fn cube(o: DVec3, d: DVec3, hits: &mut Vec<ShapeHit>) {
    // Slabs: the ray is inside the cube between the latest entry and the earliest exit.
    let (mut enter, mut exit) = ((f64::NEG_INFINITY, 0), (f64::INFINITY, 0));
    for axis in 0..3 {
        if d[axis] == 0.0 {
            if o[axis].abs() > 1.0 {
                return;
            }
            continue;
        }
        let (t1, t2) = ((-1.0 - o[axis]) / d[axis], (1.0 - o[axis]) / d[axis]);
        let (near, far) = (t1.min(t2), t1.max(t2));
        if near > enter.0 {
            enter = (near, axis);
        }
        if far < exit.0 {
            exit = (far, axis);
        }
    }
    if enter.0 > exit.0 || !enter.0.is_finite() {
        return;
    }
    for ((t, axis), sign) in [(enter, -1.0), (exit, 1.0)] {
        // Entering through a face means moving against its outward normal.
        let mut normal = DVec3::ZERO;
        normal[axis] = sign * d[axis].signum();
        let patch = 2 * axis as u8 + (normal[axis] < 0.0) as u8;
        hits.push(ShapeHit { t, normal, patch, front: None, colour: None });
    }
}

fn torus(o: DVec3, d: DVec3, hits: &mut Vec<ShapeHit>) {
    // Work along the unit direction from the point nearest the centre, so the quartic's
    // coefficients stay small however far the eye is: p = o0 + s u.
    let length = d.length();
    if length == 0.0 {
        return;
    }
    let u = d / length;
    let t0 = -o.dot(u);
    let o0 = o + t0 * u;
    let bound = RING + TUBE;
    let miss2 = o0.length_squared();
    if miss2 > bound * bound {
        return;
    }
    let half = (bound * bound - miss2).sqrt();
    // (|p|^2 + R^2 - r^2)^2 = 4 R^2 (p_x^2 + p_z^2), with |u| = 1.
    let (r2, ring2) = (TUBE * TUBE, RING * RING);
    let b = o0.dot(u);
    let k = miss2 + ring2 - r2;
    let (uxz, ouxz, oxz) = (u.x * u.x + u.z * u.z, o0.x * u.x + o0.z * u.z, o0.x * o0.x + o0.z * o0.z);
    let quartic = [
        k * k - 4.0 * ring2 * oxz,
        4.0 * b * k - 8.0 * ring2 * ouxz,
        4.0 * b * b + 2.0 * k - 4.0 * ring2 * uxz,
        4.0 * b,
        1.0,
    ];
    for s in real_roots(&quartic, -half, half) {
        let p = o0 + s * u;
        let around = DVec3::new(p.x, 0.0, p.z);
        let centre = around * (RING / around.length());
        hits.push(ShapeHit { t: (t0 + s) / length, normal: p - centre, patch: 0, front: None, colour: None });
    }
}

/// Horner's rule for `c[0] + c[1] x + c[2] x^2 + ...`.
fn eval(c: &[f64], x: f64) -> f64 {
    c.iter().rev().fold(0.0, |acc, &k| acc * x + k)
}

/// The real roots in [lo, hi] of the polynomial with coefficients `c` (lowest first), ascending.
/// Between consecutive roots of the derivative the polynomial is monotonic, so each sign change
/// there holds exactly one root, found by bisection to the last bit; a root where the polynomial
/// only touches zero (a ray tangent to the surface) counts when it evaluates to exactly 0.
pub(crate) fn real_roots(c: &[f64], lo: f64, hi: f64) -> Vec<f64> {
    let degree = c.len().saturating_sub(1);
    if degree == 0 {
        return Vec::new();
    }
    let derivative: Vec<f64> = c.iter().enumerate().skip(1).map(|(i, &k)| i as f64 * k).collect();
    let mut points = vec![lo];
    points.extend(real_roots(&derivative, lo, hi));
    points.push(hi);
    let mut roots: Vec<f64> = Vec::new();
    for pair in points.windows(2) {
        let (mut a, mut b) = (pair[0], pair[1]);
        let (fa, fb) = (eval(c, a), eval(c, b));
        if fa == 0.0 {
            if roots.last() != Some(&a) {
                roots.push(a);
            }
            continue;
        }
        if fa.signum() == fb.signum() || fb == 0.0 {
            continue;
        }
        let a_negative = fa < 0.0;
        loop {
            let mid = 0.5 * (a + b);
            if mid <= a || mid >= b {
                break;
            }
            if (eval(c, mid) < 0.0) == a_negative {
                a = mid;
            } else {
                b = mid;
            }
        }
        roots.push(0.5 * (a + b));
    }
    if eval(c, hi) == 0.0 && roots.last() != Some(&hi) {
        roots.push(hi);
    }
    roots
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn roots_of_a_quartic_with_four_real_roots() {
        // (x + 3)(x + 1)(x - 0.5)(x - 2) = x^4 + 1.5 x^3 - 6 x^2 - 3.5 x + 3
        let c = [3.0, -3.5, -6.0, 1.5, 1.0];
        let roots = real_roots(&c, -10.0, 10.0);
        let want = [-3.0, -1.0, 0.5, 2.0];
        assert_eq!(roots.len(), 4, "{roots:?}");
        for (r, w) in roots.iter().zip(want) {
            assert!((r - w).abs() < 1e-14, "{roots:?}");
        }
        assert_eq!(real_roots(&c, -0.9, 0.4), Vec::<f64>::new());
    }

    #[test]
    fn a_ray_through_the_torus_meets_it_four_times() {
        let mut hits = Vec::new();
        intersect(&MeshSource::Torus, DVec3::new(-3.0, 0.0, 0.0), DVec3::X, &mut hits);
        let mut ts: Vec<f64> = hits.iter().map(|h| h.t).collect();
        ts.sort_by(f64::total_cmp);
        let want = [3.0 - 1.25, 3.0 - 0.75, 3.0 + 0.75, 3.0 + 1.25];
        assert_eq!(ts.len(), 4, "{ts:?}");
        for (t, w) in ts.iter().zip(want) {
            assert!((t - w).abs() < 1e-12, "{ts:?}");
        }
        // The first hit's normal points back at the ray (outward, -X).
        let first = hits.iter().min_by(|a, b| a.t.total_cmp(&b.t)).unwrap();
        assert!((first.normal.normalize() - DVec3::NEG_X).length() < 1e-12);
    }

    #[test]
    fn torus_hits_lie_on_the_surface_for_many_rays() {
        let mut hits = Vec::new();
        for i in 0..200 {
            let a = i as f64 * 0.137;
            let o = DVec3::new(3.0 * a.cos(), 0.7 * (a * 1.3).sin(), 3.0 * a.sin());
            let d = (DVec3::new(0.2 * (a * 2.1).cos(), 0.1 * a.sin(), 0.0) - o).normalize();
            intersect(&MeshSource::Torus, o, d, &mut hits);
            for h in &hits {
                let p = o + h.t * d;
                let tube = ((p.x * p.x + p.z * p.z).sqrt() - RING).hypot(p.y);
                assert!((tube - TUBE).abs() < 1e-12, "ray {i}: distance {tube}");
            }
        }
    }

    #[test]
    fn cube_faces_and_sphere_roots() {
        let mut hits = Vec::new();
        intersect(&MeshSource::Cube, DVec3::new(0.2, 0.3, 5.0), DVec3::NEG_Z, &mut hits);
        assert_eq!(hits.len(), 2);
        assert_eq!((hits[0].t, hits[0].normal, hits[0].patch), (4.0, DVec3::Z, 4));
        assert_eq!((hits[1].t, hits[1].normal), (6.0, DVec3::NEG_Z));
        intersect(&MeshSource::Sphere, DVec3::new(0.0, 0.0, 5.0), DVec3::new(0.0, 0.0, -2.0), &mut hits);
        let mut ts: Vec<f64> = hits.iter().map(|h| h.t).collect();
        ts.sort_by(f64::total_cmp);
        assert_eq!(ts, [2.0, 3.0]);
        intersect(&MeshSource::Plane, DVec3::new(0.5, 1.0, 0.5), DVec3::new(0.0, -1.0, 0.0), &mut hits);
        assert_eq!((hits.len(), hits[0].t), (1, 1.0));
        intersect(&MeshSource::Plane, DVec3::new(1.5, 1.0, 0.5), DVec3::new(0.0, -1.0, 0.0), &mut hits);
        assert!(hits.is_empty());
    }
}
