//! A bounding-volume hierarchy that is built once and refitted in place.
//!
//! Picking asks "which primitives can be within r pixels of the cursor?" many
//! times between edits, and an edit moves points without changing which
//! points make up which primitive. So the tree's topology is built once (a
//! median split on the widest centroid axis, O(n log n)) and an edit only
//! recomputes boxes bottom-up (O(n), no allocation). `rstar` serves the other
//! spatial queries of the core but rebuilds to update, which is what this
//! avoids.

use glam::{Vec3, Vec4};

/// An axis-aligned box (empty when `min > max`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Aabb {
    pub min: Vec3,
    pub max: Vec3,
}

impl Aabb {
    pub const EMPTY: Aabb = Aabb {
        min: Vec3::splat(f32::INFINITY),
        max: Vec3::splat(f32::NEG_INFINITY),
    };
    pub fn point(p: Vec3) -> Aabb {
        Aabb { min: p, max: p }
    }
    pub fn grow(&mut self, p: Vec3) {
        self.min = self.min.min(p);
        self.max = self.max.max(p);
    }
    pub fn union(&mut self, b: &Aabb) {
        self.min = self.min.min(b.min);
        self.max = self.max.max(b.max);
    }
    /// The box grown by `r` on every side.
    pub fn inflated(&self, r: f32) -> Aabb {
        Aabb {
            min: self.min - Vec3::splat(r),
            max: self.max + Vec3::splat(r),
        }
    }
    pub fn centre(&self) -> Vec3 {
        0.5 * (self.min + self.max)
    }
    pub fn contains(&self, p: Vec3) -> bool {
        p.cmpge(self.min).all() && p.cmple(self.max).all()
    }
    /// Whether the box is on the inner side of every plane (`n·x + d ≥ 0`).
    /// Conservative: a box outside the region near its corners may pass.
    pub fn meets_planes(&self, planes: &[Vec4]) -> bool {
        planes.iter().all(|p| {
            let n = p.truncate();
            let v = Vec3::select(n.cmpge(Vec3::ZERO), self.max, self.min);
            n.dot(v) + p.w >= 0.0
        })
    }
    /// The least value of the linear function `r · (x, 1)` over the box.
    pub fn min_linear(&self, r: Vec4) -> f32 {
        let n = r.truncate();
        n.dot(Vec3::select(n.cmpge(Vec3::ZERO), self.min, self.max)) + r.w
    }
    /// Whether the segment `a + s (b − a)`, s ∈ [0, 1], meets the box (slabs).
    pub fn meets_segment(&self, a: Vec3, b: Vec3) -> bool {
        let d = b - a;
        let inv = d.recip();
        let t0 = (self.min - a) * inv;
        let t1 = (self.max - a) * inv;
        // An axis the segment runs parallel to: NaN from 0 × ∞ means "inside
        // the slab" when a is inside it; min/max below ignore NaN operands.
        let lo = t0.min(t1);
        let hi = t0.max(t1);
        for k in 0..3 {
            if d[k] == 0.0 && (a[k] < self.min[k] || a[k] > self.max[k]) {
                return false;
            }
        }
        let mut near = 0.0f32;
        let mut far = 1.0f32;
        for k in 0..3 {
            if d[k] != 0.0 {
                near = near.max(lo[k]);
                far = far.min(hi[k]);
            }
        }
        near <= far
    }
}

/// What a node holds (see [`Bvh::node`]); the root is node 0.
pub enum NodeKind<'a> {
    Inner(u32, u32),
    Leaf(&'a [u32]),
}

#[derive(Clone, Copy, Debug)]
struct Node {
    bounds: Aabb,
    /// A leaf's first primitive slot, or an inner node's first child (the
    /// second is `start + 1`).
    start: u32,
    /// Primitives in a leaf; 0 for an inner node.
    count: u32,
}

/// Primitives per leaf.
const LEAF: usize = 4;

#[derive(Clone, Debug, Default)]
pub struct Bvh {
    nodes: Vec<Node>,
    /// Primitive ids in leaf order.
    prims: Vec<u32>,
    /// The leaf holding each primitive.
    leaf_of: Vec<u32>,
    /// Each node's parent (the root's is itself).
    parent: Vec<u32>,
}

impl Bvh {
    /// Builds over primitives `0..boxes.len()`.
    pub fn build(boxes: &[Aabb]) -> Bvh {
        let n = boxes.len();
        let mut bvh = Bvh {
            nodes: Vec::with_capacity(2 * n.div_ceil(LEAF) + 1),
            prims: (0..n as u32).collect(),
            leaf_of: vec![0; n],
            parent: Vec::with_capacity(2 * n.div_ceil(LEAF) + 1),
        };
        if n == 0 {
            return bvh;
        }
        let centres: Vec<Vec3> = boxes.iter().map(Aabb::centre).collect();
        bvh.nodes.push(Node {
            bounds: Aabb::EMPTY,
            start: 0,
            count: n as u32,
        });
        bvh.parent.push(0);
        // Children are pushed after their parent, in pairs: a reverse sweep
        // over the nodes visits every child before its parent (see refit).
        let mut stack = vec![0usize];
        while let Some(i) = stack.pop() {
            let (s, c) = (bvh.nodes[i].start as usize, bvh.nodes[i].count as usize);
            let mut b = Aabb::EMPTY;
            let mut cb = Aabb::EMPTY;
            for &p in &bvh.prims[s..s + c] {
                b.union(&boxes[p as usize]);
                cb.grow(centres[p as usize]);
            }
            bvh.nodes[i].bounds = b;
            if c <= LEAF {
                for &p in &bvh.prims[s..s + c] {
                    bvh.leaf_of[p as usize] = i as u32;
                }
                continue;
            }
            let ext = cb.max - cb.min;
            let axis = if ext.x >= ext.y && ext.x >= ext.z {
                0
            } else if ext.y >= ext.z {
                1
            } else {
                2
            };
            let mid = c / 2;
            bvh.prims[s..s + c].select_nth_unstable_by(mid, |&a, &b| {
                centres[a as usize][axis].total_cmp(&centres[b as usize][axis])
            });
            let first = bvh.nodes.len() as u32;
            bvh.nodes.push(Node {
                bounds: Aabb::EMPTY,
                start: s as u32,
                count: mid as u32,
            });
            bvh.nodes.push(Node {
                bounds: Aabb::EMPTY,
                start: (s + mid) as u32,
                count: (c - mid) as u32,
            });
            bvh.parent.extend([i as u32, i as u32]);
            bvh.nodes[i].start = first;
            bvh.nodes[i].count = 0;
            stack.push(first as usize);
            stack.push(first as usize + 1);
        }
        bvh
    }

    pub fn is_empty(&self) -> bool {
        self.nodes.is_empty()
    }

    /// The root's box (empty for an empty tree).
    pub fn bounds(&self) -> Aabb {
        self.nodes.first().map_or(Aabb::EMPTY, |n| n.bounds)
    }

    /// How many nodes the tree has (inner and leaves).
    pub fn node_count(&self) -> usize {
        self.nodes.len()
    }

    /// A node's box, and either its children or its primitives.
    pub fn node(&self, i: u32) -> (Aabb, NodeKind<'_>) {
        let n = &self.nodes[i as usize];
        let kind = if n.count > 0 {
            NodeKind::Leaf(&self.prims[n.start as usize..(n.start + n.count) as usize])
        } else {
            NodeKind::Inner(n.start, n.start + 1)
        };
        (n.bounds, kind)
    }

    /// Recomputes every box from `prim_box`, children before parents.
    pub fn refit(&mut self, prim_box: impl Fn(u32) -> Aabb) {
        for i in (0..self.nodes.len()).rev() {
            let n = self.nodes[i];
            let mut b = Aabb::EMPTY;
            if n.count > 0 {
                for &p in &self.prims[n.start as usize..(n.start + n.count) as usize] {
                    b.union(&prim_box(p));
                }
            } else {
                b = self.nodes[n.start as usize].bounds;
                b.union(&self.nodes[n.start as usize + 1].bounds);
            }
            self.nodes[i].bounds = b;
        }
    }

    /// The leaf node holding primitive `p`.
    pub fn leaf_of(&self, p: u32) -> u32 {
        self.leaf_of[p as usize]
    }

    /// Recomputes the boxes of the given leaves from `prim_box`, then every
    /// inner node from its children (other leaves keep their boxes): the
    /// refit for an edit that moved a few primitives.
    pub fn refit_leaves(&mut self, leaves: &[u32], prim_box: impl Fn(u32) -> Aabb) {
        for &i in leaves {
            let n = self.nodes[i as usize];
            debug_assert!(n.count > 0, "node {i} is not a leaf");
            let mut b = Aabb::EMPTY;
            for &p in &self.prims[n.start as usize..(n.start + n.count) as usize] {
                b.union(&prim_box(p));
            }
            self.nodes[i as usize].bounds = b;
        }
        self.refit_above(leaves.iter().copied());
    }

    /// Grows each leaf `leaves[i].0` by `leaves[i].1` on every side (and its
    /// own rounding), then every inner node from its children: boxes that
    /// still hold what moved by at most that much.
    pub fn grow_leaves(&mut self, leaves: &[(u32, f32)]) {
        for &(i, by) in leaves {
            let b = self.nodes[i as usize].bounds;
            let scale = b.min.abs().max(b.max.abs()).max_element();
            if !scale.is_finite() {
                // An empty leaf: nothing in it to hold.
                continue;
            }
            self.nodes[i as usize].bounds = b.inflated(by * 1.001 + 1e-6 * scale + 1e-7);
        }
        self.refit_above(leaves.iter().map(|x| x.0));
    }

    /// The box of every ancestor of `changed` nodes from its children's (the
    /// same boxes a pass over every inner node gives: the others' children
    /// did not change). Children come after their parent, so a reverse sweep
    /// over the marked nodes sees every child first.
    fn refit_above(&mut self, changed: impl Iterator<Item = u32>) {
        if self.nodes.is_empty() {
            return;
        }
        let mut marked = vec![false; self.nodes.len()];
        let mut lowest = self.nodes.len();
        for i in changed {
            let mut i = i as usize;
            while i != 0 {
                let p = self.parent[i] as usize;
                if marked[p] {
                    break;
                }
                marked[p] = true;
                lowest = lowest.min(p);
                i = p;
            }
        }
        for i in (lowest..self.nodes.len()).rev() {
            if !marked[i] {
                continue;
            }
            let n = self.nodes[i];
            let mut b = self.nodes[n.start as usize].bounds;
            b.union(&self.nodes[n.start as usize + 1].bounds);
            self.nodes[i].bounds = b;
        }
    }

    /// The primitive with the least `dist`, and that distance, searched
    /// nearer boxes first: `bound` must give, for a box, a lower bound of
    /// `dist` over whatever lies in it. A box no nearer than the best found
    /// so far is never opened, so a query near the primitives opens a few
    /// leaves. `dist` is also given the best distance so far, and may answer
    /// any value no less than it for a primitive it can tell is no nearer
    /// (a cheap bound first). `None` for an empty tree (or where every
    /// `dist` is NaN).
    pub fn nearest(
        &self,
        bound: impl Fn(&Aabb) -> f64,
        mut dist: impl FnMut(u32, f64) -> f64,
    ) -> Option<(u32, f64)> {
        if self.nodes.is_empty() {
            return None;
        }
        let mut best = f64::INFINITY;
        let mut hit = None;
        // (node, its bound): the nearer child is pushed last, so opened first.
        // Median splits over at most 2^32 primitives (u32 ids) make the tree
        // at most 32 levels deep, and the stack holds at most one entry a
        // level plus one: no allocation per query.
        let mut stack = [(0u32, 0.0f64); 64];
        stack[0] = (0, bound(&self.nodes[0].bounds));
        let mut top = 1;
        while top > 0 {
            top -= 1;
            let (i, lb) = stack[top];
            if lb >= best {
                continue;
            }
            let n = &self.nodes[i as usize];
            if n.count > 0 {
                for &p in &self.prims[n.start as usize..(n.start + n.count) as usize] {
                    let d = dist(p, best);
                    if d < best {
                        best = d;
                        hit = Some(p);
                    }
                }
            } else {
                let (a, b) = (n.start, n.start + 1);
                let (la, lb) = (
                    bound(&self.nodes[a as usize].bounds),
                    bound(&self.nodes[b as usize].bounds),
                );
                let (near, far) = if la <= lb {
                    ((a, la), (b, lb))
                } else {
                    ((b, lb), (a, la))
                };
                for child in [far, near] {
                    if child.1 < best {
                        stack[top] = child;
                        top += 1;
                    }
                }
            }
        }
        hit.map(|p| (p, best))
    }

    /// Calls `visit` for every primitive in a leaf whose box, and whose
    /// ancestors' boxes, pass `test`; stops early when `visit` returns false.
    /// Returns false when it stopped early.
    pub fn query(&self, test: impl Fn(&Aabb) -> bool, mut visit: impl FnMut(u32) -> bool) -> bool {
        if self.nodes.is_empty() {
            return true;
        }
        let mut stack: Vec<u32> = Vec::with_capacity(64);
        stack.push(0);
        while let Some(i) = stack.pop() {
            let n = &self.nodes[i as usize];
            if !test(&n.bounds) {
                continue;
            }
            if n.count > 0 {
                for &p in &self.prims[n.start as usize..(n.start + n.count) as usize] {
                    if !visit(p) {
                        return false;
                    }
                }
            } else {
                stack.push(n.start);
                stack.push(n.start + 1);
            }
        }
        true
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rng::Rng;

    fn random_boxes(n: usize, seed: u64) -> Vec<Aabb> {
        let mut r = Rng::new(seed);
        let mut f = || r.uniform() as f32;
        (0..n)
            .map(|_| {
                let c = Vec3::new(f(), f(), f()) * 10.0;
                let e = Vec3::new(f(), f(), f()) * 0.3;
                Aabb {
                    min: c - e,
                    max: c + e,
                }
            })
            .collect()
    }

    #[test]
    fn the_nearest_search_finds_what_a_scan_finds() {
        let boxes = random_boxes(3_000, 11);
        let bvh = Bvh::build(&boxes);
        let gap = |b: &Aabb, p: Vec3| (b.min - p).max(p - b.max).max(Vec3::ZERO).length() as f64;
        let mut r = Rng::new(12);
        for _ in 0..500 {
            let p = Vec3::new(r.uniform() as f32, r.uniform() as f32, r.uniform() as f32) * 14.0
                - Vec3::splat(2.0);
            // The distance to a box's centre: boxes bound it from below by their gap.
            let dist = |i: u32| boxes[i as usize].centre().distance(p) as f64;
            let (i, d) = bvh.nearest(|b| gap(b, p) - 1e-6, |i, _| dist(i)).unwrap();
            let scan = (0..boxes.len() as u32)
                .map(dist)
                .fold(f64::INFINITY, f64::min);
            assert_eq!(d, scan, "{p}");
            assert_eq!(dist(i), d);
        }
        assert_eq!(Bvh::build(&[]).nearest(|_| 0.0, |_, _| 0.0), None);
    }

    #[test]
    fn a_query_finds_exactly_the_boxes_a_scan_finds_before_and_after_a_refit() {
        let mut boxes = random_boxes(5_000, 7);
        let mut bvh = Bvh::build(&boxes);
        let probe = Aabb {
            min: Vec3::new(2.0, 3.0, 1.0),
            max: Vec3::new(4.5, 5.0, 6.0),
        };
        let overlaps = |a: &Aabb| a.min.cmple(probe.max).all() && a.max.cmpge(probe.min).all();
        for round in 0..2 {
            let mut found = Vec::new();
            bvh.query(overlaps, |p| {
                if overlaps(&boxes[p as usize]) {
                    found.push(p)
                }
                true
            });
            found.sort();
            let scan: Vec<u32> = (0..boxes.len() as u32)
                .filter(|&p| overlaps(&boxes[p as usize]))
                .collect();
            assert!(!scan.is_empty());
            assert_eq!(found, scan, "round {round}");
            // Move every box and refit the same tree.
            for (i, b) in boxes.iter_mut().enumerate() {
                let d = Vec3::new((i % 7) as f32 * 0.5, -((i % 3) as f32), 0.25);
                b.min += d;
                b.max += d;
            }
            bvh.refit(|p| boxes[p as usize]);
        }
        let mut all = Aabb::EMPTY;
        boxes.iter().for_each(|b| all.union(b));
        assert_eq!(bvh.bounds(), all);
        // Moving a few boxes and refitting only their leaves gives the tree a
        // full refit gives.
        let moved = [3u32, 17, 400, 4999];
        for &p in &moved {
            boxes[p as usize].min += Vec3::splat(2.0);
            boxes[p as usize].max += Vec3::splat(2.5);
        }
        let mut leaves: Vec<u32> = moved.iter().map(|&p| bvh.leaf_of(p)).collect();
        leaves.dedup();
        let mut partial = bvh.clone();
        partial.refit_leaves(&leaves, |p| boxes[p as usize]);
        bvh.refit(|p| boxes[p as usize]);
        for i in 0..bvh.nodes.len() as u32 {
            assert_eq!(partial.node(i).0, bvh.node(i).0, "node {i}");
        }
    }

    #[test]
    fn segments_and_planes_meet_boxes_as_geometry_says() {
        let b = Aabb {
            min: Vec3::ZERO,
            max: Vec3::ONE,
        };
        assert!(b.meets_segment(Vec3::new(-1.0, 0.5, 0.5), Vec3::new(2.0, 0.5, 0.5)));
        assert!(b.meets_segment(Vec3::new(0.5, 0.5, -1.0), Vec3::new(0.5, 0.5, 0.2)));
        assert!(!b.meets_segment(Vec3::new(0.5, 0.5, -1.0), Vec3::new(0.5, 0.5, -0.2)));
        assert!(!b.meets_segment(Vec3::new(-1.0, 2.0, 0.5), Vec3::new(2.0, 2.0, 0.5)));
        assert!(!b.meets_segment(Vec3::new(-1.0, 0.0, 0.0), Vec3::new(0.0, -1.0, 0.0)));
        // x ≥ 0.5 and y ≤ 0.25 meet the unit box; x ≥ 1.5 does not.
        let planes = [
            Vec4::new(1.0, 0.0, 0.0, -0.5),
            Vec4::new(0.0, -1.0, 0.0, 0.25),
        ];
        assert!(b.meets_planes(&planes));
        assert!(!b.meets_planes(&[Vec4::new(1.0, 0.0, 0.0, -1.5)]));
        assert!(Bvh::build(&[]).is_empty());
    }
}
