//! One pick: the pick square as planes, the boxes that meet it, the exact
//! tests, and the rule that chooses one curve among those within the radius.
use super::bvh::{Aabb, Bvh};
use super::*;
use glam::{Mat4, Vec2, Vec3, Vec4};

/// A curve within the radius: its nearest point to the cursor.
#[derive(Clone, Copy, Debug)]
pub(super) struct Candidate {
    pub(super) kind: CurveKind,
    pub(super) layer: u32,
    pub(super) index: u32,
    pub(super) distance: f32,
    pub(super) depth: f32,
    pub(super) point: Vec3,
}

/// The projection of one pick: planes of the pick square, the cursor.
pub(super) struct Probe {
    pub(super) m: Mat4,
    pub(super) inv: Mat4,
    pub(super) planes: [Vec4; 5],
    pub(super) cursor: Vec2,
    pub(super) radius: f32,
    pub(super) size: Vec2,
}

impl Probe {
    pub(super) fn new(view: &PickView, x: f32, y: f32, r: f32) -> Probe {
        let m = view.view_proj;
        let (w, h) = (view.width, view.height);
        let (r0, r1, r3) = (m.row(0), m.row(1), m.row(3));
        let ndc_x = |sx: f32| 2.0 * sx / w - 1.0;
        let ndc_y = |sy: f32| 1.0 - 2.0 * sy / h;
        let (x0, x1) = (ndc_x(x - r), ndc_x(x + r));
        let (y0, y1) = (ndc_y(y + r), ndc_y(y - r));
        Probe {
            m,
            inv: m.inverse(),
            planes: [
                r0 - x0 * r3,
                x1 * r3 - r0,
                r1 - y0 * r3,
                y1 * r3 - r1,
                m.row(2) + r3,
            ],
            cursor: Vec2::new(x, y),
            radius: r,
            size: Vec2::new(w, h),
        }
    }

    pub(super) fn screen(&self, c: Vec4) -> Vec2 {
        Vec2::new(
            (c.x / c.w + 1.0) * 0.5 * self.size.x,
            (1.0 - c.y / c.w) * 0.5 * self.size.y,
        )
    }

    /// The segment's nearest point to the cursor, if within the radius:
    /// (distance, depth, world point).
    #[inline]
    pub(super) fn segment(&self, a: Vec3, b: Vec3) -> Option<(f32, f32, Vec3)> {
        self.segment_clip(a, b, self.clip(a), self.clip(b))
    }

    #[inline]
    pub(super) fn clip(&self, p: Vec3) -> Vec4 {
        self.m * p.extend(1.0)
    }

    /// [`Probe::segment`] with the endpoints' clip coordinates already made
    /// (consecutive segments share them).
    #[inline]
    pub(super) fn segment_clip(
        &self,
        a: Vec3,
        b: Vec3,
        ca: Vec4,
        cb: Vec4,
    ) -> Option<(f32, f32, Vec3)> {
        let (mut ca, mut cb) = (ca, cb);
        let (mut wa, mut wb) = (a, b);
        let da = ca.z + ca.w;
        let db = cb.z + cb.w;
        if da < 0.0 && db < 0.0 {
            return None;
        }
        if da < 0.0 {
            let s = da / (da - db);
            ca = ca.lerp(cb, s);
            wa = wa.lerp(wb, s);
        } else if db < 0.0 {
            let s = db / (db - da);
            cb = cb.lerp(ca, s);
            wb = wb.lerp(wa, s);
        }
        if ca.w <= 0.0 || cb.w <= 0.0 {
            return None;
        }
        let pa = self.screen(ca);
        let pb = self.screen(cb);
        let ab = pb - pa;
        let l2 = ab.length_squared();
        let t = if l2 > 0.0 {
            ((self.cursor - pa).dot(ab) / l2).clamp(0.0, 1.0)
        } else {
            0.0
        };
        let d = self.cursor.distance(pa + ab * t);
        if d > self.radius {
            return None;
        }
        // 1/w is linear on screen: the depth and the world point there.
        let inv = (1.0 - t) / ca.w + t / cb.w;
        let s = (t / cb.w) / inv;
        Some((d, 1.0 / inv, wa.lerp(wb, s)))
    }

    /// The point on the near plane in front of `p` on screen.
    pub(super) fn near_point(&self, p: Vec3) -> Vec3 {
        let c = self.m * p.extend(1.0);
        let n = self.inv * Vec4::new(c.x / c.w, c.y / c.w, -1.0, 1.0);
        n.truncate() / n.w
    }
}

impl PickScene {
    /// The pickable curve under the cursor, or None: the front-most curve
    /// passing within [`ON_CURSOR`] pixels of the cursor, else the curve
    /// nearest the cursor within the radius (among those within half a
    /// pixel of the nearest, the one in front). What the scalp hides (when it
    /// occludes) does not count. This is what the GPU id pass gave: the
    /// front-most curve at the nearest covered pixel.
    pub fn pick(
        &mut self,
        view: &PickView,
        req: &PickRequest,
    ) -> Result<(Option<PickHit>, PickStats), GroomError> {
        self.check(req, view)?;
        // After a brush step the boxes only grow to hold what moved: the pick is as exact, and the
        // worker makes them tight again when idle (`prepare`).
        self.refit(req, false);
        let mut stats = PickStats::default();
        let core = Probe::new(view, req.x, req.y, ON_CURSOR.min(req.radius.max(0.0)));
        if let Some(hit) = self.front_most(&core, req, &mut stats) {
            return Ok((Some(hit), stats));
        }
        stats.searched_radius = true;
        let probe = Probe::new(view, req.x, req.y, req.radius.max(0.0));
        let mut cands = Vec::new();
        let mut slot = std::collections::HashMap::new();
        let mut pts = Vec::with_capacity(req.points_per_hair as usize);
        for tree in self.trees(req) {
            self.tree_bvh(tree).query(
                |b| b.meets_planes(&probe.planes),
                |prim| {
                    if tree.1 == CurveKind::RenderHair
                        && !self.layers[tree.0 as usize]
                            .hairs
                            .chunk_box(prim, &self.scalp)
                            .meets_planes(&probe.planes)
                    {
                        return true;
                    }
                    self.prim_segments(&probe, req, tree, prim, &mut pts, &mut stats, &mut |c| {
                        push_candidate(&mut cands, &mut slot, c)
                    });
                    true
                },
            );
        }
        Ok(self.choose(&probe, req, cands, stats))
    }

    /// The BVHs a request reads: (layer, kind).
    pub(super) fn trees(&self, req: &PickRequest) -> Vec<(u32, CurveKind)> {
        let mut out = Vec::new();
        for (li, l) in self.layers.iter().enumerate() {
            for kind in CurveKind::ALL {
                let on = req.pickable[li][kind as usize]
                    && match kind {
                        CurveKind::RenderHair => {
                            req.hairs_drawn[li].min(l.hairs.triangle.len() as u32) > 0
                        }
                        CurveKind::SimGuide => !l.sim.chunks.is_empty(),
                        CurveKind::StyleGuide => !l.style.chunks.is_empty(),
                    };
                if on {
                    out.push((li as u32, kind));
                }
            }
        }
        out
    }

    pub(super) fn tree_bvh(&self, (li, kind): (u32, CurveKind)) -> &Bvh {
        let l = &self.layers[li as usize];
        match kind {
            CurveKind::RenderHair => &l.hairs.bvh,
            CurveKind::SimGuide => &l.sim.bvh,
            CurveKind::StyleGuide => &l.style.bvh,
        }
    }

    #[allow(clippy::too_many_arguments)]
    pub(super) fn prim_segments(
        &self,
        probe: &Probe,
        req: &PickRequest,
        (li, kind): (u32, CurveKind),
        prim: u32,
        pts: &mut Vec<Vec3>,
        stats: &mut PickStats,
        f: &mut impl FnMut(Candidate),
    ) {
        let l = &self.layers[li as usize];
        match kind {
            CurveKind::SimGuide => l.sim.prim_segments(probe, prim, kind, li, stats, f),
            CurveKind::StyleGuide => l.style.prim_segments(probe, prim, kind, li, stats, f),
            CurveKind::RenderHair => {
                let drawn = req.hairs_drawn[li as usize].min(l.hairs.triangle.len() as u32);
                l.hairs.prim_segments(
                    probe,
                    prim,
                    l,
                    &self.scalp,
                    li,
                    drawn,
                    req.points_per_hair,
                    pts,
                    stats,
                    f,
                )
            }
        }
    }

    pub(super) fn hidden(
        &self,
        probe: &Probe,
        req: &PickRequest,
        c: &Candidate,
        stats: &mut PickStats,
    ) -> bool {
        if !req.scalp_occludes || self.scalp.triangles.is_empty() {
            return false;
        }
        stats.rays += 1;
        self.scalp.hides(probe.near_point(c.point), c.point)
    }

    /// The front-most visible segment within the probe's radius: best-first
    /// over every BVH by the boxes' nearest depth, stopping at the first box
    /// behind the best so far.
    pub(super) fn front_most(
        &self,
        probe: &Probe,
        req: &PickRequest,
        stats: &mut PickStats,
    ) -> Option<PickHit> {
        use std::cmp::Reverse;
        use std::collections::BinaryHeap;
        let w_row = probe.m.row(3);
        let trees = self.trees(req);
        let mut heap: BinaryHeap<Reverse<(OrdF32, u32, u32)>> = BinaryHeap::new();
        let push = |heap: &mut BinaryHeap<_>, t: u32, node: u32, b: &Aabb| {
            if b.meets_planes(&probe.planes) {
                heap.push(Reverse((OrdF32(b.min_linear(w_row)), t, node)));
            }
        };
        for (t, &tree) in trees.iter().enumerate() {
            let bvh = self.tree_bvh(tree);
            if !bvh.is_empty() {
                push(&mut heap, t as u32, 0, &bvh.bounds());
            }
        }
        let mut best: Option<Candidate> = None;
        let mut pts = Vec::with_capacity(req.points_per_hair as usize);
        let mut found: Vec<Candidate> = Vec::new();
        while let Some(Reverse((OrdF32(near), t, node))) = heap.pop() {
            if best.is_some_and(|b| near > b.depth) {
                break;
            }
            let tree = trees[t as usize];
            let bvh = self.tree_bvh(tree);
            stats.nodes += 1;
            match bvh.node(node).1 {
                bvh::NodeKind::Inner(a, b) => {
                    push(&mut heap, t, a, &bvh.node(a).0);
                    push(&mut heap, t, b, &bvh.node(b).0);
                }
                bvh::NodeKind::Leaf(prims) => {
                    for &prim in prims {
                        // A render-hair leaf's prims are tested one by one
                        // (their boxes are made here, not stored): most of a
                        // leaf is off the probe or behind the best.
                        if tree.1 == CurveKind::RenderHair {
                            let b = self.layers[tree.0 as usize]
                                .hairs
                                .chunk_box(prim, &self.scalp);
                            if !b.meets_planes(&probe.planes)
                                || best.is_some_and(|c| b.min_linear(w_row) > c.depth)
                            {
                                continue;
                            }
                        }
                        found.clear();
                        self.prim_segments(probe, req, tree, prim, &mut pts, stats, &mut |c| {
                            found.push(c)
                        });
                        for c in &found {
                            stats.candidates += 1;
                            if best.is_none_or(|b| in_front(c, &b))
                                && !self.hidden(probe, req, c, stats)
                            {
                                best = Some(*c);
                            }
                        }
                    }
                }
            }
        }
        best.map(hit)
    }

    /// The same pick by a linear scan of every drawn segment: the reference
    /// the BVH pick is tested against (and timed against in benchmarks).
    pub fn pick_scan(
        &mut self,
        view: &PickView,
        req: &PickRequest,
    ) -> Result<(Option<PickHit>, PickStats), GroomError> {
        self.check(req, view)?;
        self.scalp.refit();
        let mut stats = PickStats::default();
        let core = Probe::new(view, req.x, req.y, ON_CURSOR.min(req.radius.max(0.0)));
        let mut best: Option<Candidate> = None;
        let mut on_cursor = Vec::new();
        self.scan(&core, req, &mut stats, &mut |c| on_cursor.push(c));
        for c in &on_cursor {
            if best.is_none_or(|b| in_front(c, &b)) && !self.hidden(&core, req, c, &mut stats) {
                best = Some(*c);
            }
        }
        if let Some(b) = best {
            return Ok((Some(hit(b)), stats));
        }
        let probe = Probe::new(view, req.x, req.y, req.radius.max(0.0));
        let mut cands = Vec::new();
        let mut slot = std::collections::HashMap::new();
        self.scan(&probe, req, &mut stats, &mut |c| {
            push_candidate(&mut cands, &mut slot, c)
        });
        Ok(self.choose(&probe, req, cands, stats))
    }

    /// Every drawn segment within the probe's radius, by brute force.
    pub(super) fn scan(
        &self,
        probe: &Probe,
        req: &PickRequest,
        stats: &mut PickStats,
        f: &mut impl FnMut(Candidate),
    ) {
        for (li, l) in self.layers.iter().enumerate() {
            let [hair, sim, style] = req.pickable[li];
            for (on, kind, c) in [
                (sim, CurveKind::SimGuide, &l.sim),
                (style, CurveKind::StyleGuide, &l.style),
            ] {
                if !on {
                    continue;
                }
                for i in 0..c.curve_count() {
                    let (a, b) = (c.offsets[i] as usize, c.offsets[i + 1] as usize);
                    for s in a..b.saturating_sub(1) {
                        stats.segments += 1;
                        if let Some((d, depth, point)) = probe.segment(c.points[s], c.points[s + 1])
                        {
                            f(Candidate {
                                kind,
                                layer: li as u32,
                                index: i as u32,
                                distance: d,
                                depth,
                                point,
                            });
                        }
                    }
                }
            }
            if hair {
                let drawn = req.hairs_drawn[li].min(l.hairs.triangle.len() as u32);
                let p = req.points_per_hair;
                let mut pts = Vec::with_capacity(p as usize);
                for (pos, &h) in l.hairs.order.iter().enumerate() {
                    if h >= drawn {
                        continue;
                    }
                    pts.clear();
                    l.hairs
                        .points(pos as u32, 0, p - 1, p, l, &self.scalp, &mut pts);
                    for s in 0..pts.len() - 1 {
                        stats.segments += 1;
                        if let Some((d, depth, point)) = probe.segment(pts[s], pts[s + 1]) {
                            f(Candidate {
                                kind: CurveKind::RenderHair,
                                layer: li as u32,
                                index: h,
                                distance: d,
                                depth,
                                point,
                            });
                        }
                    }
                }
            }
        }
    }

    /// The nearest-curve rule over the curves within the radius (each at its nearest point).
    pub(super) fn choose(
        &self,
        probe: &Probe,
        req: &PickRequest,
        mut cands: Vec<Candidate>,
        mut stats: PickStats,
    ) -> (Option<PickHit>, PickStats) {
        stats.candidates += cands.len() as u64;
        // Nearest on screen first; ties in a fixed order so the result does
        // not depend on how the candidates were found.
        cands.sort_by(|a, b| {
            a.distance
                .total_cmp(&b.distance)
                .then_with(|| key(a).cmp(&key(b)))
        });
        let Some(first) = cands
            .iter()
            .position(|c| !self.hidden(probe, req, c, &mut stats))
        else {
            return (None, stats);
        };
        let near = cands[first].distance + 0.5;
        let end = cands.partition_point(|c| c.distance <= near);
        let mut close: Vec<Candidate> = cands[first..end].to_vec();
        close.sort_by(front_order);
        let best = close
            .iter()
            .find(|c| !self.hidden(probe, req, c, &mut stats))
            .copied();
        (best.map(hit), stats)
    }
}

/// Curves this close to the cursor (pixels) cover its pixel.
pub const ON_CURSOR: f32 = 0.5;

/// A totally ordered f32 (for the best-first heap).
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) struct OrdF32(f32);
impl Eq for OrdF32 {}
impl PartialOrd for OrdF32 {
    fn partial_cmp(&self, o: &Self) -> Option<std::cmp::Ordering> {
        Some(self.cmp(o))
    }
}
impl Ord for OrdF32 {
    fn cmp(&self, o: &Self) -> std::cmp::Ordering {
        self.0.total_cmp(&o.0)
    }
}

pub(super) fn key(c: &Candidate) -> (CurveKind, u32, u32) {
    (c.kind, c.layer, c.index)
}

/// In front first; at equal depth the kind the GPU drew last (style over
/// sim over render hairs) wins, as the id pass did; then a fixed order.
pub(super) fn front_order(a: &Candidate, b: &Candidate) -> std::cmp::Ordering {
    a.depth
        .total_cmp(&b.depth)
        .then_with(|| b.kind.cmp(&a.kind))
        .then_with(|| key(a).cmp(&key(b)))
        .then_with(|| a.distance.total_cmp(&b.distance))
}

pub(super) fn in_front(a: &Candidate, b: &Candidate) -> bool {
    front_order(a, b) == std::cmp::Ordering::Less
}

pub(super) fn hit(c: Candidate) -> PickHit {
    PickHit {
        kind: c.kind,
        layer: c.layer,
        index: c.index,
        distance: c.distance,
        depth: c.depth,
    }
}

pub(super) fn keep_nearer(best: &mut Option<Candidate>, c: Candidate) {
    match best {
        Some(b) if b.distance < c.distance || (b.distance == c.distance && b.depth <= c.depth) => {}
        _ => *best = Some(c),
    }
}

/// Keeps the nearest candidate per curve (curve → its slot in `cands`).
pub(super) fn push_candidate(
    cands: &mut Vec<Candidate>,
    slot: &mut std::collections::HashMap<(CurveKind, u32, u32), usize>,
    c: Candidate,
) {
    match slot.get(&key(&c)) {
        Some(&i) => {
            let mut b = Some(cands[i]);
            keep_nearer(&mut b, c);
            cands[i] = b.unwrap();
        }
        None => {
            slot.insert(key(&c), cands.len());
            cands.push(c);
        }
    }
}
