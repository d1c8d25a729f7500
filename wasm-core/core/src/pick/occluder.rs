//! The scalp as drawn, for occlusion: a point behind it does not count.
use super::bvh::{Aabb, Bvh};
use glam::Vec3;

/// The scalp as drawn, for occlusion.
#[derive(Clone, Debug, Default)]
pub(super) struct Scalp {
    pub(super) positions: Vec<Vec3>,
    pub(super) normals: Vec<Vec3>,
    pub(super) triangles: Vec<[u32; 3]>,
    pub(super) bvh: Bvh,
    pub(super) dirty: bool,
}

impl Scalp {
    pub(super) fn tri_box(&self, t: u32) -> Aabb {
        let [a, b, c] = self.triangles[t as usize];
        let mut bx = Aabb::point(self.positions[a as usize]);
        bx.grow(self.positions[b as usize]);
        bx.grow(self.positions[c as usize]);
        bx
    }
    pub(super) fn refit(&mut self) {
        if self.dirty {
            let mut bvh = std::mem::take(&mut self.bvh);
            bvh.refit(|t| self.tri_box(t));
            self.bvh = bvh;
            self.dirty = false;
        }
    }
    /// Whether the open segment from `o` to just short of `p` crosses a triangle.
    pub(super) fn hides(&self, o: Vec3, p: Vec3) -> bool {
        // The last 0.1 % of the way is left out: a root on the scalp, or a
        // curve lying on it, is not hidden by the triangle it touches.
        let q = o + (p - o) * 0.999;
        !self.bvh.query(
            |b| b.meets_segment(o, q),
            |t| {
                let [a, b, c] = self.triangles[t as usize];
                !segment_hits_triangle(
                    o,
                    q,
                    self.positions[a as usize],
                    self.positions[b as usize],
                    self.positions[c as usize],
                )
            },
        )
    }
}

/// Möller–Trumbore on the segment `o → q`, both sides of the triangle.
pub(super) fn segment_hits_triangle(o: Vec3, q: Vec3, a: Vec3, b: Vec3, c: Vec3) -> bool {
    let d = q - o;
    let e1 = b - a;
    let e2 = c - a;
    let h = d.cross(e2);
    let det = e1.dot(h);
    if det.abs() < 1e-12 {
        return false;
    }
    let f = 1.0 / det;
    let s = o - a;
    let u = f * s.dot(h);
    if !(0.0..=1.0).contains(&u) {
        return false;
    }
    let qv = s.cross(e1);
    let v = f * d.dot(qv);
    if v < 0.0 || u + v > 1.0 {
        return false;
    }
    let t = f * e2.dot(qv);
    (0.0..=1.0).contains(&t)
}
