//! D² sampling for k-means++ without a running sum over every point per
//! centre. The weights are summed in blocks of [`BLOCK`] points; a draw finds
//! its block among the blocks' running sums, then its point within the block.
//! Only the blocks whose points changed are summed again. numpy's
//! `searchsorted(cumsum(w), r)` visits all `n` weights per centre, one
//! dependent addition after another: on the full demo that was 1.4 million
//! serial additions per k-means run. Here a centre costs `n / BLOCK`
//! additions, each draw at most `BLOCK` more, and each point that moved to
//! the new centre at most `BLOCK` (its block summed again).
//!
//! A draw is the point where a running sum of the weights first reaches `r`,
//! as numpy's; only the order of the additions differs (blocks first), so
//! the point can differ from a single running sum's only where `r` lies
//! within rounding of a boundary between two points. A point of weight 0 is
//! never drawn for `r > 0`.

/// Points per block. On the full demo 4, 8 and 16 measured the same (the
/// blocks' running sums fall as it grows, the re-summing of moved points'
/// blocks rises).
pub(super) const BLOCK: usize = 16;

pub(super) struct Draw {
    /// The sum of each block's weights, in order within it.
    sums: Vec<f64>,
    /// The running sum of `sums`.
    running: Vec<f64>,
    /// Whether a block's weights changed since its sum was made, and those
    /// blocks in a list.
    stale: Vec<bool>,
    to_sum: Vec<usize>,
}

/// The sum of `w` in order.
#[inline]
fn total(w: &[f64]) -> f64 {
    let mut acc = 0.0;
    for &v in w {
        acc += v;
    }
    acc
}

impl Draw {
    pub(super) fn new(w: &[f64]) -> Self {
        let sums: Vec<f64> = w.chunks(BLOCK).map(total).collect();
        let blocks = sums.len();
        let mut draw = Self {
            sums,
            running: vec![0.0; blocks],
            stale: vec![false; blocks],
            to_sum: Vec::new(),
        };
        draw.run();
        draw
    }

    fn run(&mut self) {
        let mut acc = 0.0;
        for (r, &s) in self.running.iter_mut().zip(&self.sums) {
            acc += s;
            *r = acc;
        }
    }

    /// The sum of every weight (the potential).
    pub(super) fn potential(&self) -> f64 {
        self.running.last().copied().unwrap_or(0.0)
    }

    /// Point `i`'s weight changed in `w`.
    #[inline]
    pub(super) fn changed(&mut self, i: usize) {
        let b = i / BLOCK;
        if !self.stale[b] {
            self.stale[b] = true;
            self.to_sum.push(b);
        }
    }

    /// Sum the changed blocks of `w` again.
    pub(super) fn refresh(&mut self, w: &[f64]) {
        if self.to_sum.is_empty() {
            return;
        }
        for &b in &self.to_sum {
            self.sums[b] = total(&w[b * BLOCK..((b + 1) * BLOCK).min(w.len())]);
            self.stale[b] = false;
        }
        self.to_sum.clear();
        self.run();
    }

    /// The first point at which the running sum of `w` reaches `r` (the
    /// last point of positive weight where rounding leaves `r` past every
    /// sum; the last point where there is none).
    pub(super) fn pick(&self, w: &[f64], r: f64) -> usize {
        let n = w.len();
        let blocks = self.running.len();
        let b = self.running.partition_point(|&v| v < r).min(blocks - 1);
        let start = b * BLOCK;
        let block = &w[start..(start + BLOCK).min(n)];
        let rest = r - if b > 0 { self.running[b - 1] } else { 0.0 };
        let mut acc = 0.0;
        for (j, &v) in block.iter().enumerate() {
            acc += v;
            if acc >= rest {
                return start + j;
            }
        }
        match block.iter().rposition(|&v| v > 0.0) {
            Some(j) => start + j,
            None => (start + block.len()).min(n) - 1,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::{Draw, BLOCK};
    use crate::rng::Rng;

    /// numpy's `searchsorted(cumsum(w), r)`, clamped as k-means++ clamps it.
    fn one_running_sum(w: &[f64], r: f64) -> usize {
        let mut acc = 0.0;
        let cum: Vec<f64> = w
            .iter()
            .map(|v| {
                acc += v;
                acc
            })
            .collect();
        cum.partition_point(|&v| v < r).min(w.len() - 1)
    }

    /// Whole-number weights add without rounding, so the blocks' sums are the
    /// single running sum's exactly: every draw, at every boundary and between,
    /// must be its point — before and after weights change (runs of zeros,
    /// sizes that are not a multiple of the block, one point).
    #[test]
    fn a_draw_is_the_point_where_one_running_sum_reaches_r() {
        let mut rng = Rng::new(11);
        for n in [1, 2, BLOCK - 1, BLOCK, BLOCK + 1, 5 * BLOCK + 3, 400] {
            let mut w: Vec<f64> = (0..n)
                .map(|i| {
                    if i % 7 < 3 {
                        0.0
                    } else {
                        (rng.uniform() * 9.0).floor()
                    }
                })
                .collect();
            let mut draw = Draw::new(&w);
            for round in 0..4 {
                let total: f64 = w.iter().sum();
                assert_eq!(draw.potential(), total, "n {n}, round {round}");
                if total > 0.0 {
                    let mut rs: Vec<f64> = (0..=total as usize).map(|v| v as f64).collect();
                    rs.extend((0..200).map(|_| rng.uniform() * total));
                    for r in rs.into_iter().filter(|&r| r > 0.0) {
                        let got = draw.pick(&w, r);
                        assert_eq!(got, one_running_sum(&w, r), "n {n}, round {round}, r {r}");
                        assert!(w[got] > 0.0, "a point of weight 0 drawn (n {n}, r {r})");
                    }
                }
                // Some weights fall, as points move to a new centre.
                for i in 0..n {
                    if rng.uniform() < 0.3 {
                        w[i] = (w[i] * rng.uniform()).floor();
                        draw.changed(i);
                    }
                }
                draw.refresh(&w);
            }
        }
    }

    /// Real weights: a draw never lands on a point of weight 0, even where
    /// rounding leaves `r` past the last sum, and lands where a running sum
    /// reaches `r` to within rounding.
    #[test]
    fn a_draw_of_real_weights_lands_on_a_weighted_point() {
        let mut rng = Rng::new(5);
        let mut w: Vec<f64> = (0..333)
            .map(|i| {
                if i % 5 == 0 {
                    0.0
                } else {
                    rng.uniform().powi(6) * 1e-3
                }
            })
            .collect();
        w[332] = 0.0;
        let draw = Draw::new(&w);
        let pot = draw.potential();
        for r in (0..2000).map(|_| rng.uniform() * pot).chain([
            pot,
            pot * (1.0 + 1e-15),
            f64::MIN_POSITIVE,
        ]) {
            let i = draw.pick(&w, r);
            assert!(w[i] > 0.0, "r {r}: point {i} of weight 0");
            let before: f64 = w[..i].iter().sum();
            assert!(
                before < r * (1.0 + 1e-12),
                "r {r}: point {i} starts at {before}"
            );
            assert!(
                before + w[i] >= r * (1.0 - 1e-12) || i == 331,
                "r {r}: point {i}"
            );
        }
    }
}
