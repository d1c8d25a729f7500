//! Closest-point projection onto a polygon mesh (through its fan triangles),
//! accelerated by an R*-tree (`rstar`).
//!
//! Every root binding in Tuft (sim guides, style guides, render hairs) goes
//! through [`ClosestPoint::project`], so all of them locate points on the
//! surface the same way.

use super::PolyMesh;
use glam::DVec3;
use rstar::{PointDistance, RTree, RTreeObject, AABB};

/// Where a point lands on the mesh.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SurfacePoint {
    /// Fan triangle index (see [`PolyMesh::triangles`]).
    pub triangle: u32,
    /// Barycentric weights of the triangle's second and third vertex.
    pub u: f64,
    pub v: f64,
    /// The closest point itself.
    pub point: DVec3,
    /// Distance from the query to `point`.
    pub distance: f64,
}

struct Tri {
    index: u32,
    a: DVec3,
    b: DVec3,
    c: DVec3,
}

impl RTreeObject for Tri {
    type Envelope = AABB<[f64; 3]>;
    fn envelope(&self) -> Self::Envelope {
        let lo = self.a.min(self.b).min(self.c);
        let hi = self.a.max(self.b).max(self.c);
        AABB::from_corners(lo.to_array(), hi.to_array())
    }
}

impl PointDistance for Tri {
    fn distance_2(&self, p: &[f64; 3]) -> f64 {
        let (q, _, _) = closest_on_triangle(DVec3::from_array(*p), self.a, self.b, self.c);
        q.distance_squared(DVec3::from_array(*p))
    }
}

/// Closest point of triangle `abc` to `p`, with barycentric `(u, v)` of `b`, `c`
/// (Ericson, Real-Time Collision Detection, §5.1.5).
pub fn closest_on_triangle(p: DVec3, a: DVec3, b: DVec3, c: DVec3) -> (DVec3, f64, f64) {
    let ab = b - a;
    let ac = c - a;
    let ap = p - a;
    let d1 = ab.dot(ap);
    let d2 = ac.dot(ap);
    if d1 <= 0.0 && d2 <= 0.0 {
        return (a, 0.0, 0.0);
    }
    let bp = p - b;
    let d3 = ab.dot(bp);
    let d4 = ac.dot(bp);
    if d3 >= 0.0 && d4 <= d3 {
        return (b, 1.0, 0.0);
    }
    let vc = d1 * d4 - d3 * d2;
    if vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0 {
        let t = d1 / (d1 - d3);
        return (a + ab * t, t, 0.0);
    }
    let cp = p - c;
    let d5 = ab.dot(cp);
    let d6 = ac.dot(cp);
    if d6 >= 0.0 && d5 <= d6 {
        return (c, 0.0, 1.0);
    }
    let vb = d5 * d2 - d1 * d6;
    if vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0 {
        let t = d2 / (d2 - d6);
        return (a + ac * t, 0.0, t);
    }
    let va = d3 * d6 - d5 * d4;
    if va <= 0.0 && (d4 - d3) >= 0.0 && (d5 - d6) >= 0.0 {
        let t = (d4 - d3) / ((d4 - d3) + (d5 - d6));
        return (b + (c - b) * t, 1.0 - t, t);
    }
    let denom = 1.0 / (va + vb + vc);
    let v = vb * denom;
    let w = vc * denom;
    (a + ab * v + ac * w, v, w)
}

/// A prebuilt closest-point structure over a mesh.
pub struct ClosestPoint {
    tree: RTree<Tri>,
}

impl ClosestPoint {
    pub fn new(mesh: &PolyMesh) -> Self {
        let tris = mesh
            .triangles()
            .iter()
            .enumerate()
            .map(|(i, &[a, b, c])| Tri {
                index: i as u32,
                a: mesh.position(a),
                b: mesh.position(b),
                c: mesh.position(c),
            })
            .collect();
        Self {
            tree: RTree::bulk_load(tris),
        }
    }

    /// Projects `p` onto the closest point of the mesh.
    pub fn project(&self, p: DVec3) -> Option<SurfacePoint> {
        let tri = self.tree.nearest_neighbor(p.to_array())?;
        let (q, u, v) = closest_on_triangle(p, tri.a, tri.b, tri.c);
        Some(SurfacePoint {
            triangle: tri.index,
            u,
            v,
            point: q,
            distance: q.distance(p),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rng::Rng;

    fn brute(mesh: &PolyMesh, p: DVec3) -> f64 {
        mesh.triangles()
            .iter()
            .map(|&[a, b, c]| {
                let (q, _, _) =
                    closest_on_triangle(p, mesh.position(a), mesh.position(b), mesh.position(c));
                q.distance(p)
            })
            .fold(f64::INFINITY, f64::min)
    }

    #[test]
    fn matches_brute_force_on_a_sphere() {
        let mesh = crate::demo::lat_long_mesh(24, 16, |u, v| {
            let (th, ph) = (u * std::f64::consts::TAU, v * std::f64::consts::PI);
            DVec3::new(ph.sin() * th.cos(), ph.cos(), ph.sin() * th.sin())
        });
        let cp = ClosestPoint::new(&mesh);
        let mut rng = Rng::new(42);
        for _ in 0..300 {
            let p = DVec3::new(
                rng.range(-2.0, 2.0),
                rng.range(-2.0, 2.0),
                rng.range(-2.0, 2.0),
            );
            let s = cp.project(p).unwrap();
            let b = brute(&mesh, p);
            assert!(
                (s.distance - b).abs() < 1e-12,
                "seed 42: {p} {} vs {b}",
                s.distance
            );
            let q = mesh.triangle_point(s.triangle as usize, s.u, s.v);
            assert!(q.distance(s.point) < 1e-12);
            assert!(s.u >= -1e-12 && s.v >= -1e-12 && s.u + s.v <= 1.0 + 1e-12);
        }
    }

    #[test]
    fn points_on_the_surface_project_to_themselves() {
        let a = DVec3::ZERO;
        let b = DVec3::X;
        let c = DVec3::Y;
        let (q, u, v) = closest_on_triangle(DVec3::new(0.25, 0.25, 0.0), a, b, c);
        assert!((q - DVec3::new(0.25, 0.25, 0.0)).length() < 1e-15);
        assert!((u - 0.25).abs() < 1e-15 && (v - 0.25).abs() < 1e-15);
        let (q, _, _) = closest_on_triangle(DVec3::new(0.25, 0.25, 3.0), a, b, c);
        assert!((q - DVec3::new(0.25, 0.25, 0.0)).length() < 1e-15);
    }
}
