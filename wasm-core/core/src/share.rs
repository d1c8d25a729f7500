//! Whole-groom work split by layer between workers (the app's worker pool).
//!
//! Layers are independent for render-hair binding, k-means and the mover, so
//! a pool of wasm instances can each take some of them and the caller joins
//! the parts in layer order. Every worker holds the same groom, so each
//! computes the same [`assign`]ment from the same costs and needs only its
//! own [`Share`]: no worker has to be told which layers are its.

use crate::error::GroomError;

/// Part `index` of `of` of some whole-groom work (`Share::WHOLE`: all of it).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Share {
    pub index: usize,
    pub of: usize,
}

impl Share {
    /// The whole work, on one worker.
    pub const WHOLE: Share = Share { index: 0, of: 1 };

    /// Part `index` of `of`; `of ≥ 1` and `index < of`.
    pub fn new(index: usize, of: usize) -> Result<Share, GroomError> {
        if of == 0 || index >= of {
            return Err(GroomError::InvalidParameter {
                name: "share",
                value: index as f64,
                expected: "a part index below the number of parts (at least one)",
            });
        }
        Ok(Share { index, of })
    }

    /// Whether this part computes layer `li` under `owners` (from [`assign`]).
    pub fn owns(&self, owners: &[usize], li: usize) -> bool {
        owners[li] == self.index
    }
}

/// The part that computes each layer: longest processing time first (each
/// layer, costliest first, goes to the least loaded part; ties to the lower
/// index), so the parts' totals stay within the largest layer's cost of each
/// other. Deterministic for the same `costs` and `of`.
pub fn assign(costs: &[f64], of: usize) -> Vec<usize> {
    let of = of.max(1);
    let mut order: Vec<usize> = (0..costs.len()).collect();
    // Stable sort: equal costs keep layer order.
    order.sort_by(|&a, &b| key(costs[b]).total_cmp(&key(costs[a])));
    let mut load = vec![0.0f64; of];
    let mut owner = vec![0usize; costs.len()];
    for li in order {
        let mut best = 0;
        for p in 1..of {
            if load[p] < load[best] {
                best = p;
            }
        }
        owner[li] = best;
        load[best] += key(costs[li]);
    }
    owner
}

/// A cost as the partition reads it: negative and non-finite costs count as none.
fn key(c: f64) -> f64 {
    if c.is_finite() && c > 0.0 {
        c
    } else {
        0.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn one_part_owns_every_layer() {
        assert_eq!(assign(&[3.0, 0.0, 7.0], 1), vec![0, 0, 0]);
        assert_eq!(assign(&[], 4), Vec::<usize>::new());
    }

    #[test]
    fn longest_first_balances_and_is_deterministic() {
        let costs = [5.0, 1.0, 4.0, 3.0, 3.0, f64::NAN, -2.0];
        let a = assign(&costs, 2);
        assert_eq!(a, assign(&costs, 2));
        let mut load = [0.0; 2];
        for (li, &p) in a.iter().enumerate() {
            load[p] += key(costs[li]);
        }
        // LPT: 5 → 0, 4 → 1, 3 → 1, 3 → 0, 1 → 0 or 1: totals 8/8 or 9/7.
        assert!((load[0] - load[1]).abs() <= 5.0, "{load:?}");
        assert_eq!(load[0] + load[1], 16.0);
        // More parts than layers: each costly layer has a part of its own.
        let b = assign(&[2.0, 1.0, 3.0], 5);
        assert_eq!(b, vec![1, 2, 0]);
    }

    #[test]
    fn a_share_outside_its_parts_is_refused() {
        assert!(Share::new(0, 0).is_err());
        assert!(Share::new(2, 2).is_err());
        assert_eq!(Share::new(1, 2).unwrap(), Share { index: 1, of: 2 });
    }
}
