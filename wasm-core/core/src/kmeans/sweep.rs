//! The centres in order along one axis, for Hamerly's searches over all of
//! them: a point's three closest centres, each centre's nearest other, and
//! how far each cluster's lower bounds can drop. A centre `|c_axis − x_axis|` away along the axis is at least that far in
//! all (and in floating point: `d2` adds non-negative squares to the axis's,
//! and rounding is monotone), so a search outwards from `x_axis` stops once
//! the gap alone exceeds the best distance it must beat. The answers are the
//! full scans' exactly — values, and the first index among equal distances —
//! at a cost that grows with the centres in a slab, not with all `k`.

use super::{d2, larger, Points};

/// A point's closest centre and its distance, its second closest and its
/// distance, and the distance to the third closest.
pub(super) type Three = (u32, f64, u32, f64, f64);

/// The three smallest squared distances offered, in (distance, index)
/// order for the first two.
struct Best {
    d1: f64,
    c1: u32,
    d2: f64,
    c2: u32,
    d3: f64,
}

impl Best {
    fn new() -> Self {
        Self {
            d1: f64::INFINITY,
            c1: u32::MAX,
            d2: f64::INFINITY,
            c2: u32::MAX,
            d3: f64::INFINITY,
        }
    }

    #[inline]
    fn offer(&mut self, d: f64, c: u32) {
        if d < self.d1 || (d == self.d1 && c < self.c1) {
            (self.d3, self.d2, self.c2) = (self.d2, self.d1, self.c1);
            (self.d1, self.c1) = (d, c);
        } else if d < self.d2 || (d == self.d2 && c < self.c2) {
            self.d3 = self.d2;
            (self.d2, self.c2) = (d, c);
        } else if d < self.d3 {
            self.d3 = d;
        }
    }

    fn done(&self) -> Option<Three> {
        (self.c1 != u32::MAX).then(|| {
            // One centre only: no second; its bound then never binds.
            let c2 = if self.c2 == u32::MAX {
                self.c1
            } else {
                self.c2
            };
            (self.c1, self.d1.sqrt(), c2, self.d2.sqrt(), self.d3.sqrt())
        })
    }
}

/// [`Sweep::three_closest`] by a scan of every centre (where no distance
/// compares, NaN: the first centre, an infinite upper bound and zero lower
/// bounds, so the point is looked at again).
pub(super) fn three_closest_scan(xi: &[f64], centers: &Points) -> Three {
    let mut best = Best::new();
    for c in 0..centers.len() {
        best.offer(d2(xi, centers.row(c)), c as u32);
    }
    best.done().unwrap_or((0, f64::INFINITY, 0, 0.0, 0.0))
}

pub(super) struct Sweep {
    axis: usize,
    dim: usize,
    /// The centres' coordinates along `axis`, ascending.
    keys: Vec<f64>,
    /// The centre at each place of `keys`.
    order: Vec<u32>,
    /// The centres' rows in that order (for locality).
    rows: Vec<f64>,
}

/// The room a centre `d` away from a cluster's centre leaves its points'
/// lower bounds (none below 0), with a margin for the rounding of the
/// distances it is made of: [`Sweep::lower_drops`].
#[inline(always)]
fn room(d: f64, base: f64) -> f64 {
    larger(d - base - 1e-12 * (d + base), 0.0)
}

/// Whether every centre at least `gap` away along the axis, moving at most
/// `most`, leaves the drop as it is.
#[inline(always)]
fn covers(gap: f64, base: f64, most: f64, drop: f64) -> bool {
    most - room(gap * (1.0 - 1e-15), base) <= drop
}

/// The axis along which `x` spreads the most (any axis is exact; a long one prunes most).
pub(super) fn widest_axis(x: &Points) -> usize {
    let dim = x.dim;
    let (mut lo, mut hi) = (vec![f64::INFINITY; dim], vec![f64::NEG_INFINITY; dim]);
    for i in 0..x.len() {
        for (d, &v) in x.row(i).iter().enumerate() {
            lo[d] = lo[d].min(v);
            hi[d] = hi[d].max(v);
        }
    }
    (0..dim)
        .max_by(|&a, &b| (hi[a] - lo[a]).total_cmp(&(hi[b] - lo[b])))
        .unwrap_or(0)
}

impl Sweep {
    pub(super) fn new(centers: &Points, axis: usize) -> Self {
        Self::sorted(centers, axis, (0..centers.len() as u32).collect())
    }

    /// The sweep of `centers` after they moved from the ones of `self`: the
    /// old order is nearly sorted, which the sort makes quick work of.
    pub(super) fn after(&self, centers: &Points) -> Self {
        Self::sorted(centers, self.axis, self.order.clone())
    }

    fn sorted(centers: &Points, axis: usize, mut order: Vec<u32>) -> Self {
        let dim = centers.dim;
        // A total order (ties by index), so the same whatever the start.
        order.sort_by(|&a, &b| {
            centers.row(a as usize)[axis]
                .total_cmp(&centers.row(b as usize)[axis])
                .then(a.cmp(&b))
        });
        let keys = order
            .iter()
            .map(|&c| centers.row(c as usize)[axis])
            .collect();
        let mut rows = Vec::with_capacity(order.len() * dim);
        for &c in &order {
            rows.extend_from_slice(centers.row(c as usize));
        }
        Self {
            axis,
            dim,
            keys,
            order,
            rows,
        }
    }

    /// The row at `place`, of `D` coordinates when `D > 0` (then known
    /// when compiled: each distance is a few operations without checks),
    /// else of `dim`.
    #[inline(always)]
    fn row<const D: usize>(&self, place: usize) -> &[f64] {
        let dim = if D == 0 { self.dim } else { D };
        &self.rows[place * dim..(place + 1) * dim]
    }

    /// The closest centre to `xi` (the smallest index among equals), the
    /// second (the next in distance, then index), and the distances to them
    /// and to the third closest, as a scan of every centre in index order
    /// finds them. `None` where no distance compares (NaN).
    pub(super) fn three_closest(&self, xi: &[f64]) -> Option<Three> {
        match (self.dim, xi.len()) {
            (3, 3) => self.three_closest_in::<3>(xi),
            (6, 6) => self.three_closest_in::<6>(xi),
            _ => self.three_closest_in::<0>(xi),
        }
    }

    fn three_closest_in<const D: usize>(&self, xi: &[f64]) -> Option<Three> {
        let xi = if D == 0 { xi } else { &xi[..D] };
        let key = xi[self.axis];
        let k = self.keys.len();
        let mut right = self.keys.partition_point(|&v| v < key);
        let mut left = right;
        let mut best = Best::new();
        while left > 0 || right < k {
            let gl = if left > 0 {
                key - self.keys[left - 1]
            } else {
                f64::INFINITY
            };
            let gr = if right < k {
                self.keys[right] - key
            } else {
                f64::INFINITY
            };
            // The nearer side next; past `b3` on both sides no centre can enter.
            let (gap, place) = if gl <= gr {
                (gl, left.wrapping_sub(1))
            } else {
                (gr, right)
            };
            if !(gap * gap <= best.d3) {
                break;
            }
            if gl <= gr {
                left -= 1;
            } else {
                right += 1;
            }
            best.offer(d2(xi, self.row::<D>(place)), self.order[place]);
        }
        best.done()
    }

    /// Per centre (by index), the squared distance to its nearest other centre.
    pub(super) fn nearest_others(&self) -> Vec<f64> {
        match self.dim {
            3 => self.nearest_others_in::<3>(),
            6 => self.nearest_others_in::<6>(),
            _ => self.nearest_others_in::<0>(),
        }
    }

    fn nearest_others_in<const D: usize>(&self) -> Vec<f64> {
        let k = self.keys.len();
        let mut out = vec![f64::INFINITY; k];
        for p in 0..k {
            let (key, row) = (self.keys[p], self.row::<D>(p));
            let mut best = f64::INFINITY;
            for q in p + 1..k {
                let gap = self.keys[q] - key;
                if gap * gap > best {
                    break;
                }
                best = best.min(d2(row, self.row::<D>(q)));
            }
            for q in (0..p).rev() {
                let gap = key - self.keys[q];
                if gap * gap > best {
                    break;
                }
                best = best.min(d2(row, self.row::<D>(q)));
            }
            out[self.order[p] as usize] = best;
        }
        out
    }

    /// Per centre `a` (by index), how far the lower bounds of its points can
    /// drop when the centres move by `moved` — Hamerly's bound with the
    /// largest move among the centres that can matter to those points, not
    /// among all. For a point `x` of `a` with upper bound `u ≤ reach[a]` and
    /// lower bound `l ≤ u + near[a]` (the nearest other centre is a second),
    /// any other centre `c` is at least `max(l, |c − c_a| − u)` away, so its
    /// move lowers the bound by at most `m_c − max(0, |c − c_a| − 2 reach[a]
    /// − near[a])`; centres farther along the axis cannot matter at all.
    /// These are the centres the bounds were made with (before they move).
    pub(super) fn lower_drops(&self, moved: &[f64], near: &[f64], reach: &[f64], out: &mut [f64]) {
        match self.dim {
            3 => self.lower_drops_in::<3>(moved, near, reach, out),
            6 => self.lower_drops_in::<6>(moved, near, reach, out),
            _ => self.lower_drops_in::<0>(moved, near, reach, out),
        }
    }

    fn lower_drops_in<const D: usize>(
        &self,
        moved: &[f64],
        near: &[f64],
        reach: &[f64],
        out: &mut [f64],
    ) {
        let k = self.keys.len();
        // The moves in the sweep's order, and the largest of them from each
        // place to either end.
        let step: Vec<f64> = self.order.iter().map(|&c| moved[c as usize]).collect();
        let (mut to_end, mut to_start) = (step.clone(), step.clone());
        for q in (0..k.saturating_sub(1)).rev() {
            to_end[q] = larger(to_end[q], to_end[q + 1]);
        }
        for q in 1..k {
            to_start[q] = larger(to_start[q], to_start[q - 1]);
        }
        for p in 0..k {
            let a = self.order[p] as usize;
            let (key, row) = (self.keys[p], self.row::<D>(p));
            let base = 2.0 * reach[a] + near[a];
            let mut drop = 0.0f64;
            // Outwards on each side until a gap along the axis whose room
            // covers the largest move still ahead (a centre is at least the
            // gap away, less a rounding); only a centre moving more than the
            // drop so far can add to it.
            for q in p + 1..k {
                if covers(self.keys[q] - key, base, to_end[q], drop) {
                    break;
                }
                if step[q] > drop {
                    drop = larger(drop, step[q] - room(d2(row, self.row::<D>(q)).sqrt(), base));
                }
            }
            for q in (0..p).rev() {
                if covers(key - self.keys[q], base, to_start[q], drop) {
                    break;
                }
                if step[q] > drop {
                    drop = larger(drop, step[q] - room(d2(row, self.row::<D>(q)).sqrt(), base));
                }
            }
            out[a] = drop;
        }
    }
}
