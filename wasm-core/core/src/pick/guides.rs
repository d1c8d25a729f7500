//! Guide curves (sim and style) cut into chunks of [`SEGMENTS_PER_CHUNK`]
//! segments, one BVH per layer over the chunks' boxes.
use super::bvh::{Aabb, Bvh};
use super::query::*;
use super::*;
use glam::Vec3;

/// Guide curves of one layer (sim guides, or style guides) with their BVH.
#[derive(Clone, Debug, Default)]
pub(super) struct Curves {
    pub(super) offsets: Vec<u32>,
    pub(super) points: Vec<Vec3>,
    /// (curve, first point) per chunk.
    pub(super) chunks: Vec<(u32, u32)>,
    pub(super) bvh: Bvh,
    /// Every chunk's box is stale.
    pub(super) dirty: bool,
    /// Curves whose points changed since the last refit (their chunks alone are refitted).
    pub(super) dirty_rows: Vec<u32>,
}

pub(super) fn to_vec3(xyz: &[f32]) -> Vec<Vec3> {
    xyz.chunks_exact(3)
        .map(|p| Vec3::new(p[0], p[1], p[2]))
        .collect()
}

impl Curves {
    pub(super) fn new(offsets: Vec<u32>, points: Vec<Vec3>) -> Curves {
        let mut chunks = Vec::new();
        for c in 0..offsets.len().saturating_sub(1) {
            let (s, e) = (offsets[c], offsets[c + 1]);
            let mut f = s;
            while f + 1 < e {
                chunks.push((c as u32, f));
                f += SEGMENTS_PER_CHUNK as u32;
            }
        }
        let mut out = Curves {
            offsets,
            points,
            chunks,
            bvh: Bvh::default(),
            dirty: false,
            dirty_rows: Vec::new(),
        };
        let boxes: Vec<Aabb> = (0..out.chunks.len() as u32)
            .map(|i| out.chunk_box(i))
            .collect();
        out.bvh = Bvh::build(&boxes);
        out
    }

    pub(super) fn curve_count(&self) -> usize {
        self.offsets.len().saturating_sub(1)
    }

    /// Points `first..=last` of a chunk.
    pub(super) fn chunk_range(&self, i: u32) -> (usize, usize) {
        let (c, f) = self.chunks[i as usize];
        let end = self.offsets[c as usize + 1] as usize;
        (f as usize, (f as usize + SEGMENTS_PER_CHUNK).min(end - 1))
    }

    pub(super) fn chunk_box(&self, i: u32) -> Aabb {
        let (a, b) = self.chunk_range(i);
        let mut bx = Aabb::EMPTY;
        for p in &self.points[a..=b] {
            bx.grow(*p);
        }
        bx
    }

    pub(super) fn refit(&mut self) {
        if self.dirty {
            let mut bvh = std::mem::take(&mut self.bvh);
            bvh.refit(|i| self.chunk_box(i));
            self.bvh = bvh;
            self.dirty = false;
            self.dirty_rows.clear();
        } else if !self.dirty_rows.is_empty() {
            // A brush step's rows: the leaves of their chunks (chunks are in curve order).
            let mut leaves = Vec::new();
            for &c in &self.dirty_rows {
                let first = self.chunks.partition_point(|&(k, _)| k < c);
                for i in first..self.chunks.len() {
                    if self.chunks[i].0 != c {
                        break;
                    }
                    leaves.push(self.bvh.leaf_of(i as u32));
                }
            }
            leaves.sort_unstable();
            leaves.dedup();
            let mut bvh = std::mem::take(&mut self.bvh);
            bvh.refit_leaves(&leaves, |i| self.chunk_box(i));
            self.bvh = bvh;
            self.dirty_rows.clear();
        }
    }

    pub(super) fn set_points(
        &mut self,
        points: &[f32],
        what: &'static str,
    ) -> Result<(), GroomError> {
        let expected = 3 * self.points.len();
        if points.len() != expected {
            return Err(GroomError::LengthMismatch {
                what,
                expected,
                got: points.len(),
            });
        }
        check_finite(points, what)?;
        for (p, q) in self.points.iter_mut().zip(points.chunks_exact(3)) {
            *p = Vec3::new(q[0], q[1], q[2]);
        }
        self.dirty = true;
        Ok(())
    }
}

impl Curves {
    /// Every segment of chunk `i` within the probe's radius.
    pub(super) fn prim_segments(
        &self,
        probe: &Probe,
        i: u32,
        kind: CurveKind,
        layer: u32,
        stats: &mut PickStats,
        f: &mut impl FnMut(Candidate),
    ) {
        let (a, b) = self.chunk_range(i);
        let curve = self.chunks[i as usize].0;
        let mut ca = probe.clip(self.points[a]);
        for s in a..b {
            stats.segments += 1;
            let cb = probe.clip(self.points[s + 1]);
            if let Some((d, depth, point)) =
                probe.segment_clip(self.points[s], self.points[s + 1], ca, cb)
            {
                f(Candidate {
                    kind,
                    layer,
                    index: curve,
                    distance: d,
                    depth,
                    point,
                });
            }
            ca = cb;
        }
    }
}
