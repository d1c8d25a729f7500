//! The centres in order along one axis, for Hamerly's two searches over all
//! of them: a point's two closest centres, and each centre's nearest other.
//! A centre `|c_axis − x_axis|` away along the axis is at least that far in
//! all (and in floating point: `d2` adds non-negative squares to the axis's,
//! and rounding is monotone), so a search outwards from `x_axis` stops once
//! the gap alone exceeds the best distance it must beat. The answers are the
//! full scans' exactly — values, and the first index among equal distances —
//! at a cost that grows with the centres in a slab, not with all `k`.

use super::{d2, Points};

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
        let dim = centers.dim;
        let mut order: Vec<u32> = (0..centers.len() as u32).collect();
        order.sort_by(|&a, &b| {
            centers.row(a as usize)[axis]
                .total_cmp(&centers.row(b as usize)[axis])
                .then(a.cmp(&b))
        });
        let keys = order
            .iter()
            .map(|&c| centers.row(c as usize)[axis])
            .collect();
        let rows = order
            .iter()
            .flat_map(|&c| centers.row(c as usize).to_vec())
            .collect();
        Self {
            axis,
            dim,
            keys,
            order,
            rows,
        }
    }

    fn row(&self, place: usize) -> &[f64] {
        &self.rows[place * self.dim..(place + 1) * self.dim]
    }

    /// The closest centre to `xi` (the smallest index among equals), and the
    /// distances to it and to the second closest, as a scan of every centre
    /// in index order finds them. `None` where no distance compares (NaN).
    pub(super) fn two_closest(&self, xi: &[f64]) -> Option<(u32, f64, f64)> {
        let key = xi[self.axis];
        let k = self.keys.len();
        let mut right = self.keys.partition_point(|&v| v < key);
        let mut left = right;
        let (mut b1, mut b2, mut a) = (f64::INFINITY, f64::INFINITY, u32::MAX);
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
            // The nearer side next; past `b2` on both sides no centre can enter.
            let (gap, place) = if gl <= gr {
                (gl, left.wrapping_sub(1))
            } else {
                (gr, right)
            };
            if !(gap * gap <= b2) {
                break;
            }
            if gl <= gr {
                left -= 1;
            } else {
                right += 1;
            }
            let c = self.order[place];
            let d = d2(xi, self.row(place));
            if d < b1 || (d == b1 && c < a) {
                b2 = b1;
                b1 = d;
                a = c;
            } else if d < b2 {
                b2 = d;
            }
        }
        (a != u32::MAX).then(|| (a, b1.sqrt(), b2.sqrt()))
    }

    /// Per centre (by index), the squared distance to its nearest other centre.
    pub(super) fn nearest_others(&self) -> Vec<f64> {
        let k = self.keys.len();
        let mut out = vec![f64::INFINITY; k];
        for p in 0..k {
            let (key, row) = (self.keys[p], self.row(p));
            let mut best = f64::INFINITY;
            for q in p + 1..k {
                let gap = self.keys[q] - key;
                if gap * gap > best {
                    break;
                }
                best = best.min(d2(row, self.row(q)));
            }
            for q in (0..p).rev() {
                let gap = key - self.keys[q];
                if gap * gap > best {
                    break;
                }
                best = best.min(d2(row, self.row(q)));
            }
            out[self.order[p] as usize] = best;
        }
        out
    }
}
