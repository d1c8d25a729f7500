//! Render hairs grouped for picking: per layer, the hairs on one scalp
//! triangle form a cluster, split along the curve parameter into
//! [`HAIR_CHUNKS`] chunks whose boxes are refitted from the guides' boxes
//! without visiting the hairs (see the module doc of `pick`).
use super::bvh::{Aabb, Bvh};
use super::*;
use super::{guides::*, occluder::*, query::*};
use crate::rotation::shader::{capped_matrix, min_arc_matrix, turn_cap};
use glam::{Mat3, Vec3};

/// Render hairs of one layer that share a root triangle.
#[derive(Clone, Copy, Debug)]
pub(super) struct Cluster {
    /// Range of `Hairs::order`.
    pub(super) start: u32,
    pub(super) end: u32,
    pub(super) triangle: u32,
    /// Range of `Hairs::cluster_guides`.
    pub(super) guides_start: u32,
    pub(super) guides_end: u32,
}

/// Render hairs of one layer, grouped for picking.
#[derive(Clone, Debug, Default)]
pub(super) struct Hairs {
    pub(super) triangle: Vec<u32>,
    pub(super) uv: Vec<[u16; 2]>,
    pub(super) guides: Vec<[u16; K]>,
    pub(super) weights: Vec<[u16; K]>,
    /// The layer-local hair id at each position (the per-hair arrays are in
    /// cluster order: by triangle, then guides, then id).
    pub(super) order: Vec<u32>,
    pub(super) clusters: Vec<Cluster>,
    /// K guide slots per cluster (weight range [0, 0] where no hair uses the slot).
    pub(super) cluster_guides: Vec<u16>,
    /// Per slot: the least and greatest weight among the cluster's hairs.
    pub(super) cluster_weights: Vec<[f32; 2]>,
    /// Per entry of `cluster_guides`: the minimal rotation of the guide's
    /// root normal onto the triangle's middle normal, and a bound on how far
    /// any hair's own rotation (onto its normal) is from it, per unit length.
    pub(super) cluster_rot: Vec<(Mat3, Mat3, f32)>,
    /// Per (guide, chunk): the box of `G(t) − G(0)` over the chunk's
    /// parameter range, and the largest `|G(t) − G(0)|` there.
    pub(super) guide_chunks: Vec<(Aabb, f32)>,
    /// Prim `HAIR_CHUNKS · cluster + chunk`.
    pub(super) bvh: Bvh,
    /// Points per hair the boxes were made for (0: not yet).
    pub(super) bounds_points: u32,
    /// Every box is stale (points of the whole layer, the scalp or the
    /// level of detail changed).
    pub(super) dirty: bool,
    /// Sim guides moved since the boxes were last made exact (a brush
    /// step's rows): only the clusters bound to them are refitted.
    pub(super) dirty_guides: Vec<u32>,
    /// Per sim guide: how far its points moved relative to its root since
    /// the boxes last held them (0 none), for a refit that only grows boxes.
    pub(super) moved_by: Vec<f32>,
    /// The clusters bound to each sim guide (CSR: `guide_clusters_start[g]..[g + 1]`).
    pub(super) guide_clusters_start: Vec<u32>,
    pub(super) guide_clusters: Vec<u32>,
    /// The scalp or the root normals changed: `cluster_rot` is stale.
    pub(super) normals_dirty: bool,
}

/// The parameter range a hair chunk's segments span with `points` points
/// per hair: the segments starting in `[c/C, (c+1)/C)`, to their ends.
pub(super) fn chunk_segments(c: usize, points: u32) -> (u32, u32) {
    let n = (points - 1) as f32;
    let j0 = ((c as f32 / HAIR_CHUNKS as f32) * n).ceil() as u32;
    let j1 = if c + 1 == HAIR_CHUNKS {
        points - 1
    } else {
        (((c + 1) as f32 / HAIR_CHUNKS as f32) * n).ceil() as u32
    };
    // Segments j0..j1 (exclusive), points j0..=j1.
    (j0.min(points - 1), j1.min(points - 1))
}

pub(super) fn build_hairs(
    rh: &RenderHairs,
    s: usize,
    e: usize,
    scalp: &Scalp,
    guides: usize,
) -> Result<Hairs, GroomError> {
    let n = e - s;
    let tris = scalp.triangles.len();
    let mut h = Hairs {
        triangle: rh.triangle[s..e].to_vec(),
        uv: (s..e).map(|i| [rh.uv[2 * i], rh.uv[2 * i + 1]]).collect(),
        guides: (s..e)
            .map(|i| std::array::from_fn(|k| rh.guides[K * i + k]))
            .collect(),
        weights: (s..e)
            .map(|i| std::array::from_fn(|k| rh.weights[K * i + k]))
            .collect(),
        dirty: true,
        normals_dirty: true,
        ..Hairs::default()
    };
    if n == 0 {
        return Ok(h);
    }
    if let Some(&t) = h.triangle.iter().find(|&&t| t as usize >= tris) {
        return Err(GroomError::InvalidParameter {
            name: "render-hair triangle",
            value: t as f64,
            expected: "a triangle of the scalp",
        });
    }
    if let Some(g) = h.guides.iter().flatten().find(|&&g| g as usize >= guides) {
        return Err(GroomError::InvalidParameter {
            name: "render-hair guide",
            value: *g as f64,
            expected: "a sim guide of the hair's layer",
        });
    }
    // Counting sort by triangle (ids ascending within a triangle).
    let mut count = vec![0u32; tris + 1];
    for &t in &h.triangle {
        count[t as usize + 1] += 1;
    }
    for i in 1..=tris {
        count[i] += count[i - 1];
    }
    let mut next = count.clone();
    h.order = vec![0; n];
    for (i, &t) in h.triangle.iter().enumerate() {
        h.order[next[t as usize] as usize] = i as u32;
        next[t as usize] += 1;
    }
    // Within a triangle, hairs bound to the same guides (slot by slot) form
    // a cluster, ids ascending; its box uses each slot's weight range.
    let slots = |i: u32| -> [u16; K] {
        std::array::from_fn(|k| {
            if h.weights[i as usize][k] > 0 {
                h.guides[i as usize][k]
            } else {
                NO_GUIDE
            }
        })
    };
    for t in 0..tris {
        let (a, b) = (count[t] as usize, count[t + 1] as usize);
        if a == b {
            continue;
        }
        let mut run: Vec<u32> = h.order[a..b].to_vec();
        run.sort_unstable_by_key(|&i| (slots(i), i));
        h.order[a..b].copy_from_slice(&run);
        let mut i = a;
        while i < b {
            let key = slots(h.order[i]);
            let mut j = i;
            let mut w = [[f32::INFINITY, f32::NEG_INFINITY]; K];
            while j < b && slots(h.order[j]) == key {
                for (k, r) in w.iter_mut().enumerate() {
                    let x = h.weights[h.order[j] as usize][k] as f32 / 65535.0;
                    r[0] = r[0].min(x);
                    r[1] = r[1].max(x);
                }
                j += 1;
            }
            let gs = h.cluster_guides.len() as u32;
            h.cluster_guides
                .extend(key.map(|g| if g == NO_GUIDE { 0 } else { g }));
            h.cluster_weights.extend_from_slice(&w);
            h.clusters.push(Cluster {
                start: i as u32,
                end: j as u32,
                triangle: t as u32,
                guides_start: gs,
                guides_end: h.cluster_guides.len() as u32,
            });
            i = j;
        }
    }
    h.cluster_rot = vec![(Mat3::IDENTITY, Mat3::IDENTITY, 0.0); h.cluster_guides.len()];
    // Guide → clusters, for partial refits.
    let mut start = vec![0u32; guides + 1];
    let used = |e: usize| h.cluster_weights[e][1] > 0.0;
    for e in 0..h.cluster_guides.len() {
        if used(e) {
            start[h.cluster_guides[e] as usize + 1] += 1;
        }
    }
    for g in 0..guides {
        start[g + 1] += start[g];
    }
    let mut fill = start.clone();
    h.guide_clusters = vec![0; start[guides] as usize];
    for (ci, c) in h.clusters.iter().enumerate() {
        for e in c.guides_start as usize..c.guides_end as usize {
            if used(e) {
                let g = h.cluster_guides[e] as usize;
                h.guide_clusters[fill[g] as usize] = ci as u32;
                fill[g] += 1;
            }
        }
    }
    h.guide_clusters_start = start;
    // The per-hair arrays in cluster order: a cluster's hairs are adjacent
    // in memory (picks visit them together); `order` maps back to ids.
    h.triangle = h.order.iter().map(|&i| h.triangle[i as usize]).collect();
    h.uv = h.order.iter().map(|&i| h.uv[i as usize]).collect();
    h.guides = h.order.iter().map(|&i| h.guides[i as usize]).collect();
    h.weights = h.order.iter().map(|&i| h.weights[i as usize]).collect();
    // Topology only: the boxes are made at the first refit.
    let placeholder: Vec<Aabb> = h
        .clusters
        .iter()
        .flat_map(|c| std::iter::repeat_n(scalp.tri_box(c.triangle), HAIR_CHUNKS))
        .collect();
    h.bvh = Bvh::build(&placeholder);
    Ok(h)
}

impl Hairs {
    /// Brings the boxes up to date for hairs of `points` points. After a
    /// brush step that is all `exact` asks for: without it, the boxes bound
    /// to the moved guides are only grown by how far those guides moved (a
    /// pick stays exact; its boxes are a little looser until an exact refit,
    /// which the worker makes when idle).
    pub(super) fn refit(
        &mut self,
        sim: &Curves,
        normals: &[Vec3],
        scalp: &Scalp,
        points: u32,
        exact: bool,
    ) {
        if self.clusters.is_empty() {
            return;
        }
        let full = self.dirty || self.normals_dirty || self.bounds_points != points;
        if !full && !exact {
            self.grow_for_moved();
            return;
        }
        if !full {
            self.moved_by.iter_mut().for_each(|m| *m = 0.0);
            if self.dirty_guides.is_empty() {
                return;
            }
            // A few sim guides moved: their chunk boxes, then the leaves of
            // the clusters bound to them.
            let mut guides = std::mem::take(&mut self.dirty_guides);
            guides.sort_unstable();
            guides.dedup();
            let mut leaves = Vec::new();
            for &g in &guides {
                self.guide_chunk_boxes(sim, g as usize, points);
                let (a, b) = (
                    self.guide_clusters_start[g as usize],
                    self.guide_clusters_start[g as usize + 1],
                );
                for &ci in &self.guide_clusters[a as usize..b as usize] {
                    for c in 0..HAIR_CHUNKS {
                        leaves.push(self.bvh.leaf_of(ci * HAIR_CHUNKS as u32 + c as u32));
                    }
                }
            }
            leaves.sort_unstable();
            leaves.dedup();
            let mut bvh = std::mem::take(&mut self.bvh);
            let me = &*self;
            bvh.refit_leaves(&leaves, |p| me.chunk_box(p, scalp));
            self.bvh = bvh;
            return;
        }
        self.dirty_guides.clear();
        self.moved_by.iter_mut().for_each(|m| *m = 0.0);
        // Per guide and chunk: the box of G(t) − G(0) over the chunk's parameters.
        let n = sim.curve_count();
        self.guide_chunks
            .resize(n * HAIR_CHUNKS, (Aabb::EMPTY, 0.0));
        for g in 0..n {
            self.guide_chunk_boxes(sim, g, points);
        }
        for c in self.clusters.iter().filter(|_| self.normals_dirty) {
            let [va, vb, vc] = scalp.triangles[c.triangle as usize];
            let vn = [va, vb, vc].map(|v| scalp.normals[v as usize].normalize_or_zero());
            let mid = (vn[0] + vn[1] + vn[2]).normalize_or_zero();
            // Every hair normal of the triangle is in the spherical triangle
            // of its vertex normals: within δ of the middle one.
            let delta = vn.iter().map(|v| v.distance(mid)).fold(0.0f32, f32::max) + 1e-4;
            for e in c.guides_start as usize..c.guides_end as usize {
                if self.cluster_weights[e][1] <= 0.0 {
                    continue;
                }
                let ng = normals[self.cluster_guides[e] as usize];
                let cmin = vn
                    .iter()
                    .map(|v| ng.dot(*v))
                    .fold(1.0f32, f32::min)
                    .min(ng.dot(mid));
                // Within the cap for every hair normal of the triangle: the
                // plain minimal rotation, bounded as below.
                self.cluster_rot[e] = if cmin > turn_cap().0.max(0.05) && mid != Vec3::ZERO {
                    // Q(a→b) = I + [v]× + [v]×²/(1+c), v = a×b, c = a·b; over
                    // b with a·b ≥ cmin it moves by at most
                    // (1 + 2s/(1+cmin) + s²/(1+cmin)²)·|b − b'|, s = sin θmax.
                    let sn = (1.0 - cmin * cmin).max(0.0).sqrt();
                    let k = 1.0 + 2.0 * sn / (1.0 + cmin) + (sn / (1.0 + cmin)).powi(2);
                    let r = min_arc_matrix(ng, mid);
                    let abs = Mat3::from_cols(r.x_axis.abs(), r.y_axis.abs(), r.z_axis.abs());
                    (r, abs, k * delta * 1.01 + 1e-4)
                } else {
                    // Normals beyond the cap apart: no rotation in the box,
                    // and |Qd − d| ≤ 2 sin(cap / 2)|d| for the capped turn.
                    let half = (crate::rotation::MAX_TURN_DEG / 2.0).to_radians();
                    (
                        Mat3::IDENTITY,
                        Mat3::IDENTITY,
                        2.0 * half.sin() as f32 * 1.01 + 1e-4,
                    )
                };
            }
        }
        let mut bvh = std::mem::take(&mut self.bvh);
        let me = &*self;
        bvh.refit(|p| me.chunk_box(p, scalp));
        self.bvh = bvh;
        self.bounds_points = points;
        self.dirty = false;
        self.normals_dirty = false;
    }

    /// Grows the leaves holding clusters bound to guides that moved since
    /// the boxes last held them. A hair point is `x + Σ w_k Q_k (G_k(t) −
    /// G_k(0))` with `Q_k` a rotation and `G_k(t)` a blend of the guide's
    /// points, so a guide whose points moved by at most `δ` relative to its
    /// root moves it by at most `w δ`: a cluster's chunks by `Σ w_max δ` over
    /// its moved guides.
    fn grow_for_moved(&mut self) {
        self.dirty_guides.sort_unstable();
        self.dirty_guides.dedup();
        // Per cluster, how far its hairs may have moved (dense, with the touched ones listed).
        let mut by_cluster = vec![0.0f32; self.clusters.len()];
        let mut touched: Vec<u32> = Vec::new();
        for &g in &self.dirty_guides {
            // Taken: the boxes hold it from here.
            let d = self
                .moved_by
                .get_mut(g as usize)
                .map_or(0.0, std::mem::take);
            if d <= 0.0 {
                continue;
            }
            let (a, b) = (
                self.guide_clusters_start[g as usize],
                self.guide_clusters_start[g as usize + 1],
            );
            for &ci in &self.guide_clusters[a as usize..b as usize] {
                let c = &self.clusters[ci as usize];
                let w: f32 = (c.guides_start..c.guides_end)
                    .filter(|&e| u32::from(self.cluster_guides[e as usize]) == g)
                    .map(|e| self.cluster_weights[e as usize][1].max(0.0))
                    .sum();
                let by = w * d;
                if by > 0.0 {
                    if by_cluster[ci as usize] == 0.0 {
                        touched.push(ci);
                    }
                    by_cluster[ci as usize] += by;
                }
            }
        }
        if touched.is_empty() {
            return;
        }
        // A leaf grows by the most any of its clusters' chunks moved.
        let mut by_leaf = vec![0.0f32; self.bvh.node_count()];
        let mut leaves: Vec<u32> = Vec::new();
        for &ci in &touched {
            let by = by_cluster[ci as usize];
            for c in 0..HAIR_CHUNKS {
                let leaf = self.bvh.leaf_of(ci * HAIR_CHUNKS as u32 + c as u32) as usize;
                if by_leaf[leaf] == 0.0 {
                    leaves.push(leaf as u32);
                }
                by_leaf[leaf] = by_leaf[leaf].max(by);
            }
        }
        let grow: Vec<(u32, f32)> = leaves.iter().map(|&l| (l, by_leaf[l as usize])).collect();
        self.bvh.grow_leaves(&grow);
    }

    /// Guide `g`'s chunk boxes (of `G(t) − G(0)`) for hairs of `points` points.
    pub(super) fn guide_chunk_boxes(&mut self, sim: &Curves, g: usize, points: u32) {
        let pm1 = (points - 1) as f32;
        let (a, b) = (sim.offsets[g] as usize, sim.offsets[g + 1] as usize);
        let len = b - a;
        let root = sim.points[a];
        for c in 0..HAIR_CHUNKS {
            let (j0, j1) = chunk_segments(c, points);
            let f0 = (j0 as f32 / pm1) * (len - 1) as f32;
            let f1 = (j1 as f32 / pm1) * (len - 1) as f32;
            // One guide point of slack each way for f32 rounding.
            let i0 = (f0.floor() as usize).saturating_sub(1);
            let i1 = (f1.ceil() as usize + 1).min(len - 1);
            let mut bx = Aabb::EMPTY;
            let mut rho = 0.0f32;
            for p in &sim.points[a + i0..=a + i1] {
                let d = *p - root;
                bx.grow(d);
                rho = rho.max(d.length());
            }
            self.guide_chunks[g * HAIR_CHUNKS + c] = (bx, rho);
        }
    }

    /// The box of every hair of a cluster over one parameter chunk.
    pub(super) fn chunk_box(&self, prim: u32, scalp: &Scalp) -> Aabb {
        let ci = prim as usize / HAIR_CHUNKS;
        let chunk = prim as usize % HAIR_CHUNKS;
        let c = &self.clusters[ci];
        // x + Σ w_k Q_k d_k with w_k ∈ [lo_k, hi_k]: each term is linear in
        // w_k, so it lies between its values at the two ends of the range.
        let mut off = Aabb {
            min: Vec3::ZERO,
            max: Vec3::ZERO,
        };
        for e in c.guides_start as usize..c.guides_end as usize {
            let g = self.cluster_guides[e];
            let [w0, w1] = self.cluster_weights[e];
            if w1 <= 0.0 {
                continue;
            }
            let (b, rho) = self.guide_chunks[g as usize * HAIR_CHUNKS + chunk];
            let (r, abs, eps) = &self.cluster_rot[e];
            let centre = *r * b.centre();
            let ext = *abs * (0.5 * (b.max - b.min)) + Vec3::splat(eps * rho);
            let (lo, hi) = (centre - ext, centre + ext);
            off.min += (lo * w0).min(lo * w1);
            off.max += (hi * w0).max(hi * w1);
        }
        let tri = scalp.tri_box(c.triangle);
        let bx = Aabb {
            min: tri.min + off.min,
            max: tri.max + off.max,
        };
        // Relative slack for f32 evaluation order (the shader's and ours).
        let scale = bx.min.abs().max(bx.max.abs()).max_element();
        bx.inflated(1e-5 * scale + 1e-7)
    }

    /// Points `j0..=j1` of the hair at position `h` (see `order`) with `p`
    /// points per hair, as the shader evaluates them.
    #[allow(clippy::too_many_arguments)]
    pub(super) fn points(
        &self,
        h: u32,
        j0: u32,
        j1: u32,
        p: u32,
        layer: &PickLayer,
        scalp: &Scalp,
        out: &mut Vec<Vec3>,
    ) {
        let h = h as usize;
        let [va, vb, vc] = scalp.triangles[self.triangle[h] as usize];
        let u = self.uv[h][0] as f32 / 65535.0;
        let v = self.uv[h][1] as f32 / 65535.0;
        let w0 = 1.0 - u - v;
        let (pa, pb, pc) = (
            scalp.positions[va as usize],
            scalp.positions[vb as usize],
            scalp.positions[vc as usize],
        );
        let x = w0 * pa + u * pb + v * pc;
        let n = (w0 * scalp.normals[va as usize]
            + u * scalp.normals[vb as usize]
            + v * scalp.normals[vc as usize])
            .normalize();
        let sim = &layer.sim;
        // Per guide: weight, first point, point count, and the minimal
        // rotation of its root normal towards the hair's (the shader's
        // `rotCapped`, as a matrix), made once per hair.
        let mut gs: [(f32, usize, usize, Mat3); K] = [(0.0, 0, 0, Mat3::IDENTITY); K];
        let mut used = 0;
        for k in 0..K {
            let w = self.weights[h][k] as f32 / 65535.0;
            if w <= 0.0 {
                continue;
            }
            let g = self.guides[h][k] as usize;
            let a = sim.offsets[g] as usize;
            let len = sim.offsets[g + 1] as usize - a;
            gs[used] = (w, a, len, capped_matrix(layer.root_normals[g], n));
            used += 1;
        }
        for j in j0..=j1 {
            let t = j as f32 / (p - 1) as f32;
            let mut q = x;
            for &(w, a, len, r) in &gs[..used] {
                let f = t * (len - 1) as f32;
                // f ≥ 0: truncation is the shader's floor.
                let i0 = f as usize;
                let i1 = (i0 + 1).min(len - 1);
                let root = sim.points[a];
                let gp = sim.points[a + i0].lerp(sim.points[a + i1], f - i0 as f32);
                q += w * (r * (gp - root));
            }
            out.push(q);
        }
    }

    /// Every drawn hair segment of prim (cluster chunk) `prim` within the probe's radius.
    #[allow(clippy::too_many_arguments)]
    pub(super) fn prim_segments(
        &self,
        probe: &Probe,
        prim: u32,
        layer: &PickLayer,
        scalp: &Scalp,
        li: u32,
        drawn: u32,
        p: u32,
        pts: &mut Vec<Vec3>,
        stats: &mut PickStats,
        f: &mut impl FnMut(Candidate),
    ) {
        let c = &self.clusters[prim as usize / HAIR_CHUNKS];
        let (j0, j1) = chunk_segments(prim as usize % HAIR_CHUNKS, p);
        if j0 >= j1 {
            return;
        }
        for pos in c.start..c.end {
            let h = self.order[pos as usize];
            // Ids ascend within a cluster: the rest are not drawn.
            if h >= drawn {
                break;
            }
            stats.hair_chunks += 1;
            pts.clear();
            self.points(pos, j0, j1, p, layer, scalp, pts);
            let mut ca = probe.clip(pts[0]);
            for s in 0..pts.len() - 1 {
                stats.segments += 1;
                let cb = probe.clip(pts[s + 1]);
                if let Some((d, depth, point)) = probe.segment_clip(pts[s], pts[s + 1], ca, cb) {
                    f(Candidate {
                        kind: CurveKind::RenderHair,
                        layer: li,
                        index: h,
                        distance: d,
                        depth,
                        point,
                    });
                }
                ca = cb;
            }
        }
    }
}
