//! Closest-point projection onto a polygon mesh (through its fan triangles),
//! accelerated by a bounding-volume hierarchy.
//!
//! Every root binding in Tuft (sim guides, style guides, render hairs) goes
//! through [`ClosestPoint::project`], so all of them locate points on the
//! surface the same way.

use super::PolyMesh;
use crate::pick::bvh::{Aabb, Bvh};
use glam::{DVec3, Vec3};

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

/// A prebuilt closest-point structure over a mesh: a bounding-volume
/// hierarchy over its fan triangles ([`Bvh`], built once), searched nearer
/// boxes first. It answers exactly the nearest triangle; it replaced an
/// R*-tree (`rstar`'s nearest neighbour, a heap of boxes), which took 2.7
/// times as long in the wasm build, where the floor's exact queries were
/// two fifths of a mover update.
pub struct ClosestPoint {
    bvh: Bvh,
    corners: Vec<[DVec3; 3]>,
    /// Per triangle: a point of it, its unit normal and how far the
    /// computed normal may be off it (zero normal for a sliver). The distance
    /// to the plane, less that error times the distance to the point, bounds
    /// the distance to the triangle from below, for a few operations.
    planes: Vec<Plane>,
}

#[derive(Clone, Copy)]
struct Plane {
    m: DVec3,
    n: DVec3,
    off: f64,
}

/// How much farther than the best a plane must be before its triangle is
/// passed over: far more than the rounding of the triangle's distance, so
/// that the plane test never passes over a triangle the full test would
/// have taken (ties included).
const PLANE_MARGIN: f64 = 1e-9;

/// Triangle `abc`'s [`Plane`]: through its centroid, with the error of its
/// unit normal from rounding, which grows as the triangle thins (`ε / sin`
/// of its angle at `a`); a triangle too thin for a normal (or degenerate)
/// gets none, and is always tested in full.
fn plane_of(a: DVec3, b: DVec3, c: DVec3) -> Plane {
    let m = (a + b + c) / 3.0;
    let (ab, ac) = (b - a, c - a);
    let cross = ab.cross(ac);
    let area2 = cross.length();
    let sin = area2 / (ab.length() * ac.length());
    if !(sin >= 1e-6) {
        return Plane {
            m,
            n: DVec3::ZERO,
            off: f64::INFINITY,
        };
    }
    Plane {
        m,
        n: cross / area2,
        off: 64.0 * f64::EPSILON * (1.0 + 1.0 / sin),
    }
}

/// `x` as an f32 no greater (`up`: no less) than it: moved out by a
/// millionth first, far more than an f32's rounding.
fn to_f32(x: f64, up: bool) -> f32 {
    let margin = x.abs() * 1e-6 + 1e-30;
    (if up { x + margin } else { x - margin }) as f32
}

/// The squared distance from `p` to box `b` (0 inside), a lower bound of
/// the squared distance to anything in it.
fn box_distance_2(b: &Aabb, p: DVec3) -> f64 {
    let (lo, hi) = (b.min.as_dvec3(), b.max.as_dvec3());
    let d = (lo - p).max(p - hi).max(DVec3::ZERO);
    d.length_squared()
}

impl ClosestPoint {
    pub fn new(mesh: &PolyMesh) -> Self {
        let corners: Vec<[DVec3; 3]> = mesh
            .triangles()
            .iter()
            .map(|&[a, b, c]| [mesh.position(a), mesh.position(b), mesh.position(c)])
            .collect();
        // Boxes in f32 rounded outward, so each still holds its triangle.
        let boxes: Vec<Aabb> = corners
            .iter()
            .map(|&[a, b, c]| {
                let (lo, hi) = (a.min(b).min(c), a.max(b).max(c));
                Aabb {
                    min: Vec3::new(
                        to_f32(lo.x, false),
                        to_f32(lo.y, false),
                        to_f32(lo.z, false),
                    ),
                    max: Vec3::new(to_f32(hi.x, true), to_f32(hi.y, true), to_f32(hi.z, true)),
                }
            })
            .collect();
        let planes = corners.iter().map(|&[a, b, c]| plane_of(a, b, c)).collect();
        Self {
            bvh: Bvh::build(&boxes),
            corners,
            planes,
        }
    }

    /// Projects `p` onto the closest point of the mesh.
    pub fn project(&self, p: DVec3) -> Option<SurfacePoint> {
        if !p.is_finite() {
            return None;
        }
        let (t, _) = self.bvh.nearest(
            |b| box_distance_2(b, p),
            |t, best| {
                // A point deep under a surface is near many triangles' boxes
                // but far from most of their planes.
                let Plane { m, n, off } = self.planes[t as usize];
                let q = p - m;
                let (h, most) = (n.dot(q), best * (1.0 + PLANE_MARGIN));
                if h * h > most {
                    // Far enough from the computed plane: from the exact one too?
                    let below = h.abs() - off * q.length();
                    if below > 0.0 && below * below > most {
                        return f64::INFINITY;
                    }
                }
                let [a, b, c] = self.corners[t as usize];
                closest_on_triangle(p, a, b, c).0.distance_squared(p)
            },
        )?;
        let [a, b, c] = self.corners[t as usize];
        let (q, u, v) = closest_on_triangle(p, a, b, c);
        Some(SurfacePoint {
            triangle: t,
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

    /// A nasty head with every defect, repaired as an import repairs it, and its query.
    fn nasty(u: usize, v: usize, seed: u64) -> (PolyMesh, ClosestPoint) {
        use crate::mesh::nasty::{nasty_head, Defect};
        let r = nasty_head(u, v, &Defect::ALL, seed);
        let (mesh, _) = PolyMesh::repaired(r.offsets, r.vertices, r.positions).unwrap();
        let cp = ClosestPoint::new(&mesh);
        (mesh, cp)
    }

    #[test]
    fn matches_brute_force_on_nasty_meshes_near_deep_and_far() {
        for seed in 0..4u64 {
            let (mesh, cp) = nasty(20, 14, 40 + seed);
            let (lo, hi) = mesh.bounds();
            let mut rng = Rng::new(seed);
            let mut points: Vec<DVec3> = Vec::new();
            // Inside and around the head, far outside it, on its vertices
            // (ties between the triangles that share one) and its edges' midpoints.
            for _ in 0..300 {
                let t = DVec3::new(rng.uniform(), rng.uniform(), rng.uniform());
                points.push(lo + (hi - lo) * (t * 1.4 - 0.2));
                points.push(lo + (hi - lo) * (t * 40.0 - 20.0));
            }
            for i in (0..mesh.vertex_count()).step_by(7) {
                points.push(mesh.position(i as u32));
            }
            for &[a, b, _] in mesh.triangles().iter().step_by(5) {
                points.push(0.5 * (mesh.position(a) + mesh.position(b)));
            }
            for p in points {
                let s = cp.project(p).unwrap();
                let b = brute(&mesh, p);
                assert!(
                    (s.distance - b).abs() <= 1e-12 * (1.0 + b),
                    "seed {seed}: {p}: {} vs {b}",
                    s.distance
                );
                let q = mesh.triangle_point(s.triangle as usize, s.u, s.v);
                assert!(q.distance(s.point) < 1e-9, "seed {seed}: {p}");
            }
            assert_eq!(cp.project(DVec3::NAN), None);
            assert_eq!(cp.project(DVec3::new(f64::INFINITY, 0.0, 0.0)), None);
        }
    }

    /// The query as it was before the plane test: every triangle in an
    /// opened leaf tested in full.
    fn project_testing_every_triangle(cp: &ClosestPoint, p: DVec3) -> Option<(u32, f64)> {
        cp.bvh.nearest(
            |b| box_distance_2(b, p),
            |t, _| {
                let [a, b, c] = cp.corners[t as usize];
                closest_on_triangle(p, a, b, c).0.distance_squared(p)
            },
        )
    }

    #[test]
    fn the_plane_test_passes_over_no_triangle_the_full_test_would_take() {
        for seed in 0..3u64 {
            let (mesh, cp) = nasty(24, 16, 70 + seed);
            let (lo, hi) = mesh.bounds();
            let mut rng = Rng::new(seed + 5);
            let mut points: Vec<DVec3> = Vec::new();
            // Deep inside (where the test passes over most triangles), around,
            // far out, and on vertices and edges (ties between triangles).
            for _ in 0..400 {
                let t = DVec3::new(rng.uniform(), rng.uniform(), rng.uniform());
                points.push(lo + (hi - lo) * (0.3 + 0.4 * t));
                points.push(lo + (hi - lo) * (t * 1.4 - 0.2));
                points.push(lo + (hi - lo) * (t * 30.0 - 15.0));
            }
            for i in (0..mesh.vertex_count()).step_by(5) {
                points.push(mesh.position(i as u32));
            }
            for &[a, b, c] in mesh.triangles().iter().step_by(3) {
                let (a, b, c) = (mesh.position(a), mesh.position(b), mesh.position(c));
                points.push(0.5 * (a + b));
                // Just off the face, either side: the plane and the triangle agree to rounding.
                let n = (b - a).cross(c - a).normalize_or_zero();
                let m = (a + b + c) / 3.0;
                points.extend([m + n * 1e-9, m - n * 1e-9, m + n * 0.05, m - n * 0.05]);
            }
            for p in points {
                let s = cp.project(p).unwrap();
                let (t, d2) = project_testing_every_triangle(&cp, p).unwrap();
                assert_eq!(s.triangle, t, "seed {seed}: {p}");
                assert_eq!(s.distance, d2.sqrt(), "seed {seed}: {p}");
            }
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
